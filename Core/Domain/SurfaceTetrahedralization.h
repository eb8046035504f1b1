// Boundary-conforming tetrahedralisation of a closed triangle surface
// (TetGen, `p` switch; see PolyhedronDomain.h for why TetGen).
//
// Kept in its own translation unit so that tetgen.h stays out of the rest of
// the core and the dependency stays optional (CVT_HAVE_TETGEN).
#ifndef CVT_DOMAIN_SURFACETETRAHEDRALIZATION_H
#define CVT_DOMAIN_SURFACETETRAHEDRALIZATION_H

#include "Domain/PolyhedronDomain.h"

#include <string>
#include <vector>

namespace cvt
{
namespace detail
{

/// Whether this build has a tetrahedraliser.
bool haveTetrahedralizer();

/// Tetrahedralises the solid bounded by `triangles` (closed, oriented,
/// non-self-intersecting). On success `vertices` holds `points` in the same
/// order followed by any Steiner points, and `tetrahedra` indexes them (any
/// orientation). Returns false with `error` set when it fails.
bool tetrahedralizeSurface(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::vector<Point3>& vertices,
  std::vector<Tetrahedron>& tetrahedra, std::string& error);

} // namespace detail
} // namespace cvt

#endif
