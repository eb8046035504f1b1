// Line search with guaranteed sufficient decrease [Moré and Thuente 1994].
//
// Finds a step t in (0, tMax] along a descent direction that satisfies the
// strong Wolfe conditions
//   phi(t) <= phi(0) + ftol t phi'(0)   and   |phi'(t)| <= gtol |phi'(0)|,
// by safeguarded cubic/quadratic interpolation inside a bracketing interval
// (the dcsrch/dcstep scheme of the paper). Written from the paper because the
// optimizers need a bounded step (tMax from the domain) and a callback-based
// phi, which the Debian-packaged line searches do not offer together.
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
    double SufficientDecrease = 1e-4; ///< ftol (mu)
    double Curvature = 0.9;           ///< gtol (eta); 0.9 for quasi-Newton
    double StepTolerance = 1e-16;     ///< relative width of an uncertainty interval
    double MinimumStep = 1e-20;
    int MaximumEvaluations = 20;
  };

  enum class Status
  {
    Converged,        ///< strong Wolfe conditions hold
    MaximumStep,      ///< t = tMax and sufficient decrease holds there
    MinimumStep,      ///< t hit MinimumStep
    IntervalTooSmall, ///< rounding prevents further progress
    TooManyEvaluations,
    NotDescent        ///< phi'(0) >= 0
  };

  /// phi(t) and phi'(t) at a trial step.
  using Function = std::function<void(double t, double& phi, double& dphi)>;

  struct Result
  {
    Status Status = Status::Converged;
    double Step = 0.0;
    double Value = 0.0;      ///< phi(Step)
    double Derivative = 0.0; ///< phi'(Step)
    int Evaluations = 0;
    /// True when phi(Step) satisfies the sufficient-decrease condition.
    bool sufficientDecrease = false;
  };

  explicit MoreThuenteLineSearch(Parameters parameters = Parameters()) : Params(parameters) {}

  /// Searches from phi0 = phi(0), dphi0 = phi'(0) < 0, trying `initialStep`
  /// first and never exceeding tMax. The last call of `phi` is always at the
  /// returned step, so callers may keep the state of that evaluation.
  Result search(const Function& phi, double phi0, double dphi0, double initialStep,
    double tMax) const;

private:
  Parameters Params;
};

} // namespace cvt

#endif
