// Edge adjacency of a planar triangle mesh, with the checks that make it a
// valid domain triangulation (edge-manifold, consistently oriented).
#ifndef CVT_DOMAIN_TRIANGLEADJACENCY_H
#define CVT_DOMAIN_TRIANGLEADJACENCY_H

#include "Domain/PolygonDomain.h"

#include <array>
#include <vector>

namespace cvt
{

/// neighbors[t][k] = the triangle across edge k (vertex k -> k+1) of t, or -1.
/// Throws when an edge has more than two triangles or two triangles on the
/// same side (triangles must be counter-clockwise already).
std::vector<std::array<int, 3>> buildTriangleAdjacency(
  const std::vector<Point2>& points, const std::vector<std::array<int, 3>>& triangles);

} // namespace cvt

#endif
