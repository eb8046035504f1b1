// The function every optimizer minimises.
//
// X = (x_1, ..., x_n) stacks the coordinates of n sites in d dimensions
// (x_i occupies entries [d*i, d*i + d)). An Objective evaluates the CVT energy
// F(X) = sum_i \int_{Omega_i} rho(x) |x - x_i|^2 (paper eq. 1), its gradient
// dF/dx_i = 2 m_i (x_i - c_i) (eq. 2) and, when it can, the sparse Hessian
// (paper §4.3). Optimizers see only this interface, so Lloyd, L-BFGS, Newton
// and their variants run unchanged on 2D, 3D and surface problems.
#ifndef CVT_OPTIMIZATION_OBJECTIVE_H
#define CVT_OPTIMIZATION_OBJECTIVE_H

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace cvt
{

class Objective
{
public:
  virtual ~Objective() = default;

  /// Coordinates per site: 2 for planar problems, 3 for volumes and surfaces.
  virtual int dimension() const = 0;

  /// Number of sites n. X has n * dimension() entries.
  virtual Eigen::Index numberOfSites() const = 0;

  Eigen::Index size() const { return numberOfSites() * dimension(); }

  /// F(X); writes dF/dX into `gradient` (resized as needed). When `hessian` is
  /// not null and hasHessian() is true, also assembles the exact Hessian.
  /// Throws cvt::Error when X cannot be evaluated (e.g. duplicate sites).
  virtual double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* hessian) = 0;

  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)
  {
    return this->evaluate(x, gradient, nullptr);
  }

  /// Per-site masses m_i of the last evaluation.
  virtual const Eigen::VectorXd& masses() const = 0;

  /// Per-site centroids c_i of the last evaluation, stacked like X.
  virtual const Eigen::VectorXd& centroids() const = 0;

  /// The Lloyd map T(X) at the last evaluated X: the centroids, made
  /// admissible (on a surface: the constrained centroids, i.e. projected).
  /// Sites whose cell is empty stay where they are.
  virtual void lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const = 0;

  /// Step control (paper §5.1): the largest t in [0, tMax] such that every
  /// site of X + t D is admissible (inside the domain). Default: tMax.
  virtual double admissibleStep(
    const Eigen::VectorXd& /*x*/, const Eigen::VectorXd& /*d*/, double tMax) const
  {
    return tMax;
  }

  /// Active-set step control: for every site that admissibleStep() would
  /// stop before BlockedStepFraction of the trial step t — a site pressed
  /// against the domain boundary — the direction is made to slide along the
  /// boundary where the domain allows, else zeroed, so that the site does
  /// not block the others; returns how many were changed. Default: none.
  static constexpr double BlockedStepFraction = 0.01;
  virtual int freezeBlockedSites(
    const Eigen::VectorXd& /*x*/, Eigen::VectorXd& /*d*/, double /*t*/) const
  {
    return 0;
  }

  /// The first-order (KKT) stationarity measure the optimizers stop on and
  /// report as |grad F|: the norm of the steepest feasible descent, i.e. of
  /// -g projected onto the cone of directions that keep each site in the
  /// domain. It is |g| for sites away from the boundary; in a non-convex
  /// domain the centroid of a site's cell can lie outside, and the
  /// constrained CVT holds that site on the boundary with g_i pointing out,
  /// where only the tangential part of g_i counts. Default: |g|.
  virtual double stationarity(const Eigen::VectorXd& /*x*/, const Eigen::VectorXd& g) const
  {
    return g.norm();
  }

  /// The gradient as feasible motion sees it: g less, for each site held
  /// on the boundary, the part of g_i that only presses it out (its normal
  /// force); -out is the steepest feasible descent. L-BFGS builds its directions
  /// and correction pairs from it, so that the pressing forces, which no
  /// step can relieve, do not leak into the other sites' directions through
  /// the inverse Hessian approximation. An objective that overrides it must
  /// keep stationarity() equal to |out|: L-BFGS reports the norm of the
  /// feasible gradient it already holds instead of asking again.
  /// Default: out = g.
  virtual void feasibleGradient(
    const Eigen::VectorXd& /*x*/, const Eigen::VectorXd& g, Eigen::VectorXd& out) const
  {
    out = g;
  }

  /// Whether site `site` of X is admissible (inside the closed domain);
  /// Lloyd–Newton (paper §5.2) counts the sites a Newton step moves out.
  /// Default: every site is (no constraint, like admissibleStep()).
  virtual bool isAdmissible(const Eigen::VectorXd& /*x*/, Eigen::Index /*site*/) const
  {
    return true;
  }

  /// Maps a trial point back onto the constraint set; surface CVT projects
  /// each site to its nearest surface point (paper §6.1). Default: identity.
  virtual void retract(Eigen::VectorXd& /*x*/) const {}

  /// Whether evaluate() can assemble the exact Hessian.
  virtual bool hasHessian() const { return false; }
};

} // namespace cvt

#endif
