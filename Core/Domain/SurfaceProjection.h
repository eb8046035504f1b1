// Closest points on a triangle surface and on its boundary loops.
//
// CGAL AABB trees (double arithmetic): one over the triangles, one per boundary
// loop over its segments. Built once; queries are const and thread-safe.
// This is the only translation unit that instantiates the AABB tree.
#ifndef CVT_DOMAIN_SURFACEPROJECTION_H
#define CVT_DOMAIN_SURFACEPROJECTION_H

#include "Domain/SurfaceDomain.h"

#include <memory>
#include <vector>

namespace cvt
{

class SurfaceProjection
{
public:
  SurfaceProjection(const std::vector<Point3>& vertices, const std::vector<Triangle>& triangles,
    const std::vector<std::vector<int>>& loops);
  ~SurfaceProjection();
  SurfaceProjection(const SurfaceProjection&) = delete;
  SurfaceProjection& operator=(const SurfaceProjection&) = delete;

  /// Nearest point of the surface; `hintFace` (or -1) seeds the search.
  SurfacePoint closestPoint(const Point3& p, int hintFace) const;

  /// Nearest point of boundary loop `loop`; `hintSegment` (or -1) seeds it.
  BoundaryPoint closestBoundaryPoint(const Point3& p, int loop, int hintSegment) const;

  /// The triangles within distance `radius` of `center` (touching the
  /// closed ball), in increasing index order, into `faces`.
  void trianglesWithin(const Point3& center, double radius, std::vector<int>& faces) const;

private:
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
