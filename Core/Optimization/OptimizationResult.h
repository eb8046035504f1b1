// What an optimizer reports: why it stopped and the per-iteration history.
#ifndef CVT_OPTIMIZATION_OPTIMIZATIONRESULT_H
#define CVT_OPTIMIZATION_OPTIMIZATIONRESULT_H

#include <string>
#include <vector>

namespace cvt
{

enum class StopReason
{
  GradientTolerance,    ///< |grad F| <= tolerance: converged.
  MaximumIterations,    ///< the iteration budget is spent.
  NoSufficientDecrease, ///< the line search found no step that decreases F enough.
  Stagnation,           ///< the iterate no longer moves (a fixed point to rounding).
  Aborted,              ///< the iteration callback asked to stop.
  Failure               ///< the method broke down (see the message), e.g. the
                        ///< Lloyd-Newton loop of paper §5.2.
};

/// Short human-readable name ("gradient tolerance reached", ...).
const char* toString(StopReason reason);

/// One row of the convergence history. Iteration 0 is the initial point.
struct IterationRecord
{
  int Iteration = 0;
  double Energy = 0.0;
  double GradientNorm = 0.0;   ///< |grad F|: Objective::stationarity(), the norm of the gradient
                               ///< less what would push sites on the boundary out.
  long long Evaluations = 0;   ///< cumulative energy evaluations so far.
  double Seconds = 0.0;        ///< wall time since minimize() started.
};

struct OptimizationResult
{
  StopReason Reason = StopReason::MaximumIterations;
  std::string Message;                 ///< details of the stop, never empty.
  std::vector<IterationRecord> History;

  const IterationRecord& final() const { return History.back(); }
  bool converged() const { return Reason == StopReason::GradientTolerance; }
};

} // namespace cvt

#endif
