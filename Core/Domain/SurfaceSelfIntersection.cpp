#include "Domain/SurfaceSelfIntersection.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>

namespace cvt
{
namespace detail
{

std::size_t countSelfIntersections(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::pair<int, int>& first)
{
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  using Face = Mesh::Face_index;

  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertex(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    vertex[i] = mesh.add_vertex(Kernel::Point_3(points[i].x(), points[i].y(), points[i].z()));
  }
  // Faces are added in order, so face index k is triangle k.
  for (const Triangle& t : triangles)
  {
    if (mesh.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]) == Mesh::null_face())
    {
      // Cannot happen for a validated manifold surface; report it as an
      // intersection of the triangle with itself rather than ignore it.
      const int k = static_cast<int>(&t - triangles.data());
      first = { k, k };
      return 1;
    }
  }

  std::vector<std::pair<Face, Face>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(pairs));
  if (pairs.empty())
  {
    return 0;
  }
  std::vector<std::pair<int, int>> indices;
  indices.reserve(pairs.size());
  for (const auto& p : pairs)
  {
    const int a = static_cast<int>(p.first.idx()), b = static_cast<int>(p.second.idx());
    indices.emplace_back(std::min(a, b), std::max(a, b));
  }
  first = *std::min_element(indices.begin(), indices.end());
  return pairs.size();
}

} // namespace detail
} // namespace cvt
