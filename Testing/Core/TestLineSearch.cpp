// Moré–Thuente line search: strong Wolfe conditions at the returned step,
// the step bound, non-descent and non-finite input, rounding-level values,
// and that it always ends (bounded calls, last call at the returned step).
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Optimization/MoreThuenteLineSearch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <vector>

namespace
{

using cvt::MoreThuenteLineSearch;
using Status = MoreThuenteLineSearch::Status;
const double NaN = std::numeric_limits<double>::quiet_NaN();
const double Pi = 3.14159265358979323846;

/// phi and phi' of a test function, and a log of the steps it was called at.
struct LoggedFunction
{
  std::function<double(double)> Value;
  std::function<double(double)> Slope;
  std::vector<double> Calls;

  MoreThuenteLineSearch::Function callback()
  {
    return [this](double t, double& f, double& g) {
      Calls.push_back(t);
      f = Value(t);
      g = Slope(t);
    };
  }
};

MoreThuenteLineSearch::Result run(LoggedFunction& fn, const MoreThuenteLineSearch& search,
  double t0, double tMax = 1e10)
{
  return search.search(fn.callback(), fn.Value(0.0), fn.Slope(0.0), t0, tMax);
}

/// Strong Wolfe conditions, checked with the test function itself.
void expectStrongWolfe(const LoggedFunction& fn, const MoreThuenteLineSearch::Parameters& p,
  double t)
{
  const double f0 = fn.Value(0.0);
  const double g0 = fn.Slope(0.0);
  EXPECT_LE(fn.Value(t), f0 + p.SufficientDecrease * t * g0) << "at t = " << t;
  EXPECT_LE(std::abs(fn.Slope(t)), p.Curvature * std::abs(g0)) << "at t = " << t;
}

/// Invariants of every search: bounded calls, calls within [tMin, tMax],
/// last call at the returned step.
void expectWellBehaved(const LoggedFunction& fn, const MoreThuenteLineSearch::Result& r,
  const MoreThuenteLineSearch::Parameters& p, double tMax)
{
  EXPECT_EQ(static_cast<int>(fn.Calls.size()), r.Evaluations);
  EXPECT_LE(r.Evaluations, p.MaximumEvaluations + 1);
  for (double t : fn.Calls)
  {
    EXPECT_GE(t, p.MinimumStep);
    EXPECT_LE(t, tMax);
  }
  EXPECT_GE(r.Step, 0.0);
  EXPECT_LE(r.Step, tMax);
  if (r.Step > 0.0)
  {
    ASSERT_FALSE(fn.Calls.empty());
    EXPECT_EQ(fn.Calls.back(), r.Step) << "the last call must be at the returned step";
    EXPECT_TRUE(std::isfinite(r.Value));
  }
}

// The three test functions of Moré and Thuente (1994, §5) with their
// parameters; each has a unique minimiser on (0, inf).
LoggedFunction moreThuente1()
{
  const double beta = 2.0;
  return { [=](double a) { return -a / (a * a + beta); },
    [=](double a) { return (a * a - beta) / ((a * a + beta) * (a * a + beta)); }, {} };
}

LoggedFunction moreThuente2()
{
  const double beta = 0.004;
  return { [=](double a) { return std::pow(a + beta, 5) - 2.0 * std::pow(a + beta, 4); },
    [=](double a) { return 5.0 * std::pow(a + beta, 4) - 8.0 * std::pow(a + beta, 3); }, {} };
}

LoggedFunction moreThuente3()
{
  const double beta = 0.01;
  const double l = 39.0;
  const auto phi0 = [=](double a) {
    if (a <= 1.0 - beta)
    {
      return 1.0 - a;
    }
    if (a >= 1.0 + beta)
    {
      return a - 1.0;
    }
    return (a - 1.0) * (a - 1.0) / (2.0 * beta) + beta / 2.0;
  };
  const auto dphi0 = [=](double a) {
    if (a <= 1.0 - beta)
    {
      return -1.0;
    }
    if (a >= 1.0 + beta)
    {
      return 1.0;
    }
    return (a - 1.0) / beta;
  };
  return { [=](double a) { return phi0(a) + 2.0 * (1.0 - beta) / (l * Pi) * std::sin(l * Pi * a / 2.0); },
    [=](double a) { return dphi0(a) + (1.0 - beta) * std::cos(l * Pi * a / 2.0); }, {} };
}

struct PaperCase
{
  int Function;
  double Ftol;
  double Gtol;
};

class MoreThuenteFunctions : public ::testing::TestWithParam<PaperCase>
{
};

TEST_P(MoreThuenteFunctions, StrongWolfeFromEveryStartingStep)
{
  const PaperCase c = GetParam();
  MoreThuenteLineSearch::Parameters p;
  p.SufficientDecrease = c.Ftol;
  p.Curvature = c.Gtol;
  const MoreThuenteLineSearch search(p);
  for (double t0 : { 1e-3, 1e-1, 1e1, 1e3 })
  {
    LoggedFunction fn =
      c.Function == 1 ? moreThuente1() : (c.Function == 2 ? moreThuente2() : moreThuente3());
    const auto r = run(fn, search, t0);
    SCOPED_TRACE("function " + std::to_string(c.Function) + ", t0 = " + std::to_string(t0));
    EXPECT_EQ(r.Status, Status::Converged) << cvt::toString(r.Status);
    EXPECT_TRUE(r.SufficientDecrease);
    expectStrongWolfe(fn, p, r.Step);
    expectWellBehaved(fn, r, p, 1e10);
    EXPECT_EQ(r.Value, fn.Value(r.Step));
    EXPECT_EQ(r.Derivative, fn.Slope(r.Step));
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, MoreThuenteFunctions,
  ::testing::Values(PaperCase{ 1, 1e-3, 1e-1 }, PaperCase{ 2, 1e-1, 1e-1 },
    PaperCase{ 3, 1e-1, 1e-1 }));

TEST(LineSearch, FindsKnownMinimiserOfQuartic)
{
  // phi(t) = t^4 / 4 - t: minimiser t = 1, phi'(t) = t^3 - 1.
  MoreThuenteLineSearch::Parameters p;
  p.Curvature = 1e-6;
  const MoreThuenteLineSearch search(p);
  for (double t0 : { 1e-4, 0.5, 1.0, 3.0, 100.0 })
  {
    LoggedFunction fn{ [](double t) { return t * t * t * t / 4.0 - t; },
      [](double t) { return t * t * t - 1.0; }, {} };
    const auto r = run(fn, search, t0);
    SCOPED_TRACE("t0 = " + std::to_string(t0));
    EXPECT_EQ(r.Status, Status::Converged);
    // |t^3 - 1| <= 1e-6 implies |t - 1| <= ~3.4e-7.
    EXPECT_NEAR(r.Step, 1.0, 4e-7);
    expectStrongWolfe(fn, p, r.Step);
    expectWellBehaved(fn, r, p, 1e10);
  }
}

TEST(LineSearch, QuadraticIsExactAfterOneInterpolation)
{
  // On a quadratic the cubic through two points is the quadratic itself.
  MoreThuenteLineSearch::Parameters p;
  p.Curvature = 1e-10;
  const MoreThuenteLineSearch search(p);
  LoggedFunction fn{ [](double t) { return (t - 3.0) * (t - 3.0) - 9.0; },
    [](double t) { return 2.0 * (t - 3.0); }, {} };
  const auto r = run(fn, search, 1.0);
  EXPECT_EQ(r.Status, Status::Converged);
  EXPECT_NEAR(r.Step, 3.0, 1e-12);
  EXPECT_LE(r.Evaluations, 3);
  expectWellBehaved(fn, r, p, 1e10);
}

TEST(LineSearch, NeverStepsBeyondTheMaximumStep)
{
  // Unbounded below: the search must stop at tMax.
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [](double t) { return -t; }, [](double) { return -1.0; }, {} };
  const auto r = run(fn, search, 1.0, 5.0);
  EXPECT_EQ(r.Status, Status::MaximumStep);
  EXPECT_EQ(r.Step, 5.0);
  EXPECT_TRUE(r.SufficientDecrease);
  expectWellBehaved(fn, r, search.parameters(), 5.0);

  // A first trial beyond tMax is clamped to it.
  LoggedFunction quadratic{ [](double t) { return (t - 10.0) * (t - 10.0); },
    [](double t) { return 2.0 * (t - 10.0); }, {} };
  const auto q = run(quadratic, search, 50.0, 0.25);
  EXPECT_EQ(quadratic.Calls.front(), 0.25);
  EXPECT_EQ(q.Status, Status::MaximumStep);
  EXPECT_EQ(q.Step, 0.25);
  expectWellBehaved(quadratic, q, search.parameters(), 0.25);
}

TEST(LineSearch, NoAdmissibleStepMeansNoCall)
{
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [](double t) { return -t; }, [](double) { return -1.0; }, {} };
  for (double tMax : { 0.0, 1e-30, -1.0, NaN })
  {
    const auto r = run(fn, search, 1.0, tMax);
    EXPECT_EQ(r.Status, Status::MinimumStep);
    EXPECT_EQ(r.Step, 0.0);
    EXPECT_EQ(r.Evaluations, 0);
  }
  EXPECT_TRUE(fn.Calls.empty());
}

TEST(LineSearch, RejectsNonDescentDirections)
{
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [](double t) { return t * t; }, [](double t) { return 2.0 * t; }, {} };
  for (double dphi0 : { 1.0, 0.0, NaN })
  {
    const auto r = search.search(fn.callback(), 0.0, dphi0, 1.0, 10.0);
    EXPECT_EQ(r.Status, Status::NotDescent);
    EXPECT_EQ(r.Step, 0.0);
    EXPECT_EQ(r.Evaluations, 0);
  }
  const auto r = search.search(fn.callback(), NaN, -1.0, 1.0, 10.0);
  EXPECT_EQ(r.Status, Status::NotDescent);
  EXPECT_TRUE(fn.Calls.empty());
}

TEST(LineSearch, ShrinksWhereTheFunctionIsNotFinite)
{
  // phi = (t - 1)^2 is defined only for t <= 2 (think: sites collide).
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [](double t) { return t <= 2.0 ? (t - 1.0) * (t - 1.0) : NaN; },
    [](double t) { return t <= 2.0 ? 2.0 * (t - 1.0) : NaN; }, {} };
  const auto r = run(fn, search, 100.0);
  EXPECT_EQ(r.Status, Status::Converged) << cvt::toString(r.Status);
  EXPECT_LE(r.Step, 2.0);
  EXPECT_TRUE(std::isfinite(r.Value));
  expectStrongWolfe(fn, search.parameters(), r.Step);
  expectWellBehaved(fn, r, search.parameters(), 1e10);

  // Infinite derivative only, beyond 1e-3; the minimum lies beyond it.
  LoggedFunction narrow{ [](double t) { return -t; },
    [](double t) { return t <= 1e-3 ? -1.0 : -std::numeric_limits<double>::infinity(); }, {} };
  const auto n = run(narrow, search, 1.0);
  EXPECT_GT(n.Step, 0.0);
  EXPECT_LE(n.Step, 1e-3);
  EXPECT_TRUE(n.SufficientDecrease);
  expectWellBehaved(narrow, n, search.parameters(), 1e10);

  // Not finite anywhere: gives up in bounded calls with no step.
  LoggedFunction nowhere{ [](double) { return NaN; }, [](double) { return NaN; }, {} };
  const auto w = search.search(nowhere.callback(), 0.0, -1.0, 1.0, 1e10);
  EXPECT_EQ(w.Step, 0.0);
  expectWellBehaved(nowhere, w, search.parameters(), 1e10);
}

/// A deterministic value in [-1, 1] that depends on every bit of t.
double bitNoise(double t)
{
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  bits *= 0x9E3779B97F4A7C15ULL;
  bits ^= bits >> 31;
  return static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
}

TEST(LineSearch, AcceptsProgressBelowTheRoundingLevelOfPhi)
{
  // The regime of a CVT near |grad F| = 1e-15: F ~ 1e-2 changes by ~1e-30
  // along the step, far below its rounding (+-2 ulps here), while phi' is
  // accurate. phi' = 2e-30 (t - 1): the minimiser is t = 1.
  const double c = 1e-2;
  const double ulp = std::nextafter(c, 1.0) - c;
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [=](double t) { return c + 2.0 * ulp * bitNoise(t); },
    [](double t) { return 2e-30 * (t - 1.0); }, {} };
  for (double t0 : { 1.0, 0.3, 1.7, 8.0 })
  {
    fn.Calls.clear();
    const auto r = search.search(fn.callback(), c, fn.Slope(0.0), t0, 1e10);
    SCOPED_TRACE("t0 = " + std::to_string(t0));
    EXPECT_EQ(r.Status, Status::Converged) << cvt::toString(r.Status);
    EXPECT_TRUE(r.SufficientDecrease);
    // Curvature condition: |phi'(t)| <= 0.9 |phi'(0)|, i.e. |t - 1| <= 0.9;
    // the derivative form of sufficient decrease: t <= 2 (1 - 1e-4).
    EXPECT_LE(std::abs(r.Step - 1.0), 0.9);
    expectWellBehaved(fn, r, search.parameters(), 1e10);
  }
}

TEST(LineSearch, RealIncreasesAreNotMistakenForRounding)
{
  // phi(0) = 1, phi rises by 1e-6 t while the claimed slopes suggest a
  // decrease: values above the rounding level win, so no step that raises
  // phi by more than FunctionPrecision |phi(0)| may come back.
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [](double t) { return 1.0 + 1e-6 * t; },
    [](double t) { return -1.0 + 0.5 * t; }, {} };
  const auto r = run(fn, search, 1.0);
  EXPECT_NE(r.Status, Status::Converged);
  if (r.Step > 0.0)
  {
    EXPECT_LE(r.Value, 1.0 + search.parameters().FunctionPrecision);
  }
  expectWellBehaved(fn, r, search.parameters(), 1e10);
}

TEST(LineSearch, EndsOnFunctionsInconsistentWithTheirDerivative)
{
  const MoreThuenteLineSearch search;
  const auto p = search.parameters();

  // Increasing, but claims phi' = -1: there is no acceptable step.
  LoggedFunction liar{ [](double t) { return t; }, [](double) { return -1.0; }, {} };
  const auto r = run(liar, search, 1.0);
  EXPECT_NE(r.Status, Status::Converged);
  EXPECT_FALSE(r.SufficientDecrease);
  expectWellBehaved(liar, r, p, 1e10);

  // A cliff at t = 1: decreasing before it, far higher after.
  LoggedFunction cliff{ [](double t) { return t < 1.0 ? -t : 10.0; },
    [](double) { return -1.0; }, {} };
  const auto c = run(cliff, search, 4.0);
  EXPECT_GT(c.Step, 0.0);
  EXPECT_LT(c.Step, 1.0);
  EXPECT_TRUE(c.SufficientDecrease);
  expectWellBehaved(cliff, c, p, 1e10);
}

TEST(LineSearch, RandomSmoothFunctionsAlwaysEndWellBehaved)
{
  // phi(t) = q t^2 + sum_k a_k sin(w_k t + p_k) - s t: bounded below when
  // q > 0; the invariants and, at convergence, strong Wolfe must hold.
  cvt::RandomGenerator random(20240607);
  const MoreThuenteLineSearch search;
  int converged = 0;
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial)
  {
    const double q = random.uniform(0.01, 2.0);
    const double s = random.uniform(0.5, 3.0);
    double a[3];
    double w[3];
    double ph[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = random.uniform(0.0, 0.5);
      w[k] = random.uniform(0.5, 20.0);
      ph[k] = random.uniform(0.0, 2.0 * Pi);
    }
    LoggedFunction fn{ [=](double t) {
                        double v = q * t * t - s * t;
                        for (int k = 0; k < 3; ++k)
                        {
                          v += a[k] * std::sin(w[k] * t + ph[k]);
                        }
                        return v;
                      },
      [=](double t) {
        double v = 2.0 * q * t - s;
        for (int k = 0; k < 3; ++k)
        {
          v += a[k] * w[k] * std::cos(w[k] * t + ph[k]);
        }
        return v;
      },
      {} };
    if (!(fn.Slope(0.0) < 0.0))
    {
      continue;
    }
    const double t0 = std::pow(10.0, random.uniform(-4.0, 4.0));
    const double tMax = std::pow(10.0, random.uniform(-1.0, 6.0));
    const auto r = run(fn, search, t0, tMax);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectWellBehaved(fn, r, search.parameters(), tMax);
    if (r.Status == Status::Converged)
    {
      ++converged;
      expectStrongWolfe(fn, search.parameters(), r.Step);
    }
    if (r.SufficientDecrease)
    {
      EXPECT_LE(fn.Value(r.Step), fn.Value(0.0) + 1e-4 * r.Step * fn.Slope(0.0));
    }
  }
  // Smooth, bounded-below functions: the search is expected to succeed
  // (Converged or MaximumStep) essentially always.
  EXPECT_GT(converged, trials / 3);
}

TEST(LineSearch, RejectsBadParameters)
{
  MoreThuenteLineSearch::Parameters p;
  p.SufficientDecrease = 0.0;
  EXPECT_THROW(MoreThuenteLineSearch{ p }, cvt::InvalidArgumentError);
  p = {};
  p.Curvature = 1.0;
  EXPECT_THROW(MoreThuenteLineSearch{ p }, cvt::InvalidArgumentError);
  p = {};
  p.MaximumEvaluations = 0;
  EXPECT_THROW(MoreThuenteLineSearch{ p }, cvt::InvalidArgumentError);
  p = {};
  p.FunctionPrecision = NaN;
  EXPECT_THROW(MoreThuenteLineSearch{ p }, cvt::InvalidArgumentError);
  const MoreThuenteLineSearch search;
  LoggedFunction fn{ [](double t) { return t * t; }, [](double t) { return 2.0 * t - 1.0; }, {} };
  EXPECT_THROW(search.search(fn.callback(), 0.0, -1.0, 0.0, 1.0), cvt::InvalidArgumentError);
}

} // namespace
