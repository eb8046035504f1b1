// A triangle-mesh surface in 3D: the domain of a constrained CVT (paper §6).
//
// The surface may be closed or have boundary loops, have several components
// and any genus. Construction validates and cleans the input, saying what it
// did in a Report:
//  - vertices with identical coordinates are merged (safe: the point set is
//    unchanged, and it turns triangle soups into meshes); vertices no
//    triangle uses are dropped;
//  - triangles with a repeated vertex (after merging) have no area and no
//    edges of their own: skipped; a triangle repeating another's vertex set
//    is skipped too (its area would count twice);
//  - inconsistently oriented triangles are flipped to agree with the
//    majority of their component (the output follows the input's orientation);
//  - a zero-area triangle with three distinct, collinear vertices is
//    removed and its neighbour across the long edge split at the middle
//    vertex (safe: the same points are covered; DegenerateTriangleRepair.h);
//  - a vertex whose triangles form several fans (a non-manifold vertex, a
//    pinch point: two cones touching, a boundary loop that touches itself)
//    is split into one vertex per fan, all at its position (safe: the
//    triangles and the point set stay; only fans that share no edge are
//    no longer joined);
//  - an edge of more than two triangles (marching-cubes sheets touching
//    along it) whose triangles alternate in direction along it, in their
//    order around it, is split: each triangle is paired with its neighbour
//    across the wedge inside them, and the split of vertices above gives
//    the edge's ends one copy per sheet (safe as the vertex split is);
// and rejects, with InvalidDomainError giving counts and the first offender:
// no triangles, indices out of range, non-finite coordinates, degenerate
// triangles that could not be removed so (on a non-manifold edge), edges
// shared by more than two triangles that do not pair up so (an odd number,
// a fin) or whose ends stay shared, and non-orientable components.
//
// Boundary edges (one incident triangle) form the boundary loops, polylines
// that follow the triangles' orientation. Closest-point queries on the
// surface and on each boundary loop use CGAL AABB trees
// (Domain/SurfaceProjection.h).
#ifndef CVT_DOMAIN_SURFACEDOMAIN_H
#define CVT_DOMAIN_SURFACEDOMAIN_H

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace cvt
{

using Point3 = Eigen::Vector3d;
using Triangle = std::array<int, 3>;

class SurfaceProjection;

/// A point of the surface and the triangle it lies on.
struct SurfacePoint
{
  Point3 Position = Point3::Zero();
  int Face = -1;
};

/// A point of a boundary loop: on segment Segment, from loop vertex Segment
/// to Segment + 1 (cyclically).
struct BoundaryPoint
{
  Point3 Position = Point3::Zero();
  int Loop = -1;
  int Segment = -1;
};

class SurfaceDomain
{
public:
  /// What construction found and did.
  struct Report
  {
    long long InputVertices = 0;
    long long InputTriangles = 0;
    long long MergedVertices = 0;      ///< merged into an earlier identical vertex
    long long UnusedVertices = 0;      ///< used by no triangle: dropped
    long long CollapsedTriangles = 0;  ///< a repeated vertex: skipped
    long long DuplicateTriangles = 0;  ///< same vertices as an earlier one: skipped
    long long ReorientedTriangles = 0; ///< flipped to agree with their component
    long long SplitEdges = 0;          ///< non-manifold edges split, triangles paired around them
    long long SplitVertices = 0;       ///< non-manifold vertices split, one copy per fan
    long long RepairedDegenerateTriangles = 0; ///< zero-area, collinear: absorbed by a neighbour
    long long Components = 0;          ///< edge-connected components
    long long BoundaryLoops = 0;

    /// One line, e.g. "merged 3 duplicate vertices; skipped 1 collapsed
    /// triangle", or "" when the input was used as given.
    std::string describe() const;
  };

  /// The surface of `triangles` (0-based indices into `points`).
  /// Throws InvalidDomainError.
  static SurfaceDomain fromTriangles(
    const std::vector<Point3>& points, const std::vector<Triangle>& triangles);

  SurfaceDomain(const SurfaceDomain&);
  SurfaceDomain(SurfaceDomain&&) noexcept;
  SurfaceDomain& operator=(const SurfaceDomain&);
  SurfaceDomain& operator=(SurfaceDomain&&) noexcept;
  ~SurfaceDomain();

  const Report& report() const;

  /// The cleaned mesh: vertices (used and distinct) and triangles.
  const std::vector<Point3>& vertices() const;
  const std::vector<Triangle>& triangles() const;
  Eigen::Index numberOfVertices() const { return static_cast<Eigen::Index>(vertices().size()); }
  Eigen::Index numberOfTriangles() const { return static_cast<Eigen::Index>(triangles().size()); }

  /// Unit normal (right-hand rule) and area of each triangle.
  const std::vector<Eigen::Vector3d>& normals() const;
  const std::vector<double>& areas() const;
  double area() const;

  /// Axis-aligned bounding box and its diagonal length.
  const Point3& lowerCorner() const;
  const Point3& upperCorner() const;
  double diagonal() const;

  /// Triangle across edge k (from corner k to corner k + 1) of triangle t,
  /// or -1 on the boundary.
  const std::vector<std::array<int, 3>>& adjacency() const;

  /// One triangle incident to each vertex.
  const std::vector<int>& vertexFaces() const;

  /// Whether there is no boundary edge.
  bool isClosed() const { return boundaryLoops().empty(); }

  /// Boundary loops as vertex sequences (closing edge implied), in the
  /// direction of the triangles' orientation, the loop starting at its
  /// smallest vertex index, loops ordered by that index.
  const std::vector<std::vector<int>>& boundaryLoops() const;

  /// The triangle on the boundary segment (loop, segment).
  int boundaryFace(int loop, int segment) const;

  /// The boundary loop that edge k (corner k to k + 1) of triangle t is
  /// on, or -1 for an interior edge.
  int boundaryLoopOfEdge(int t, int k) const { return edgeLoops()[t][k]; }
  const std::vector<std::array<int, 3>>& edgeLoops() const;

  /// Length of each boundary loop.
  double boundaryLength(int loop) const;

  /// Input vertex -> domain vertex (-1 when unused). A split non-manifold
  /// vertex's input vertices map to the first copy.
  const std::vector<int>& vertexOfInput() const;

  /// Domain vertex -> the non-manifold vertex it is a copy of (at the same
  /// position), or -1. Copies come after every other vertex.
  const std::vector<int>& splitSource() const;

  /// Values given per input vertex mapped to the domain's vertices; merged
  /// vertices take the mean of their values. Throws InvalidArgumentError
  /// when the size differs from the number of input vertices.
  std::vector<double> valuesFromInput(const std::vector<double>& inputValues) const;

  /// Nearest surface point. A hint face (e.g. where the point was before a
  /// small move) speeds the query up; the answer does not depend on it except
  /// between equally near points.
  SurfacePoint closestPoint(const Point3& p, int hintFace = -1) const;

  /// Nearest point of boundary loop `loop`.
  BoundaryPoint closestBoundaryPoint(const Point3& p, int loop, int hintSegment = -1) const;

  /// The triangles within distance `radius` of `center`, by increasing index.
  void trianglesWithin(const Point3& center, double radius, std::vector<int>& faces) const;

  /// Unit direction of boundary segment (loop, segment).
  Eigen::Vector3d boundaryTangent(int loop, int segment) const;

private:
  SurfaceDomain();
  struct Impl;
  std::shared_ptr<const Impl> Internals; // immutable once built: copies share it
};

} // namespace cvt

#endif
