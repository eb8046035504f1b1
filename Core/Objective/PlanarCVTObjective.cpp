#include "Objective/PlanarCVTObjective.h"

#include "Common/Errors.h"

#include <algorithm>
#include <limits>

namespace cvt
{

namespace
{
// Nearest point of the closed domain to p (p outside): nearest point on the
// boundary loops. Linear in the boundary size; used only for the rare Lloyd
// centroid that falls outside a non-convex domain.
Point2 nearestBoundaryPoint(const PolygonDomain& domain, const Point2& p)
{
  Point2 best = p;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (const PolygonLoop& loop : domain.loops())
  {
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      const Point2& a = loop[k];
      const Point2& b = loop[(k + 1) % loop.size()];
      const Point2 e = b - a;
      const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      const Point2 q = a + t * e;
      const double distance = (q - p).squaredNorm();
      if (distance < bestDistance)
      {
        bestDistance = distance;
        best = q;
      }
    }
  }
  return best;
}
} // namespace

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
      target = nearestBoundaryPoint(Domain, target);
    }
    next[2 * i] = target.x();
    next[2 * i + 1] = target.y();
  }
}

double PlanarCVTObjective::admissibleStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const
{
  // Per site, the largest t <= tMax keeping x_i + t d_i in the domain:
  // accepted at once when the far end is inside (a site's path can leave and
  // re-enter a non-convex domain; only evaluated points matter), otherwise by
  // bisection on [0, tMax] starting from the inside point x_i.
  double step = tMax;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    const Point2 xi(x[2 * i], x[2 * i + 1]);
    const Point2 di(d[2 * i], d[2 * i + 1]);
    if (di.isZero() || Domain.contains(xi + step * di))
    {
      continue;
    }
    double inside = 0.0, outside = step;
    for (int k = 0; k < 60 && outside - inside > 1e-12 * step; ++k)
    {
      const double mid = 0.5 * (inside + outside);
      (Domain.contains(xi + mid * di) ? inside : outside) = mid;
    }
    step = inside;
  }
  return step;
}

} // namespace cvt
