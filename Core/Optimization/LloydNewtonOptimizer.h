// The Lloyd–Newton method [Du and Emelianenko 2006] as the paper ran it for
// comparison (§5.2): Lloyd iterations until the sites are close to their
// centroids, then Newton root finding on G(X) = X - T(X) = 0 (T the Lloyd
// map), with J_G = I - J_T from the exact Hessian (LloydMapJacobian.h).
//
// The flow of §5.2, with epsilon = the switch tolerance:
//   (1) Lloyd: if the sites differ from the centroids by more than epsilon
//       (see below), x <- T(x), goto (1);
//       otherwise set the step size to 1, goto (2).
//   (2) Newton: solve J_G delta = -G(X).
//   (3) let n be the number of sites of x + stepsize delta outside the
//       domain: n = 0: x <- x + stepsize delta (goto 2); n = 1: halve the step
//       size, goto (3); n > 1: goto (1).
// "The difference between the centroids and the sites" is measured, by
// default, as F^ = 1/2 sum_i |x_i - c_i|^2 (paper eq. 6, the function
// Lloyd–Newton minimises): with it Table IV comes out in the paper's shape
// (failures, unstable and stable counts, and Lloyd iterations per decade of
// epsilon close to the paper's; Examples/Paper/ReproduceTableIV.cpp and
// BENCHMARKS.md). The largest site-centroid distance max_i |c_i - x_i| is
// the alternative (LargestSiteMove): it switches so late (it is about the
// square root of the other) that Newton almost never fails.
// The step size is reset to 1 at every Newton iteration (the damped Newton
// of Du & Emelianenko); keeping a halved step for all later iterations would
// make the rate linear.
//
// The defect the paper points out: when (1) finds the difference <= epsilon and
// (2) moves two or more sites outside, (3) sends the flow back to (1) with
// the same X, which goes to (2) with the same step: an infinite loop, which
// the paper counts as a *failure*. It is detected the moment it closes (back
// in (1) from (3) with the Lloyd test passing at the same X) and ends the
// run with StopReason::Failure. So do a step-halving that cannot bring the
// single outside site back (MaximumHalvings), a singular J_G and a
// non-finite Newton step. Every other path either moves the sites or spends
// an iteration: the run is bounded by MaximumIterations (Lloyd and Newton
// steps together).
//
// Stops with GradientTolerance when |grad F| <= tolerance after any step.
// Lloyd–Newton does not minimise F: at convergence the CVT may be unstable
// (a saddle of F); see Optimization/Stability.h.
#ifndef CVT_OPTIMIZATION_LLOYDNEWTONOPTIMIZER_H
#define CVT_OPTIMIZATION_LLOYDNEWTONOPTIMIZER_H

#include "Optimization/Optimizer.h"

namespace cvt
{

class LloydNewtonOptimizer : public Optimizer
{
public:
  /// epsilon > 0 (default 1e-6, the paper's central value). Throws
  /// InvalidArgumentError otherwise.
  explicit LloydNewtonOptimizer(double switchTolerance = 1e-6);

  void setSwitchTolerance(double epsilon);
  double switchTolerance() const { return SwitchTolerance; }

  /// What is compared with epsilon in step (1).
  enum class SwitchMeasure
  {
    HalfSquaredResidual, ///< 1/2 sum_i |c_i - x_i|^2 (paper eq. 6), the default
    LargestSiteMove      ///< max_i |c_i - x_i|
  };
  void setSwitchMeasure(SwitchMeasure measure) { Measure = measure; }
  SwitchMeasure switchMeasure() const { return Measure; }

  std::string name() const override;
  OptimizationResult minimize(Objective& objective, Eigen::VectorXd& x) override;

  /// Halvings of the Newton step for one outside site before giving up.
  static constexpr int MaximumHalvings = 60;

  /// Counts of the last run (the columns of the paper's Table IV).
  struct Statistics
  {
    int LloydIterations = 0;  ///< Lloyd updates x <- T(x)
    int NewtonIterations = 0; ///< Newton solves J_G delta = -G
    int NewtonSteps = 0;      ///< of which updated the sites (n = 0)
    int Halvings = 0;         ///< step halvings for one outside site (n = 1)
    int ReturnsToLloyd = 0;   ///< Newton steps with n > 1
  };
  const Statistics& statistics() const { return Stats; }

private:
  double SwitchTolerance;
  SwitchMeasure Measure = SwitchMeasure::HalfSquaredResidual;
  Statistics Stats;
};

} // namespace cvt

#endif
