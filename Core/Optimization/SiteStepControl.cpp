#include "Optimization/SiteStepControl.h"

#include <vector>

namespace cvt
{

int SiteStepControl::limitIncrements(const Objective& objective, const Eigen::VectorXd& x,
  const Eigen::VectorXd& g, Eigen::VectorXd& d, double t0)
{
  const int dim = std::max(1, objective.dimension());
  const Eigen::Index sites = x.size() / dim;
  if (!(t0 > 0.0) || d.size() != x.size())
  {
    return 0;
  }
  const Eigen::VectorXd trial = x + t0 * d;
  std::vector<Eigen::Index> leaving;
  for (Eigen::Index i = 0; i < sites; ++i)
  {
    if (!objective.isAdmissible(trial, i))
    {
      leaving.push_back(i);
    }
  }
  if (leaving.empty())
  {
    return 0;
  }
  const Eigen::VectorXd original = d;
  Eigen::VectorXd single = Eigen::VectorXd::Zero(x.size());
  for (Eigen::Index i : leaving)
  {
    // The admissible part of site i's own move, as a fraction of t0.
    single.segment(i * dim, dim) = original.segment(i * dim, dim);
    const double ti = objective.admissibleStep(x, single, t0);
    single.segment(i * dim, dim).setZero();
    const double keep = ti > 0.0 ? Fraction * std::min(ti, t0) / t0 : 0.0;
    d.segment(i * dim, dim) *= keep;
  }
  if (!(g.dot(d) < 0.0))
  {
    d = original;
    return 0;
  }
  return static_cast<int>(leaving.size());
}

} // namespace cvt
