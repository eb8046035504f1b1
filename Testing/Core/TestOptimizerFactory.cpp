// Optimizers by method name: parameters reach the optimizer, bad parameters
// give typed errors that name the problem.
#include "Common/Errors.h"
#include "Optimization/OptimizerFactory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace
{

using cvt::makeOptimizer;
using cvt::Method;
using cvt::MethodParameters;

/// The message of the InvalidArgumentError that f throws ("" if none).
template <typename F>
std::string invalidArgumentMessage(F f)
{
  try
  {
    f();
  }
  catch (const cvt::InvalidArgumentError& e)
  {
    return e.what();
  }
  return std::string();
}

TEST(OptimizerFactory, MakesLloydAndLBFGSWithTheirParameters)
{
  MethodParameters p;
  p.MaximumIterations = 42;
  p.GradientTolerance = 1e-9;
  const auto lloyd = makeOptimizer(Method::Lloyd, p);
  EXPECT_EQ(lloyd->name(), "Lloyd");
  EXPECT_EQ(lloyd->maximumIterations(), 42);
  EXPECT_EQ(lloyd->gradientTolerance(), 1e-9);

  p.LBFGSMemory = 5;
  const auto lbfgs = makeOptimizer(Method::LBFGS, p);
  EXPECT_EQ(lbfgs->name(), "L-BFGS(5)");
  EXPECT_EQ(lbfgs->maximumIterations(), 42);
  EXPECT_EQ(makeOptimizer(Method::LBFGS, MethodParameters())->name(), "L-BFGS(7)");
}

TEST(OptimizerFactory, MakesTheSecondOrderMethodsWithTheirParameters)
{
  MethodParameters p;
  p.MaximumIterations = 17;
  p.GradientTolerance = 1e-11;
  p.LBFGSMemory = 20;
  p.HessianUpdatePeriod = 10;
  p.LloydNewtonSwitchTolerance = 1e-8;
  const auto plbfgs = makeOptimizer(Method::PLBFGS, p);
  EXPECT_EQ(plbfgs->name(), "P-L-BFGS(20,10)");
  const auto newton = makeOptimizer(Method::Newton, p);
  EXPECT_EQ(newton->name(), "Newton");
  const auto lloydNewton = makeOptimizer(Method::LloydNewton, p);
  EXPECT_EQ(lloydNewton->name(), "Lloyd-Newton(1e-08)");
  for (const auto* o : { plbfgs.get(), newton.get(), lloydNewton.get() })
  {
    EXPECT_EQ(o->maximumIterations(), 17) << o->name();
    EXPECT_EQ(o->gradientTolerance(), 1e-11) << o->name();
  }
  p.HessianUpdatePeriod = 0; // every iteration
  EXPECT_EQ(makeOptimizer(Method::PLBFGS, p)->name(), "P-L-BFGS(20,0)");
}

TEST(OptimizerFactory, RejectsBadParameters)
{
  MethodParameters p;
  p.LBFGSMemory = 0;
  EXPECT_NE(invalidArgumentMessage([&] { makeOptimizer(Method::LBFGS, p); }).find("memory"),
    std::string::npos);
  EXPECT_NE(invalidArgumentMessage([&] { makeOptimizer(Method::PLBFGS, p); }).find("memory"),
    std::string::npos);
  EXPECT_NO_THROW(makeOptimizer(Method::Lloyd, p)); // Lloyd has no memory

  p = MethodParameters();
  p.MaximumIterations = -1;
  EXPECT_NE(invalidArgumentMessage([&] { makeOptimizer(Method::Lloyd, p); }).find("iterations"),
    std::string::npos);
  p = MethodParameters();
  p.GradientTolerance = std::nan("");
  EXPECT_NE(invalidArgumentMessage([&] { makeOptimizer(Method::LBFGS, p); }).find("tolerance"),
    std::string::npos);
  p = MethodParameters();
  p.HessianUpdatePeriod = -2;
  EXPECT_NE(invalidArgumentMessage([&] { makeOptimizer(Method::PLBFGS, p); }).find("period"),
    std::string::npos);
  p = MethodParameters();
  p.LloydNewtonSwitchTolerance = 0.0;
  EXPECT_NE(
    invalidArgumentMessage([&] { makeOptimizer(Method::LloydNewton, p); }).find("switch"),
    std::string::npos);
  EXPECT_THROW(makeOptimizer(static_cast<Method>(99), MethodParameters()),
    cvt::InvalidArgumentError);
}

TEST(OptimizerFactory, MethodNamesRoundTrip)
{
  for (Method m :
    { Method::Lloyd, Method::LBFGS, Method::PLBFGS, Method::Newton, Method::LloydNewton })
  {
    EXPECT_EQ(cvt::methodFromString(cvt::toString(m)), m);
  }
  EXPECT_STREQ(cvt::toString(Method::LBFGS), "LBFGS");
  EXPECT_THROW(cvt::methodFromString("BFGS"), cvt::InvalidArgumentError);
}

} // namespace
