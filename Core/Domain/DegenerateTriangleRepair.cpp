#include "Domain/DegenerateTriangleRepair.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace cvt
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = std::array<int, 3>;

// A repair can make a neighbour's split triangle degenerate only when that
// neighbour was degenerate too; a few passes settle chains of them.
constexpr int MaximumPasses = 8;

std::uint64_t edgeKey(int a, int b)
{
  const auto low = static_cast<std::uint32_t>(std::min(a, b));
  const auto high = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(low) << 32) | high;
}

/// Triangles by undirected edge; removed triangles stay listed and are
/// skipped by the caller.
class EdgeTriangles
{
public:
  void add(const Triangle& t, int index)
  {
    for (int k = 0; k < 3; ++k)
    {
      Map[edgeKey(t[k], t[(k + 1) % 3])].push_back(index);
    }
  }
  const std::vector<int>& at(int a, int b) const
  {
    static const std::vector<int> none;
    const auto found = Map.find(edgeKey(a, b));
    return found == Map.end() ? none : found->second;
  }

private:
  std::unordered_map<std::uint64_t, std::vector<int>> Map;
};

bool isDegenerateTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  return CGAL::collinear(Kernel::Point_3(a.x(), a.y(), a.z()), Kernel::Point_3(b.x(), b.y(), b.z()),
           Kernel::Point_3(c.x(), c.y(), c.z())) ||
    (b - a).cross(c - a).squaredNorm() == 0.0;
}

/// Indices of the degenerate triangles.
std::vector<int> degenerateTriangles(
  const std::vector<Eigen::Vector3d>& points, const std::vector<Triangle>& triangles)
{
  std::vector<int> found;
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
  {
    const Triangle& tri = triangles[t];
    if (isDegenerateTriangle(points[tri[0]], points[tri[1]], points[tri[2]]))
    {
      found.push_back(t);
    }
  }
  return found;
}
} // namespace

long long removeDegenerateTriangles(const std::vector<Eigen::Vector3d>& points,
  std::vector<Triangle>& triangles, std::vector<int>& origin, std::vector<int>& left)
{
  const auto degenerate = [&](const Triangle& t) {
    return isDegenerateTriangle(points[t[0]], points[t[1]], points[t[2]]);
  };
  long long removed = 0;
  for (int pass = 0;; ++pass)
  {
    std::vector<int> candidates = degenerateTriangles(points, triangles);
    if (candidates.empty() || pass == MaximumPasses)
    {
      left = std::move(candidates);
      break;
    }
    EdgeTriangles edges;
    for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
    {
      edges.add(triangles[t], t);
    }
    std::vector<char> gone(triangles.size(), 0), touched(triangles.size(), 0);
    std::vector<Triangle> added;
    std::vector<int> addedOrigin;
    long long progress = 0;
    for (int t : candidates)
    {
      if (touched[t])
      {
        continue; // its neighbourhood changed in this pass: next pass
      }
      // The middle vertex c: the one the other two lie on either side of.
      const Triangle& tri = triangles[t];
      int m = -1;
      for (int k = 0; k < 3; ++k)
      {
        const Eigen::Vector3d& c = points[tri[k]];
        if ((points[tri[(k + 1) % 3]] - c).dot(points[tri[(k + 2) % 3]] - c) < 0.0)
        {
          m = k;
        }
      }
      if (m < 0)
      {
        continue;
      }
      const int c = tri[m], a = tri[(m + 1) % 3], b = tri[(m + 2) % 3];
      int neighbour = -1, others = 0;
      for (int u : edges.at(a, b))
      {
        if (u != t && !gone[u])
        {
          neighbour = u;
          ++others;
        }
      }
      if (others > 1 || (neighbour >= 0 && (touched[neighbour] || degenerate(triangles[neighbour]))))
      {
        continue; // non-manifold there, or a chain: left for the caller or the next pass
      }
      gone[t] = 1;
      touched[t] = 1;
      ++progress;
      if (neighbour < 0)
      {
        continue; // ab on the boundary
      }
      // u = (p, q, d) cyclically with p-q the edge ab: split at c.
      const Triangle& u = triangles[neighbour];
      int k = 0;
      while (!((u[k] == a || u[k] == b) && (u[(k + 1) % 3] == a || u[(k + 1) % 3] == b)))
      {
        ++k;
      }
      const int p = u[k], q = u[(k + 1) % 3], d = u[(k + 2) % 3];
      added.push_back({ p, c, d });
      added.push_back({ c, q, d });
      addedOrigin.push_back(origin[neighbour]);
      addedOrigin.push_back(origin[neighbour]);
      gone[neighbour] = 1;
      touched[neighbour] = 1;
    }
    if (progress == 0)
    {
      left = std::move(candidates); // no triangle changed: these are what is left
      break;
    }
    removed += progress;
    std::vector<Triangle> kept;
    std::vector<int> keptOrigin;
    kept.reserve(triangles.size() + added.size());
    keptOrigin.reserve(triangles.size() + added.size());
    for (std::size_t t = 0; t < triangles.size(); ++t)
    {
      if (!gone[t])
      {
        kept.push_back(triangles[t]);
        keptOrigin.push_back(origin[t]);
      }
    }
    kept.insert(kept.end(), added.begin(), added.end());
    keptOrigin.insert(keptOrigin.end(), addedOrigin.begin(), addedOrigin.end());
    triangles.swap(kept);
    origin.swap(keptOrigin);
  }
  return removed;
}

} // namespace cvt
