// A 3D domain: the solid bounded by a closed triangle surface, or the union
// of a tetrahedral mesh.
//
// Surfaces are validated (finite coordinates, no degenerate triangle, closed:
// every edge shared by exactly two triangles, manifold vertices, no
// self-intersection — CGAL Polygon_mesh_processing — and non-zero volume)
// and their orientation is normalised: triangles are made consistent across
// edges, then flipped if needed so that normals point out of the domain.
// A surface may have several connected components (shells): disjoint
// parts, cavities, parts inside cavities. The domain is then the set of
// points inside an odd number of shells (SurfaceShells.h): cavity walls are
// oriented into the cavity. Every shell must enclose a volume, and shells
// must not meet (the self-intersection test covers pairs of shells, and
// the error names the components). Such a domain is not convex and is
// tetrahedralised; the tetrahedra TetGen leaves in cavities are removed. Tetrahedral meshes are validated (finite, indices in range, no
// zero-volume tetrahedron, every face shared by at most two tetrahedra) and
// negatively oriented tetrahedra are re-oriented. Problems are reported by
// InvalidDomainError with counts and the first offending element.
//
// Convexity is decided exactly (CGAL orientation predicates: every vertex on
// the inner side of every face plane). A convex domain keeps its distinct
// face planes: restricted Voronoi cells are clipped by them directly (the
// fast path). Every domain also has a tetrahedral mesh that covers it
// exactly: the user's tetrahedra; for a convex surface a fan from one
// vertex; for a non-convex surface a boundary-conforming tetrahedralisation
// by TetGen (`pY` switches: a constrained Delaunay tetrahedralisation of the
// piecewise linear complex that keeps the input triangles as they are —
// Steiner points only inside, where needed — so the surface is represented
// exactly: the bunny's tetrahedra add up to its volume to 1e-14; without Y,
// TetGen's boundary Steiner points lost 7e-8 of it). TetGen was chosen over CGAL Mesh_3 because Mesh_3
// approximates the boundary (its surface facets only sample the input
// surface unless every sharp edge is protected, so the volume of the mesh
// differs from the domain's) and costs a heavy compile; TetGen 1.5 (Debian
// libtet1.5-dev) is AGPL-3.0-or-later, which is compatible with the GPL-3.0+
// licence of the CGAL packages we already link (GPL section 13 / AGPL
// section 13 allow combining them). Builds without TetGen reject non-convex
// surfaces with a message saying so (tetrahedral meshes still work).
#ifndef CVT_DOMAIN_POLYHEDRONDOMAIN_H
#define CVT_DOMAIN_POLYHEDRONDOMAIN_H

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace cvt
{

using Point3 = Eigen::Vector3d;
using Triangle = std::array<int, 3>;
using Tetrahedron = std::array<int, 4>;

class PolyhedronDomain
{
public:
  /// The solid bounded by a closed triangle surface (0-based indices).
  /// Throws InvalidDomainError.
  static PolyhedronDomain fromSurface(
    const std::vector<Point3>& points, const std::vector<Triangle>& triangles);

  /// The union of a tetrahedral mesh (0-based indices); the mesh is kept as
  /// the domain's tetrahedra (so that a piecewise-linear density can live on
  /// its vertices). Throws InvalidDomainError.
  static PolyhedronDomain fromTetrahedra(
    const std::vector<Point3>& points, const std::vector<Tetrahedron>& tetrahedra);

  /// Whether TetGen is available for non-convex surfaces in this build.
  static bool canTetrahedralize();

  PolyhedronDomain(const PolyhedronDomain&);
  PolyhedronDomain(PolyhedronDomain&&) noexcept;
  PolyhedronDomain& operator=(const PolyhedronDomain&);
  PolyhedronDomain& operator=(PolyhedronDomain&&) noexcept;
  ~PolyhedronDomain();

  /// Volume of the domain.
  double volume() const;

  /// Axis-aligned bounding box.
  const Point3& lowerCorner() const;
  const Point3& upperCorner() const;

  /// Whether the domain is convex (decided exactly on its boundary).
  bool isConvex() const;

  /// Whether the tetrahedra are the user's (fromTetrahedra).
  bool hasUserTetrahedra() const;

  /// Mesh vertices: the tetrahedra index them, and so do the boundary
  /// triangles. For a surface domain the surface points come first (same
  /// order as given), then any Steiner points of the tetrahedralisation.
  const std::vector<Point3>& vertices() const;

  /// Positively oriented tetrahedra covering the domain without overlap.
  const std::vector<Tetrahedron>& tetrahedra() const;

  /// For tetrahedron t, the tetrahedron across its face f (the face
  /// opposite vertex f), or -1 where that face is on the boundary.
  const std::vector<std::array<int, 4>>& tetrahedronNeighbors() const;

  /// Boundary triangles, oriented with outward normals (right-hand rule).
  const std::vector<Triangle>& boundaryTriangles() const;

  /// A face plane of a convex domain: inside is Normal . x <= Offset, with
  /// |Normal| = 1. Coplanar boundary triangles share one plane.
  struct Plane
  {
    Eigen::Vector3d Normal;
    double Offset;
  };
  /// The distinct face planes (convex domains only, empty otherwise).
  const std::vector<Plane>& facePlanes() const;

  /// Whether p is in the closed domain (exact orientation predicates
  /// against the face planes or the tetrahedra).
  bool contains(const Point3& p) const;

  /// Index of a tetrahedron containing p (closed), or -1.
  int locateTetrahedron(const Point3& p) const;

  /// Indices of the tetrahedra whose bounding boxes meet [lo, hi], sorted.
  void tetrahedraOverlapping(const Point3& lo, const Point3& hi, std::vector<int>& result) const;

  /// Indices of the boundary triangles whose bounding boxes meet [lo, hi],
  /// sorted.
  void boundaryTrianglesOverlapping(
    const Point3& lo, const Point3& hi, std::vector<int>& result) const;

  /// Whether some boundary triangle's bounding box meets [lo, hi]. When it
  /// does not, a connected set in the box that touches the domain lies in it.
  bool boundaryMayMeet(const Point3& lo, const Point3& hi) const;

  /// The largest t in [0, tMax] such that the segment x + [0, t] d stays in
  /// the closed domain, for x in the domain (step control, paper §5.1).
  /// Slightly conservative: the returned point is inside.
  double admissibleStep(const Point3& x, const Point3& d, double tMax) const;

  /// The domain point nearest to p (p itself when inside): for p outside,
  /// the nearest boundary point, by a CGAL AABB tree over the boundary
  /// triangles (SurfaceProjection), built on the first such query.
  Point3 closestPoint(const Point3& p) const;

private:
  PolyhedronDomain();
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
