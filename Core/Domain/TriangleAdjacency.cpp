#include "Domain/TriangleAdjacency.h"

#include "Common/Errors.h"
#include "Domain/PlanarPredicates.h"

#include <algorithm>
#include <sstream>
#include <tuple>

namespace cvt
{

using planar::formatPoint;
using Triangle = std::array<int, 3>;

std::vector<Triangle> buildTriangleAdjacency(
  const std::vector<Point2>& points, const std::vector<Triangle>& triangles)
{
  struct HalfEdge
  {
    int Low, High, Triangle, Edge;
  };
  std::vector<HalfEdge> edges;
  edges.reserve(3 * triangles.size());
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      edges.push_back({ std::min(a, b), std::max(a, b), t, k });
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.Low, x.High, x.Triangle, x.Edge) < std::tie(y.Low, y.High, y.Triangle, y.Edge);
  });
  std::vector<Triangle> neighbors(triangles.size(), Triangle{ -1, -1, -1 });
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].Low == edges[i].Low && edges[j].High == edges[i].High)
    {
      ++j;
    }
    const HalfEdge& e0 = edges[i];
    if (j - i > 2)
    {
      std::ostringstream out;
      out << "the triangulation is not edge-manifold: the edge from point " << e0.Low << " "
          << formatPoint(points[e0.Low]) << " to point " << e0.High << " " << formatPoint(points[e0.High])
          << " belongs to " << (j - i) << " triangles (" << e0.Triangle << ", "
          << edges[i + 1].Triangle << ", " << edges[i + 2].Triangle << ", ...)";
      throw InvalidDomainError(out.str());
    }
    if (j - i == 2)
    {
      const HalfEdge& e1 = edges[i + 1];
      if (triangles[e0.Triangle][e0.Edge] == triangles[e1.Triangle][e1.Edge])
      {
        std::ostringstream out;
        out << "triangles " << e0.Triangle << " and " << e1.Triangle
            << " overlap: they lie on the same side of their common edge from point " << e0.Low
            << " " << formatPoint(points[e0.Low]) << " to point " << e0.High << " "
            << formatPoint(points[e0.High]);
        throw InvalidDomainError(out.str());
      }
      neighbors[e0.Triangle][e0.Edge] = e1.Triangle;
      neighbors[e1.Triangle][e1.Edge] = e0.Triangle;
    }
    i = j;
  }
  return neighbors;
}

} // namespace cvt
