// The restricted Delaunay triangulation: the triangle mesh dual to a
// restricted Voronoi diagram on a surface.
//
// Every point where three cells i, j, k meet on the surface (an RVD vertex
// inside a mesh triangle, RestrictedVoronoiSurface::dualTriangles) gives the
// triangle (i, j, k) on the sites; its orientation is the counter-clockwise
// order of the cells around the point, seen from the side the input
// surface's normal points to, so the result is oriented like the input. For
// a dense enough sampling of a closed surface (every cell a topological
// disc, every Voronoi edge crossing the surface once: Edelsbrunner and
// Shah's closed ball property) this is a closed manifold mesh homeomorphic
// to the input; for an open surface with sites on the boundary loops the
// boundary follows them.
//
// Where the sampling is not dense enough, or rounding makes near-degenerate
// cell corners (four cells almost meeting at a point) come out differently
// for different cells, the raw triples can hold the same vertex triple in
// both orientations (it is dropped: it cannot be oriented) or overlap
// around a non-manifold edge; the Report counts every such defect, so that
// callers and tests can tell a clean result from a defective one.
#ifndef CVT_REMESH_RESTRICTEDDELAUNAYSURFACE_H
#define CVT_REMESH_RESTRICTEDDELAUNAYSURFACE_H

#include "Domain/SurfaceDomain.h"

#include <array>
#include <string>
#include <vector>

namespace cvt
{

class RestrictedDelaunaySurface
{
public:
  struct Report
  {
    long long Triangles = 0;
    long long BoundaryEdges = 0;       ///< edges of one triangle
    long long BoundaryLoops = 0;
    long long NonManifoldEdges = 0;    ///< edges of more than two triangles, after cleaning
    long long NonManifoldVertices = 0; ///< vertices whose triangles form several fans
    long long InconsistentEdges = 0;   ///< edges traversed twice in the same direction
    long long IsolatedSites = 0;       ///< sites in no triangle
    long long DroppedBothOrientations = 0; ///< triples present both ways

    /// Closed, manifold and consistently oriented.
    bool isClosedManifold() const
    {
      return BoundaryEdges == 0 && NonManifoldEdges == 0 && NonManifoldVertices == 0 &&
        InconsistentEdges == 0 && Triangles > 0;
    }
    /// Manifold (possibly with boundary) and consistently oriented.
    bool isManifold() const
    {
      return NonManifoldEdges == 0 && NonManifoldVertices == 0 && InconsistentEdges == 0 &&
        Triangles > 0;
    }
    std::string describe() const;
  };

  /// The triangulation of `sites` sites from the oriented dual triples.
  RestrictedDelaunaySurface(Eigen::Index sites, const std::vector<std::array<int, 3>>& duals);

  const std::vector<Triangle>& triangles() const { return Triangles; }
  const Report& report() const { return TheReport; }

private:
  std::vector<Triangle> Triangles;
  Report TheReport;
};

} // namespace cvt

#endif
