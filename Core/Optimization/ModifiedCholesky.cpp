#include "Optimization/ModifiedCholesky.h"

#include "Common/Errors.h"
#include "Common/HugePageAllocator.h"
#include "Optimization/BlockLDLT.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace cvt
{
namespace
{
using SparseMatrix = Eigen::SparseMatrix<double>;

// Tries beyond the Gershgorin cap before giving up (the cap makes B + tau I
// diagonally dominant, which factors in exact arithmetic; these cover
// rounding only).
constexpr int ExtraAttemptsBeyondCap = 8;
// Eigen's IncompleteCholesky doubles its shift ten times; raising the
// initial shift tenfold this often covers any scaled matrix (|b_ij| <= 1).
constexpr int IncompleteRestarts = 6;
// Fill growth (blocks of L) beyond which the fill-reducing order is
// recomputed for a changed pattern.
constexpr double RefillFactor = 1.2;
// Share of changed block-graph entries beyond which it is recomputed.
constexpr double ReorderChangedFraction = 0.05;

} // namespace

struct ModifiedCholesky::Impl
{
  // ShiftedLDLT: P B P^T, upper block triangle, factored in natural order
  // after our block ordering.
  BlockLDLT LDLT;
  std::vector<int> PatternOuter;        // pattern of h last analysed
  // The buffers of nnz(h) entries in huge pages where possible (first-touch
  // page faults, see Common/HugePageAllocator.h).
  HugePageVector<int> PatternInner;
  bool Analysed = false;
  std::vector<int> Permutation;         // scalar unknown i -> position P[i]
  // int like h's own indices (a value slot is below nnz(h) + n): half the
  // memory of Eigen::Index, whose first touch costs page faults.
  HugePageVector<int> Slot;             // entry k of h -> value of B at (P[r], P[c]), or -1
  HugePageVector<int> MirrorSlot;       // ... at (P[c], P[r]), or -1
  std::vector<Eigen::Index> DiagonalSlot; // unknown i -> value of B(P[i], P[i])
  HugePageVector<double> Values;        // blocks of P B P^T (BlockLDLT's layout)
  Eigen::VectorXd Scaling;              // S = diag(w_i)^(-1/2)
  double LastShift = 0.0;
  Eigen::VectorXd SolveBuffer;          // solve()'s permuted right-hand side
  // IncompleteCholesky
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> Incomplete;

  bool samePattern(const SparseMatrix& h) const
  {
    return Analysed && PatternOuter.size() == static_cast<std::size_t>(h.outerSize() + 1) &&
      PatternInner.size() == static_cast<std::size_t>(h.nonZeros()) &&
      std::equal(PatternOuter.begin(), PatternOuter.end(), h.outerIndexPtr()) &&
      std::equal(PatternInner.begin(), PatternInner.end(), h.innerIndexPtr());
  }
  // Ordering kept across patterns: near convergence the Delaunay graph
  // changes by a few flips between Hessian refreshes, and the previous AMD
  // order stays good for it. It is recomputed when more than
  // ReorderChangedFraction of the block graph's entries changed since that
  // ordering, or when the factor grew by more than RefillFactor.
  std::vector<int> BlockPosition;               // block -> position of the last AMD
  std::vector<int> OrderedStart, OrderedRows;   // block graph of the last AMD
  long long OrderedFill = 0;                    // blocks of L right after it
  // Workspace of analyse(), kept between calls: the block graph of h, the
  // upper block pattern of P B P^T, the entries of h bucketed by the block
  // column they go to.
  std::vector<int> GraphStart, GraphRows, UpperStart, UpperRows, Marker, BucketStart;
  HugePageVector<int> BucketEntries, BucketColumns; // entry k of h, permuted column P[c]
  // order()'s copy of the block graph, which Eigen's AMD overwrites (with
  // its elbow room of a fifth): kept so that its capacity is reused.
  SparseMatrix AmdGraph;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> AmdOrder;
  // factorize()'s per-unknown sums: column norms and Gershgorin sums.
  Eigen::VectorXd Weight, OffDiagonalSum;
  void analyse(const SparseMatrix& h, int blockSize);
  void order(int blocks);                   // AMD of the block graph -> BlockPosition
  void analyseOrdered(int blocks, int bs);  // upper pattern + BlockLDLT::analyze

  // Entries in exactly one of the block graph and the graph of the last
  // ordering (rows sorted within columns in both).
  long long changedEntries(const std::vector<int>& start, const std::vector<int>& rows) const
  {
    if (OrderedStart.size() != start.size())
    {
      return static_cast<long long>(rows.size()) + 1;
    }
    long long changed = 0;
    for (std::size_t c = 0; c + 1 < start.size(); ++c)
    {
      int p = start[c], q = OrderedStart[c];
      const int pEnd = start[c + 1], qEnd = OrderedStart[c + 1];
      while (p < pEnd && q < qEnd)
      {
        if (rows[static_cast<std::size_t>(p)] == OrderedRows[static_cast<std::size_t>(q)])
        {
          ++p;
          ++q;
        }
        else if (rows[static_cast<std::size_t>(p)] < OrderedRows[static_cast<std::size_t>(q)])
        {
          ++p;
          ++changed;
        }
        else
        {
          ++q;
          ++changed;
        }
      }
      changed += (pEnd - p) + (qEnd - q);
    }
    return changed;
  }
};

void ModifiedCholesky::Impl::order(int blocks)
{
  OrderedStart = GraphStart;
  OrderedRows = GraphRows;
  // A kept matrix: Eigen's AMD grows it by a fifth plus 2 blocks per
  // column for its work, which a fresh matrix would allocate (and first
  // touch: page faults) at every new ordering.
  SparseMatrix& graph = AmdGraph;
  const Eigen::Index entries = static_cast<Eigen::Index>(GraphRows.size());
  graph.resize(blocks, blocks); // keeps the entries' storage
  graph.reserve(entries + entries / 5 + 2 * static_cast<Eigen::Index>(blocks));
  graph.resizeNonZeros(entries);
  std::copy(GraphStart.begin(), GraphStart.end(), graph.outerIndexPtr());
  std::copy(GraphRows.begin(), GraphRows.end(), graph.innerIndexPtr());
  std::fill(graph.valuePtr(), graph.valuePtr() + graph.nonZeros(), 1.0);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& order = AmdOrder;
  // Eigen's orderings return the elimination order: indices()[new] = old.
  // The block graph is symmetric already (h is), so the AMD kernel is
  // called directly: AMDOrdering would first form G + G^T.
  Eigen::internal::minimum_degree_ordering(graph, order);
  BlockPosition.resize(static_cast<std::size_t>(blocks));
  for (int p = 0; p < blocks; ++p)
  {
    BlockPosition[static_cast<std::size_t>(order.indices()[p])] = p;
  }
}

void ModifiedCholesky::Impl::analyseOrdered(int blocks, int bs)
{
  // Upper block triangle of P B P^T by block columns, from both triangles
  // of the block graph, with every diagonal block: sorted, duplicates (an
  // edge seen from both ends) removed.
  const std::vector<int>& position = BlockPosition;
  std::vector<int>& start = UpperStart;
  std::vector<int>& rows = UpperRows;
  start.assign(static_cast<std::size_t>(blocks) + 2, 0);
  const auto forEachUpper = [&](auto&& visit) {
    for (int bc = 0; bc < blocks; ++bc)
    {
      const int pc = position[static_cast<std::size_t>(bc)];
      visit(pc, pc);
      for (int q = GraphStart[static_cast<std::size_t>(bc)];
           q < GraphStart[static_cast<std::size_t>(bc) + 1]; ++q)
      {
        const int pr = position[static_cast<std::size_t>(GraphRows[static_cast<std::size_t>(q)])];
        if (pr != pc)
        {
          visit(std::min(pr, pc), std::max(pr, pc));
        }
      }
    }
  };
  // Counts in start[c + 2], then prefix sums: start[c + 1] is where column
  // c is filled from, and ends as its end.
  forEachUpper([&](int, int col) { ++start[static_cast<std::size_t>(col) + 2]; });
  for (int c = 0; c < blocks; ++c)
  {
    start[static_cast<std::size_t>(c) + 2] += start[static_cast<std::size_t>(c) + 1];
  }
  rows.resize(static_cast<std::size_t>(start[static_cast<std::size_t>(blocks) + 1]));
  forEachUpper([&](int row, int col) {
    rows[static_cast<std::size_t>(start[static_cast<std::size_t>(col) + 1]++)] = row;
  });
  int kept = 0;
  for (int c = 0; c < blocks; ++c)
  {
    const auto first = rows.begin() + start[static_cast<std::size_t>(c)];
    const auto last = rows.begin() + start[static_cast<std::size_t>(c) + 1];
    std::sort(first, last);
    const auto unique = std::unique(first, last);
    start[static_cast<std::size_t>(c)] = kept;
    kept = static_cast<int>(std::copy(first, unique, rows.begin() + kept) - rows.begin());
  }
  start[static_cast<std::size_t>(blocks)] = kept;
  start.resize(static_cast<std::size_t>(blocks) + 1);
  rows.resize(static_cast<std::size_t>(kept));
  LDLT.analyze(bs, start, rows);
}

void ModifiedCholesky::Impl::analyse(const SparseMatrix& h, int blockSize)
{
  const Eigen::Index n = h.rows();
  PatternOuter.assign(h.outerIndexPtr(), h.outerIndexPtr() + h.outerSize() + 1);
  if (PatternInner.capacity() < static_cast<std::size_t>(h.nonZeros()))
  {
    PatternInner.reserve(static_cast<std::size_t>(h.nonZeros() + h.nonZeros() / 4));
  }
  PatternInner.assign(h.innerIndexPtr(), h.innerIndexPtr() + h.nonZeros());
  const int bs = blockSize >= 1 && blockSize <= 3 && n % blockSize == 0 ? blockSize : 1;
  const int area = bs * bs;

  // The block graph: pattern of h, blocks of bs unknowns.
  const int blocks = static_cast<int>(n / bs);
  std::vector<int>& marker = Marker;
  marker.assign(static_cast<std::size_t>(blocks), -1);
  GraphStart.assign(static_cast<std::size_t>(blocks) + 1, 0);
  GraphRows.clear();
  GraphRows.reserve(static_cast<std::size_t>(h.nonZeros() / area + blocks));
  for (int bc = 0; bc < blocks; ++bc)
  {
    for (Eigen::Index c = bc * bs; c < (bc + 1) * bs; ++c)
    {
      for (Eigen::Index k = h.outerIndexPtr()[c]; k < h.outerIndexPtr()[c + 1]; ++k)
      {
        const int br = static_cast<int>(h.innerIndexPtr()[k] / bs);
        if (marker[static_cast<std::size_t>(br)] != bc)
        {
          marker[static_cast<std::size_t>(br)] = bc;
          GraphRows.push_back(br);
        }
      }
    }
    GraphStart[static_cast<std::size_t>(bc) + 1] = static_cast<int>(GraphRows.size());
  }

  // AMD on the block graph, expanded to the unknowns with each block kept
  // contiguous; the last order is kept while the graph changed little
  // (ReorderChangedFraction) and the fill stays within RefillFactor of the
  // fill right after that ordering. The fill is known from the symbolic
  // analysis alone, before any value is mapped.
  const bool reuseOrdering = BlockPosition.size() == static_cast<std::size_t>(blocks) &&
    changedEntries(GraphStart, GraphRows) <=
      ReorderChangedFraction * static_cast<double>(GraphRows.size());
  if (!reuseOrdering)
  {
    order(blocks);
  }
  analyseOrdered(blocks, bs);
  if (!reuseOrdering)
  {
    OrderedFill = LDLT.factorBlocks();
  }
  else if (static_cast<double>(LDLT.factorBlocks()) > RefillFactor * static_cast<double>(OrderedFill))
  {
    order(blocks);
    analyseOrdered(blocks, bs);
    OrderedFill = LDLT.factorBlocks();
  }
  const std::vector<int>& position = BlockPosition;
  Permutation.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    Permutation[static_cast<std::size_t>(i)] =
      position[static_cast<std::size_t>(i / bs)] * bs + static_cast<int>(i % bs);
  }
  const std::vector<int>& start = UpperStart;
  const std::vector<int>& rows = UpperRows;
  const std::size_t valueCount = rows.size() * static_cast<std::size_t>(area);
  if (Values.capacity() < valueCount)
  {
    Values.reserve(valueCount + valueCount / 4);
  }
  Values.assign(valueCount, 0.0);

  // Where each entry (r, c), r >= c, of h goes: B(P[r], P[c]) and its
  // mirror B(P[c], P[r]), each when that position lies in the stored upper
  // block triangle (a block at (pr / bs, pc / bs), offsets (pr % bs, pc % bs),
  // column-major). Both lie in block column max(P[r], P[c]) / bs: the
  // entries are bucketed by that column, whose rows are then scattered into
  // `marker` (block row -> stored block), so that every look-up is O(1).
  const std::size_t entries = static_cast<std::size_t>(h.nonZeros());
  // Headroom: the pattern grows and shrinks by a few flips between calls.
  for (HugePageVector<int>* slots : { &Slot, &MirrorSlot })
  {
    if (slots->capacity() < entries)
    {
      slots->reserve(entries + entries / 4);
    }
    slots->assign(entries, -1);
  }
  std::vector<int>& bucketStart = BucketStart;
  bucketStart.assign(static_cast<std::size_t>(blocks) + 2, 0);
  const auto targetColumn = [&](Eigen::Index r, Eigen::Index c) {
    return std::max(Permutation[static_cast<std::size_t>(r)], Permutation[static_cast<std::size_t>(c)]) / bs;
  };
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = h.outerIndexPtr()[c]; k < h.outerIndexPtr()[c + 1]; ++k)
    {
      const Eigen::Index r = h.innerIndexPtr()[k];
      if (r >= c)
      {
        ++bucketStart[static_cast<std::size_t>(targetColumn(r, c)) + 2];
      }
    }
  }
  for (int b = 0; b < blocks; ++b)
  {
    bucketStart[static_cast<std::size_t>(b) + 2] += bucketStart[static_cast<std::size_t>(b) + 1];
  }
  HugePageVector<int>& bucketEntries = BucketEntries;
  HugePageVector<int>& bucketColumns = BucketColumns;
  const std::size_t bucketed = static_cast<std::size_t>(bucketStart[static_cast<std::size_t>(blocks) + 1]);
  for (HugePageVector<int>* bucket : { &bucketEntries, &bucketColumns })
  {
    if (bucket->capacity() < bucketed)
    {
      bucket->reserve(bucketed + bucketed / 4);
    }
    bucket->resize(bucketed);
  }
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = h.outerIndexPtr()[c]; k < h.outerIndexPtr()[c + 1]; ++k)
    {
      const Eigen::Index r = h.innerIndexPtr()[k];
      if (r >= c)
      {
        const std::size_t at = static_cast<std::size_t>(bucketStart[static_cast<std::size_t>(targetColumn(r, c)) + 1]++);
        bucketEntries[at] = static_cast<int>(k);
        bucketColumns[at] = Permutation[static_cast<std::size_t>(c)];
      }
    }
  }
  for (int bc = 0; bc < blocks; ++bc)
  {
    for (int q = start[static_cast<std::size_t>(bc)]; q < start[static_cast<std::size_t>(bc) + 1]; ++q)
    {
      marker[static_cast<std::size_t>(rows[static_cast<std::size_t>(q)])] = q;
    }
    for (int e = bucketStart[static_cast<std::size_t>(bc)]; e < bucketStart[static_cast<std::size_t>(bc) + 1]; ++e)
    {
      const int k = bucketEntries[static_cast<std::size_t>(e)];
      const int pr = Permutation[static_cast<std::size_t>(h.innerIndexPtr()[k])];
      const int pc = bucketColumns[static_cast<std::size_t>(e)];
      if (pr / bs <= pc / bs) // B(pr, pc) is in block column pc / bs == bc
      {
        Slot[static_cast<std::size_t>(k)] =
          marker[static_cast<std::size_t>(pr / bs)] * area + (pc % bs) * bs + (pr % bs);
      }
      if (pc / bs <= pr / bs) // B(pc, pr) is in block column pr / bs == bc
      {
        MirrorSlot[static_cast<std::size_t>(k)] =
          marker[static_cast<std::size_t>(pc / bs)] * area + (pr % bs) * bs + (pc % bs);
      }
    }
  }
  // The diagonal block is the last of its column (rows sorted, all <= the column).
  DiagonalSlot.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const int p = Permutation[static_cast<std::size_t>(i)];
    DiagonalSlot[static_cast<std::size_t>(i)] =
      static_cast<Eigen::Index>(start[static_cast<std::size_t>(p / bs) + 1] - 1) * area + (p % bs) * bs + (p % bs);
  }
  Analysed = true;
}

ModifiedCholesky::ModifiedCholesky(Variant variant)
  : ModifiedCholesky(variant, Parameters())
{
}

namespace
{
void validate(const ModifiedCholesky::Parameters& parameters)
{
  if (!(parameters.InitialShift > 0.0) || !std::isfinite(parameters.InitialShift))
  {
    throw InvalidArgumentError("modified Cholesky: the initial shift must be finite and > 0, got " +
      std::to_string(parameters.InitialShift));
  }
  if (!(parameters.PivotTolerance >= 0.0) || !(parameters.PivotTolerance < 1.0))
  {
    throw InvalidArgumentError("modified Cholesky: the pivot tolerance must be in [0, 1), got " +
      std::to_string(parameters.PivotTolerance));
  }
}
} // namespace

ModifiedCholesky::ModifiedCholesky(Variant variant, const Parameters& parameters)
  : Kind(variant)
  , Params(parameters)
  , Internals(std::make_unique<Impl>())
{
  validate(Params);
}

void ModifiedCholesky::restart(const Parameters& parameters)
{
  validate(parameters);
  Params = parameters;
  Impl& d = *Internals;
  // What makes the next factorize() behave as on a new object: no analysis,
  // no ordering, no last shift. The buffers stay allocated.
  d.Analysed = false;
  d.PatternOuter.clear();
  d.PatternInner.clear();
  d.BlockPosition.clear();
  d.OrderedStart.clear();
  d.OrderedRows.clear();
  d.OrderedFill = 0;
  d.LastShift = 0.0;
  Stats = Statistics();
  Rows = 0;
  Factorized = false;
}

ModifiedCholesky::~ModifiedCholesky() = default;
ModifiedCholesky::ModifiedCholesky(ModifiedCholesky&&) noexcept = default;
ModifiedCholesky& ModifiedCholesky::operator=(ModifiedCholesky&&) noexcept = default;

void ModifiedCholesky::factorize(const SparseMatrix& h)
{
  Factorized = false;
  Stats = Statistics();
  const Eigen::Index n = h.rows();
  if (n == 0 || h.cols() != n)
  {
    throw InvalidArgumentError("modified Cholesky: expected a non-empty square matrix, got " +
      std::to_string(h.rows()) + " x " + std::to_string(h.cols()));
  }
  for (Eigen::Index k = 0; k < h.nonZeros(); ++k)
  {
    if (!std::isfinite(h.valuePtr()[k]))
    {
      throw NumericalError("modified Cholesky: the matrix has a non-finite entry");
    }
  }
  Rows = n;
  Impl& d = *Internals;

  if (Kind == Variant::IncompleteCholesky)
  {
    double initialShift = Params.InitialShift;
    for (int restart = 0; restart <= IncompleteRestarts; ++restart, initialShift *= 10.0)
    {
      d.Incomplete.setInitialShift(initialShift);
      d.Incomplete.compute(h);
      Stats.Attempts += 1;
      if (d.Incomplete.info() == Eigen::Success)
      {
        Stats.Shift = -1.0;
        Factorized = true;
        return;
      }
    }
    throw NumericalError("modified Cholesky: the incomplete Cholesky factorisation failed for "
                         "every shift up to " +
      std::to_string(initialShift / 10.0) + " (scaled)");
  }

  // Scaling by the column norms w_i = |H e_i|. A column without any
  // non-zero entry (a site with an empty cell: no mass, no facet) is
  // decoupled; it gets a unit scaled diagonal so that it does not force a
  // shift on all.
  Stats.ReusedAnalysis = d.samePattern(h);
  if (!Stats.ReusedAnalysis)
  {
    d.analyse(h, Params.BlockSize);
  }
  Eigen::VectorXd& weight = d.Weight;
  weight.setZero(n);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (SparseMatrix::InnerIterator it(h, c); it; ++it)
    {
      weight[c] += it.value() * it.value();
    }
  }
  d.Scaling.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    d.Scaling[i] = weight[i] > 0.0 ? 1.0 / std::sqrt(std::sqrt(weight[i])) : 1.0;
  }

  // Values of P B P^T, and the Gershgorin bound from the lower triangle
  // of h (each off-diagonal entry counts in its row and its column).
  HugePageVector<double>& values = d.Values;
  std::fill(values.begin(), values.end(), 0.0);
  Eigen::VectorXd& offDiagonalSum = d.OffDiagonalSum;
  offDiagonalSum.setZero(n);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = h.outerIndexPtr()[c]; k < h.outerIndexPtr()[c + 1]; ++k)
    {
      const Eigen::Index r = h.innerIndexPtr()[k];
      if (r < c)
      {
        continue;
      }
      const double v = d.Scaling[r] * h.valuePtr()[k] * d.Scaling[c];
      for (const int slot :
        { d.Slot[static_cast<std::size_t>(k)], d.MirrorSlot[static_cast<std::size_t>(k)] })
      {
        if (slot >= 0)
        {
          values[static_cast<std::size_t>(slot)] = v;
        }
      }
      if (r != c)
      {
        offDiagonalSum[r] += std::abs(v);
        offDiagonalSum[c] += std::abs(v);
      }
    }
  }
  double minimumDiagonal = std::numeric_limits<double>::infinity();
  double gershgorin = 0.0; // max_i (sum_{j != i} |b_ij| - b_ii)
  for (Eigen::Index i = 0; i < n; ++i)
  {
    double& diagonal = values[static_cast<std::size_t>(d.DiagonalSlot[static_cast<std::size_t>(i)])];
    if (!(weight[i] > 0.0))
    {
      diagonal = 1.0; // decoupled empty row
    }
    minimumDiagonal = std::min(minimumDiagonal, diagonal);
    gershgorin = std::max(gershgorin, offDiagonalSum[i] - diagonal);
  }
  const double beta = Params.InitialShift;
  const double cap = std::max(gershgorin, 0.0) + beta;

  // tau = 0 when the diagonal allows it (H may be positive definite); then
  // from the last successful shift (a quarter of it: the Hessian changes
  // slowly between iterations) or beta, at least enough to make the
  // diagonal positive, doubled up to the Gershgorin cap. A failed try stops
  // at its first non-positive pivot (BlockLDLT), so it costs only part of a
  // factorisation.
  const double warmStart = std::max(beta, 0.25 * d.LastShift);
  double tau = 0.0;
  if (!(minimumDiagonal > Params.PivotTolerance))
  {
    tau = std::min(std::max(warmStart, beta - minimumDiagonal), cap);
  }
  int triesBeyondCap = 0;
  for (;;)
  {
    ++Stats.Attempts;
    if (d.LDLT.factorize(values.data(), tau, Params.PivotTolerance) < 0)
    {
      break;
    }
    if (tau >= cap && ++triesBeyondCap > ExtraAttemptsBeyondCap)
    {
      throw NumericalError(
        "modified Cholesky: no positive-definite factorisation up to the shift " +
        std::to_string(tau) + " (Gershgorin bound " + std::to_string(cap) + ")");
    }
    const double next = tau == 0.0 ? warmStart : 2.0 * tau;
    tau = tau < cap ? std::min(next, cap) : next;
  }
  d.LastShift = tau;
  Stats.Shift = tau;
  Factorized = true;
}

void ModifiedCholesky::solve(const Eigen::VectorXd& r, Eigen::VectorXd& out) const
{
  if (!Factorized)
  {
    throw InvalidArgumentError("modified Cholesky: solve() before a successful factorize()");
  }
  if (r.size() != Rows)
  {
    throw InvalidArgumentError("modified Cholesky: right-hand side of size " +
      std::to_string(r.size()) + ", expected " + std::to_string(Rows));
  }
  Impl& d = *Internals;
  if (Kind == Variant::IncompleteCholesky)
  {
    out = d.Incomplete.solve(r);
    return;
  }
  // Ĥ^-1 = S P^T (P B P^T + tau I)^-1 P S.
  // One solve per P-L-BFGS iteration: the permuted vector is a kept buffer.
  Eigen::VectorXd& work = d.SolveBuffer;
  work.resize(Rows);
  for (Eigen::Index i = 0; i < Rows; ++i)
  {
    work[d.Permutation[static_cast<std::size_t>(i)]] = d.Scaling[i] * r[i];
  }
  d.LDLT.solve(work.data());
  out.resize(Rows);
  for (Eigen::Index i = 0; i < Rows; ++i)
  {
    out[i] = d.Scaling[i] * work[d.Permutation[static_cast<std::size_t>(i)]];
  }
}

} // namespace cvt
