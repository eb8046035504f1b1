// The hot loops of the clipping path as SIMD kernels: those of ConvexCell
// that run over all its vertex slots (the sign pass of a clip: side[t] =
// n . x_t - h for every slot, the slots beyond `snap` listed, in ascending
// order, in `conflicts`, their number returned; the squared radius max
// |x_t|^2; which of four planes have any slot beyond, in one pass; the
// moments of the cone from the origin, ConeMoments), and the
// scan of rows of grid slots for a cell's candidate neighbours (NearSites).
// Lists are written four entries at a time (NearSites: up to eight): they
// need that many spare.
//
// Slots come in blocks of four; free slots hold NaN, which no comparison
// counts. With AVX where the processor has it (and AVX-512 for NearSites),
// chosen at run time (the library is built for plain x86-64), else SSE2,
// else plain C++: the same operations in the same order (no fused
// multiply-add), so all give the same bits. Written by hand: the loops are the cell's hot path, and the
// compiler vectorises neither the conflict list, nor the NaN-ignoring max,
// nor the moments' gathers.
#ifndef CVT_VORONOI_CONVEXCELLKERNELS_H
#define CVT_VORONOI_CONVEXCELLKERNELS_H

namespace cvt
{

/// A cell's vertex coordinates by slot.
struct VertexSlots
{
  const double *X, *Y, *Z;
  int Count; // a multiple of 4
};

/// A cell's dual triangles by slot, as ConvexCell stores them: six ints
/// each, its three planes (the first negative for a free slot) and the
/// three slots across its edges; and every plane's foot, the point of the
/// plane nearest the origin (three doubles each).
struct TriangleSlots
{
  const int* Triangles;
  const double* Feet;
};

/// Sums over the tetrahedra (0, f, a, b), one per edge a -> b of every
/// face (f the face's foot), of V = f . (a x b), V (f + a + b) and
/// V (|f|^2 + |a|^2 + |b|^2 + |f + a + b|^2): six times the cone's volume,
/// 24 times its first moment and 120 times its second (ConvexCell's
/// forEachEdgeTriangle).
struct ConeMoments
{
  double Volume6 = 0.0;
  double First24[3] = { 0.0, 0.0, 0.0 };
  double Second120 = 0.0;
};

/// Site positions by grid slot, four readable entries past the last.
struct SitePoints
{
  const double *X, *Y, *Z;
};

/// Grid slots [Begin, End): a row of a block or ring.
struct SlotRange
{
  int Begin, End;
};

enum class CellSimd
{
  Portable, ///< plain C++
  SSE2,
  Widest ///< AVX if the processor has it, else SSE2 (the default)
};

struct CellKernels
{
  int (*SignPass)(const VertexSlots& slots, const double direction[3], double offset, double snap,
    double* side, int* conflicts);
  double (*SquaredRadius)(const VertexSlots& slots);
  /// Bit p set: some slot x_t has n_p . x_t - h_p > snap_p (the sign
  /// pass's test, to the bit), for the planes (n_p, h_p, snap_p) given as
  /// planes[p] = { n_x, n_y, n_z, h, snap }; and the squared radius, as
  /// SquaredRadius gives it, in the same pass.
  int (*PlanesBeyond)(const VertexSlots& slots, const double planes[4][5], double& squaredRadius);
  ConeMoments (*Moments)(const VertexSlots& slots, const TriangleSlots& triangles);
  /// Appends (d2, k), d2 = |p_k - x|^2, for the slots k of the ranges but
  /// `self` with d2 < limit2, to d2s and slots from `count` on (range by
  /// range, in order); returns the new count.
  int (*NearSites)(const SitePoints& points, const SlotRange* ranges, int rangeCount, const double x[3],
    double limit2, int self, double* d2s, int* slots, int count);
};

/// The kernels in use: the widest, chosen when the library is loaded.
extern CellKernels ActiveCellKernels;

/// Selects the kernels; narrower ones are for tests (all give the same
/// bits). Not while any cell is being clipped.
void selectCellSimd(CellSimd simd);

} // namespace cvt

#endif
