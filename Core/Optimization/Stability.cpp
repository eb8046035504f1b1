#include "Optimization/Stability.h"

#include "Common/Errors.h"

#include <Eigen/Eigenvalues>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cvt
{
namespace
{
using SparseMatrix = Eigen::SparseMatrix<double>;
using LDLT = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

// Krylov subspace size and budget of the Lanczos iteration.
constexpr Eigen::Index LanczosVectors = 24;
constexpr Eigen::Index LanczosRestarts = 2000;
constexpr double LanczosTolerance = 1e-10;
// Shifts tried below the spectrum: -delta, delta = FirstShift * s doubled.
constexpr double FirstShift = 1e-3;

/// (H - sigma I)^-1 for Spectra, by a sparse LDL^T (H - sigma I is
/// positive definite at the shifts used, so no pivoting is needed).
class ShiftSolve
{
public:
  using Scalar = double;

  ShiftSolve(const SparseMatrix& h, const LDLT& factor)
    : Rows(h.rows())
    , Factor(factor)
  {
  }
  Eigen::Index rows() const { return Rows; }
  Eigen::Index cols() const { return Rows; }
  void set_shift(const Scalar& /*sigma: already factored*/) {}
  void perform_op(const Scalar* in, Scalar* out) const
  {
    Eigen::Map<const Eigen::VectorXd> x(in, Rows);
    Eigen::Map<Eigen::VectorXd> y(out, Rows);
    y = Factor.solve(x);
  }

private:
  Eigen::Index Rows;
  const LDLT& Factor;
};

SparseMatrix identity(Eigen::Index n)
{
  SparseMatrix i(n, n);
  i.setIdentity();
  return i;
}

/// Whether h - sigma I factors with all pivots positive, i.e. sigma < lambda_min.
bool isBelowSpectrum(const SparseMatrix& h, double sigma, LDLT& factor)
{
  factor.compute(h - sigma * identity(h.rows()));
  return factor.info() == Eigen::Success && factor.vectorD().minCoeff() > 0.0 &&
    factor.vectorD().allFinite();
}

CriticalPointKind classify(double lambda, double tolerance)
{
  if (lambda > tolerance)
  {
    return CriticalPointKind::Stable;
  }
  return lambda < -tolerance ? CriticalPointKind::Unstable : CriticalPointKind::Degenerate;
}
} // namespace

const char* toString(CriticalPointKind kind)
{
  switch (kind)
  {
    case CriticalPointKind::Stable:
      return "stable";
    case CriticalPointKind::Unstable:
      return "unstable";
    case CriticalPointKind::Degenerate:
      return "degenerate";
  }
  return "unknown";
}

StabilityReport analyzeStability(const SparseMatrix& hessian, const StabilityOptions& options)
{
  const Eigen::Index n = hessian.rows();
  if (n == 0 || hessian.cols() != n)
  {
    throw InvalidArgumentError("stability: expected a non-empty square Hessian, got " +
      std::to_string(hessian.rows()) + " x " + std::to_string(hessian.cols()));
  }
  if (!(options.RelativeTolerance >= 0.0) || !(options.RelativeTolerance < 1.0))
  {
    throw InvalidArgumentError("stability: the relative tolerance must be in [0, 1), got " +
      std::to_string(options.RelativeTolerance));
  }
  for (Eigen::Index k = 0; k < hessian.nonZeros(); ++k)
  {
    if (!std::isfinite(hessian.valuePtr()[k]))
    {
      throw NumericalError("stability: the Hessian has a non-finite entry");
    }
  }

  StabilityReport report;
  const Eigen::VectorXd diagonal = hessian.diagonal();
  report.Scale = diagonal.maxCoeff() > 0.0 ? diagonal.maxCoeff() : 1.0;
  report.Tolerance = options.RelativeTolerance * report.Scale;

  if (n <= options.DenseLimit || n < 3)
  {
    const Eigen::MatrixXd dense = Eigen::MatrixXd(hessian);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(dense, Eigen::EigenvaluesOnly);
    if (solver.info() != Eigen::Success)
    {
      throw NumericalError("stability: the dense eigenvalue solver did not converge");
    }
    report.SmallestEigenvalue = solver.eigenvalues().minCoeff();
    report.Method = "dense";
    report.Kind = classify(report.SmallestEigenvalue, report.Tolerance);
    return report;
  }

  // A shift sigma below the spectrum: -delta, doubled from FirstShift * s up
  // to the Gershgorin bound (below which no eigenvalue lies).
  double gershgorin = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < n; ++c)
  {
    double off = 0.0;
    for (SparseMatrix::InnerIterator it(hessian, c); it; ++it)
    {
      off += it.row() == c ? 0.0 : std::abs(it.value());
    }
    gershgorin = std::min(gershgorin, diagonal[c] - off);
  }
  LDLT factor;
  double sigma = -FirstShift * report.Scale;
  const double lowest = std::min(sigma, gershgorin - FirstShift * report.Scale);
  while (!isBelowSpectrum(hessian, sigma, factor))
  {
    if (sigma <= lowest)
    {
      throw NumericalError("stability: no shift below the spectrum of the Hessian factors");
    }
    sigma = std::max(2.0 * sigma, lowest);
  }

  ShiftSolve op(hessian, factor);
  Spectra::SymEigsShiftSolver<ShiftSolve> eigs(op, 1, std::min<Eigen::Index>(LanczosVectors, n), sigma);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, LanczosRestarts, LanczosTolerance,
    Spectra::SortRule::SmallestAlge);
  report.Method = "shift-invert Lanczos";
  if (eigs.info() == Spectra::CompInfo::Successful)
  {
    report.SmallestEigenvalue = eigs.eigenvalues()[0];
    report.Kind = classify(report.SmallestEigenvalue, report.Tolerance);
    return report;
  }
  // Not converged: decide by the factorisations at +-tolerance (exact
  // inertia tests), report the best estimate.
  report.Converged = false;
  report.SmallestEigenvalue = eigs.eigenvalues().size() > 0 ? eigs.eigenvalues()[0] : sigma;
  if (isBelowSpectrum(hessian, report.Tolerance, factor))
  {
    report.Kind = CriticalPointKind::Stable;
  }
  else if (!isBelowSpectrum(hessian, -report.Tolerance, factor))
  {
    report.Kind = CriticalPointKind::Unstable;
  }
  else
  {
    report.Kind = CriticalPointKind::Degenerate;
  }
  return report;
}

StabilityReport analyzeStability(
  Objective& objective, const Eigen::VectorXd& x, const StabilityOptions& options)
{
  if (!objective.hasHessian())
  {
    throw InvalidArgumentError(
      "stability: the objective does not provide the Hessian needed for the test");
  }
  Eigen::VectorXd g;
  SparseMatrix h;
  objective.evaluate(x, g, &h);
  return analyzeStability(h, options);
}

} // namespace cvt
