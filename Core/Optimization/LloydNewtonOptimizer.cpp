#include "Optimization/LloydNewtonOptimizer.h"

#include "Common/Errors.h"
#include "Common/FormatNumber.h"
#include "Optimization/LloydMapJacobian.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>

#include <cmath>
#include <limits>
#include <string>

namespace cvt
{
namespace
{

// A Newton update that moves no coordinate by more than this many ulps of
// the largest coordinate is rounding (as in LloydOptimizer): stagnation.
constexpr double StagnationUlps = 4.0;

/// max_i |c_i - x_i| with c = T(x), or 1/2 sum_i |c_i - x_i|^2.
double siteCentroidDifference(const Eigen::VectorXd& x, const Eigen::VectorXd& next, int dimension,
  LloydNewtonOptimizer::SwitchMeasure measure)
{
  if (measure == LloydNewtonOptimizer::SwitchMeasure::HalfSquaredResidual)
  {
    return 0.5 * (next - x).squaredNorm();
  }
  double largest = 0.0;
  for (Eigen::Index i = 0; i < x.size() / dimension; ++i)
  {
    largest = std::max(largest,
      (next.segment(i * dimension, dimension) - x.segment(i * dimension, dimension)).norm());
  }
  return largest;
}

} // namespace

LloydNewtonOptimizer::LloydNewtonOptimizer(double switchTolerance)
  : SwitchTolerance(1e-6)
{
  setSwitchTolerance(switchTolerance);
}

void LloydNewtonOptimizer::setSwitchTolerance(double epsilon)
{
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
  {
    throw InvalidArgumentError(
      "Lloyd-Newton switch tolerance must be finite and > 0, got " + std::to_string(epsilon));
  }
  SwitchTolerance = epsilon;
}

std::string LloydNewtonOptimizer::name() const
{
  return "Lloyd-Newton(" + formatNumber(SwitchTolerance) + ")";
}

OptimizationResult LloydNewtonOptimizer::minimize(Objective& objective, Eigen::VectorXd& x)
{
  OptimizationResult result;
  startRun(result);
  checkStart(objective, x);
  Stats = Statistics();
  if (!objective.hasHessian())
  {
    throw InvalidArgumentError(
      "Lloyd-Newton needs the exact Hessian, which this objective does not provide");
  }
  const int dim = std::max(1, objective.dimension());
  const Eigen::Index n = x.size();
  const Eigen::Index sites = n / dim;
  Eigen::VectorXd g(n), next(n), delta(n), trial(n);
  Eigen::SparseMatrix<double> h;
  bool haveHessian = false; // h belongs to the current x
  long long evaluations = 0;
  int iteration = 0;
  double f = 0.0, gNorm = 0.0;

  // Evaluates at x (with the Hessian when asked), records the iteration and
  // tells whether the run is over (converged, aborted or out of budget).
  bool over = false;
  const auto evaluateAndRecord = [&](bool withHessian) {
    f = objective.evaluate(x, g, withHessian ? &h : nullptr);
    ++evaluations;
    haveHessian = withHessian;
    if (!std::isfinite(f) || !g.allFinite())
    {
      throw NumericalError(
        "Lloyd-Newton: the objective is not finite at iteration " + std::to_string(iteration));
    }
    gNorm = objective.stationarity(x, g);
    if (!record(result, iteration, f, gNorm, evaluations))
    {
      finish(result, StopReason::Aborted,
        "aborted by the iteration callback at iteration " + std::to_string(iteration));
      return over = true;
    }
    if (gNorm <= GradientTolerance)
    {
      finish(result, StopReason::GradientTolerance,
        "gradient norm " + formatNumber(gNorm) + " <= " + formatNumber(GradientTolerance) +
          " after " + std::to_string(Stats.LloydIterations) + " Lloyd and " +
          std::to_string(Stats.NewtonIterations) + " Newton iterations");
      return over = true;
    }
    if (iteration >= MaximumIterations)
    {
      finish(result, StopReason::MaximumIterations,
        "maximum number of iterations (" + std::to_string(MaximumIterations) +
          ") reached, |grad F| = " + formatNumber(gNorm));
      return over = true;
    }
    return false;
  };
  const auto counts = [&]() {
    return std::to_string(Stats.LloydIterations) + " Lloyd and " +
      std::to_string(Stats.NewtonIterations) + " Newton iterations";
  };

  if (evaluateAndRecord(false))
  {
    return result;
  }
  bool fromNewton = false; // entering (1) because (3) found n > 1
  for (;;)
  {
    // (1) Lloyd while the sites are farther than epsilon from the centroids.
    objective.lloydMap(x, next);
    const double move = siteCentroidDifference(x, next, dim, Measure);
    if (move > SwitchTolerance)
    {
      x.swap(next);
      ++Stats.LloydIterations;
      ++iteration;
      fromNewton = false;
      if (evaluateAndRecord(false))
      {
        return result;
      }
      continue;
    }
    if (fromNewton)
    {
      // The same X goes to (2) again and gives the same step: the loop.
      return finish(result, StopReason::Failure,
        "Lloyd-Newton failure (paper §5.2): the site-centroid difference " + formatNumber(move) +
          " <= epsilon = " + formatNumber(SwitchTolerance) +
          " sends the flow to Newton, whose step moves two or more sites outside the domain, "
          "which sends it back to Lloyd at the same sites: an infinite loop, stopped after " +
          counts() + ", |grad F| = " + formatNumber(gNorm));
    }

    // (2)-(3) Newton root finding on G(X) = X - T(X), until it leaves.
    for (;;)
    {
      if (!haveHessian)
      {
        // The Hessian at x (one extra evaluation on entering Newton).
        f = objective.evaluate(x, g, &h);
        ++evaluations;
        haveHessian = true;
        objective.lloydMap(x, next);
      }
      const Eigen::VectorXd residual = x - next; // G(X)
      Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
      lu.compute(lloydResidualJacobian(h, x, objective.masses(), objective.centroids(), dim));
      ++Stats.NewtonIterations;
      if (lu.info() != Eigen::Success)
      {
        return finish(result, StopReason::Failure,
          "Lloyd-Newton: the Jacobian I - J_T is singular at Newton iteration " +
            std::to_string(Stats.NewtonIterations) + " (" + counts() +
            "), |grad F| = " + formatNumber(gNorm));
      }
      delta = lu.solve(-residual);
      if (!delta.allFinite())
      {
        return finish(result, StopReason::Failure,
          "Lloyd-Newton: non-finite Newton step at Newton iteration " +
          std::to_string(Stats.NewtonIterations) + ", |grad F| = " + formatNumber(gNorm));
      }

      // (3) Step size 1, halved while exactly one site lands outside.
      double stepSize = 1.0;
      Eigen::Index outside = 0;
      for (int halvings = 0;; ++halvings)
      {
        trial = x + stepSize * delta;
        outside = 0;
        for (Eigen::Index i = 0; i < sites && outside < 2; ++i)
        {
          outside += objective.isAdmissible(trial, i) ? 0 : 1;
        }
        if (outside != 1)
        {
          break;
        }
        if (halvings == MaximumHalvings)
        {
          return finish(result, StopReason::Failure,
            "Lloyd-Newton: " + std::to_string(MaximumHalvings) +
              " halvings of the Newton step did not bring the one outside site back into the "
              "domain (" +
              counts() + "), |grad F| = " + formatNumber(gNorm));
        }
        stepSize *= 0.5;
        ++Stats.Halvings;
      }
      if (outside > 1)
      {
        ++Stats.ReturnsToLloyd;
        fromNewton = true;
        break; // goto (1)
      }

      const double scale = x.lpNorm<Eigen::Infinity>();
      const double moved = (trial - x).lpNorm<Eigen::Infinity>();
      if (moved <= StagnationUlps * std::numeric_limits<double>::epsilon() * scale)
      {
        return finish(result, StopReason::Stagnation,
          "the Newton step is at the rounding level of the coordinates (largest move " +
            formatNumber(moved) + ") after " + counts() + ", |grad F| = " + formatNumber(gNorm));
      }
      x.swap(trial);
      ++Stats.NewtonSteps;
      ++iteration;
      try
      {
        if (evaluateAndRecord(true))
        {
          return result;
        }
      }
      catch (const InvalidSitesError& e)
      {
        // Back to the last good sites, and the objective's state with them.
        x.swap(trial);
        objective.evaluate(x, g);
        ++evaluations;
        return finish(result, StopReason::Failure,
          std::string("Lloyd-Newton: the Newton step produced sites the objective rejects: ") +
            e.what());
      }
      objective.lloydMap(x, next);
    }
  }
}

} // namespace cvt
