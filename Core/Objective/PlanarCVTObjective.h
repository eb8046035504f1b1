// The CVT energy of n sites in a polygonal domain (paper eq. 1).
//
// Wraps RestrictedVoronoi2D as an Objective: F, its gradient 2 m_i (x_i - c_i)
// and, for the second-order methods, the exact Hessian. Step control keeps
// sites inside the domain: admissibleStep() returns the largest step for
// which the path of every site, x_i + s d_i for s in [0, t], stays in the
// closed domain (the line search evaluates points anywhere on it), and a
// site pressed against the boundary (in a non-convex domain its centroid can
// lie outside) slides along the boundary (or, in a corner, waits) rather
// than blocking all the others; stationarity() discounts the part of its
// gradient that points out, so such constrained CVTs converge.
// The Lloyd map sends a
// site to its centroid; in a non-convex domain the centroid can fall outside,
// then the site moves to the nearest domain point instead.
#ifndef CVT_OBJECTIVE_PLANARCVTOBJECTIVE_H
#define CVT_OBJECTIVE_PLANARCVTOBJECTIVE_H

#include "Optimization/Objective.h"
#include "Voronoi/RestrictedVoronoi2D.h"

#include <vector>

namespace cvt
{

class PlanarCVTObjective : public Objective
{
public:
  PlanarCVTObjective(const PolygonDomain& domain, const Density& density, Eigen::Index sites);

  int dimension() const override { return 2; }
  Eigen::Index numberOfSites() const override { return Sites; }

  using Objective::evaluate;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* hessian) override;

  const Eigen::VectorXd& masses() const override { return Diagram.masses(); }
  const Eigen::VectorXd& centroids() const override { return Diagram.centroids(); }
  void lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const override;
  double admissibleStep(
    const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const override;
  int freezeBlockedSites(const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const override;
  bool isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const override;
  double stationarity(const Eigen::VectorXd& x, const Eigen::VectorXd& g) const override;
  void feasibleGradient(
    const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) const override;
  bool hasHessian() const override { return true; }

  const PolygonDomain& domain() const { return Domain; }
  const RestrictedVoronoi2D& diagram() const { return Diagram; }

private:
  /// Largest t' <= t with the path x_i + s d_i, s in [0, t'], in the domain
  /// (x_i inside); `candidates` is scratch space.
  double siteStep(const Eigen::VectorXd& x, const Eigen::VectorXd& d, Eigen::Index i, double t,
    std::vector<int>& candidates) const;
  /// The same for the path xi + s di of one point.
  double pathStep(const Point2& xi, const Point2& di, double t, std::vector<int>& candidates) const;

  /// How close to the boundary a site counts as on it.
  double onBoundaryDistance() const;

  /// The projection of v onto the tangent cone of the walls (the
  /// directions that point into none of them): v along one wall, or along
  /// the wall of a convex corner that keeps the most of it; zero when no
  /// direction is left.
  static Point2 tangentialPart(Point2 v, const std::vector<PolygonDomain::NearbyWall>& walls);

  const PolygonDomain Domain; // copies share the domain's data
  Eigen::Index Sites;
  RestrictedVoronoi2D Diagram;
};

} // namespace cvt

#endif
