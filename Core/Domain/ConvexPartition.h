// Partition of a triangulated polygon into convex parts, which the
// restricted Voronoi diagram clips cells against.
//
// Hertel-Mehlhorn: start from the triangles and remove a diagonal whenever
// the union of the two parts it separates stays convex. Every part is then
// convex and the number of parts is at most four times the minimum. Merges
// are done smallest result first (then longest diagonal first), so that
// parts grow evenly and the vertex cap does not leave fragments beside a
// few full parts. A merge refused once stays refused
// (angles and sizes of parts only grow), so each diagonal is decided once
// after its last re-evaluation.
#ifndef CVT_DOMAIN_CONVEXPARTITION_H
#define CVT_DOMAIN_CONVEXPARTITION_H

#include "Domain/PolygonDomain.h"

#include <array>
#include <vector>

namespace cvt
{

/// Convex parts of at most `maximumVertices` vertices from the triangles T
/// (counter-clockwise) of the points V and their adjacency N
/// (buildTriangleAdjacency), with Neighbor and Diagonal filled in.
std::vector<PolygonDomain::ConvexPart> mergeConvexParts(const std::vector<Point2>& V,
  const std::vector<std::array<int, 3>>& T, const std::vector<std::array<int, 3>>& N,
  int maximumVertices);

/// One part per triangle (the partition of TrianglesOnly queries).
std::vector<PolygonDomain::ConvexPart> triangleParts(const std::vector<Point2>& V,
  const std::vector<std::array<int, 3>>& T, const std::vector<std::array<int, 3>>& N);

} // namespace cvt

#endif
