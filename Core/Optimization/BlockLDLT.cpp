#include "Optimization/BlockLDLT.h"

#include "Common/Errors.h"

#include <Eigen/LU>

#include <algorithm>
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
template <typename T>
void resizeKeepingCapacity(std::vector<T>& buffer, std::size_t size)
{
  if (buffer.capacity() < size)
  {
    std::vector<T>().swap(buffer); // no copy of the old contents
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
  double* y = Accumulator.data();
  std::fill(Flag.begin(), Flag.end(), -1);
  // Davis's ldl_numeric, blockwise: y holds A(:, k) and is reduced by the
  // columns of L on row k's pattern (in topological order) to z_i = D_i L(k, i)^T.
  for (int k = 0; k < n; ++k)
  {
    int top = n;
    Flag[k] = k;
    Count[k] = 0;
    for (int p = ColumnStart[k]; p < ColumnStart[k + 1]; ++p)
    {
      int i = ColumnRows[p];
      Block<D>(y + static_cast<std::ptrdiff_t>(i) * Area) += ConstBlock<D>(values + static_cast<std::ptrdiff_t>(p) * Area);
      int length = 0;
      for (; Flag[i] != k; i = Parent[i])
      {
        Pattern[length++] = i;
        Flag[i] = k;
      }
      while (length > 0)
      {
        Pattern[--top] = Pattern[--length];
      }
    }
    Block<D> yk(y + static_cast<std::ptrdiff_t>(k) * Area);
    Matrix dk = yk;
    dk.diagonal().array() += shift;
    yk.setZero();
    for (; top < n; ++top)
    {
      const int i = Pattern[top];
      Block<D> yiSlot(y + static_cast<std::ptrdiff_t>(i) * Area);
      const Matrix zi = yiSlot;
      yiSlot.setZero();
      const int end = Start[i] + Count[i];
      for (int p = Start[i]; p < end; ++p)
      {
        Block<D>(y + static_cast<std::ptrdiff_t>(Row[p]) * Area).noalias() -=
          ConstBlock<D>(Value.data() + static_cast<std::ptrdiff_t>(p) * Area) * zi;
      }
      const Matrix lki = zi.transpose() * ConstBlock<D>(InverseD.data() + static_cast<std::ptrdiff_t>(i) * Area);
      dk.noalias() -= lki * zi;
      Row[end] = k;
      Block<D>(Value.data() + static_cast<std::ptrdiff_t>(end) * Area) = lki;
      ++Count[i];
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
  for (int j = 0; j < n; ++j)
  {
    const Vector xj = Segment<D>(x + static_cast<std::ptrdiff_t>(j) * D);
    for (int p = Start[j]; p < Start[j + 1]; ++p)
    {
      Segment<D>(x + static_cast<std::ptrdiff_t>(Row[p]) * D).noalias() -=
        ConstBlock<D>(Value.data() + static_cast<std::ptrdiff_t>(p) * Area) * xj;
    }
  }
  for (int j = 0; j < n; ++j)
  {
    Segment<D> xj(x + static_cast<std::ptrdiff_t>(j) * D);
    const Vector v = xj;
    xj.noalias() = ConstBlock<D>(InverseD.data() + static_cast<std::ptrdiff_t>(j) * Area) * v;
  }
  for (int j = n - 1; j >= 0; --j)
  {
    Segment<D> xj(x + static_cast<std::ptrdiff_t>(j) * D);
    for (int p = Start[j]; p < Start[j + 1]; ++p)
    {
      xj.noalias() -= ConstBlock<D>(Value.data() + static_cast<std::ptrdiff_t>(p) * Area).transpose() *
        Segment<D>(x + static_cast<std::ptrdiff_t>(Row[p]) * D);
    }
  }
}

} // namespace cvt
