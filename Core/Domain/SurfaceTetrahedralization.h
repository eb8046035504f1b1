// Boundary-conforming tetrahedralisation of a closed triangle surface
// (TetGen, `p` switch; see PolyhedronDomain.h for why TetGen).
//
// Kept in its own translation unit so that tetgen.h stays out of the rest of
// the core and the dependency stays optional (CVT_HAVE_TETGEN).
#ifndef CVT_DOMAIN_SURFACETETRAHEDRALIZATION_H
#define CVT_DOMAIN_SURFACETETRAHEDRALIZATION_H

#include "Domain/PolyhedronDomain.h"

#include <functional>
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
///
/// A surface of several shells: TetGen removes only the tetrahedra reached
/// from its convex hull without crossing the surface, so cavities stay
/// filled. Given `inSolid` (whether a point on no shell is in the solid),
/// the tetrahedra are grouped into the regions the surface separates
/// (connected across faces that are not surface triangles) and a region is
/// kept iff inSolid holds at the centroid of its first tetrahedron. When
/// TetGen had to put Steiner points on the surface (its faces no longer
/// match the triangles), every tetrahedron is tested instead.
bool tetrahedralizeSurface(const std::vector<Point3>& points,
  const std::vector<Triangle>& triangles, std::vector<Point3>& vertices,
  std::vector<Tetrahedron>& tetrahedra, std::string& error,
  const std::function<bool(const Point3&)>& inSolid = {});

} // namespace detail
} // namespace cvt

#endif
