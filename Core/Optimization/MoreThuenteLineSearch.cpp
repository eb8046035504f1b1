#include "Optimization/MoreThuenteLineSearch.h"

#include "Common/Errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cvt
{
namespace
{

// While the minimiser is not bracketed, the next trial extrapolates into
// [t + 1.1 (t - t_x), t + 4 (t - t_x)] (Moré–Thuente's delta_min, delta_max).
constexpr double ExtrapolationMinimum = 1.1;
constexpr double ExtrapolationMaximum = 4.0;
// A bracketing interval that did not shrink to this fraction of its width
// two steps ago is bisected, so that its width goes to zero.
constexpr double RequiredShrink = 0.66;

/// A point of the search: step t, the value f the search reasons with
/// (phi(t), or its derivative-based estimate when phi is flat to rounding),
/// phi'(t), and phi(t) as evaluated.
struct Sample
{
  double t;
  double f;
  double g;
  double value;
};

/// The fraction r such that u.t + r (v.t - u.t) minimises the cubic that
/// interpolates the values and slopes at u and v, in Moré–Thuente's
/// overflow-safe form. `gamma` = 0 flags a cubic without a real minimiser.
double cubicFraction(const Sample& u, const Sample& v, double& gamma)
{
  const double theta = 3.0 * (u.f - v.f) / (v.t - u.t) + u.g + v.g;
  const double s = std::max({ std::abs(theta), std::abs(u.g), std::abs(v.g) });
  if (!(s > 0.0))
  {
    gamma = 0.0;
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double a = theta / s;
  gamma = s * std::sqrt(std::max(0.0, a * a - (u.g / s) * (v.g / s)));
  if (v.t < u.t)
  {
    gamma = -gamma;
  }
  const double p = (gamma - u.g) + theta;
  const double q = ((gamma - u.g) + gamma) + v.g;
  return p / q;
}

/// Minimiser of the quadratic with value and slope at u and value at v.
double quadraticMinimizer(const Sample& u, const Sample& v)
{
  return u.t + (u.g / ((u.f - v.f) / (v.t - u.t) + u.g)) / 2.0 * (v.t - u.t);
}

/// Minimiser of the quadratic with the slopes at u and v (secant on phi').
double secantMinimizer(const Sample& u, const Sample& v)
{
  return u.t + u.g / (u.g - v.g) * (v.t - u.t);
}

/// The safeguarded step of Moré–Thuente (their dcstep). x is the best point
/// so far, y the other end of the interval of uncertainty, p the new trial.
/// Updates x, y and `bracketed` and returns the next trial step; while not
/// bracketed, extrapolation stays within [lower, upper]. A y with a
/// non-finite value marks a step where phi could not be evaluated.
double safeguardedStep(
  Sample& x, Sample& y, const Sample& p, bool& bracketed, double lower, double upper)
{
  const bool higher = p.f > x.f;
  const bool slopesDiffer = (p.g > 0.0 && x.g < 0.0) || (p.g < 0.0 && x.g > 0.0);
  double gamma = 0.0;
  double next;

  if (higher)
  {
    // Case 1: the minimiser is bracketed by x and p. Take the cubic step if
    // it is closer to x than the quadratic one, else their mean.
    const double cubic = x.t + cubicFraction(x, p, gamma) * (p.t - x.t);
    const double quadratic = quadraticMinimizer(x, p);
    if (!std::isfinite(cubic) || !std::isfinite(quadratic))
    {
      next = 0.5 * (x.t + p.t);
    }
    else
    {
      next = std::abs(cubic - x.t) < std::abs(quadratic - x.t)
        ? cubic
        : cubic + 0.5 * (quadratic - cubic);
    }
    bracketed = true;
  }
  else if (slopesDiffer)
  {
    // Case 2: lower value and a sign change of phi': bracketed as well. Take
    // the step farther from p, which keeps the next interval small.
    const double cubic = p.t + cubicFraction(p, x, gamma) * (x.t - p.t);
    const double secant = secantMinimizer(p, x);
    if (!std::isfinite(cubic) || !std::isfinite(secant))
    {
      next = 0.5 * (x.t + p.t);
    }
    else
    {
      next = std::abs(cubic - p.t) > std::abs(secant - p.t) ? cubic : secant;
    }
    bracketed = true;
  }
  else if (std::abs(p.g) < std::abs(x.g))
  {
    // Case 3: lower value, same slope sign, the slope decreases in size. The
    // cubic is used only if it tends to infinity beyond p.
    const double r = cubicFraction(p, x, gamma);
    double cubic;
    if (r < 0.0 && gamma != 0.0)
    {
      cubic = p.t + r * (x.t - p.t);
    }
    else
    {
      cubic = p.t > x.t ? upper : lower;
    }
    double secant = secantMinimizer(p, x);
    if (!std::isfinite(secant))
    {
      secant = cubic;
    }
    if (bracketed)
    {
      // Stay well inside [p, y].
      next = std::abs(cubic - p.t) < std::abs(secant - p.t) ? cubic : secant;
      if (p.t > x.t)
      {
        next = std::min(p.t + RequiredShrink * (y.t - p.t), next);
      }
      else
      {
        next = std::max(p.t + RequiredShrink * (y.t - p.t), next);
      }
    }
    else
    {
      next = std::abs(cubic - p.t) > std::abs(secant - p.t) ? cubic : secant;
      next = std::min(upper, std::max(lower, next));
    }
    if (!std::isfinite(next))
    {
      next = bracketed ? 0.5 * (p.t + y.t) : upper;
    }
  }
  else
  {
    // Case 4: lower value, same slope sign, the slope does not decrease. If
    // bracketed, the cubic through p and y; else extrapolate to the bound.
    if (bracketed)
    {
      next = std::isfinite(y.f) ? p.t + cubicFraction(p, y, gamma) * (y.t - p.t)
                                : 0.5 * (p.t + y.t);
      if (!std::isfinite(next))
      {
        next = 0.5 * (p.t + y.t);
      }
    }
    else
    {
      next = p.t > x.t ? upper : lower;
    }
  }

  // The new interval of uncertainty.
  if (higher)
  {
    y = p;
  }
  else
  {
    if (slopesDiffer)
    {
      y = x;
    }
    x = p;
  }
  return next;
}

} // namespace

const char* toString(MoreThuenteLineSearch::Status status)
{
  using Status = MoreThuenteLineSearch::Status;
  switch (status)
  {
    case Status::Converged:
      return "strong Wolfe conditions hold";
    case Status::MaximumStep:
      return "maximum step reached";
    case Status::MinimumStep:
      return "minimum step reached";
    case Status::IntervalTooSmall:
      return "interval of uncertainty below rounding";
    case Status::TooManyEvaluations:
      return "too many function evaluations";
    case Status::NotDescent:
      return "not a descent direction";
  }
  return "unknown";
}

MoreThuenteLineSearch::MoreThuenteLineSearch() : MoreThuenteLineSearch(Parameters()) {}

MoreThuenteLineSearch::MoreThuenteLineSearch(const Parameters& parameters) : Params(parameters)
{
  const auto inOpenUnitInterval = [](double v) { return v > 0.0 && v < 1.0; };
  if (!inOpenUnitInterval(Params.SufficientDecrease))
  {
    throw InvalidArgumentError("line search: sufficient-decrease parameter must be in (0, 1), got " +
      std::to_string(Params.SufficientDecrease));
  }
  if (!inOpenUnitInterval(Params.Curvature))
  {
    throw InvalidArgumentError("line search: curvature parameter must be in (0, 1), got " +
      std::to_string(Params.Curvature));
  }
  if (!(Params.StepTolerance >= 0.0) || !std::isfinite(Params.StepTolerance))
  {
    throw InvalidArgumentError("line search: step tolerance must be finite and >= 0, got " +
      std::to_string(Params.StepTolerance));
  }
  if (!(Params.MinimumStep >= 0.0) || !std::isfinite(Params.MinimumStep))
  {
    throw InvalidArgumentError("line search: minimum step must be finite and >= 0, got " +
      std::to_string(Params.MinimumStep));
  }
  if (Params.MaximumEvaluations < 1)
  {
    throw InvalidArgumentError("line search: maximum number of evaluations must be >= 1, got " +
      std::to_string(Params.MaximumEvaluations));
  }
  if (!(Params.FunctionPrecision >= 0.0) || !(Params.FunctionPrecision < 1.0))
  {
    throw InvalidArgumentError("line search: function precision must be in [0, 1), got " +
      std::to_string(Params.FunctionPrecision));
  }
}

MoreThuenteLineSearch::Result MoreThuenteLineSearch::search(
  const Function& phi, double phi0, double dphi0, double initialStep, double tMax) const
{
  Result result;
  if (!std::isfinite(phi0) || !std::isfinite(dphi0) || !(dphi0 < 0.0))
  {
    result.Status = Status::NotDescent;
    return result;
  }
  if (!(initialStep > 0.0) || !std::isfinite(initialStep))
  {
    throw InvalidArgumentError(
      "line search: initial step must be positive and finite, got " + std::to_string(initialStep));
  }
  const double tMin = Params.MinimumStep;
  if (!(tMax > 0.0) || !(tMax >= tMin))
  {
    // No admissible trial at all (e.g. a site sits on the domain boundary
    // and the direction points outwards): stay at t = 0, no call.
    result.Status = Status::MinimumStep;
    return result;
  }

  const double ftol = Params.SufficientDecrease;
  const double gtol = Params.Curvature;
  const double gtest = ftol * dphi0;
  const double noise = Params.FunctionPrecision * std::abs(phi0);
  // Sufficient decrease; an estimated value must also not be above phi(0)
  // by more than rounding as evaluated (estimates chained over several
  // points could drift).
  const auto decreases = [&](const Sample& s) {
    return s.f <= phi0 + s.t * gtest && s.value <= phi0 + noise;
  };

  Sample x{ 0.0, phi0, dphi0, phi0 }; // best point
  Sample y = x;                       // other end of the interval of uncertainty
  Sample last = x;                    // the last call, as evaluated
  bool bracketed = false;
  bool firstStage = true; // Moré–Thuente stage 1: work on psi(t) = phi(t) - phi0 - ftol t phi'(0)
  double width = tMax - tMin;
  double previousWidth = 2.0 * width;
  double t = std::min(std::max(initialStep, tMin), tMax);
  double lower = 0.0;
  double upper = t + ExtrapolationMaximum * t;

  const auto finish = [&](Status status, const Sample& at) {
    result.Status = status;
    result.Step = at.t;
    result.Value = at.value;
    result.Derivative = at.g;
    result.SufficientDecrease = at.t > 0.0 && decreases(at);
    return result;
  };
  // Ends at the best point x; evaluates there once more if the last call
  // was elsewhere, so that the caller's state belongs to the returned step.
  const auto finishAtBest = [&](Status status) {
    if (x.t == 0.0)
    {
      result.Status = status;
      result.Step = 0.0;
      result.Value = phi0;
      result.Derivative = dphi0;
      result.SufficientDecrease = false;
      return result;
    }
    if (x.t != last.t)
    {
      double f = 0.0;
      double g = 0.0;
      phi(x.t, f, g);
      ++result.Evaluations;
      if (!std::isfinite(f) || !std::isfinite(g))
      {
        // The objective changed its mind about x: report no step.
        result.Status = status;
        result.Step = 0.0;
        result.Value = phi0;
        result.Derivative = dphi0;
        return result;
      }
      x.value = f;
      x.g = g;
    }
    return finish(status, x);
  };

  for (;;)
  {
    double f = 0.0;
    double g = 0.0;
    phi(t, f, g);
    ++result.Evaluations;
    last = Sample{ t, f, g, f };
    double next;

    if (!std::isfinite(f) || !std::isfinite(g))
    {
      // Too far: phi cannot be evaluated at t. Bracket with a "bad" end and
      // bisect towards the best point.
      if (t <= tMin)
      {
        return finishAtBest(Status::MinimumStep);
      }
      const double bad = std::numeric_limits<double>::infinity();
      y = Sample{ t, bad, 0.0, bad };
      bracketed = true;
      next = x.t + 0.5 * (t - x.t);
      previousWidth = width;
      width = std::abs(y.t - x.t);
    }
    else
    {
      Sample p{ t, f, g, f };
      if (noise > 0.0 && std::abs(f - phi0) <= noise && std::abs(x.value - phi0) <= noise)
      {
        // phi(t), phi(x.t) and phi(0) agree to rounding: their differences
        // are noise, trust the slopes instead (trapezoid rule from x).
        p.f = x.f + (t - x.t) * 0.5 * (x.g + g);
      }
      const bool decrease = decreases(p);
      if (firstStage && decrease && g >= std::min(ftol, gtol) * dphi0)
      {
        firstStage = false;
      }

      if (decrease && std::abs(g) <= gtol * -dphi0)
      {
        return finish(Status::Converged, p);
      }
      if (t == tMax && decrease && g <= gtest)
      {
        return finish(Status::MaximumStep, p);
      }
      if (t == tMin && (!decrease || g >= gtest))
      {
        return decrease ? finish(Status::MinimumStep, p) : finishAtBest(Status::MinimumStep);
      }

      if (firstStage && p.f <= x.f && !decrease)
      {
        // Stage 1 with phi(t) lower than at x but above the sufficient-
        // decrease line: interpolate psi, whose minimisers satisfy it.
        const auto psi = [gtest](Sample s) {
          s.f -= s.t * gtest;
          s.g -= gtest;
          return s;
        };
        const auto unpsi = [gtest](Sample& s) {
          s.f += s.t * gtest;
          s.g += gtest;
        };
        Sample xm = psi(x);
        Sample ym = psi(y);
        next = safeguardedStep(xm, ym, psi(p), bracketed, lower, upper);
        unpsi(xm);
        unpsi(ym);
        x = xm;
        y = ym;
      }
      else
      {
        next = safeguardedStep(x, y, p, bracketed, lower, upper);
      }
      if (bracketed)
      {
        // Bisect if the interval did not shrink enough in two steps.
        const double w = std::abs(y.t - x.t);
        if (w >= RequiredShrink * previousWidth)
        {
          next = x.t + 0.5 * (y.t - x.t);
        }
        previousWidth = width;
        width = w;
      }
    }

    if (bracketed)
    {
      lower = std::min(x.t, y.t);
      upper = std::max(x.t, y.t);
    }
    else
    {
      lower = next + ExtrapolationMinimum * (next - x.t);
      upper = next + ExtrapolationMaximum * (next - x.t);
    }
    next = std::min(std::max(next, tMin), tMax);

    if (bracketed &&
      (next <= lower || next >= upper || upper - lower <= Params.StepTolerance * upper))
    {
      // Rounding prevents progress inside the interval.
      return finishAtBest(Status::IntervalTooSmall);
    }
    if (next == t)
    {
      // Clamped onto the step just evaluated (at tMax or tMin): no progress.
      return finishAtBest(t == tMax ? Status::MaximumStep : Status::IntervalTooSmall);
    }
    if (result.Evaluations >= Params.MaximumEvaluations)
    {
      return finishAtBest(Status::TooManyEvaluations);
    }
    t = next;
  }
}

} // namespace cvt
