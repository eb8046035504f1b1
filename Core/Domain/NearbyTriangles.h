// Exact nearest surface points for sites that move a little at a time.
//
// Each site keeps the list of triangles within a radius R_i of an anchor
// point a_i (Verlet-style, as Voronoi/SiteNeighborhoods.h does for sites).
// For a query p, let d be the distance to the nearest listed triangle: any
// triangle nearer to p than d lies within d + |p - a_i| of a_i, hence is
// listed when d + |p - a_i| <= R_i, and the listed nearest is the nearest
// of the whole surface. Otherwise the list is renewed around p, with R_i =
// (distance to the triangle the site was on) + a skin, by one ball query
// of the AABB tree. The answer depends only on p (ties between equally
// near triangles go to the lowest index), not on the lists' history.
//
// Closest points on a triangle are computed here (after Ericson,
// Real-Time Collision Detection 5.1.5): a few listed triangles cost far
// less than a traversal of the tree from its root per query. A listed
// triangle whose plane is farther than the best distance so far (the hint
// triangle's first) is skipped: for points near the surface, most are.
#ifndef CVT_DOMAIN_NEARBYTRIANGLES_H
#define CVT_DOMAIN_NEARBYTRIANGLES_H

#include "Domain/SurfaceDomain.h"

#include <vector>

namespace cvt
{

class NearbyTriangles
{
public:
  /// Lists for `sites` sites on `domain` (held by reference), renewed with
  /// a skin of `skin` (a length, > 0).
  NearbyTriangles(const SurfaceDomain& domain, Eigen::Index sites, double skin);

  /// The nearest surface point to p for site i; `hintFace` is a triangle
  /// near p (e.g. where the site was), or -1. Calls for different sites may
  /// run concurrently; calls for one site may not.
  SurfacePoint closestPoint(Eigen::Index i, const Point3& p, int hintFace);

  /// Lists renewed so far (all sites).
  long long renewals() const;

private:
  struct List
  {
    Point3 Anchor = Point3::Zero();
    double Radius = -1.0; // no list yet
    std::vector<int> Faces;
  };
  // Nearest of the listed triangles of `list` to p (Face -1 if none);
  // hintFace (or -1) is a triangle p is likely nearest to.
  SurfacePoint nearestListed(const List& list, const Point3& p, int hintFace, double& distance2) const;

  const SurfaceDomain& Domain;
  double Skin;
  double Margin; // a length far above rounding, far below the distances compared
  std::vector<double> PlaneOffsets; // n_f . v0_f: the plane of each triangle
  std::vector<List> Lists;
  std::vector<long long> Renewals; // per site, summed on request
};

/// Closest point to p on the triangle (a, b, c).
Point3 closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c);

} // namespace cvt

#endif
