// Is a CVT stable? The smallest eigenvalue of the Hessian of F at it.
//
// A CVT is a critical point of F; it is *stable* when it is a local
// minimum, i.e. the Hessian there is positive definite, and unstable when
// the Hessian has a negative eigenvalue (a saddle, paper Definition 2 and
// Fig. 2).
//
// Tolerance for "positive". The Hessian's entries scale like its diagonal
// 2 m_i (minus facet terms), so the test is relative to the largest
// diagonal entry s = max_i H_ii:
//   stable      lambda_min >  RelativeTolerance * s,
//   unstable    lambda_min < -RelativeTolerance * s,
//   degenerate  otherwise (a zero eigenvalue to this precision; reported as
//               not stable, since second order cannot decide).
// Exact zero eigenvalues occur only in degenerate symmetric cases (e.g. a
// continuous symmetry of the domain such as a disk, where rotating all
// sites leaves F unchanged). The default 1e-8 sits far above the rounding
// level of the computed eigenvalue (about n * 1e-16 * s for the dense
// solver, 1e-10 relative for the iterative one) and of the Hessian itself
// (facet quadrature exact for linear rho; symmetrised), and far below the
// softest mode of a stable CVT, which scales like s / n (long-wavelength
// shears; ~5e-4 s for 2000 sites, ~1e-6 s for 10^6).
//
// Computation: Eigen's dense SelfAdjointEigenSolver for at most DenseLimit
// unknowns; beyond, Spectra's Lanczos in shift-invert mode at a shift sigma
// below the spectrum, found by LDL^T factorisations of H - sigma I (all
// pivots positive <=> sigma < lambda_min): then lambda_min is the eigenvalue
// nearest sigma, the one shift-invert finds fastest.
#ifndef CVT_OPTIMIZATION_STABILITY_H
#define CVT_OPTIMIZATION_STABILITY_H

#include "Optimization/Objective.h"

#include <Eigen/SparseCore>

#include <string>

namespace cvt
{

enum class CriticalPointKind
{
  Stable,    ///< positive-definite Hessian: a local minimum of F
  Unstable,  ///< a negative eigenvalue: a saddle of F
  Degenerate ///< smallest eigenvalue zero to the tolerance
};

/// "stable", "unstable", "degenerate".
const char* toString(CriticalPointKind kind);

struct StabilityOptions
{
  double RelativeTolerance = 1e-8; ///< see above; in [0, 1)
  Eigen::Index DenseLimit = 800;   ///< unknowns up to which the dense solver is used
};

struct StabilityReport
{
  double SmallestEigenvalue = 0.0; ///< lambda_min(H)
  double Scale = 0.0;              ///< s = max_i H_ii (1 if not positive)
  double Tolerance = 0.0;          ///< RelativeTolerance * s
  CriticalPointKind Kind = CriticalPointKind::Degenerate;
  bool Converged = true;           ///< false if Lanczos did not converge (then the
                                   ///< kind comes from the LDL^T tests at +-tolerance)
  std::string Method;              ///< "dense" or "shift-invert Lanczos"

  bool isStable() const { return Kind == CriticalPointKind::Stable; }
  /// lambda_min / s, the scale-free smallest eigenvalue.
  double relativeEigenvalue() const { return SmallestEigenvalue / Scale; }
};

/// Stability of a symmetric Hessian (both triangles stored). Throws
/// InvalidArgumentError for a non-square or empty matrix or bad options,
/// NumericalError for non-finite entries.
StabilityReport analyzeStability(
  const Eigen::SparseMatrix<double>& hessian, const StabilityOptions& options = {});

/// Evaluates the Hessian of `objective` at x (one evaluation; the
/// objective's state is at x afterwards) and analyses it. Throws
/// InvalidArgumentError when the objective has no Hessian.
StabilityReport analyzeStability(
  Objective& objective, const Eigen::VectorXd& x, const StabilityOptions& options = {});

} // namespace cvt

#endif
