#include "Optimization/Optimizer.h"

#include "Common/Errors.h"
#include "Common/FormatNumber.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace cvt
{

const char* toString(StopReason reason)
{
  switch (reason)
  {
    case StopReason::GradientTolerance:
      return "gradient tolerance reached";
    case StopReason::MaximumIterations:
      return "maximum number of iterations reached";
    case StopReason::NoSufficientDecrease:
      return "no sufficient decrease in the line search";
    case StopReason::Stagnation:
      return "iterate no longer moves";
    case StopReason::Aborted:
      return "aborted";
    case StopReason::Failure:
      return "failure";
  }
  return "unknown";
}

void Optimizer::setMaximumIterations(int iterations)
{
  if (iterations < 0)
  {
    throw InvalidArgumentError(
      "maximum number of iterations must be >= 0, got " + std::to_string(iterations));
  }
  MaximumIterations = iterations;
}

void Optimizer::setGradientTolerance(double tolerance)
{
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
  {
    throw InvalidArgumentError(
      "gradient tolerance must be finite and >= 0, got " + std::to_string(tolerance));
  }
  GradientTolerance = tolerance;
}

void Optimizer::startRun(OptimizationResult& result)
{
  Start = std::chrono::steady_clock::now();
  result = OptimizationResult();
}

void Optimizer::checkStart(const Objective& objective, const Eigen::VectorXd& x)
{
  if (x.size() != objective.size())
  {
    throw InvalidArgumentError("the start vector has " + std::to_string(x.size()) +
      " entries, the objective expects " + std::to_string(objective.size()) + " (" +
      std::to_string(objective.numberOfSites()) + " sites x " +
      std::to_string(objective.dimension()) + " coordinates)");
  }
  for (Eigen::Index i = 0; i < x.size(); ++i)
  {
    if (!std::isfinite(x[i]))
    {
      throw InvalidSitesError("site " + std::to_string(i / std::max(1, objective.dimension())) +
        " has a non-finite coordinate");
    }
  }
}

bool Optimizer::record(OptimizationResult& result, int iteration, double energy,
  double gradientNorm, long long evaluations)
{
  IterationRecord row;
  row.Iteration = iteration;
  row.Energy = energy;
  row.GradientNorm = gradientNorm;
  row.Evaluations = evaluations;
  row.Seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
  result.History.push_back(row);
  return !Callback || Callback(row);
}

bool Optimizer::stopsAtStart(
  OptimizationResult& result, double energy, double gradientNorm, long long evaluations)
{
  if (!record(result, 0, energy, gradientNorm, evaluations))
  {
    finish(result, StopReason::Aborted, "aborted by the iteration callback at iteration 0");
    return true;
  }
  if (gradientNorm <= GradientTolerance)
  {
    finish(result, StopReason::GradientTolerance,
      "gradient norm " + formatNumber(gradientNorm) + " <= " + formatNumber(GradientTolerance) +
        " at the start point");
    return true;
  }
  if (MaximumIterations == 0)
  {
    finish(result, StopReason::MaximumIterations, "maximum number of iterations (0) reached");
    return true;
  }
  return false;
}

OptimizationResult& Optimizer::finish(
  OptimizationResult& result, StopReason reason, std::string message)
{
  result.Reason = reason;
  result.Message = message.empty() ? std::string(toString(reason)) : std::move(message);
  return result;
}

} // namespace cvt
