// The shells (connected components) of a closed triangle surface and how
// they nest: the solid a surface of several shells bounds is the set of
// points inside an odd number of them (a cavity is a shell inside one
// other shell, a part in a cavity is inside two, disjoint parts are inside
// none), so a shell at even depth faces out of its own solid and one at
// odd depth (a cavity wall) faces into it.
//
// Inside/outside of one shell is decided by CGAL's Side_of_triangle_mesh
// (ray parity over an AABB tree, exact predicates, degenerate rays
// retried), kept in this translation unit (CGAL-heavy, compiled once) and
// out of PolyhedronDomain.h (pimpl).
#ifndef CVT_DOMAIN_SURFACESHELLS_H
#define CVT_DOMAIN_SURFACESHELLS_H

#include "Domain/PolyhedronDomain.h"

#include <memory>
#include <vector>

namespace cvt
{
namespace detail
{

class SurfaceShells
{
public:
  /// `shellOf[t]` in [0, count) is the connected component of triangle t.
  /// The surface is closed and manifold; shells must not intersect each
  /// other (checked before nesting is asked for).
  SurfaceShells(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
    std::vector<int> shellOf, int count);
  ~SurfaceShells();
  SurfaceShells(const SurfaceShells&) = delete;
  SurfaceShells& operator=(const SurfaceShells&) = delete;

  int count() const;
  int shellOf(int triangle) const;
  int numberOfTriangles(int shell) const;

  /// The diagonal of shell k's bounding box.
  double diameter(int shell) const;

  /// The volume bounded by shell k alone, signed by its triangles'
  /// orientation (positive when they face out of it), divergence theorem
  /// about the shell's box centre.
  double signedVolume(int shell) const;

  /// Whether p is strictly inside the solid bounded by shell k alone.
  /// Throws InvalidDomainError when p is on shell k (shells that touch).
  bool strictlyInside(int shell, const Point3& p) const;

  /// The number of other shells whose solid contains shell k (tested at
  /// one of k's vertices: disjoint shells are wholly inside or outside).
  int depth(int shell) const;

  /// Whether p, which is on no shell, is in the solid (inside an odd
  /// number of shells).
  bool inSolid(const Point3& p) const;

private:
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace detail
} // namespace cvt

#endif
