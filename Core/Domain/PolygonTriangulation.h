// Triangulation of one polygonal face of a surface mesh given in 3D.
//
// Faces of OFF, OBJ or PLY meshes are often not planar (quads of a
// coarse model) or have sliver corners (a vertex almost on the edge
// between its neighbours) where ear cutting in a projection plane gives
// up. This fills the face's boundary polyline as a hole (CGAL PMP's
// triangulate_hole_polyline, Liepa 2003: the triangulation minimising the
// largest dihedral angle, then the area, over the 3D Delaunay search space
// or, failing that, all triangulations; O(k^3) for k corners in the worst
// case), without new vertices.
#ifndef CVT_DOMAIN_POLYGONTRIANGULATION_H
#define CVT_DOMAIN_POLYGONTRIANGULATION_H

#include "Domain/SurfaceDomain.h"

#include <vector>

namespace cvt
{

/// The k - 2 triangles of the polygon `corners` (k >= 3, in order), as
/// indices into `corners`, oriented like the polygon. Throws
/// InvalidDomainError when it has fewer than 3 corners or no triangulation
/// without degenerate (zero-area) triangles exists (e.g. collinear corners).
std::vector<Triangle> triangulatePolygon(const std::vector<Point3>& corners);

} // namespace cvt

#endif
