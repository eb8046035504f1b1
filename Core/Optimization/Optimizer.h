// Common interface and bookkeeping of the CVT optimizers.
//
// An Optimizer minimises an Objective from a starting point, records one
// IterationRecord per iteration (iteration 0 is the start) and reports why it
// stopped. The iteration callback serves progress reporting and abort: it is
// called after every iteration and stops the run by returning false.
#ifndef CVT_OPTIMIZATION_OPTIMIZER_H
#define CVT_OPTIMIZATION_OPTIMIZER_H

#include "Optimization/Objective.h"
#include "Optimization/OptimizationResult.h"

#include <chrono>
#include <functional>

namespace cvt
{

class Optimizer
{
public:
  using IterationCallback = std::function<bool(const IterationRecord&)>;

  virtual ~Optimizer() = default;

  /// Name used in logs and tables, e.g. "L-BFGS(7)".
  virtual std::string name() const = 0;

  /// Minimises `objective` starting from `x`; `x` holds the result on return.
  virtual OptimizationResult minimize(Objective& objective, Eigen::VectorXd& x) = 0;

  /// Iteration budget (default 1000, the paper's setting). Must be >= 0.
  void setMaximumIterations(int iterations);
  int maximumIterations() const { return MaximumIterations; }

  /// Convergence when |grad F| <= tolerance (default 1e-7, the paper's).
  void setGradientTolerance(double tolerance);
  double gradientTolerance() const { return GradientTolerance; }

  void setIterationCallback(IterationCallback callback) { Callback = std::move(callback); }

protected:
  /// Starts the clock and clears the history; call first in minimize().
  void startRun(OptimizationResult& result);

  /// Throws InvalidArgumentError when x does not have objective.size()
  /// entries and InvalidSitesError when an entry is not finite.
  static void checkStart(const Objective& objective, const Eigen::VectorXd& x);

  /// Appends a history row and calls the callback; false means "aborted".
  bool record(OptimizationResult& result, int iteration, double energy, double gradientNorm,
    long long evaluations);

  /// Records row 0 (the start point) and decides whether the run ends
  /// there: aborted by the callback, the gradient already within
  /// tolerance, or no iterations allowed. True: result is finished.
  bool stopsAtStart(OptimizationResult& result, double energy, double gradientNorm,
    long long evaluations);

  /// Sets the stop reason and message and returns the result.
  static OptimizationResult& finish(
    OptimizationResult& result, StopReason reason, std::string message);

  int MaximumIterations = 1000;
  double GradientTolerance = 1e-7;
  IterationCallback Callback;

private:
  std::chrono::steady_clock::time_point Start;
};

} // namespace cvt

#endif
