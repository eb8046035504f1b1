#include "Remesh/MeshQuality.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace cvt
{

MeshQuality measureMeshQuality(const std::vector<Point3>& points, const std::vector<Triangle>& triangles)
{
  MeshQuality q;
  q.Triangles = static_cast<long long>(triangles.size());
  if (triangles.empty())
  {
    return q;
  }
  q.MinimumAngle = 180.0;
  long long below30 = 0;
  double sumMinimum = 0.0;
  std::map<std::pair<int, int>, int> edgeCount;
  for (const Triangle& t : triangles)
  {
    double smallest = 180.0;
    for (int k = 0; k < 3; ++k)
    {
      const Eigen::Vector3d u = points[t[(k + 1) % 3]] - points[t[k]];
      const Eigen::Vector3d v = points[t[(k + 2) % 3]] - points[t[k]];
      const double angle = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
      smallest = std::min(smallest, angle);
      const int a = t[k], b = t[(k + 1) % 3];
      ++edgeCount[{ std::min(a, b), std::max(a, b) }];
    }
    q.MinimumAngle = std::min(q.MinimumAngle, smallest);
    sumMinimum += smallest;
    below30 += smallest < 30.0;
  }
  q.MeanMinimumAngle = sumMinimum / static_cast<double>(triangles.size());
  q.FractionBelow30 = static_cast<double>(below30) / static_cast<double>(triangles.size());

  std::vector<int> valence(points.size(), 0);
  std::vector<char> used(points.size(), 0), boundary(points.size(), 0);
  for (const auto& [edge, count] : edgeCount)
  {
    ++valence[edge.first];
    ++valence[edge.second];
    used[edge.first] = used[edge.second] = 1;
    if (count == 1)
    {
      boundary[edge.first] = boundary[edge.second] = 1;
    }
  }
  long long six = 0;
  for (std::size_t v = 0; v < points.size(); ++v)
  {
    q.Vertices += used[v];
    if (used[v] && !boundary[v])
    {
      ++q.InteriorVertices;
      six += valence[v] == 6;
    }
  }
  q.InteriorValence6 = q.InteriorVertices > 0 ? static_cast<double>(six) / static_cast<double>(q.InteriorVertices) : 0.0;
  return q;
}

namespace
{
// sup over the sample points of `from` of the distance to `to`.
double oneSided(const SurfaceDomain& from, const SurfaceDomain& to, int subdivisions)
{
  const std::vector<Point3>& v = from.vertices();
  const std::vector<Triangle>& triangles = from.triangles();
  return tbb::parallel_reduce(
    tbb::blocked_range<std::size_t>(0, triangles.size(), 64), 0.0,
    [&](const tbb::blocked_range<std::size_t>& r, double largest) {
      for (std::size_t t = r.begin(); t != r.end(); ++t)
      {
        const Point3 &a = v[triangles[t][0]], &b = v[triangles[t][1]], &c = v[triangles[t][2]];
        for (int i = 0; i <= subdivisions; ++i)
        {
          for (int j = 0; i + j <= subdivisions; ++j)
          {
            const double s = static_cast<double>(i) / subdivisions, u = static_cast<double>(j) / subdivisions;
            const Point3 p = a + s * (b - a) + u * (c - a);
            largest = std::max(largest, (to.closestPoint(p).Position - p).norm());
          }
        }
      }
      return largest;
    },
    [](double x, double y) { return std::max(x, y); });
}
} // namespace

double hausdorffDistance(const SurfaceDomain& a, const SurfaceDomain& b, int subdivisions)
{
  const int steps = std::max(1, subdivisions);
  return std::max(oneSided(a, b, steps), oneSided(b, a, steps));
}

} // namespace cvt
