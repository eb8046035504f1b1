// Re-joins the pieces of one Voronoi cell that the convex partition of the
// domain cut apart.
//
// The restricted Voronoi diagram clips each cell against convex parts of the
// domain, so a cell crossing an interior diagonal comes out as two pieces with
// a common edge on that diagonal. For output the pieces sharing a diagonal
// edge (same diagonal label, endpoints equal within `tolerance`, opposite
// direction) are glued into one simple polygon, and the vertices left in the
// middle of a straight bisector edge are dropped. A cell that would close
// around a hole is left with its last seam, so every result stays simple.
#ifndef CVT_VORONOI_MERGECELLPIECES2D_H
#define CVT_VORONOI_MERGECELLPIECES2D_H

#include "Integration/TriangleIntegrals.h"
#include "Voronoi/LabeledPolygon2D.h"

#include <vector>

namespace cvt
{

struct CellPiece2D
{
  LabeledPolygon2D Polygon;
  CellMoments2D Moments;
};

/// Merges `pieces` (all of one site) in place.
void mergeCellPieces(std::vector<CellPiece2D>& pieces, double tolerance);

} // namespace cvt

#endif
