#include "Optimization/LloydOptimizer.h"

#include "Common/Errors.h"
#include "Common/FormatNumber.h"

#include <cmath>
#include <limits>
#include <string>

namespace cvt
{
namespace
{

// A Lloyd update that moves no coordinate by more than this many units in
// the last place of the largest coordinate is rounding: the centroids are
// themselves only that accurate, so the iterate is a fixed point to working
// precision and further iterations cannot make progress.
constexpr double StagnationUlps = 4.0;

} // namespace

OptimizationResult LloydOptimizer::minimize(Objective& objective, Eigen::VectorXd& x)
{
  OptimizationResult result;
  startRun(result);
  checkStart(objective, x);

  Eigen::VectorXd g(x.size());
  Eigen::VectorXd next(x.size());
  long long evaluations = 0;

  for (int iteration = 0;; ++iteration)
  {
    const double f = objective.evaluate(x, g);
    ++evaluations;
    if (!std::isfinite(f) || !g.allFinite())
    {
      throw NumericalError(
        "Lloyd: the objective is not finite at iteration " + std::to_string(iteration));
    }
    const double gNorm = objective.stationarity(x, g);
    if (!record(result, iteration, f, gNorm, evaluations))
    {
      return finish(result, StopReason::Aborted,
        "aborted by the iteration callback at iteration " + std::to_string(iteration));
    }
    if (gNorm <= GradientTolerance)
    {
      return finish(result, StopReason::GradientTolerance,
        "gradient norm " + formatNumber(gNorm) + " <= " + formatNumber(GradientTolerance) +
          " after " + std::to_string(iteration) + " iterations");
    }
    if (iteration >= MaximumIterations)
    {
      return finish(result, StopReason::MaximumIterations,
        "maximum number of iterations (" + std::to_string(MaximumIterations) +
          ") reached, |grad F| = " + formatNumber(gNorm));
    }

    // x <- T(x): every site to the (admissible) centroid of its cell, from
    // the evaluation just made at x.
    objective.lloydMap(x, next);
    if (next.size() != x.size() || !next.allFinite())
    {
      throw NumericalError("Lloyd: the Lloyd map gave a non-finite or mis-sized iterate at "
                           "iteration " +
        std::to_string(iteration));
    }
    const double scale = x.lpNorm<Eigen::Infinity>();
    const double moved = (next - x).lpNorm<Eigen::Infinity>();
    if (moved <= StagnationUlps * std::numeric_limits<double>::epsilon() * scale)
    {
      // Stop without moving: the objective's state stays at x.
      return finish(result, StopReason::Stagnation,
        "the sites no longer move (largest move " + formatNumber(moved) +
          ", rounding level of the coordinates) after " + std::to_string(iteration) +
          " iterations, |grad F| = " + formatNumber(gNorm));
    }
    x.swap(next);
  }
}

} // namespace cvt
