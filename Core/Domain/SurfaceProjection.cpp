#include "Domain/SurfaceProjection.h"

#include "Common/Errors.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <iterator>
#include <string>

namespace cvt
{
namespace
{
// Closest points need no exact predicates (they construct a point anyway);
// plain double arithmetic makes the tree's box tests several times faster.
using Kernel = CGAL::Simple_cartesian<double>;
using CPoint = Kernel::Point_3;
using CTriangle = Kernel::Triangle_3;
using CSegment = Kernel::Segment_3;

using TriangleIterator = std::vector<CTriangle>::const_iterator;
using TrianglePrimitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, TrianglePrimitive>>;

using SegmentIterator = std::vector<CSegment>::const_iterator;
using SegmentPrimitive = CGAL::AABB_segment_primitive<Kernel, SegmentIterator>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, SegmentPrimitive>>;

CPoint toCgal(const Point3& p)
{
  return CPoint(p.x(), p.y(), p.z());
}

Point3 fromCgal(const CPoint& p)
{
  return Point3(p.x(), p.y(), p.z());
}

struct Loop
{
  std::vector<CSegment> Segments;
  SegmentTree Tree;
};

/// The primitive of `tree` (over `primitives`) closest to `query` and the
/// closest point on it. A valid `hint` primitive starts the search with its
/// own distance, which prunes the tree when the query moved little.
template <typename Tree, typename Primitives>
typename Tree::Point_and_primitive_id closestWithHint(
  const Tree& tree, const Primitives& primitives, int hint, const CPoint& query)
{
  if (hint < 0 || hint >= static_cast<int>(primitives.size()))
  {
    return tree.closest_point_and_primitive(query);
  }
  const auto start = primitives.cbegin() + hint;
  const CPoint onHint = Kernel::Construct_projected_point_3()(*start, query);
  return tree.closest_point_and_primitive(query, typename Tree::Point_and_primitive_id(onHint, start));
}

} // namespace

struct SurfaceProjection::Impl
{
  std::vector<CTriangle> Triangles;
  TriangleTree Tree;
  std::vector<std::unique_ptr<Loop>> Loops; // the trees point into Segments: never moved
};

SurfaceProjection::SurfaceProjection(const std::vector<Point3>& vertices,
  const std::vector<Triangle>& triangles, const std::vector<std::vector<int>>& loops)
  : Internals(new Impl)
{
  Impl& d = *Internals;
  d.Triangles.reserve(triangles.size());
  for (const Triangle& t : triangles)
  {
    d.Triangles.emplace_back(toCgal(vertices[t[0]]), toCgal(vertices[t[1]]), toCgal(vertices[t[2]]));
  }
  d.Tree.insert(d.Triangles.cbegin(), d.Triangles.cend());
  d.Tree.build();
  // The kd-tree that seeds hint-less queries is built lazily on the first
  // query, which would race between threads: build it now.
  d.Tree.accelerate_distance_queries();

  for (const std::vector<int>& loop : loops)
  {
    auto l = std::make_unique<Loop>();
    const std::size_t n = loop.size();
    l->Segments.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      l->Segments.emplace_back(toCgal(vertices[loop[k]]), toCgal(vertices[loop[(k + 1) % n]]));
    }
    l->Tree.insert(l->Segments.cbegin(), l->Segments.cend());
    l->Tree.build();
    l->Tree.accelerate_distance_queries();
    d.Loops.push_back(std::move(l));
  }
}

SurfaceProjection::~SurfaceProjection() = default;

SurfacePoint SurfaceProjection::closestPoint(const Point3& p, int hintFace) const
{
  const Impl& d = *Internals;
  const auto best = closestWithHint(d.Tree, d.Triangles, hintFace, toCgal(p));
  SurfacePoint result;
  result.Position = fromCgal(best.first);
  result.Face = static_cast<int>(best.second - d.Triangles.cbegin());
  return result;
}

BoundaryPoint SurfaceProjection::closestBoundaryPoint(
  const Point3& p, int loop, int hintSegment) const
{
  const Impl& d = *Internals;
  if (loop < 0 || loop >= static_cast<int>(d.Loops.size()))
  {
    throw InvalidArgumentError("no boundary loop " + std::to_string(loop));
  }
  const Loop& l = *d.Loops[static_cast<std::size_t>(loop)];
  const auto best = closestWithHint(l.Tree, l.Segments, hintSegment, toCgal(p));
  BoundaryPoint result;
  result.Position = fromCgal(best.first);
  result.Loop = loop;
  result.Segment = static_cast<int>(best.second - l.Segments.cbegin());
  return result;
}

void SurfaceProjection::trianglesWithin(const Point3& center, double radius, std::vector<int>& faces) const
{
  // The tree's sphere queries mean the sphere's surface (a triangle inside
  // the ball does not count): query the ball's box instead, then keep the
  // triangles within the radius.
  const Impl& d = *Internals;
  const CGAL::Bbox_3 box(center.x() - radius, center.y() - radius, center.z() - radius,
    center.x() + radius, center.y() + radius, center.z() + radius);
  std::vector<TriangleTree::Primitive_id> found;
  d.Tree.all_intersected_primitives(box, std::back_inserter(found));
  faces.clear();
  const CPoint c = toCgal(center);
  const double r2 = radius * radius;
  for (const TriangleIterator& t : found)
  {
    if (CGAL::squared_distance(c, *t) <= r2)
    {
      faces.push_back(static_cast<int>(t - d.Triangles.cbegin()));
    }
  }
  std::sort(faces.begin(), faces.end());
}

} // namespace cvt
