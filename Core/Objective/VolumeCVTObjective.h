// The CVT energy of n sites in a polyhedral domain (paper eq. 1, in 3D).
//
// Wraps RestrictedVoronoi3D as an Objective: F, its gradient
// 2 m_i (x_i - c_i) and, for the second-order methods, the exact Hessian.
// Step control keeps sites inside the domain: admissibleStep() returns the
// largest step for which every site stays in the closed domain along its
// segment. The Lloyd map sends a site to its centroid; in a non-convex
// domain the centroid can fall outside, then the site moves to the nearest
// domain point instead.
//
// The constrained CVT (as in the plane, PlanarCVTObjective): in a
// non-convex domain the centroid of a site's cell can lie beyond a wall,
// and the minimum holds that site on the wall with grad F pointing out.
// stationarity() is the KKT measure, the norm of feasibleGradient(): for a
// site within onBoundaryDistance() of the boundary only the projection of
// -g_i onto the cone of directions the nearby walls admit,
// {u : u . n_k <= 0}, counts (L-BFGS builds its directions from it).
// freezeBlockedSites() lets a site whose step a wall blocks slide along the
// walls (that projection, tilted slightly inward: at most 1e-3 of it, a
// tenth of its descent, and never farther at the trial step than half the
// on-boundary distance the site has left), half the way when the next wall
// stops the slide, instead of stopping it.
#ifndef CVT_OBJECTIVE_VOLUMECVTOBJECTIVE_H
#define CVT_OBJECTIVE_VOLUMECVTOBJECTIVE_H

#include "Optimization/Objective.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include <vector>

namespace cvt
{

class VolumeCVTObjective : public Objective
{
public:
  VolumeCVTObjective(const PolyhedronDomain& domain, const Density& density, Eigen::Index sites);

  int dimension() const override { return 3; }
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
  double stationarity(const Eigen::VectorXd& x, const Eigen::VectorXd& g) const override;
  void feasibleGradient(
    const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) const override;
  bool isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const override;
  bool hasHessian() const override { return true; }

  const PolyhedronDomain& domain() const { return Domain; }
  const RestrictedVoronoi3D& diagram() const { return Diagram; }
  /// For settings such as RestrictedVoronoi3D::setNeighborClipping.
  RestrictedVoronoi3D& diagram() { return Diagram; }

  /// A boundary triangle near a point: its outward unit normal and its
  /// distance from the point.
  struct NearbyWall
  {
    Point3 OutwardNormal;
    double Distance;
  };

  /// The boundary triangles within `radius` of p (closed), in the order of
  /// the triangles: the walls holding a site on or next to the boundary.
  void wallsNear(const Point3& p, double radius, std::vector<NearbyWall>& walls) const;

  /// The Euclidean projection of v onto the cone {u : u . n_k <= 0 for
  /// every wall normal n_k}: the directions that keep a point on those
  /// walls inside.
  static Point3 tangentialPart(const Point3& v, const std::vector<Point3>& normals);
  static Point3 tangentialPart(const Point3& v, const std::vector<NearbyWall>& walls);

  /// Sites this close to the boundary are on it (1e-9 of the diagonal of the
  /// domain's bounding box): blocked sites come to rest on a wall geometrically.
  double onBoundaryDistance() const;

private:
  const PolyhedronDomain& Domain;
  Eigen::Index Sites;
  RestrictedVoronoi3D Diagram;
};

} // namespace cvt

#endif
