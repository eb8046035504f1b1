// A planar domain bounded by simple, pairwise disjoint polygonal loops.
//
// Loops nest: a loop inside an odd number of other loops is a hole, inside
// an even number it bounds another component (an island in a lake). The
// domain is the closed region of odd winding depth. Orientation is
// normalised on construction (outer boundaries counter-clockwise, holes
// clockwise) and validated: every loop has >= 3 distinct vertices and
// positive area, no loop self-intersects or touches another, coordinates are
// finite. Problems are reported by InvalidDomainError naming the loop and
// vertex.
//
// The domain keeps a constrained Delaunay triangulation of its loops (CGAL,
// exact predicates, no Steiner points) and a partition into convex parts
// built from it; the restricted Voronoi diagram clips cells against these.
#ifndef CVT_DOMAIN_POLYGONDOMAIN_H
#define CVT_DOMAIN_POLYGONDOMAIN_H

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace cvt
{

using Point2 = Eigen::Vector2d;
using PolygonLoop = std::vector<Point2>;

class PolygonDomain
{
public:
  /// Builds the domain bounded by `loops` (any orientation, any order).
  /// Consecutive duplicate vertices and a closing vertex equal to the first
  /// are dropped. Throws InvalidDomainError.
  explicit PolygonDomain(const std::vector<PolygonLoop>& loops);

  /// Builds the domain covered by a triangulation (e.g. to carry a
  /// piecewise-linear density on it). Triangles must be non-degenerate and
  /// form an edge-manifold, non-overlapping set; their orientation is
  /// normalised. The given triangles are kept as the domain triangulation.
  static PolygonDomain fromTriangulation(
    const std::vector<Point2>& points, const std::vector<std::array<int, 3>>& triangles);

  PolygonDomain(const PolygonDomain&);
  PolygonDomain(PolygonDomain&&) noexcept;
  PolygonDomain& operator=(const PolygonDomain&);
  PolygonDomain& operator=(PolygonDomain&&) noexcept;
  ~PolygonDomain();

  /// The normalised loops: outer boundaries counter-clockwise, holes clockwise.
  const std::vector<PolygonLoop>& loops() const;

  /// Area of the domain.
  double area() const;

  /// Axis-aligned bounding box.
  const Point2& lowerCorner() const;
  const Point2& upperCorner() const;

  /// Whether every part is convex and there is one (fast paths).
  bool isConvex() const;

  /// Triangulation of the domain: vertices and counter-clockwise triangles.
  const std::vector<Point2>& triangulationVertices() const;
  const std::vector<std::array<int, 3>>& triangles() const;

  /// A convex polygon of the partition (counter-clockwise, no three
  /// consecutive vertices collinear) and the domain triangles it unites.
  struct ConvexPart
  {
    std::vector<Point2> Vertices;
    std::vector<int> Triangles;
    Point2 Lower, Upper; ///< bounding box
    /// Per edge k (from vertex k to k+1): true when it lies on the domain
    /// boundary, false when it is an interior diagonal shared with another part.
    std::vector<bool> BoundaryEdge;
  };

  /// Convex parts covering the domain without overlap. With
  /// `trianglesOnly`, every part is a single domain triangle (needed when
  /// the density is linear per triangle).
  const std::vector<ConvexPart>& convexParts(bool trianglesOnly = false) const;

  /// Indices of the convex parts whose bounding box meets the box [lo, hi].
  void partsOverlapping(const Point2& lo, const Point2& hi, std::vector<int>& parts,
    bool trianglesOnly = false) const;

  /// Whether p is in the closed domain (exact predicates).
  bool contains(const Point2& p) const;

  /// Index of the domain triangle containing p, or -1 outside. `hint` is a
  /// triangle near p (e.g. the previous answer) that speeds up the walk.
  int locateTriangle(const Point2& p, int hint = -1) const;

private:
  PolygonDomain();
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
