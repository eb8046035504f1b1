// Sparse LDL^T of a symmetric matrix made of d x d blocks, stopping at the
// first pivot that is not positive.
//
// A = L D L^T with L block unit lower triangular and D block diagonal
// (d x d blocks: the unknowns of one site). Up-looking, row by row, on the
// elimination tree (T. Davis, "Algorithm 849: a concise sparse Cholesky
// factorization package", 2005), with every scalar operation of the scalar
// algorithm replaced by a d x d block operation. The pivots of each D_k
// (its own LDL^T, in order) are the scalar pivots of the scalar algorithm
// in the same order, so "all pivots > tolerance" means the same thing.
//
// Written here because the shifted modified Cholesky (ModifiedCholesky)
// needs what no library offers: Eigen's SimplicialLDLT always factors the
// whole matrix even when an early pivot has already shown that the shift is
// too small, and works on scalars, where the CVT Hessian has d x d blocks
// (4x fewer index operations per flop for d = 2; measured in BENCHMARKS.md).
// The caller supplies the ordering (elimination order = block index order).
#ifndef CVT_OPTIMIZATION_BLOCKLDLT_H
#define CVT_OPTIMIZATION_BLOCKLDLT_H

#include "Common/HugePageAllocator.h"

#include <Eigen/Core>

#include <vector>

namespace cvt
{

class BlockLDLT
{
public:
  /// The upper block triangle of A, diagonal blocks included, by block
  /// columns: the blocks of column k are rows[start[k] .. start[k+1]),
  /// every row <= k, the diagonal block present. Values are given to
  /// factorize() in the same order, d*d column-major doubles per block.
  /// blockSize is 1, 2 or 3.
  void analyze(int blockSize, const std::vector<int>& start, const std::vector<int>& rows);

  /// Factors A + shift I. Returns -1 on success, or the block column at
  /// which a pivot <= pivotTolerance (or not finite) appeared: the factor
  /// is then unusable, and the work stopped there.
  int factorize(const double* values, double shift, double pivotTolerance);

  /// x <- A^-1 x (in the block order of the matrix). Requires a successful
  /// factorize().
  void solve(double* x) const;

  int blockSize() const { return Size; }
  int blocks() const { return Blocks; }
  /// Blocks of L below the diagonal (the fill).
  long long factorBlocks() const { return Start.empty() ? 0 : Start.back(); }

private:
  void reserveNumeric();
  template <int D>
  int factorizeBlocks(const double* values, double shift, double pivotTolerance);
  template <int D>
  void solveBlocks(double* x) const;

  int Size = 1;
  int Blocks = 0;
  std::vector<int> ColumnStart, ColumnRows; // A's upper pattern
  std::vector<int> Parent;                  // elimination tree
  std::vector<int> Start;                   // L's column starts (counts from the analysis)
  std::vector<int> Count;                   // blocks filled in each column of L
  // The factor's megabytes in huge pages where possible: their first touch
  // in a run otherwise costs as much as the factorisation (page faults).
  // L's row indices, as the first unknown of the block row (d * block
  // row): the solve indexes x with them directly (no multiply per block).
  HugePageVector<int> Row;
  HugePageVector<double> Value;             // L's blocks, d*d each
  HugePageVector<double> InverseD;          // D_k^-1, d*d each
  // Workspace of factorize().
  HugePageVector<double> Accumulator;
  std::vector<int> Flag, Pattern;
};

} // namespace cvt

#endif
