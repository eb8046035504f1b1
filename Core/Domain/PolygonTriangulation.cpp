#include "Domain/PolygonTriangulation.h"

#include "Common/Errors.h"

#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Simple_cartesian.h>

#include <string>

namespace cvt
{

std::vector<Triangle> triangulatePolygon(const std::vector<Point3>& corners)
{
  const std::size_t k = corners.size();
  if (k < 3)
  {
    throw InvalidDomainError("a polygon needs at least 3 corners, got " + std::to_string(k));
  }
  if (k == 3)
  {
    return { Triangle{ 0, 1, 2 } };
  }
  // Only constructions on the given points: no exact predicates needed.
  using Kernel = CGAL::Simple_cartesian<double>;
  std::vector<Kernel::Point_3> polyline;
  polyline.reserve(k);
  for (const Point3& p : corners)
  {
    polyline.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<CGAL::Triple<int, int, int>> patch;
  CGAL::Polygon_mesh_processing::triangulate_hole_polyline(polyline, std::back_inserter(patch));
  if (patch.size() != k - 2)
  {
    throw InvalidDomainError("a polygon with " + std::to_string(k) +
      " corners has no triangulation without degenerate triangles (collinear corners?)");
  }
  std::vector<Triangle> triangles;
  triangles.reserve(patch.size());
  for (const CGAL::Triple<int, int, int>& t : patch)
  {
    triangles.push_back({ t.first, t.second, t.third });
  }
  return triangles;
}

} // namespace cvt
