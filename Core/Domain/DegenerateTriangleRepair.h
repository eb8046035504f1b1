// Removing zero-area triangles whose three vertices are distinct but lie on
// one line (CAD and scanner exports leave them where a T-junction was
// filled), without changing the surface.
//
// Such a triangle t = (c, a, b) has its middle vertex c strictly inside its
// long edge ab. The triangle u across ab, (p, q, d) with {p, q} = {a, b}, is
// split at c into (p, c, d) and (c, q, d), and t is dropped: t's short
// edges c-a and b-c now meet the new triangles, u's orientation is kept,
// and the covered point set is the same (t had none of its own). When ab is
// a boundary edge t is just dropped: the boundary runs a, c, b instead of a,
// b, through the same points. Written here because CGAL's
// remove_degenerate_faces works on a halfedge mesh we do not otherwise
// build; this is the one operation the surface domain needs.
#ifndef CVT_DOMAIN_DEGENERATETRIANGLEREPAIR_H
#define CVT_DOMAIN_DEGENERATETRIANGLEREPAIR_H

#include <Eigen/Core>

#include <array>
#include <vector>

namespace cvt
{

/// Removes the degenerate triangles of `triangles` (no repeated vertex in
/// any) as described above, a few passes at most (a repair can uncover
/// another one). `origin` gives each triangle's input index and is updated
/// with it (new triangles inherit the split neighbour's). Returns the
/// number of degenerate triangles removed. Those that cannot be removed (a
/// long edge shared by more than two triangles, a neighbour degenerate
/// itself after the last pass) stay, their indices in `left` (collinear
/// exactly, CGAL, or so nearly that the cross product underflows to zero),
/// for the caller to report.
long long removeDegenerateTriangles(const std::vector<Eigen::Vector3d>& points,
  std::vector<std::array<int, 3>>& triangles, std::vector<int>& origin, std::vector<int>& left);

} // namespace cvt

#endif
