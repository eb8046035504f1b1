#include "Optimization/NewtonOptimizer.h"

#include "Common/Errors.h"
#include "Common/FormatNumber.h"
#include "Optimization/SiteStepControl.h"

#include <cmath>
#include <limits>
#include <string>

namespace cvt
{
namespace
{

// As in LBFGSOptimizer: the search may extrapolate up to this multiple of
// the unit Newton step (the domain's step control may cut it further).
constexpr double MaximumStepFactor = 1e3;

} // namespace

NewtonOptimizer::NewtonOptimizer(ModifiedCholesky::Variant factorization)
  : Factorization(factorization)
{
}

OptimizationResult NewtonOptimizer::minimize(Objective& objective, Eigen::VectorXd& x)
{
  OptimizationResult result;
  startRun(result);
  checkStart(objective, x);
  Stats = Statistics();
  if (!objective.hasHessian())
  {
    throw InvalidArgumentError(
      "Newton's method needs the exact Hessian, which this objective does not provide");
  }
  const MoreThuenteLineSearch lineSearch(LineSearchParameters); // validates the parameters
  const double precision = LineSearchParameters.FunctionPrecision;

  const Eigen::Index n = x.size();
  Eigen::VectorXd g(n), d(n), xTrial(n), gTrial(n), masses;
  Eigen::SparseMatrix<double> h, hTrial;
  ModifiedCholesky::Parameters factorParameters;
  factorParameters.BlockSize = objective.dimension();
  ModifiedCholesky cholesky(Factorization, factorParameters);

  long long evaluations = 1;
  double f = objective.evaluate(x, g, &h);
  if (!std::isfinite(f) || !g.allFinite())
  {
    throw NumericalError("Newton: the objective is not finite at the start point");
  }
  masses = objective.masses();
  double gNorm = objective.stationarity(x, g);
  if (stopsAtStart(result, f, gNorm, evaluations))
  {
    return result;
  }

  // phi(t) = F(retract(x + t d)) with its Hessian, phi'(t) = grad F . d.
  double fTrial = 0.0;
  bool objectiveAtX = true;
  std::string trialError;
  const MoreThuenteLineSearch::Function phi = [&](double t, double& value, double& slope) {
    xTrial = x + t * d;
    objective.retract(xTrial);
    ++evaluations;
    objectiveAtX = false;
    try
    {
      fTrial = objective.evaluate(xTrial, gTrial, &hTrial);
      value = fTrial;
      slope = gTrial.dot(d);
    }
    catch (const InvalidSitesError& e)
    {
      trialError = e.what();
      value = slope = std::numeric_limits<double>::quiet_NaN();
    }
    catch (const NumericalError& e)
    {
      trialError = e.what();
      value = slope = std::numeric_limits<double>::quiet_NaN();
    }
  };

  // The Lloyd direction -g_i / (2 m_i) = c_i - x_i (0 for an empty cell).
  const auto lloydDirection = [&]() {
    const int dim = std::max(1, objective.dimension());
    for (Eigen::Index k = 0; k < n; ++k)
    {
      const double m = masses.size() * dim == n ? masses[k / dim] : 0.0;
      d[k] = m > 0.0 ? -g[k] / (2.0 * m) : 0.0;
    }
    return g.dot(d);
  };

  for (int k = 0;; ++k)
  {
    trialError.clear();
    bool lloyd = false;
    double slope = 0.0;
    try
    {
      cholesky.factorize(h);
      ++Stats.Factorizations;
      Stats.FactorAttempts += cholesky.statistics().Attempts;
      if (cholesky.statistics().Shift != 0.0)
      {
        ++Stats.ShiftedFactorizations;
      }
      cholesky.solve(g, d);
      d = -d;
      slope = g.dot(d);
    }
    catch (const NumericalError& e)
    {
      if (!objectiveAtX)
      {
        objective.evaluate(x, g);
        ++evaluations;
      }
      return finish(result, StopReason::Failure,
        std::string("Newton: the Hessian at iteration ") + std::to_string(k + 1) +
          " could not be made positive definite: " + e.what());
    }
    if (!(slope < 0.0) || !d.allFinite())
    {
      lloyd = true;
      slope = lloydDirection();
    }

    MoreThuenteLineSearch::Result search;
    double tMax = 0.0;
    bool accepted = false;
    for (int attempt = 0;; ++attempt)
    {
      // Sites pressed against the boundary sit the step out (active set);
      // sites the unit step would move out go half way to the boundary.
      if (objective.freezeBlockedSites(x, d, 1.0) > 0)
      {
        slope = g.dot(d);
      }
      if (slope < 0.0 && SiteStepControl::limitIncrements(objective, x, g, d, 1.0) > 0)
      {
        slope = g.dot(d);
      }
      tMax = objective.admissibleStep(x, d, MaximumStepFactor);
      if (!(tMax >= 0.0))
      {
        tMax = 0.0;
      }
      if (slope < 0.0)
      {
        search = lineSearch.search(phi, f, slope, 1.0, tMax);
        if (search.Step > 0.0 && (xTrial.array() != x.array()).any())
        {
          // The acceptance rules of LBFGSOptimizer: what the search accepts,
          // a real decrease, or at rounding level an unchanged F with a
          // smaller gradient.
          const double noise = precision * std::abs(f);
          const bool searchSucceeded = search.SufficientDecrease &&
            (search.Status == MoreThuenteLineSearch::Status::Converged ||
              search.Status == MoreThuenteLineSearch::Status::MaximumStep);
          accepted = searchSucceeded || fTrial < f - noise ||
            (fTrial <= f + noise && gTrial.norm() < g.norm());
        }
      }
      if (accepted || attempt == 1 || lloyd)
      {
        break;
      }
      lloyd = true;
      slope = lloydDirection();
    }

    if (!accepted)
    {
      if (!objectiveAtX)
      {
        objective.evaluate(x, g);
        ++evaluations;
      }
      std::string message = "no sufficient decrease along the Newton and Lloyd directions at "
                            "iteration " +
        std::to_string(k + 1) + " (line search: " + toString(search.Status);
      if (tMax == 0.0)
      {
        message += "; the step control admits no step along the direction";
      }
      else if (!trialError.empty())
      {
        message += "; objective failed at a trial point: " + trialError;
      }
      message += "), |grad F| = " + formatNumber(gNorm);
      return finish(result, StopReason::NoSufficientDecrease, message);
    }
    if (lloyd)
    {
      ++Stats.LloydFallbacks;
    }

    // The search's last call was at the accepted step.
    x.swap(xTrial);
    g.swap(gTrial);
    h.swap(hTrial);
    f = fTrial;
    gNorm = objective.stationarity(x, g);
    masses = objective.masses();
    objectiveAtX = true;

    const int iteration = k + 1;
    if (!record(result, iteration, f, gNorm, evaluations))
    {
      return finish(result, StopReason::Aborted,
        "aborted by the iteration callback at iteration " + std::to_string(iteration));
    }
    const std::string shifts = Stats.ShiftedFactorizations > 0
      ? ", " + std::to_string(Stats.ShiftedFactorizations) + " shifted Hessian(s)"
      : std::string();
    if (gNorm <= GradientTolerance)
    {
      return finish(result, StopReason::GradientTolerance,
        "gradient norm " + formatNumber(gNorm) + " <= " + formatNumber(GradientTolerance) +
          " after " + std::to_string(iteration) + " iterations" + shifts);
    }
    if (iteration >= MaximumIterations)
    {
      return finish(result, StopReason::MaximumIterations,
        "maximum number of iterations (" + std::to_string(MaximumIterations) +
          ") reached, |grad F| = " + formatNumber(gNorm) + shifts);
    }
  }
}

} // namespace cvt
