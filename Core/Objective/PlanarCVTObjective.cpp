#include "Objective/PlanarCVTObjective.h"

#include "Common/Errors.h"

#include <limits>
#include <vector>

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

namespace
{
// Largest s in [0, tMax] with the segment [x, x + s d] inside the closed
// domain, by walking the ray through the convex parts: in a part (convex,
// counter-clockwise) the ray leaves through the edge with the smallest exit
// parameter; across a diagonal it enters the neighbouring part, at a
// boundary edge it leaves the domain. Returns a negative value when the walk
// cannot decide (x in no part, or the ray runs exactly through a vertex into
// a part it does not enter): the caller falls back to bisection.
double segmentStep(const PolygonDomain& domain, const Point2& x, const Point2& d, double tMax,
  std::vector<int>& candidates)
{
  const auto& parts = domain.convexParts();
  const auto inside = [](const PolygonDomain::ConvexPart& part, const Point2& p) {
    const std::size_t m = part.Vertices.size();
    for (std::size_t k = 0; k < m; ++k)
    {
      const Point2 e = part.Vertices[(k + 1) % m] - part.Vertices[k];
      const Point2 q = p - part.Vertices[k];
      if (e.x() * q.y() - e.y() * q.x() < -1e-12 * e.norm() * (q.norm() + e.norm()))
      {
        return false;
      }
    }
    return true;
  };
  domain.partsOverlapping(x, x, candidates);
  int current = -1;
  for (int p : candidates)
  {
    if (inside(parts[p], x))
    {
      current = p;
      break;
    }
  }
  double entered = 0.0; // ray parameter where it entered the current part
  for (std::size_t steps = 0; current >= 0 && steps <= parts.size() + 1; ++steps)
  {
    const PolygonDomain::ConvexPart& part = parts[current];
    const std::size_t m = part.Vertices.size();
    double exit = std::numeric_limits<double>::infinity();
    std::size_t exitEdge = m;
    for (std::size_t k = 0; k < m; ++k)
    {
      const Point2& a = part.Vertices[k];
      const Point2 e = part.Vertices[(k + 1) % m] - a;
      const Point2 normal(e.y(), -e.x()); // outward for counter-clockwise parts
      const double rate = normal.dot(d);
      if (rate > 0.0)
      {
        const double s = normal.dot(a - x) / rate;
        if (s < exit)
        {
          exit = s;
          exitEdge = k;
        }
      }
    }
    if (exitEdge == m || exit >= tMax)
    {
      return tMax;
    }
    if (exit < entered - 1e-12 * (1.0 + tMax))
    {
      return -1.0; // the ray does not run through this part: undecided
    }
    if (part.BoundaryEdge[exitEdge])
    {
      return std::max(exit, 0.0);
    }
    current = part.Neighbor[exitEdge];
    entered = exit;
  }
  return -1.0;
}
} // namespace

double PlanarCVTObjective::siteStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, Eigen::Index i, double t,
  std::vector<int>& candidates) const
{
  // The largest t' <= t keeping the whole path x_i + s d_i, s in [0, t'], in
  // the domain: the line search evaluates points anywhere on it. In a convex
  // domain the far end decides; otherwise the ray is walked through the
  // convex parts (segmentStep). The result is made to satisfy contains() at
  // its end (rounding), by bisection from the inside point x_i when needed.
  const Point2 xi(x[2 * i], x[2 * i + 1]);
  const Point2 di(d[2 * i], d[2 * i + 1]);
  if (di.isZero())
  {
    return t;
  }
  double limit = t;
  if (!Domain.isConvex())
  {
    const double walked = segmentStep(Domain, xi, di, t, candidates);
    if (walked >= 0.0)
    {
      limit = walked;
    }
  }
  if (Domain.contains(xi + limit * di))
  {
    return limit;
  }
  double inside = 0.0, outside = limit;
  for (int k = 0; k < 60 && outside - inside > 1e-12 * limit; ++k)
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
  std::vector<int> candidates;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    step = siteStep(x, d, i, step, candidates);
  }
  return step;
}

int PlanarCVTObjective::freezeBlockedSites(
  const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const
{
  int frozen = 0;
  std::vector<int> candidates;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    if (siteStep(x, d, i, t, candidates) < BlockedStepFraction * t)
    {
      d[2 * i] = d[2 * i + 1] = 0.0;
      ++frozen;
    }
  }
  return frozen;
}

bool PlanarCVTObjective::isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const
{
  return Domain.contains(Point2(x[2 * site], x[2 * site + 1]));
}

} // namespace cvt
