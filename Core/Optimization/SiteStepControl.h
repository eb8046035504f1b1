// Per-site step control (paper §5.1): "reduce the increment of the sites if
// the iteration moves them outside the domain".
//
// Cutting the whole step at the first site that would leave the domain
// (Objective::admissibleStep) lands that site exactly on the boundary; when
// the next direction (a Hessian or quasi-Newton step, whose long first steps
// overshoot) points outward there again, no step at all is admissible and
// the method stalls. Instead, before the line search, each site that the
// trial step t0 d would move outside gets its own increment d_i scaled so
// that t0 d_i takes it only `Fraction` of the way to the boundary: sites
// approach the boundary geometrically and never sit on it, the others keep
// their full step. Objectives that do not override isAdmissible() (no
// constraint) are left unchanged.
#ifndef CVT_OPTIMIZATION_SITESTEPCONTROL_H
#define CVT_OPTIMIZATION_SITESTEPCONTROL_H

#include "Optimization/Objective.h"

namespace cvt
{

struct SiteStepControl
{
  /// How far towards the boundary a reduced increment goes, in (0, 1).
  static constexpr double Fraction = 0.5;

  /// Reduces in place the increments d_i of the sites with x_i + t0 d_i not
  /// admissible, and returns how many were reduced. If the result is no
  /// longer a descent direction for the gradient g (g . d >= 0), d is
  /// restored and 0 returned (the global step control then applies).
  static int limitIncrements(const Objective& objective, const Eigen::VectorXd& x,
    const Eigen::VectorXd& g, Eigen::VectorXd& d, double t0);
};

} // namespace cvt

#endif
