// Limited-memory BFGS (paper §4.2) with a Moré–Thuente line search.
//
// Direction by the two-loop recursion over the M newest pairs (s_k, y_k);
// the middle step d = H0 r is delegated to an InitialInverseHessian, which
// makes this class both L-BFGS(M) (scaled identity) and P-L-BFGS(M, T)
// (modified-Cholesky solve of the exact Hessian). The line search never
// steps beyond Objective::admissibleStep (paper §5.1: sites stay inside the
// domain) and evaluates trial points after Objective::retract (surfaces).
// Before it, sites that the first trial step would move outside get their
// own increment reduced (SiteStepControl), so that no site lands on the
// boundary and blocks all later steps.
//
// First trial step: 1 when H0 carries a scale (a pair exists, or a Hessian
// solve), else a move as long as the last step (at k = 0, d = -g, as long
// as the Lloyd step |T(x) - x|, which has the domain's scale; 1 if T does
// not move). The line search
// may go up to 1000 times that, cut by admissibleStep. A direction that does
// not descend resets the memory (then falls back to -g); a failed line
// search is retried once with the memory reset (or with -g when the memory
// was empty), and only then ends the run with NoSufficientDecrease. Pairs
// with s^T y <= 1e-10 |s| |y| are skipped (see CorrectionMemory).
//
// An H0 that refreshes from the exact Hessian (needsHessian) gets it from
// the evaluation that produced the iterate: the start point and, before a
// refresh, every trial point are evaluated with the Hessian, and the
// accepted one's is handed over (offerHessian), so that the refresh does
// not evaluate the iterate again. The correction pairs are kept between
// runs of one optimizer (same M and n): no fresh megabytes per run.
//
// Stops when |grad F| <= tolerance (also at the start), after
// MaximumIterations, when the line search finds no sufficient decrease, or
// when aborted by the callback. On return the objective's last evaluation
// is at the returned x (masses, centroids belong to it).
#ifndef CVT_OPTIMIZATION_LBFGSOPTIMIZER_H
#define CVT_OPTIMIZATION_LBFGSOPTIMIZER_H

#include "Optimization/CorrectionMemory.h"
#include "Optimization/InitialInverseHessian.h"
#include "Optimization/MoreThuenteLineSearch.h"
#include "Optimization/Optimizer.h"

#include <memory>
#include <optional>

namespace cvt
{

class LBFGSOptimizer : public Optimizer
{
public:
  /// L-BFGS(memory) with the scaled-identity H0. memory >= 1 (default 7).
  explicit LBFGSOptimizer(int memory = 7);

  /// Number M of correction pairs kept.
  void setMemory(int memory);
  int memory() const { return Memory; }

  /// Replaces H0 (default ScaledIdentityInverseHessian).
  void setInitialInverseHessian(std::shared_ptr<InitialInverseHessian> h0);

  /// Line-search parameters (sufficient decrease, curvature, evaluations).
  MoreThuenteLineSearch::Parameters& lineSearchParameters() { return LineSearchParameters; }

  /// "L-BFGS(M)", or "P-L-BFGS(M<suffix>)" for an H0 with a describe() suffix.
  std::string name() const override;
  OptimizationResult minimize(Objective& objective, Eigen::VectorXd& x) override;

private:
  int Memory;
  std::shared_ptr<InitialInverseHessian> H0;
  MoreThuenteLineSearch::Parameters LineSearchParameters;
  // The correction pairs, kept from one run to the next when M and n are
  // the same: 2 M vectors of n doubles (1.3 MB for M = 20, 2000 planar
  // sites), whose page faults on a virtual machine cost ~3 ms per run.
  std::optional<CorrectionMemory> Pairs;
};

} // namespace cvt

#endif
