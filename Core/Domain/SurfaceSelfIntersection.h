// Self-intersection test of a closed, oriented triangle surface.
//
// Kept in its own translation unit: CGAL Polygon_mesh_processing is a heavy
// header and only PolyhedronDomain needs it.
#ifndef CVT_DOMAIN_SURFACESELFINTERSECTION_H
#define CVT_DOMAIN_SURFACESELFINTERSECTION_H

#include "Domain/PolyhedronDomain.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace cvt
{
namespace detail
{

/// Number of pairs of triangles that intersect other than in their shared
/// vertex or edge (0: none); `first` receives one such pair (smallest
/// indices first). The triangles must form an edge-manifold, consistently
/// oriented surface (PolyhedronDomain checks that before).
std::size_t countSelfIntersections(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::pair<int, int>& first);

} // namespace detail
} // namespace cvt

#endif
