// Line search with guaranteed sufficient decrease [Moré and Thuente 1994].
//
// Finds a step t in (0, tMax] along a descent direction that satisfies the
// strong Wolfe conditions
//   phi(t) <= phi(0) + ftol t phi'(0)   and   |phi'(t)| <= gtol |phi'(0)|,
// by safeguarded cubic/quadratic interpolation inside a bracketing interval
// (the dcsrch/dcstep scheme of the paper). Written from the paper because the
// optimizers need a bounded step (tMax from the domain) and a callback-based
// phi, which the Debian-packaged line searches do not offer together.
//
// Two additions to the paper's scheme, both for CVT near convergence:
// - Rounding: when two values of phi differ by less than FunctionPrecision
//   |phi(0)|, their difference is noise; the search then uses the difference
//   the derivatives predict, (t1 - t0)(phi'(t0) + phi'(t1)) / 2. Against
//   phi(0) this turns the sufficient-decrease test into its derivative form
//   phi'(t) <= (1 - 2 ftol) |phi'(0)| (exact for a quadratic), so a step that
//   leaves F unchanged to rounding but reduces the slope is still accepted.
// - Non-finite phi(t) or phi'(t) (or a trial the objective cannot evaluate)
//   means "too far": the step is shrunk by bisection towards the best point.
#ifndef CVT_OPTIMIZATION_MORETHUENTELINESEARCH_H
#define CVT_OPTIMIZATION_MORETHUENTELINESEARCH_H

#include <functional>

namespace cvt
{

class MoreThuenteLineSearch
{
public:
  struct Parameters
  {
    double SufficientDecrease = 1e-4; ///< ftol (mu), in (0, 1)
    double Curvature = 0.9;           ///< gtol (eta), in (0, 1); 0.9 for quasi-Newton
    double StepTolerance = 1e-16;     ///< relative width of an uncertainty interval
    double MinimumStep = 1e-20;
    int MaximumEvaluations = 20;      ///< calls of phi per search, >= 1
    /// Relative rounding level of phi: values closer than this times
    /// |phi(0)| compare by their derivatives (see above). 0 disables it.
    double FunctionPrecision = 1e-12;
  };

  enum class Status
  {
    Converged,          ///< strong Wolfe conditions hold
    MaximumStep,        ///< t = tMax, sufficient decrease holds and phi still descends
    MinimumStep,        ///< t hit MinimumStep (or tMax < MinimumStep: no call at all)
    IntervalTooSmall,   ///< rounding prevents further progress
    TooManyEvaluations, ///< MaximumEvaluations calls without convergence
    NotDescent          ///< phi'(0) >= 0 (or phi(0), phi'(0) not finite): no call
  };

  /// phi(t) and phi'(t) at a trial step. It may report non-finite values
  /// (e.g. for a trial the objective cannot evaluate): the search shrinks.
  using Function = std::function<void(double t, double& phi, double& dphi)>;

  struct Result
  {
    MoreThuenteLineSearch::Status Status = MoreThuenteLineSearch::Status::Converged;
    double Step = 0.0;       ///< 0 when no acceptable step was found
    double Value = 0.0;      ///< phi(Step) as evaluated
    double Derivative = 0.0; ///< phi'(Step) as evaluated
    int Evaluations = 0;     ///< calls of phi, at most MaximumEvaluations
    /// True when Step > 0 satisfies the sufficient-decrease condition (in the
    /// derivative form when the values agree to rounding).
    bool SufficientDecrease = false;
  };

  /// Throws InvalidArgumentError for parameters out of range.
  MoreThuenteLineSearch();
  explicit MoreThuenteLineSearch(const Parameters& parameters);

  const Parameters& parameters() const { return Params; }

  /// Searches from phi0 = phi(0), dphi0 = phi'(0) < 0, trying `initialStep`
  /// (clamped to [MinimumStep, tMax]) first and never calling phi outside
  /// [MinimumStep, tMax]. When Step > 0, the last call of `phi` was at Step,
  /// so callers may keep the state of that evaluation. Step == 0 means "stay
  /// at t = 0": phi may then have been called elsewhere last (the caller
  /// holds the state of t = 0 itself, or re-evaluates there).
  Result search(const Function& phi, double phi0, double dphi0, double initialStep,
    double tMax) const;

private:
  Parameters Params;
};

/// Short name of a line-search status ("converged", "maximum step", ...).
const char* toString(MoreThuenteLineSearch::Status status);

} // namespace cvt

#endif
