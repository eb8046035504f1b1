// A planar domain bounded by polygonal loops that meet at most at shared
// vertices.
//
// Loops nest: a loop inside an odd number of other loops is a hole, inside
// an even number it bounds another component (an island in a lake). The
// domain is the closed region of odd winding depth. Orientation is
// normalised on construction (outer boundaries counter-clockwise, holes
// clockwise) and validated: a loop through one point twice is first split
// there into two loops (the "keyhole" encoding of a polygon with a hole as
// one loop; split-off pieces without area, the bridge, are dropped); then
// no loop crosses itself or another, no two share an edge or overlap along
// collinear edges, no vertex lies inside another's edge, coordinates are
// finite. Loops may touch at a vertex they share (the parts of a
// multipolygon meeting at a point, a hole touching the outer boundary, the
// two halves of a figure eight), but not cross there. A loop of fewer than
// 3 distinct vertices or of zero area (all vertices on one line) is left
// out; when all are, the domain is refused. Problems are reported by
// InvalidDomainError naming the loop and vertex. On request
// (LoopReading::EvenOdd) loops that fail these checks are instead read as
// the boundary of their even-odd region (EvenOddBoundary.h): crossings
// become vertices, an edge covered twice bounds nothing.
//
// The domain keeps a constrained Delaunay triangulation of its loops (CGAL,
// exact predicates, no Steiner points) and a partition into convex parts
// built from it; the restricted Voronoi diagram clips cells against these.
//
// A domain is immutable once built; copies (and moves) share its data, so
// they are cheap and a moved-from domain stays valid. Every const method is
// safe to call from many threads at once.
#ifndef CVT_DOMAIN_POLYGONDOMAIN_H
#define CVT_DOMAIN_POLYGONDOMAIN_H

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace cvt
{

using Point2 = Eigen::Vector2d;
using PolygonLoop = std::vector<Point2>;

class PolygonDomain
{
public:
  /// Largest number of vertices of a convex part (the partition stops
  /// merging there, so that clipping a cell against one part stays cheap).
  static constexpr int MaximumConvexPartVertices = 16;

  /// Builds the domain bounded by `loops` (any orientation, any order).
  /// Consecutive duplicate vertices and a closing vertex equal to the first
  /// are dropped, so are the tips of zero-width spikes (a vertex whose two
  /// edges run back along each other: the region is the same without it)
  /// and loops without area (see above); vertices of equal position are one
  /// vertex. Throws InvalidDomainError.
  ///
  /// Loops that cross themselves or each other, share an edge or touch an
  /// edge at a vertex are refused (Strict), or (EvenOdd) read as the
  /// boundary of the region a point is in when a ray from it crosses them
  /// an odd number of times, the rule GIS tools apply to invalid rings;
  /// repairReport() then says what changed. Valid loops are read the same
  /// either way.
  enum class LoopReading
  {
    Strict,
    EvenOdd
  };
  explicit PolygonDomain(
    const std::vector<PolygonLoop>& loops, LoopReading reading = LoopReading::Strict);

  /// Builds the domain covered by a triangulation (e.g. to carry a
  /// piecewise-linear density on it). Triangles must be non-degenerate and
  /// form an edge-manifold, non-overlapping set whose boundary loops are
  /// simple and disjoint; their orientation is normalised (each triangle made
  /// counter-clockwise). The points and triangles are kept as the domain
  /// triangulation, in the given order. Throws InvalidDomainError.
  static PolygonDomain fromTriangulation(
    const std::vector<Point2>& points, const std::vector<std::array<int, 3>>& triangles);

  PolygonDomain(const PolygonDomain&);
  PolygonDomain(PolygonDomain&&) noexcept;
  PolygonDomain& operator=(const PolygonDomain&);
  PolygonDomain& operator=(PolygonDomain&&) noexcept;
  ~PolygonDomain();

  /// The normalised loops: outer boundaries counter-clockwise, holes
  /// clockwise, in the order given without the loops left out (for
  /// fromTriangulation: the boundary loops of the triangles).
  const std::vector<PolygonLoop>& loops() const;

  /// Empty, or (LoopReading::EvenOdd) why the loops as given were refused
  /// and how many crossing vertices and cancelled edges their even-odd
  /// reading has: a warning for the user.
  const std::string& repairReport() const;

  /// Area of the domain.
  double area() const;

  /// Axis-aligned bounding box.
  const Point2& lowerCorner() const;
  const Point2& upperCorner() const;

  /// Whether the domain is a single convex polygon (then convexParts() is
  /// that one polygon: fast paths).
  bool isConvex() const;

  /// Triangulation of the domain: vertices and counter-clockwise triangles.
  /// From loops: the distinct loop vertices in input order (loop by loop,
  /// each loop in the order given, dropped duplicates and spike tips and a
  /// vertex at the position of an earlier one left out; see
  /// triangulationVertexSources()). From fromTriangulation: the given points.
  const std::vector<Point2>& triangulationVertices() const;
  const std::vector<std::array<int, 3>>& triangles() const;

  /// Where triangulation vertex k came from: loop index and vertex index in
  /// the loops given to the constructor (indices before duplicates were
  /// dropped), so that per-input-vertex data (e.g. density values) can be
  /// carried over. For fromTriangulation, Loop = -1 and Vertex = k.
  struct VertexSource
  {
    int Loop = -1;
    int Vertex = -1;
  };
  const std::vector<VertexSource>& triangulationVertexSources() const;

  /// A convex polygon of the partition (counter-clockwise, no three
  /// consecutive vertices collinear) and the domain triangles it unites.
  struct ConvexPart
  {
    std::vector<Point2> Vertices;
    std::vector<int> Triangles;
    Point2 Lower, Upper; ///< bounding box
    /// Per edge k (from vertex k to k+1): true when it lies on the domain
    /// boundary, false when it is an interior diagonal shared with another
    /// part (diagonals are whole edges of both parts: no T-junctions).
    std::vector<bool> BoundaryEdge;
    /// Per edge k: the part across the diagonal, or -1 on the boundary.
    std::vector<int> Neighbor;
    /// Per edge k: the id of the diagonal, the same in the two parts it
    /// separates (ids 0, 1, ... in order of first appearance), or -1 on the
    /// boundary.
    std::vector<int> Diagonal;
  };

  /// Convex parts covering the domain without overlap. With
  /// `trianglesOnly`, every part is a single domain triangle, part k being
  /// triangle k (needed when the density is linear per triangle; built on
  /// first use). Otherwise domain triangles are merged greedily
  /// (Hertel-Mehlhorn) into convex parts of at most
  /// MaximumConvexPartVertices vertices; a convex domain is one part.
  const std::vector<ConvexPart>& convexParts(bool trianglesOnly = false) const;

  /// Indices (ascending) of the convex parts whose closed bounding box meets
  /// the closed box [lo, hi]. Cost O(1 + answer) for boxes of about a
  /// part's size (uniform grid over the part boxes). `parts` is cleared first.
  void partsOverlapping(const Point2& lo, const Point2& hi, std::vector<int>& parts,
    bool trianglesOnly = false) const;

  /// Whether p is in the closed domain (exact predicates; boundary points
  /// are inside). O(1) for typical points (uniform grid of cells known to be
  /// inside, outside, or crossed by the boundary).
  bool contains(const Point2& p) const;

  /// Conservative test that the closed box [lo, hi] lies in the domain:
  /// true only when every point of it does; false also for some boxes that
  /// are inside but within about a grid cell (~ sqrt(area / (4 triangles)),
  /// at least 1/64 of the extent) of the boundary, or that span more than
  /// 255 grid cells in x or 256 in y. One look-up per grid row the box
  /// meets (a few for a Voronoi cell's box): lets the restricted Voronoi
  /// diagram skip clipping cells far from the boundary.
  bool containsBox(const Point2& lo, const Point2& hi) const;

  /// Index of a domain triangle containing p (closed), or -1 outside. `hint`
  /// is a triangle near p (e.g. the previous answer): a short walk from it
  /// is tried before the grid.
  int locateTriangle(const Point2& p, int hint = -1) const;

  /// The point of the closed domain nearest to p (p itself when inside);
  /// the result is guaranteed to satisfy contains(). Cost O(boundary edges)
  /// for points outside.
  Point2 closestPoint(const Point2& p) const;

  /// A boundary edge near a point: its outward unit normal and its distance.
  struct NearbyWall
  {
    Point2 OutwardNormal;
    double Distance;
  };

  /// The boundary edges within `radius` of p (none when p is farther from
  /// the boundary; collinear edges once, at the smaller distance). O(edges
  /// near p): the grid of triangles is searched, not the whole boundary.
  void wallsNear(const Point2& p, double radius, std::vector<NearbyWall>& walls) const;

private:
  PolygonDomain();
  struct Impl;
  static std::shared_ptr<Impl> buildFromLoops(const std::vector<PolygonLoop>& loops);
  std::shared_ptr<const Impl> Internals;
};

} // namespace cvt

#endif
