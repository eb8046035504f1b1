// The optimization methods by name, as the filters expose them.
#ifndef CVT_OPTIMIZATION_OPTIMIZERFACTORY_H
#define CVT_OPTIMIZATION_OPTIMIZERFACTORY_H

#include "Optimization/Optimizer.h"

#include <memory>
#include <string>

namespace cvt
{

enum class Method
{
  Lloyd,      ///< Lloyd's fixed-point iteration.
  LBFGS,      ///< L-BFGS(M) (paper §4.2), the default.
  PLBFGS,     ///< preconditioned L-BFGS(M, T) (paper §4.3).
  Newton,     ///< Newton with a modified-Cholesky Hessian and line search.
  LloydNewton ///< Lloyd, then Newton root finding on X - T(X) (paper §5.2).
};

struct MethodParameters
{
  int LBFGSMemory = 7;                       ///< M
  int HessianUpdatePeriod = 20;              ///< T of P-L-BFGS(M, T)
  double LloydNewtonSwitchTolerance = 1e-6;  ///< epsilon of Lloyd-Newton (on 1/2 sum |x_i - c_i|^2)
  int MaximumIterations = 1000;
  double GradientTolerance = 1e-7;
};

/// "Lloyd", "LBFGS", ... (the names the filters accept).
const char* toString(Method method);

/// The inverse of toString(Method); throws InvalidArgumentError for an
/// unknown name.
Method methodFromString(const std::string& name);

/// Creates the optimizer. Throws InvalidArgumentError for bad parameters or
/// a method this build does not provide.
std::unique_ptr<Optimizer> makeOptimizer(Method method, const MethodParameters& parameters);

} // namespace cvt

#endif
