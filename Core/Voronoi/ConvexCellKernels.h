// The two loops of ConvexCell that run over all its vertex slots, as SIMD
// kernels: the sign pass of a clip (side[t] = n . x_t - h for every slot,
// the slots beyond `snap` listed, in ascending order, in `conflicts`, their
// number returned; it writes `conflicts` four entries at a time, so it
// needs four spare) and the squared radius max |x_t|^2.
//
// Slots come in blocks of four; free slots hold NaN, which no comparison
// counts. With AVX where the processor has it, chosen at run time (the
// library is built for plain x86-64), else SSE2, else plain C++: the same
// operations in the same order (no fused multiply-add), so all give the
// same bits. Written by hand: the loops are the cell's hot path, and the
// compiler vectorises neither the conflict list nor the NaN-ignoring max.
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
};

/// The kernels in use: the widest, chosen when the library is loaded.
extern CellKernels ActiveCellKernels;

/// Selects the kernels; narrower ones are for tests (all give the same
/// bits). Not while any cell is being clipped.
void selectCellSimd(CellSimd simd);

} // namespace cvt

#endif
