// Newton's method for the CVT energy (paper §4.1) with a modified Cholesky
// factorisation and a Moré–Thuente line search.
//
// Each iteration solves Ĥ d = -grad F with Ĥ the positive-definite
// modification of the exact sparse Hessian (ModifiedCholesky; Ĥ = H when H
// is positive definite, so the rate is quadratic near a stable CVT) and
// searches along d from the unit step, never beyond
// Objective::admissibleStep (paper §5.1: sites stay inside the domain);
// sites pressed against the boundary are frozen for the step
// (Objective::freezeBlockedSites) and sites the unit step would move out get
// their increment reduced (SiteStepControl).
// Trial points are evaluated with their Hessian, so an accepted step needs
// no second evaluation. When the search along the Newton direction fails,
// it is retried once along the Lloyd direction -g / (2 m) (the Newton step
// of Iri et al.'s diagonal Hessian, always a descent direction), and only
// then the run ends with NoSufficientDecrease; the acceptance rules at
// rounding level are those of LBFGSOptimizer.
//
// Requires Objective::hasHessian(). Stops on |grad F| <= tolerance (also at
// the start), MaximumIterations, NoSufficientDecrease, Aborted, or Failure
// when no positive-definite modification can be factored. On return the
// objective's last evaluation is at the returned x.
#ifndef CVT_OPTIMIZATION_NEWTONOPTIMIZER_H
#define CVT_OPTIMIZATION_NEWTONOPTIMIZER_H

#include "Optimization/ModifiedCholesky.h"
#include "Optimization/MoreThuenteLineSearch.h"
#include "Optimization/Optimizer.h"

namespace cvt
{

class NewtonOptimizer : public Optimizer
{
public:
  explicit NewtonOptimizer(
    ModifiedCholesky::Variant factorization = ModifiedCholesky::Variant::ShiftedLDLT);

  std::string name() const override { return "Newton"; }
  OptimizationResult minimize(Objective& objective, Eigen::VectorXd& x) override;

  /// Line-search parameters (sufficient decrease, curvature, evaluations).
  MoreThuenteLineSearch::Parameters& lineSearchParameters() { return LineSearchParameters; }

  /// Statistics of the last run.
  struct Statistics
  {
    int Factorizations = 0;       ///< Hessians factored (one per iteration)
    int ShiftedFactorizations = 0; ///< of which needed a shift (H not positive definite)
    int FactorAttempts = 0;       ///< numeric factorisations, all shifts included
    int LloydFallbacks = 0;       ///< iterations that took the Lloyd direction
  };
  const Statistics& statistics() const { return Stats; }

private:
  ModifiedCholesky::Variant Factorization;
  MoreThuenteLineSearch::Parameters LineSearchParameters;
  Statistics Stats;
};

} // namespace cvt

#endif
