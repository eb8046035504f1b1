#include "Optimization/ModifiedCholesky.h"

#include "Common/Errors.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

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

} // namespace

struct ModifiedCholesky::Impl
{
  // ShiftedLDLT. B is stored permuted (P B P^T, lower triangle) so that the
  // factorisation runs in natural order with our block ordering.
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> LDLT;
  std::vector<int> PatternOuter, PatternInner; // pattern of h last analysed
  bool Analysed = false;
  std::vector<int> Permutation;    // scalar unknown i -> position P[i]
  std::vector<Eigen::Index> Slot;  // entry k of h -> value slot in B, or -1 (upper part)
  std::vector<Eigen::Index> DiagonalSlot; // unknown i -> slot of B(P[i], P[i])
  SparseMatrix B;
  Eigen::VectorXd Scaling;         // S = diag(w_i)^(-1/2)
  double LastShift = 0.0;
  // IncompleteCholesky
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> Incomplete;

  bool samePattern(const SparseMatrix& h) const
  {
    return Analysed && PatternOuter.size() == static_cast<std::size_t>(h.outerSize() + 1) &&
      PatternInner.size() == static_cast<std::size_t>(h.nonZeros()) &&
      std::equal(PatternOuter.begin(), PatternOuter.end(), h.outerIndexPtr()) &&
      std::equal(PatternInner.begin(), PatternInner.end(), h.innerIndexPtr());
  }
  void analyse(const SparseMatrix& h, int blockSize);
};

void ModifiedCholesky::Impl::analyse(const SparseMatrix& h, int blockSize)
{
  const Eigen::Index n = h.rows();
  PatternOuter.assign(h.outerIndexPtr(), h.outerIndexPtr() + h.outerSize() + 1);
  PatternInner.assign(h.innerIndexPtr(), h.innerIndexPtr() + h.nonZeros());
  const int bs = blockSize >= 1 && n % blockSize == 0 ? blockSize : 1;

  // AMD on the block graph (symmetric pattern of h, blocks of bs unknowns),
  // expanded to the unknowns with each block kept contiguous.
  const Eigen::Index blocks = n / bs;
  std::vector<Eigen::Triplet<double>> pattern;
  pattern.reserve(static_cast<std::size_t>(h.nonZeros() / (bs * bs) + blocks));
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (SparseMatrix::InnerIterator it(h, c); it; ++it)
    {
      if (it.row() % bs == 0 && c % bs == 0)
      {
        pattern.emplace_back(it.row() / bs, c / bs, 1.0);
        pattern.emplace_back(c / bs, it.row() / bs, 1.0);
      }
    }
  }
  for (Eigen::Index b = 0; b < blocks; ++b)
  {
    pattern.emplace_back(b, b, 1.0);
  }
  SparseMatrix graph(blocks, blocks);
  graph.setFromTriplets(pattern.begin(), pattern.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  // Eigen's orderings return the elimination order: indices()[new] = old.
  Eigen::AMDOrdering<int>()(graph, order);
  std::vector<int> position(static_cast<std::size_t>(blocks));
  for (Eigen::Index p = 0; p < blocks; ++p)
  {
    position[static_cast<std::size_t>(order.indices()[p])] = static_cast<int>(p);
  }
  Permutation.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    Permutation[static_cast<std::size_t>(i)] =
      position[static_cast<std::size_t>(i / bs)] * bs + static_cast<int>(i % bs);
  }

  // Pattern of P B P^T (lower triangle, every diagonal entry stored); the
  // values carry the index k of the entry of h (diagonals missing in h: -1).
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(h.nonZeros() / 2 + n));
  std::vector<char> hasDiagonal(static_cast<std::size_t>(n), 0);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = h.outerIndexPtr()[c]; k < h.outerIndexPtr()[c + 1]; ++k)
    {
      const Eigen::Index r = h.innerIndexPtr()[k];
      const int pr = Permutation[static_cast<std::size_t>(r)];
      const int pc = Permutation[static_cast<std::size_t>(c)];
      if (pr >= pc)
      {
        triplets.emplace_back(pr, pc, static_cast<double>(k));
      }
      if (r == c)
      {
        hasDiagonal[static_cast<std::size_t>(c)] = 1;
      }
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!hasDiagonal[static_cast<std::size_t>(i)])
    {
      const int p = Permutation[static_cast<std::size_t>(i)];
      triplets.emplace_back(p, p, -1.0);
    }
  }
  B.resize(n, n);
  B.setFromTriplets(triplets.begin(), triplets.end());
  Slot.assign(static_cast<std::size_t>(h.nonZeros()), -1);
  DiagonalSlot.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> inverse(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    inverse[static_cast<std::size_t>(Permutation[static_cast<std::size_t>(i)])] = static_cast<int>(i);
  }
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = B.outerIndexPtr()[c]; k < B.outerIndexPtr()[c + 1]; ++k)
    {
      const double source = B.valuePtr()[k];
      if (source >= 0.0)
      {
        Slot[static_cast<std::size_t>(source)] = k;
      }
      if (B.innerIndexPtr()[k] == c)
      {
        DiagonalSlot[static_cast<std::size_t>(inverse[static_cast<std::size_t>(c)])] = k;
      }
    }
  }
  LDLT.analyzePattern(B);
  Analysed = true;
}

ModifiedCholesky::ModifiedCholesky(Variant variant)
  : ModifiedCholesky(variant, Parameters())
{
}

ModifiedCholesky::ModifiedCholesky(Variant variant, const Parameters& parameters)
  : Kind(variant)
  , Params(parameters)
  , Internals(std::make_unique<Impl>())
{
  if (!(Params.InitialShift > 0.0) || !std::isfinite(Params.InitialShift))
  {
    throw InvalidArgumentError("modified Cholesky: the initial shift must be finite and > 0, got " +
      std::to_string(Params.InitialShift));
  }
  if (!(Params.PivotTolerance >= 0.0) || !(Params.PivotTolerance < 1.0))
  {
    throw InvalidArgumentError("modified Cholesky: the pivot tolerance must be in [0, 1), got " +
      std::to_string(Params.PivotTolerance));
  }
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
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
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

  // Values of P B P^T.
  SparseMatrix& b = d.B;
  double* values = b.valuePtr();
  std::fill(values, values + b.nonZeros(), 0.0);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = h.outerIndexPtr()[c]; k < h.outerIndexPtr()[c + 1]; ++k)
    {
      const Eigen::Index slot = d.Slot[static_cast<std::size_t>(k)];
      if (slot >= 0)
      {
        values[slot] = d.Scaling[h.innerIndexPtr()[k]] * h.valuePtr()[k] * d.Scaling[c];
      }
    }
  }
  Eigen::VectorXd bDiagonal(n);
  Eigen::VectorXd offDiagonalSum = Eigen::VectorXd::Zero(n);
  for (Eigen::Index c = 0; c < n; ++c)
  {
    for (Eigen::Index k = b.outerIndexPtr()[c]; k < b.outerIndexPtr()[c + 1]; ++k)
    {
      const Eigen::Index r = b.innerIndexPtr()[k];
      if (r != c)
      {
        offDiagonalSum[r] += std::abs(values[k]);
        offDiagonalSum[c] += std::abs(values[k]);
      }
    }
  }
  double minimumDiagonal = std::numeric_limits<double>::infinity();
  double gershgorin = 0.0; // max_i (sum_{j != i} |b_ij| - b_ii), permuted order
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const Eigen::Index slot = d.DiagonalSlot[static_cast<std::size_t>(i)];
    if (!(weight[i] > 0.0))
    {
      values[slot] = 1.0; // decoupled empty row
    }
    bDiagonal[i] = values[slot];
    minimumDiagonal = std::min(minimumDiagonal, bDiagonal[i]);
    gershgorin = std::max(gershgorin,
      offDiagonalSum[d.Permutation[static_cast<std::size_t>(i)]] - bDiagonal[i]);
  }
  const double beta = Params.InitialShift;
  const double cap = std::max(gershgorin, 0.0) + beta;

  // tau = 0 when the diagonal allows it (H may be positive definite); then
  // from the last successful shift (a quarter of it: the Hessian changes
  // slowly between iterations) or beta, at least enough to make the
  // diagonal positive, doubled up to the Gershgorin cap.
  const double warmStart = std::max(beta, 0.25 * d.LastShift);
  double tau = 0.0;
  if (!(minimumDiagonal > Params.PivotTolerance))
  {
    tau = std::min(std::max(warmStart, beta - minimumDiagonal), cap);
  }
  int triesBeyondCap = 0;
  for (;;)
  {
    for (Eigen::Index i = 0; i < n; ++i)
    {
      values[d.DiagonalSlot[static_cast<std::size_t>(i)]] = bDiagonal[i] + tau;
    }
    d.LDLT.factorize(b);
    ++Stats.Attempts;
    if (d.LDLT.info() == Eigen::Success && d.LDLT.vectorD().minCoeff() > Params.PivotTolerance &&
      d.LDLT.vectorD().allFinite())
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
  const Impl& d = *Internals;
  if (Kind == Variant::IncompleteCholesky)
  {
    out = d.Incomplete.solve(r);
    return;
  }
  // Ĥ^-1 = S P^T (P B P^T + tau I)^-1 P S.
  Eigen::VectorXd work(Rows);
  for (Eigen::Index i = 0; i < Rows; ++i)
  {
    work[d.Permutation[static_cast<std::size_t>(i)]] = d.Scaling[i] * r[i];
  }
  work = d.LDLT.solve(work);
  out.resize(Rows);
  for (Eigen::Index i = 0; i < Rows; ++i)
  {
    out[i] = d.Scaling[i] * work[d.Permutation[static_cast<std::size_t>(i)]];
  }
}

} // namespace cvt
