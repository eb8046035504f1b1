// The constrained CVT energy of n sites on a triangle surface (paper §6.1).
//
// F(X) = sum_i \int_{Omega_i} rho |x - x_i|^2 over the restricted Voronoi
// cells (Voronoi/RestrictedVoronoiSurface.h), for sites on the surface. Its
// gradient in space is 2 m_i (x_i - c_i); on the surface only the tangential
// part counts (paper eq. 7): g_i - (g_i . N) N with N the normal of the
// triangle x_i lies on. A site constrained to a curve (Domain/
// ConstraintCurves.h: a boundary loop, so that holes stay holes, or a
// feature line, so that creases stay sharp) moves along it: its gradient is
// projected on the direction u of the curve segment it is on, (g_i . u) u.
// A fixed site (a corner of the surface or the end of a feature line, see
// Sampling/SurfaceSites.h) does not move: its gradient is zero.
//
// The constraint is kept by the retraction (Objective::retract): after a
// step every site moves to its nearest surface point (Domain/NearbyTriangles.h
// over the CGAL AABB tree), a
// curve site to its nearest point of its own curve. A site on an open
// feature line stays inside it: the fixed site at its end is not reached. This makes F∘retract
// the function the optimizers see; on a face interior its gradient is
// exactly the projected gradient, so the line search's slopes are
// consistent. The Lloyd map is the constrained centroid of Du et al. 2003:
// the 3D centroid projected the same way.
//
// Step control (admissibleStep): the nearest-point projection is only
// faithful for moves that are small against the local sampling, otherwise a
// site can jump across a thin part of the surface. A step is therefore
// limited so that no site moves more than StepLimit times its cell's size
// sqrt(area) (default 1), and a site on an open feature line moves at most
// half the way to the line's end it heads for.
#ifndef CVT_OBJECTIVE_SURFACECVTOBJECTIVE_H
#define CVT_OBJECTIVE_SURFACECVTOBJECTIVE_H

#include "Domain/ConstraintCurves.h"
#include "Domain/NearbyTriangles.h"
#include "Optimization/Objective.h"
#include "Voronoi/RestrictedVoronoiSurface.h"

#include <vector>

namespace cvt
{

class SurfaceCVTObjective : public Objective
{
public:
  /// constraints[i]: FreeSite, FixedSite or the curve of site i
  /// (Sampling/SurfaceSites.h) among `curves`.
  SurfaceCVTObjective(const SurfaceDomain& domain, const ConstraintCurves& curves,
    const Density& density, std::vector<int> constraints);
  /// The same with the boundary loops as the only curves.
  SurfaceCVTObjective(
    const SurfaceDomain& domain, const Density& density, std::vector<int> constraints);

  int dimension() const override { return 3; }
  Eigen::Index numberOfSites() const override
  {
    return static_cast<Eigen::Index>(Constraints.size());
  }

  using Objective::evaluate;
  /// F(X) and the constrained (projected) gradient. X should be on the
  /// surface (retracted). No Hessian: `hessian` must be null.
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* hessian) override;

  const Eigen::VectorXd& masses() const override { return Diagram.masses(); }
  const Eigen::VectorXd& centroids() const override { return Diagram.centroids(); }
  void lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const override;
  double admissibleStep(
    const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const override;
  void retract(Eigen::VectorXd& x) const override;
  /// Sites on an open feature line that are pressed against its end sit
  /// the step out (active set) instead of blocking the others.
  int freezeBlockedSites(const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const override;

  /// The unconstrained gradient 2 m_i (x_i - c_i) of the last evaluation.
  const Eigen::VectorXd& spatialGradient() const { return SpatialGradient; }

  /// What evaluate() keeps of the diagram beyond the sums (default
  /// nothing: pieces and dual triangles cost time; ask before the final
  /// evaluation).
  void setRequest(const RestrictedVoronoiSurface::Request& request) { TheRequest = request; }

  /// Largest move of a site per step, in units of its cell size (> 0).
  void setStepLimit(double cellSizes);
  double stepLimit() const { return StepLimit; }

  const SurfaceDomain& domain() const { return Domain; }
  const ConstraintCurves& curves() const { return Curves; }
  const std::vector<int>& constraints() const { return Constraints; }
  RestrictedVoronoiSurface& diagram() { return Diagram; }
  const RestrictedVoronoiSurface& diagram() const { return Diagram; }

private:
  // The largest step t of site i along d that goes at most half the way to
  // the end of its open feature line (infinity for other sites).
  double lineEndStep(const Eigen::VectorXd& x, const Eigen::VectorXd& d, Eigen::Index i) const;
  // The nearest admissible point to p for site i (surface or its curve).
  Point3 project(Eigen::Index i, const Point3& p) const;

  const SurfaceDomain Domain;
  const ConstraintCurves Curves;
  std::vector<int> Constraints;
  // Per site, the triangles near it: exact nearest points without a tree
  // traversal per query (written by retract/lloydMap, one site per thread).
  mutable NearbyTriangles Nearby;
  RestrictedVoronoiSurface Diagram;
  Eigen::VectorXd SpatialGradient;
  std::vector<int> CurveSegments; // per site: its curve segment at the last evaluation
  RestrictedVoronoiSurface::Request TheRequest;
  double StepLimit = 1.0;
  // The last evaluation: its sites, projected gradient and request, and the
  // diagram's evaluation count after it (an evaluation at the same sites
  // returns these instead of computing the diagram again).
  Eigen::VectorXd LastX, LastGradient;
  RestrictedVoronoiSurface::Request LastRequest;
  long long LastEvaluations = -1;
  bool LastValid = false;
};

} // namespace cvt

#endif
