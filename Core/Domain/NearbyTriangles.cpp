#include "Domain/NearbyTriangles.h"

#include "Common/Errors.h"

#include <algorithm>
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
  , Margin(1e-9 *
      std::max({ domain.diagonal(), domain.lowerCorner().cwiseAbs().maxCoeff(),
        domain.upperCorner().cwiseAbs().maxCoeff() }))
  , Lists(static_cast<std::size_t>(sites))
  , Renewals(static_cast<std::size_t>(sites), 0)
{
  if (!(skin > 0.0) || !std::isfinite(skin))
  {
    throw InvalidArgumentError("the skin of the nearby-triangle lists must be finite and > 0, got " +
      std::to_string(skin));
  }
  const std::vector<Point3>& v = domain.vertices();
  const std::vector<Triangle>& triangles = domain.triangles();
  const std::vector<Eigen::Vector3d>& normals = domain.normals();
  PlaneOffsets.resize(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
  {
    PlaneOffsets[f] = normals[f].dot(v[triangles[f][0]]);
  }
}

SurfacePoint NearbyTriangles::nearestListed(
  const List& list, const Point3& p, int hintFace, double& distance2) const
{
  const std::vector<Point3>& v = Domain.vertices();
  const std::vector<Triangle>& triangles = Domain.triangles();
  const std::vector<Eigen::Vector3d>& normals = Domain.normals();
  // A triangle is no nearer than its plane. The triangle the point was
  // near (hint) bounds the distance first; a listed triangle whose plane
  // is farther by more than a margin far above rounding (so that skipping
  // changes no answer) is not computed. For a point near a smooth surface
  // that skips most of them. (The margin also covers the rounding of
  // n.p - n.v0 far from the origin: it scales with the coordinates.)
  double bound = std::numeric_limits<double>::infinity();
  Point3 hinted = Point3::Zero();
  if (hintFace >= 0 && hintFace < static_cast<int>(triangles.size()))
  {
    const Triangle& t = triangles[hintFace];
    hinted = closestPointOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]);
    bound = (hinted - p).norm() + Margin;
  }
  SurfacePoint best;
  distance2 = std::numeric_limits<double>::infinity();
  for (int f : list.Faces) // increasing index: ties go to the lowest
  {
    if (f != hintFace && std::abs(normals[f].dot(p) - PlaneOffsets[f]) > bound)
    {
      continue;
    }
    const Triangle& t = triangles[f];
    const Point3 q = f == hintFace ? hinted : closestPointOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]);
    const double d2 = (q - p).squaredNorm();
    if (d2 < distance2)
    {
      distance2 = d2;
      best.Position = q;
      best.Face = f;
      bound = std::min(bound, std::sqrt(d2) + Margin);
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
    const SurfacePoint found = nearestListed(list, p, hintFace, d2);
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
  SurfacePoint found = nearestListed(list, p, hintFace, d2);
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
