#include "Domain/NearbyTriangles.h"

#include "Common/Errors.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace cvt
{

Point3 closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c)
{
  // The Voronoi regions of the triangle's vertices, edges and face in turn.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0)
  {
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3)
  {
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
  {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6)
  {
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
  {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
  {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

NearbyTriangles::NearbyTriangles(const SurfaceDomain& domain, Eigen::Index sites, double skin)
  : Domain(domain)
  , Skin(skin)
  , Lists(static_cast<std::size_t>(sites))
  , Renewals(static_cast<std::size_t>(sites), 0)
{
  if (!(skin > 0.0) || !std::isfinite(skin))
  {
    throw InvalidArgumentError("the skin of the nearby-triangle lists must be finite and > 0, got " +
      std::to_string(skin));
  }
}

SurfacePoint NearbyTriangles::nearestListed(const List& list, const Point3& p, double& distance2) const
{
  const std::vector<Point3>& v = Domain.vertices();
  const std::vector<Triangle>& triangles = Domain.triangles();
  SurfacePoint best;
  distance2 = std::numeric_limits<double>::infinity();
  for (int f : list.Faces) // increasing index: ties go to the lowest
  {
    const Triangle& t = triangles[f];
    const Point3 q = closestPointOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]);
    const double d2 = (q - p).squaredNorm();
    if (d2 < distance2)
    {
      distance2 = d2;
      best.Position = q;
      best.Face = f;
    }
  }
  return best;
}

SurfacePoint NearbyTriangles::closestPoint(Eigen::Index i, const Point3& p, int hintFace)
{
  List& list = Lists[static_cast<std::size_t>(i)];
  double d2 = 0.0;
  if (list.Radius >= 0.0)
  {
    const SurfacePoint found = nearestListed(list, p, d2);
    if (found.Face >= 0 && std::sqrt(d2) + (p - list.Anchor).norm() <= list.Radius)
    {
      return found;
    }
  }
  // Renew around p: the nearest triangle is within the distance to the
  // hint (or to the nearest of the surface, without a usable hint).
  double reach = 0.0;
  const std::vector<Triangle>& triangles = Domain.triangles();
  if (hintFace >= 0 && hintFace < static_cast<int>(triangles.size()))
  {
    const Triangle& t = triangles[hintFace];
    const std::vector<Point3>& v = Domain.vertices();
    reach = (closestPointOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]) - p).norm();
  }
  else
  {
    reach = (Domain.closestPoint(p).Position - p).norm();
  }
  list.Anchor = p;
  list.Radius = reach + Skin;
  // A slightly larger ball: the tree's test rounds differently from ours.
  Domain.trianglesWithin(p, list.Radius * (1.0 + 1e-9), list.Faces);
  ++Renewals[static_cast<std::size_t>(i)];
  SurfacePoint found = nearestListed(list, p, d2);
  if (found.Face < 0)
  {
    found = Domain.closestPoint(p); // cannot happen: the hint's triangle is listed
  }
  return found;
}

long long NearbyTriangles::renewals() const
{
  return std::accumulate(Renewals.begin(), Renewals.end(), 0LL);
}

} // namespace cvt
