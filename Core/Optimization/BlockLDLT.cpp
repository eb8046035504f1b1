#include "Optimization/BlockLDLT.h"

#include "Common/Errors.h"

#include <Eigen/LU>

#include <algorithm>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cmath>
#include <string>

namespace cvt
{
namespace
{
template <int D>
using Block = Eigen::Map<Eigen::Matrix<double, D, D>>;
template <int D>
using ConstBlock = Eigen::Map<const Eigen::Matrix<double, D, D>>;
template <int D>
using Segment = Eigen::Map<Eigen::Matrix<double, D, 1>>;

// Unpivoted LDL^T of the small pivot block: its pivots in order, the same
// as the scalar algorithm's for these D unknowns.
template <int D>
bool pivotsArePositive(const Eigen::Matrix<double, D, D>& m, double tolerance)
{
  Eigen::Matrix<double, D, D> l = Eigen::Matrix<double, D, D>::Identity();
  Eigen::Matrix<double, D, 1> d;
  for (int a = 0; a < D; ++a)
  {
    double pivot = m(a, a);
    for (int b = 0; b < a; ++b)
    {
      pivot -= l(a, b) * l(a, b) * d[b];
    }
    if (!(pivot > tolerance) || !std::isfinite(pivot))
    {
      return false;
    }
    d[a] = pivot;
    for (int c = a + 1; c < D; ++c)
    {
      double v = m(c, a);
      for (int b = 0; b < a; ++b)
      {
        v -= l(c, b) * l(a, b) * d[b];
      }
      l(c, a) = v / pivot;
    }
  }
  return true;
}
// Sizes a buffer whose contents need not survive, with room to grow: the
// factor's size changes a little at every refresh, and on virtual machines
// the page faults of a fresh allocation cost as much as the factorisation.
template <typename Vector>
void resizeKeepingCapacity(Vector& buffer, std::size_t size)
{
  if (buffer.capacity() < size)
  {
    Vector().swap(buffer); // no copy of the old contents
    buffer.reserve(2 * size);
  }
  buffer.resize(size);
}
} // namespace

void BlockLDLT::analyze(int blockSize, const std::vector<int>& start, const std::vector<int>& rows)
{
  if (blockSize < 1 || blockSize > 3 || start.empty() ||
    static_cast<std::size_t>(start.back()) != rows.size())
  {
    throw InvalidArgumentError("BlockLDLT: block size " + std::to_string(blockSize) +
      " (1..3) or pattern of " + std::to_string(rows.size()) + " blocks is inconsistent");
  }
  Size = blockSize;
  Blocks = static_cast<int>(start.size()) - 1;
  ColumnStart = start;
  ColumnRows = rows;
  const int n = Blocks;
  Parent.assign(static_cast<std::size_t>(n), -1);
  Flag.assign(static_cast<std::size_t>(n), -1);
  Count.assign(static_cast<std::size_t>(n), 0);
  // Elimination tree and column counts of L (Davis's ldl_symbolic): row k of
  // L is the set of nodes met walking up the tree from each i < k of A(:, k).
  for (int k = 0; k < n; ++k)
  {
    Flag[k] = k;
    bool diagonal = false;
    for (int p = start[k]; p < start[k + 1]; ++p)
    {
      int i = rows[p];
      if (i > k || i < 0)
      {
        throw InvalidArgumentError("BlockLDLT: the pattern must hold the upper triangle only");
      }
      diagonal = diagonal || i == k;
      for (; Flag[i] != k; i = Parent[i])
      {
        if (Parent[i] == -1)
        {
          Parent[i] = k;
        }
        ++Count[i];
        Flag[i] = k;
      }
    }
    if (!diagonal)
    {
      throw InvalidArgumentError(
        "BlockLDLT: diagonal block " + std::to_string(k) + " missing from the pattern");
    }
  }
  Start.assign(static_cast<std::size_t>(n) + 1, 0);
  Pattern.clear();
  for (int k = 0; k < n; ++k)
  {
    Start[k + 1] = Start[k] + Count[k];
  }
  // The numeric storage is sized by the first factorize(): a caller that
  // rejects this analysis (too much fill) never pays for it.
}

void BlockLDLT::reserveNumeric()
{
  // resize() keeps the capacity: the memory of earlier, larger factors is
  // reused without new page faults.
  const std::size_t area = static_cast<std::size_t>(Size) * static_cast<std::size_t>(Size);
  resizeKeepingCapacity(Row, static_cast<std::size_t>(Start[Blocks]));
  resizeKeepingCapacity(Value, static_cast<std::size_t>(Start[Blocks]) * area);
  resizeKeepingCapacity(InverseD, static_cast<std::size_t>(Blocks) * area);
  Accumulator.assign(static_cast<std::size_t>(Blocks) * area, 0.0);
  Pattern.resize(static_cast<std::size_t>(Blocks));
}

int BlockLDLT::factorize(const double* values, double shift, double pivotTolerance)
{
  if (Pattern.size() != static_cast<std::size_t>(Blocks) ||
    Row.size() != static_cast<std::size_t>(Start[Blocks]))
  {
    reserveNumeric();
  }
  switch (Size)
  {
    case 1:
      return factorizeBlocks<1>(values, shift, pivotTolerance);
    case 2:
      return factorizeBlocks<2>(values, shift, pivotTolerance);
    default:
      return factorizeBlocks<3>(values, shift, pivotTolerance);
  }
}

template <int D>
int BlockLDLT::factorizeBlocks(const double* values, double shift, double pivotTolerance)
{
  using Matrix = Eigen::Matrix<double, D, D>;
  constexpr int Area = D * D;
  const int n = Blocks;
  // Raw pointers: the stores into y and L could alias the vectors' own
  // fields as far as the compiler knows, which would reload them per block.
  double* const y = Accumulator.data();
  double* const lValues = Value.data();
  const double* const inverseD = InverseD.data();
  int* const lRows = Row.data();
  int* const flag = Flag.data();
  int* const pattern = Pattern.data();
  int* const count = Count.data();
  const int* const parent = Parent.data();
  const int* const lStart = Start.data();
  const int* const aStart = ColumnStart.data();
  const int* const aRows = ColumnRows.data();
  std::fill(Flag.begin(), Flag.end(), -1);
  // Davis's ldl_numeric, blockwise: y holds A(:, k) and is reduced by the
  // columns of L on row k's pattern (in topological order) to z_i = D_i L(k, i)^T.
  for (int k = 0; k < n; ++k)
  {
    int top = n;
    flag[k] = k;
    count[k] = 0;
    for (int p = aStart[k]; p < aStart[k + 1]; ++p)
    {
      int i = aRows[p];
      Block<D>(y + static_cast<std::ptrdiff_t>(i) * Area) += ConstBlock<D>(values + static_cast<std::ptrdiff_t>(p) * Area);
      int length = 0;
      for (; flag[i] != k; i = parent[i])
      {
        pattern[length++] = i;
        flag[i] = k;
      }
      while (length > 0)
      {
        pattern[--top] = pattern[--length];
      }
    }
    Block<D> yk(y + static_cast<std::ptrdiff_t>(k) * Area);
    Matrix dk = yk;
    dk.diagonal().array() += shift;
    yk.setZero();
    for (; top < n; ++top)
    {
      const int i = pattern[top];
      Block<D> yiSlot(y + static_cast<std::ptrdiff_t>(i) * Area);
      const Matrix zi = yiSlot;
      yiSlot.setZero();
      const int end = lStart[i] + count[i];
      for (int p = lStart[i]; p < end; ++p)
      {
        Block<D>(y + static_cast<std::ptrdiff_t>(lRows[p]) * D).noalias() -=
          ConstBlock<D>(lValues + static_cast<std::ptrdiff_t>(p) * Area) * zi;
      }
      const Matrix lki = zi.transpose() * ConstBlock<D>(inverseD + static_cast<std::ptrdiff_t>(i) * Area);
      dk.noalias() -= lki * zi;
      lRows[end] = D * k;
      Block<D>(lValues + static_cast<std::ptrdiff_t>(end) * Area) = lki;
      ++count[i];
    }
    // y is all zero again here (every block of row k's pattern was taken
    // out), so the next attempt can start from this point of failure.
    if (!pivotsArePositive<D>(dk, pivotTolerance))
    {
      return k;
    }
    Block<D>(InverseD.data() + static_cast<std::ptrdiff_t>(k) * Area) = dk.inverse();
  }
  return -1;
}

#ifdef __SSE2__
// The planar case (2 x 2 blocks, the common one) with SSE2: a block is two
// column packets. The backward sweep's L_p^T x is [c0 . x, c1 . x]; the
// generic code forms each dot with a horizontal add of its own, here the
// two products are transposed into one sum (the same two sums, so the same
// bits). Measured in BENCHMARKS.md (instructions of the solve).
template <>
void BlockLDLT::solveBlocks<2>(double* x) const
{
  const int n = Blocks;
  const double* const lValues = Value.data();
  const double* const inverseD = InverseD.data();
  const int* const lRows = Row.data();
  const int* const lStart = Start.data();
  // Forward: z = L^-1 x, by columns: x_row -= (c0 x_j0 + c1 x_j1).
  for (int j = 0; j < n; ++j)
  {
    const __m128d xj = _mm_loadu_pd(x + 2 * static_cast<std::ptrdiff_t>(j));
    const __m128d x0 = _mm_unpacklo_pd(xj, xj);
    const __m128d x1 = _mm_unpackhi_pd(xj, xj);
    const int end = lStart[j + 1];
    const double* block = lValues + 4 * static_cast<std::ptrdiff_t>(lStart[j]);
    for (int p = lStart[j]; p < end; ++p, block += 4)
    {
      double* const target = x + lRows[p];
      const __m128d product = _mm_add_pd(
        _mm_mul_pd(_mm_loadu_pd(block), x0), _mm_mul_pd(_mm_loadu_pd(block + 2), x1));
      _mm_storeu_pd(target, _mm_sub_pd(_mm_loadu_pd(target), product));
    }
  }
  // Backward with the diagonal: x_j = D_j^-1 z_j - sum_p L_pj^T x_row(p).
  for (int j = n - 1; j >= 0; --j)
  {
    double* const xj = x + 2 * static_cast<std::ptrdiff_t>(j);
    const __m128d zj = _mm_loadu_pd(xj);
    const double* const dj = inverseD + 4 * static_cast<std::ptrdiff_t>(j);
    __m128d v = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(dj), _mm_unpacklo_pd(zj, zj)),
      _mm_mul_pd(_mm_loadu_pd(dj + 2), _mm_unpackhi_pd(zj, zj)));
    const int end = lStart[j + 1];
    const double* block = lValues + 4 * static_cast<std::ptrdiff_t>(lStart[j]);
    for (int p = lStart[j]; p < end; ++p, block += 4)
    {
      const __m128d xr = _mm_loadu_pd(x + lRows[p]);
      const __m128d p0 = _mm_mul_pd(_mm_loadu_pd(block), xr);     // [l00 x0, l10 x1]
      const __m128d p1 = _mm_mul_pd(_mm_loadu_pd(block + 2), xr); // [l01 x0, l11 x1]
      v = _mm_sub_pd(v, _mm_add_pd(_mm_unpacklo_pd(p0, p1), _mm_unpackhi_pd(p0, p1)));
    }
    _mm_storeu_pd(xj, v);
  }
}
#endif

void BlockLDLT::solve(double* x) const
{
  switch (Size)
  {
    case 1:
      solveBlocks<1>(x);
      break;
    case 2:
      solveBlocks<2>(x);
      break;
    default:
      solveBlocks<3>(x);
      break;
  }
}

template <int D>
void BlockLDLT::solveBlocks(double* x) const
{
  using Vector = Eigen::Matrix<double, D, 1>;
  constexpr int Area = D * D;
  const int n = Blocks;
  // Raw pointers (x could alias the vectors' fields as far as the compiler
  // knows) and the backward sweep's block accumulated in registers.
  const double* const lValues = Value.data();
  const double* const inverseD = InverseD.data();
  const int* const lRows = Row.data();
  const int* const lStart = Start.data();
  // Forward: z = L^-1 x, by columns.
  for (int j = 0; j < n; ++j)
  {
    const Vector xj = Segment<D>(x + static_cast<std::ptrdiff_t>(j) * D);
    const int end = lStart[j + 1];
    for (int p = lStart[j]; p < end; ++p)
    {
      Segment<D>(x + lRows[p]).noalias() -=
        ConstBlock<D>(lValues + static_cast<std::ptrdiff_t>(p) * Area) * xj;
    }
  }
  // Backward with the diagonal: x_j = D_j^-1 z_j - sum_p L_pj^T x_row(p),
  // the rows below j being final already (z_j is untouched until here).
  for (int j = n - 1; j >= 0; --j)
  {
    Segment<D> xj(x + static_cast<std::ptrdiff_t>(j) * D);
    const Vector zj = xj;
    Vector v = ConstBlock<D>(inverseD + static_cast<std::ptrdiff_t>(j) * Area) * zj;
    const int end = lStart[j + 1];
    for (int p = lStart[j]; p < end; ++p)
    {
      v.noalias() -= ConstBlock<D>(lValues + static_cast<std::ptrdiff_t>(p) * Area).transpose() *
        Segment<D>(x + lRows[p]);
    }
    xj = v;
  }
}

} // namespace cvt
