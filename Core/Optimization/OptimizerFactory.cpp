#include "Optimization/OptimizerFactory.h"

#include "Common/Errors.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydNewtonOptimizer.h"
#include "Optimization/LloydOptimizer.h"
#include "Optimization/NewtonOptimizer.h"
#include "Optimization/PreconditionedInverseHessian.h"

#include <cmath>
#include <string>

namespace cvt
{

const char* toString(Method method)
{
  switch (method)
  {
    case Method::Lloyd:
      return "Lloyd";
    case Method::LBFGS:
      return "LBFGS";
    case Method::PLBFGS:
      return "PLBFGS";
    case Method::Newton:
      return "Newton";
    case Method::LloydNewton:
      return "LloydNewton";
  }
  return "unknown";
}

Method methodFromString(const std::string& name)
{
  for (Method method :
    { Method::Lloyd, Method::LBFGS, Method::PLBFGS, Method::Newton, Method::LloydNewton })
  {
    if (name == toString(method))
    {
      return method;
    }
  }
  throw InvalidArgumentError("unknown optimization method '" + name +
    "' (expected Lloyd, LBFGS, PLBFGS, Newton or LloydNewton)");
}

std::unique_ptr<Optimizer> makeOptimizer(Method method, const MethodParameters& parameters)
{
  // Parameters of every method first, so that a bad value is reported as
  // such whatever the method.
  if (parameters.MaximumIterations < 0)
  {
    throw InvalidArgumentError("maximum number of iterations must be >= 0, got " +
      std::to_string(parameters.MaximumIterations));
  }
  if (!(parameters.GradientTolerance >= 0.0) || !std::isfinite(parameters.GradientTolerance))
  {
    throw InvalidArgumentError("gradient tolerance must be finite and >= 0, got " +
      std::to_string(parameters.GradientTolerance));
  }
  const bool usesMemory = method == Method::LBFGS || method == Method::PLBFGS;
  if (usesMemory && parameters.LBFGSMemory < 1)
  {
    throw InvalidArgumentError(
      "L-BFGS memory must be >= 1, got " + std::to_string(parameters.LBFGSMemory));
  }
  if (method == Method::PLBFGS && parameters.HessianUpdatePeriod < 0)
  {
    throw InvalidArgumentError("Hessian update period must be >= 0 (0: every iteration), got " +
      std::to_string(parameters.HessianUpdatePeriod));
  }
  if (method == Method::LloydNewton &&
    (!(parameters.LloydNewtonSwitchTolerance > 0.0) ||
      !std::isfinite(parameters.LloydNewtonSwitchTolerance)))
  {
    throw InvalidArgumentError("Lloyd-Newton switch tolerance must be finite and > 0, got " +
      std::to_string(parameters.LloydNewtonSwitchTolerance));
  }

  std::unique_ptr<Optimizer> optimizer;
  switch (method)
  {
    case Method::Lloyd:
      optimizer = std::make_unique<LloydOptimizer>();
      break;
    case Method::LBFGS:
      optimizer = std::make_unique<LBFGSOptimizer>(parameters.LBFGSMemory);
      break;
    case Method::PLBFGS:
    {
      auto lbfgs = std::make_unique<LBFGSOptimizer>(parameters.LBFGSMemory);
      lbfgs->setInitialInverseHessian(
        std::make_shared<PreconditionedInverseHessian>(parameters.HessianUpdatePeriod));
      optimizer = std::move(lbfgs);
      break;
    }
    case Method::Newton:
      optimizer = std::make_unique<NewtonOptimizer>();
      break;
    case Method::LloydNewton:
      optimizer = std::make_unique<LloydNewtonOptimizer>(parameters.LloydNewtonSwitchTolerance);
      break;
  }
  if (!optimizer)
  {
    throw InvalidArgumentError(
      "unknown optimization method " + std::to_string(static_cast<int>(method)));
  }
  optimizer->setMaximumIterations(parameters.MaximumIterations);
  optimizer->setGradientTolerance(parameters.GradientTolerance);
  return optimizer;
}

} // namespace cvt
