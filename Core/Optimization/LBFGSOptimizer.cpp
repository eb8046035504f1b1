#include "Optimization/LBFGSOptimizer.h"

#include "Common/Errors.h"
#include "Common/FormatNumber.h"
#include "Optimization/CorrectionMemory.h"
#include "Optimization/SiteStepControl.h"

#include <cmath>
#include <limits>
#include <string>

namespace cvt
{
namespace
{

// The line search may extrapolate up to this multiple of the first trial
// step (the domain's step control may cut it further). Far beyond any
// sensible quasi-Newton step, yet it bounds the search on functions that are
// unbounded below: a step cut here is accepted and the next iteration goes on.
constexpr double MaximumStepFactor = 1e3;

} // namespace

LBFGSOptimizer::LBFGSOptimizer(int memory)
  : Memory(7)
  , H0(std::make_shared<ScaledIdentityInverseHessian>())
{
  setMemory(memory);
}

void LBFGSOptimizer::setMemory(int memory)
{
  if (memory < 1)
  {
    throw InvalidArgumentError(
      "L-BFGS memory (number of correction pairs) must be >= 1, got " + std::to_string(memory));
  }
  Memory = memory;
}

void LBFGSOptimizer::setInitialInverseHessian(std::shared_ptr<InitialInverseHessian> h0)
{
  if (!h0)
  {
    throw InvalidArgumentError("L-BFGS: the initial inverse Hessian H0 must not be null");
  }
  H0 = std::move(h0);
}

std::string LBFGSOptimizer::name() const
{
  const std::string suffix = H0->describe();
  return (suffix.empty() ? "L-BFGS(" : "P-L-BFGS(") + std::to_string(Memory) + suffix + ")";
}

OptimizationResult LBFGSOptimizer::minimize(Objective& objective, Eigen::VectorXd& x)
{
  OptimizationResult result;
  startRun(result);
  checkStart(objective, x);
  const MoreThuenteLineSearch lineSearch(LineSearchParameters); // validates the parameters
  const double precision = LineSearchParameters.FunctionPrecision;

  const Eigen::Index n = x.size();
  Eigen::VectorXd g(n);
  Eigen::VectorXd d(n);
  Eigen::VectorXd xTrial(n);
  Eigen::VectorXd gTrial(n);
  if (Pairs && Pairs->capacity() == Memory && Pairs->dimension() == n)
  {
    Pairs->reset();
  }
  else
  {
    Pairs.emplace(Memory, n);
  }
  CorrectionMemory& pairs = *Pairs;

  // An H0 that refreshes from the exact Hessian at x_k (P-L-BFGS) gets it
  // from the evaluation that produced x_k — the start point's, or every
  // trial of the line search before a refresh — instead of evaluating x_k
  // once more (InitialInverseHessian::needsHessian / offerHessian).
  const bool objectiveHasHessian = objective.hasHessian();
  // One matrix for the start point and the trials: the line search's last
  // evaluation is at the accepted step, and the H0 swaps its last Hessian
  // back in, so two buffers serve the whole run.
  Eigen::SparseMatrix<double> hessianAtX;
  bool hessianAtXValid = objectiveHasHessian && H0->needsHessian(0, n);
  bool trialWithHessian = false;

  long long evaluations = 1;
  double f = objective.evaluate(x, g, hessianAtXValid ? &hessianAtX : nullptr);
  if (!std::isfinite(f) || !g.allFinite())
  {
    throw NumericalError("L-BFGS: the objective is not finite at the start point");
  }
  // Directions and correction pairs come from the feasible gradient (the
  // boundary's normal forces on pressed sites left out); its norm is the
  // stationarity measure (Objective::stationarity()).
  Eigen::VectorXd gFeasible(n);
  Eigen::VectorXd gTrialFeasible(n);
  objective.feasibleGradient(x, g, gFeasible);
  double gNorm = gFeasible.norm();
  if (stopsAtStart(result, f, gNorm, evaluations))
  {
    return result;
  }

  // phi(t) = F(retract(x + t d)), phi'(t) = grad F(x_t) . d. A trial the
  // objective rejects (e.g. coincident sites) counts as "too far".
  double fTrial = 0.0;
  bool objectiveAtX = true; // whether the objective's last evaluation was at x
  std::string trialError;
  const MoreThuenteLineSearch::Function phi = [&](double t, double& value, double& slope) {
    xTrial = x + t * d;
    objective.retract(xTrial);
    ++evaluations;
    objectiveAtX = false;
    try
    {
      fTrial = objective.evaluate(xTrial, gTrial, trialWithHessian ? &hessianAtX : nullptr);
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

  int resets = 0;
  int skippedUpdates = 0;
  // Length of the last accepted step; before the first one, the length of
  // the Lloyd step T(x) - x, which has the scale of the domain and of the
  // site spacing (1 if the map does not move).
  double lastStepNorm = 0.0;
  objective.lloydMap(x, xTrial);
  if (xTrial.size() == n)
  {
    const double lloydStep = (xTrial - x).norm();
    lastStepNorm = std::isfinite(lloydStep) && lloydStep > 0.0 ? lloydStep : 0.0;
  }
  const auto statistics = [&]() {
    std::string text;
    if (resets > 0)
    {
      text += ", " + std::to_string(resets) + " memory reset(s)";
    }
    if (skippedUpdates > 0)
    {
      text += ", " + std::to_string(skippedUpdates) + " update(s) skipped for lack of curvature";
    }
    return text;
  };

  for (int k = 0;; ++k)
  {
    trialError.clear();
    if (hessianAtXValid)
    {
      H0->offerHessian(hessianAtX);
      hessianAtXValid = false;
    }
    if (pairs.empty())
    {
      evaluations += H0->prepare(objective, k, x, g, nullptr, nullptr);
    }
    else
    {
      // The newest pair, as views into the memory (no copy).
      const InitialInverseHessian::VectorView newestS = pairs.s(0);
      const InitialInverseHessian::VectorView newestY = pairs.y(0);
      evaluations += H0->prepare(objective, k, x, g, &newestS, &newestY);
    }
    trialWithHessian = objectiveHasHessian && H0->needsHessian(k + 1, n);

    // Search direction; if it does not descend (rounding, or an H0 that is
    // not positive definite), forget the pairs, then fall back to -g.
    bool rawGradient = false;
    const auto chooseDirection = [&]() {
      pairs.direction(gFeasible, *H0, d);
      double slope = g.dot(d);
      if (!(slope < 0.0) && !pairs.empty())
      {
        pairs.clear();
        ++resets;
        pairs.direction(gFeasible, *H0, d);
        slope = g.dot(d);
      }
      rawGradient = !(slope < 0.0);
      if (rawGradient)
      {
        d = -g;
        slope = -g.squaredNorm();
      }
      return slope;
    };
    double slope = chooseDirection();

    // Line search; on failure retry once: with the memory forgotten (-H0 g)
    // if there was one, else with the raw gradient if H0 carried a scale.
    MoreThuenteLineSearch::Result search;
    double tMax = 0.0;
    bool accepted = false;
    bool allBlocked = false;
    for (int attempt = 0;; ++attempt)
    {
      // A scaled direction tries the unit step; an unscaled one (first
      // iteration, or the raw gradient) moves as far as the last step did
      // (at the start: as far as a Lloyd step, else by a length of 1).
      const bool unitStep = !rawGradient && (!pairs.empty() || H0->isScaled());
      double t0 = unitStep ? 1.0 : (lastStepNorm > 0.0 ? lastStepNorm : 1.0) / d.norm();
      if (!(t0 > 0.0) || !std::isfinite(t0))
      {
        t0 = 1.0;
      }
      // Sites pressed against the domain boundary sit this step out instead
      // of blocking everyone (active set); if what remains no longer
      // descends, the raw gradient gets the same treatment.
      if (objective.freezeBlockedSites(x, d, t0) > 0)
      {
        slope = g.dot(d);
        if (!(slope < 0.0) && !rawGradient)
        {
          d = -g;
          rawGradient = true;
          t0 = (lastStepNorm > 0.0 ? lastStepNorm : 1.0) / d.norm();
          objective.freezeBlockedSites(x, d, t0);
          slope = g.dot(d);
        }
        if (!(slope < 0.0))
        {
          allBlocked = true;
          break;
        }
      }
      // Sites the trial step would move out go only part of the way to the
      // boundary (SiteStepControl), so that none comes to sit on it.
      if (SiteStepControl::limitIncrements(objective, x, g, d, t0) > 0)
      {
        slope = g.dot(d);
      }
      tMax = objective.admissibleStep(
        x, d, std::min(MaximumStepFactor * t0, std::numeric_limits<double>::max()));
      if (!(tMax >= 0.0))
      {
        tMax = 0.0;
      }
      search = lineSearch.search(phi, f, slope, t0, tMax);

      if (search.Step > 0.0 && (xTrial.array() != x.array()).any())
      {
        // Accept what the line search accepts (strong Wolfe, or sufficient
        // decrease at the step bound). From a search that ended otherwise,
        // accept a real decrease of F, or — at rounding level, where F no
        // longer resolves the progress — a step that leaves F unchanged to
        // rounding and reduces the gradient.
        const double noise = precision * std::abs(f);
        const bool searchSucceeded = search.SufficientDecrease &&
          (search.Status == MoreThuenteLineSearch::Status::Converged ||
            search.Status == MoreThuenteLineSearch::Status::MaximumStep);
        accepted = searchSucceeded || fTrial < f - noise ||
          (fTrial <= f + noise && gTrial.norm() < g.norm());
      }
      if (accepted || attempt == 1)
      {
        break;
      }
      if (!pairs.empty())
      {
        pairs.clear();
        ++resets;
        slope = chooseDirection();
      }
      else if (!rawGradient && H0->isScaled())
      {
        d = -g;
        slope = -g.squaredNorm();
        rawGradient = true;
      }
      else
      {
        break;
      }
    }

    if (!accepted)
    {
      if (!objectiveAtX)
      {
        // Leave the objective's state (masses, centroids) at x.
        objective.evaluate(x, g);
        ++evaluations;
      }
      std::string message = "no sufficient decrease along the search direction at iteration " +
        std::to_string(k + 1) + " (line search: " + toString(search.Status);
      if (allBlocked)
      {
        message = "no descent direction at iteration " + std::to_string(k + 1) +
          " (every site that could decrease F is blocked by the domain boundary";
      }
      else if (tMax == 0.0)
      {
        message += "; the step control admits no step along the direction";
      }
      else if (!trialError.empty())
      {
        message += "; objective failed at a trial point: " + trialError;
      }
      message += "), |grad F| = " + formatNumber(gNorm) + statistics();
      return finish(result, StopReason::NoSufficientDecrease, message);
    }

    // The line search's last call was at the accepted step: xTrial, gTrial
    // and the objective's state belong to it. New pair s = x+ - x, y = g+ - g.
    CorrectionMemory::Vector s = pairs.nextS();
    s = xTrial - x;
    objective.feasibleGradient(xTrial, gTrial, gTrialFeasible);
    pairs.nextY() = gTrialFeasible - gFeasible;
    lastStepNorm = s.norm();
    if (!pairs.commit())
    {
      ++skippedUpdates;
    }
    x.swap(xTrial);
    g.swap(gTrial);
    gFeasible.swap(gTrialFeasible);
    f = fTrial;
    gNorm = gFeasible.norm();
    objectiveAtX = true;
    hessianAtXValid = trialWithHessian;

    const int iteration = k + 1;
    if (!record(result, iteration, f, gNorm, evaluations))
    {
      return finish(result, StopReason::Aborted,
        "aborted by the iteration callback at iteration " + std::to_string(iteration));
    }
    if (gNorm <= GradientTolerance)
    {
      return finish(result, StopReason::GradientTolerance,
        "gradient norm " + formatNumber(gNorm) + " <= " + formatNumber(GradientTolerance) +
          " after " + std::to_string(iteration) + " iterations" + statistics());
    }
    if (iteration >= MaximumIterations)
    {
      return finish(result, StopReason::MaximumIterations,
        "maximum number of iterations (" + std::to_string(MaximumIterations) +
          ") reached, |grad F| = " + formatNumber(gNorm) + statistics());
    }
  }
}

} // namespace cvt
