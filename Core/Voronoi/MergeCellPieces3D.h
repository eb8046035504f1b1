// Re-joins the pieces of one restricted Voronoi cell that the domain's
// tetrahedra cut apart (the 3D counterpart of MergeCellPieces2D), into as
// few convex polyhedra as the cell's shape allows.
//
// A cell clipped tetrahedron by tetrahedron comes as convex pieces
// P_t = V_i ∩ T_t whose faces on tetrahedron planes carry the label
// tetrahedronFaceLabel(t, f). The output must be convex: VTK's
// vtkCellValidator (VTK 9.1) flags every non-convex VTK_POLYHEDRON, however
// slightly (even by 1e-12), as Nonconvex. So, per face-connected component
// S of pieces (glued across shared tetrahedron faces):
//  - if S's union is convex it is one polyhedron. The test: every piece
//    inside the plane of every face of S that glues no two pieces (then
//    the union lies in C = V_i cut by those planes), and vol(C) = vol(S)
//    to 1e-11 (then C is the union); C, recomputed by clipping V_i with
//    each geometric plane once, is the output shape. A cell ∩ domain that
//    meets no reflex edge of the domain is always convex, hence one piece.
//  - else S meets a reflex edge: S is cut by the plane of its largest
//    domain-boundary face that cuts another piece (the wall on one side of
//    a reflex edge, continued through the cell), the cut pieces are
//    integrated anew, and each side is treated the same way. Each cut
//    plane cuts once, so this ends with a few convex parts per reflex edge
//    inside the cell (seams on the cut planes, not on the tetrahedra).
// The work (part-plane tests) is bounded per cell: against a finely
// triangulated curved boundary a cell meets hundreds of slightly reflex
// edges and both tests and cuts grow with the square of its pieces; past
// the budget the remaining parts stay as they are, and a cell whose cuts
// would leave more parts than it had pieces keeps its pieces.
// Moments of uncut pieces are summed, so the total mass is kept exactly;
// cut pieces are integrated again (exact for constant and linear rho, to
// the quadrature's accuracy for a density function).
#ifndef CVT_VORONOI_MERGECELLPIECES3D_H
#define CVT_VORONOI_MERGECELLPIECES3D_H

#include "Integration/TetrahedronIntegrals.h"
#include "Voronoi/ConvexPolytope.h"

#include <array>
#include <functional>
#include <vector>

namespace cvt
{

/// The label of a cell face on face f of domain tetrahedron t (below -1,
/// so that it never collides with a site index or the boundary label -1).
inline int tetrahedronFaceLabel(int t, int f)
{
  return -2 - (4 * t + f);
}
inline bool isTetrahedronFaceLabel(int label)
{
  return label <= -2;
}
inline int labelTetrahedron(int label)
{
  return (-2 - label) / 4;
}
inline int labelFace(int label)
{
  return (-2 - label) % 4;
}

/// A convex piece of one cell: its shape, its moments about the site, its
/// volume and the domain tetrahedra it covers (ascending).
struct CellPiece3D
{
  ConvexPolytope Shape;
  CellMoments Moments;
  double Volume = 0.0;
  std::vector<int> Tetrahedra;
  /// A ball around the shape's vertices, computed by mergeCellPieces when
  /// first needed (radius < 0: not yet).
  mutable Eigen::Vector3d BallCentre = Eigen::Vector3d::Zero();
  mutable double BallRadius = -1.0;
};

/// The planes of the domain's tetrahedra, (n, offset) with inside
/// n . x <= offset, face f opposite vertex f; their neighbours across each
/// face (-1 on the boundary).
struct TetrahedronFaces
{
  const std::vector<std::array<Eigen::Vector4d, 4>>& Planes;
  const std::vector<std::array<int, 4>>& Neighbors;
};

/// The moments about the site of a convex part of tetrahedron t.
using PieceIntegrator = std::function<CellMoments(const ConvexPolytope&, int)>;

/// Merges `pieces` (all of one cell, each in one tetrahedron, sorted by
/// tetrahedron) into convex parts, in place, ordered by their tetrahedra.
/// `cell` is the Voronoi cell they were cut from; `scale` the domain's
/// diameter (tolerances: vertices within 1e-12 scale of a plane are on it).
void mergeCellPieces(const ConvexPolytope& cell, const TetrahedronFaces& faces, double scale,
  const PieceIntegrator& integrate, std::vector<CellPiece3D>& pieces);

} // namespace cvt

#endif
