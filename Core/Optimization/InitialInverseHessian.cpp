#include "Optimization/InitialInverseHessian.h"

#include <cmath>

namespace cvt
{

int ScaledIdentityInverseHessian::prepare(Objective& /*objective*/, int k,
  const Eigen::VectorXd& /*x*/, const Eigen::VectorXd& /*g*/, const VectorView* s,
  const VectorView* y)
{
  if (k == 0)
  {
    Scale = 1.0;
    Scaled = false;
  }
  if (s && y)
  {
    // gamma = s^T y / y^T y: the inverse curvature along the last step,
    // i.e. the Rayleigh-quotient estimate of an inverse Hessian eigenvalue.
    const double sy = s->dot(*y);
    const double yy = y->squaredNorm();
    const double gamma = sy / yy;
    if (sy > 0.0 && yy > 0.0 && std::isfinite(gamma) && gamma > 0.0)
    {
      Scale = gamma;
      Scaled = true;
    }
  }
  return 0;
}

void ScaledIdentityInverseHessian::apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const
{
  d = Scale * r;
}

} // namespace cvt
