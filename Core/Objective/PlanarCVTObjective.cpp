#include "Objective/PlanarCVTObjective.h"

#include "Common/Errors.h"

namespace cvt
{

PlanarCVTObjective::PlanarCVTObjective(
  const PolygonDomain& domain, const Density& density, Eigen::Index sites)
  : Domain(domain)
  , Sites(sites)
  , Diagram(domain, density)
{
  if (sites < 1)
  {
    throw InvalidSitesError("a CVT needs at least one site, got " + std::to_string(sites));
  }
}

double PlanarCVTObjective::evaluate(
  const Eigen::VectorXd& x, Eigen::VectorXd& gradient, Eigen::SparseMatrix<double>* hessian)
{
  if (x.size() != size())
  {
    throw InvalidArgumentError("expected " + std::to_string(size()) + " coordinates, got " +
      std::to_string(x.size()));
  }
  Diagram.compute(x, hessian != nullptr);
  Diagram.gradient(gradient);
  if (hessian)
  {
    *hessian = Diagram.hessian();
  }
  return Diagram.energy();
}

void PlanarCVTObjective::lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const
{
  const Eigen::VectorXd& c = Diagram.centroids();
  const Eigen::VectorXd& m = Diagram.masses();
  next.resize(x.size());
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    Point2 target(c[2 * i], c[2 * i + 1]);
    if (!(m[i] > 0.0))
    {
      target = Point2(x[2 * i], x[2 * i + 1]);
    }
    else if (!Domain.contains(target))
    {
      target = Domain.closestPoint(target);
    }
    next[2 * i] = target.x();
    next[2 * i + 1] = target.y();
  }
}

double PlanarCVTObjective::siteStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, Eigen::Index i, double t) const
{
  // Accepted at once when the far end is inside (a site's path can leave
  // and re-enter a non-convex domain; only evaluated points matter),
  // otherwise by bisection on [0, t] starting from the inside point x_i.
  const Point2 xi(x[2 * i], x[2 * i + 1]);
  const Point2 di(d[2 * i], d[2 * i + 1]);
  if (di.isZero() || Domain.contains(xi + t * di))
  {
    return t;
  }
  double inside = 0.0, outside = t;
  for (int k = 0; k < 60 && outside - inside > 1e-12 * t; ++k)
  {
    const double mid = 0.5 * (inside + outside);
    (Domain.contains(xi + mid * di) ? inside : outside) = mid;
  }
  return inside;
}

double PlanarCVTObjective::admissibleStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const
{
  double step = tMax;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    step = siteStep(x, d, i, step);
  }
  return step;
}

int PlanarCVTObjective::freezeBlockedSites(
  const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const
{
  int frozen = 0;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    if (siteStep(x, d, i, t) < 0.01 * t)
    {
      d[2 * i] = d[2 * i + 1] = 0.0;
      ++frozen;
    }
  }
  return frozen;
}

} // namespace cvt
