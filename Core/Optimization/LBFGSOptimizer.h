// Limited-memory BFGS (paper §4.2) with a Moré–Thuente line search.
//
// Direction by the two-loop recursion over the M newest pairs (s_k, y_k);
// the middle step d = H0 r is delegated to an InitialInverseHessian, which
// makes this class both L-BFGS(M) (scaled identity) and P-L-BFGS(M, T)
// (modified-Cholesky solve of the exact Hessian). The line search never
// steps beyond Objective::admissibleStep (paper §5.1: sites stay inside the
// domain) and evaluates trial points after Objective::retract (surfaces).
//
// Stops when |grad F| <= tolerance, after MaximumIterations, when the line
// search finds no sufficient decrease, or when aborted by the callback.
#ifndef CVT_OPTIMIZATION_LBFGSOPTIMIZER_H
#define CVT_OPTIMIZATION_LBFGSOPTIMIZER_H

#include "Optimization/InitialInverseHessian.h"
#include "Optimization/MoreThuenteLineSearch.h"
#include "Optimization/Optimizer.h"

#include <memory>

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

  std::string name() const override;
  OptimizationResult minimize(Objective& objective, Eigen::VectorXd& x) override;

private:
  int Memory;
  std::shared_ptr<InitialInverseHessian> H0;
  MoreThuenteLineSearch::Parameters LineSearchParameters;
};

} // namespace cvt

#endif
