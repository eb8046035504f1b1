#include "Remesh/TipInsertion.h"

#include <algorithm>
#include <limits>

namespace cvt
{

long long insertIsolatedTips(
  const SurfaceSites& sites, const ConstraintCurves& curves, std::vector<std::array<int, 3>>& duals)
{
  const Eigen::Index n = sites.size();
  // Sites in a triple that is not also there reversed (the restricted
  // Delaunay triangulation drops those pairs).
  std::vector<std::array<int, 3>> canonical;
  for (std::array<int, 3> t : duals)
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    canonical.push_back(t);
  }
  std::sort(canonical.begin(), canonical.end());
  std::vector<char> used(static_cast<std::size_t>(n), 0);
  for (const std::array<int, 3>& t : canonical)
  {
    if (!std::binary_search(canonical.begin(), canonical.end(), std::array<int, 3>{ t[0], t[2], t[1] }))
    {
      for (int v : t)
      {
        used[v] = 1;
      }
    }
  }
  const std::vector<Point3>& vertices = curves.domain().vertices();
  long long inserted = 0;
  for (Eigen::Index tip = 0; tip < n; ++tip)
  {
    if (used[tip] || sites.Constraints[tip] != FixedSite)
    {
      continue;
    }
    const Point3 p = sites.Positions.segment<3>(3 * tip);
    int vertex = -1;
    for (int v : curves.fixedVertices())
    {
      vertex = vertices[v] == p ? v : vertex;
    }
    if (vertex < 0)
    {
      continue; // a fixed site elsewhere
    }
    // The nearest site on each curve through the tip.
    std::vector<int> nearest;
    for (int c : curves.curvesAt(vertex))
    {
      int best = -1;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < n; ++i)
      {
        const double d = (sites.Positions.segment<3>(3 * i) - p).squaredNorm();
        if (sites.Constraints[i] == c && d < bestDistance)
        {
          best = static_cast<int>(i);
          bestDistance = d;
        }
      }
      if (best >= 0)
      {
        nearest.push_back(best);
      }
    }
    const auto isNearest = [&](int v) { return std::find(nearest.begin(), nearest.end(), v) != nearest.end(); };
    // The cap: every triple on three of the nearest sites (when its three
    // cells meet on two faces, it is there in both orientations).
    std::vector<std::array<int, 3>> caps;
    for (std::size_t k = 0; nearest.size() >= 3 && k < duals.size(); ++k)
    {
      const std::array<int, 3>& t = duals[k];
      if (isNearest(t[0]) && isNearest(t[1]) && isNearest(t[2]))
      {
        caps.push_back(t);
      }
    }
    if (caps.empty())
    {
      continue;
    }
    std::array<int, 3> cap = caps.front();
    for (const std::array<int, 3>& other : caps)
    {
      std::array<int, 3> a = cap, b = other;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (a != b)
      {
        cap = { -1, -1, -1 }; // not one triangle: leave the tip out
      }
    }
    if (cap[0] < 0)
    {
      continue;
    }
    // Orient the cap like the surface at the tip (the area-weighted normal
    // of the input triangles there), so that the fan faces outward.
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    const SurfaceDomain& domain = curves.domain();
    for (int f = 0; f < static_cast<int>(domain.numberOfTriangles()); ++f)
    {
      const Triangle& tri = domain.triangles()[f];
      if (tri[0] == vertex || tri[1] == vertex || tri[2] == vertex)
      {
        normal += domain.areas()[f] * domain.normals()[f];
      }
    }
    const auto position = [&](int v) { return Point3(sites.Positions.segment<3>(3 * v)); };
    const Eigen::Vector3d capNormal =
      (position(cap[1]) - position(cap[0])).cross(position(cap[2]) - position(cap[0]));
    if (capNormal.dot(normal) < 0.0)
    {
      std::swap(cap[1], cap[2]);
    }
    // The cap goes, and so do the pairs of opposite triples on the tip.
    const int t = static_cast<int>(tip);
    duals.erase(std::remove_if(duals.begin(), duals.end(),
                  [&](const std::array<int, 3>& d) {
                    return (isNearest(d[0]) && isNearest(d[1]) && isNearest(d[2])) ||
                      d[0] == t || d[1] == t || d[2] == t;
                  }),
      duals.end());
    duals.push_back({ cap[0], cap[1], t });
    duals.push_back({ cap[1], cap[2], t });
    duals.push_back({ cap[2], cap[0], t });
    used[tip] = 1;
    ++inserted;
  }
  return inserted;
}

} // namespace cvt
