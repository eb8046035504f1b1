#include "Objective/PlanarCVTObjective.h"

#include "Common/Errors.h"

#include <cmath>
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
  // The Hessian is assembled in the caller's matrix: no copy, and the
  // caller's one buffer serves every evaluation.
  if (hessian)
  {
    Diagram.compute(x, *hessian);
  }
  else
  {
    Diagram.compute(x);
  }
  Diagram.gradient(gradient);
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
  return pathStep(Point2(x[2 * i], x[2 * i + 1]), Point2(d[2 * i], d[2 * i + 1]), t, candidates);
}

double PlanarCVTObjective::pathStep(
  const Point2& xi, const Point2& di, double t, std::vector<int>& candidates) const
{
  // The largest t' <= t keeping the whole path x_i + s d_i, s in [0, t'], in
  // the domain: the line search evaluates points anywhere on it. In a convex
  // domain the far end decides; otherwise the ray is walked through the
  // convex parts (segmentStep). The result is made to satisfy contains() at
  // its end (rounding), by bisection from the inside point x_i when needed.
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

Point2 PlanarCVTObjective::tangentialPart(
  Point2 v, const std::vector<PolygonDomain::NearbyWall>& walls)
{
  // The Euclidean projection of v onto the cone K = {u : u . n_k <= 0 for
  // every wall k}. In the plane K is a wedge (or a half-plane, or {0}): the
  // projection is v itself, or v's projection onto the line of one wall
  // when that lands in K (then |v - p|^2 = |v|^2 - |p|^2: the longest such
  // p is the nearest), or the apex. Removing the outward components wall
  // after wall instead is wrong at an obtuse convex corner (e.g. 135
  // degrees, where pixel staircases and polygon vertices put sites): the
  // second removal brings back some of the first, and the result can even
  // point uphill (v . p < 0).
  const double scale = v.norm();
  const auto inCone = [&](const Point2& u) {
    for (const PolygonDomain::NearbyWall& w : walls)
    {
      if (u.dot(w.OutwardNormal) > 1e-12 * scale)
      {
        return false;
      }
    }
    return true;
  };
  if (inCone(v))
  {
    return v;
  }
  Point2 best = Point2::Zero();
  for (const PolygonDomain::NearbyWall& w : walls)
  {
    const Point2 p = v - v.dot(w.OutwardNormal) * w.OutwardNormal;
    if (p.squaredNorm() > best.squaredNorm() && inCone(p))
    {
      best = p;
    }
  }
  return best;
}

double PlanarCVTObjective::onBoundaryDistance() const
{
  // Blocked sites come to rest on the boundary geometrically (SiteStepControl
  // takes them half the way at each step); the error this admits in F is
  // |g_i| times this length.
  return 1e-9 * (Domain.upperCorner() - Domain.lowerCorner()).norm();
}

int PlanarCVTObjective::freezeBlockedSites(
  const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const
{
  int changed = 0;
  std::vector<int> candidates;
  std::vector<PolygonDomain::NearbyWall> walls;
  const double reach = onBoundaryDistance();
  const Eigen::VectorXd& c = Diagram.centroids(); // of the last evaluation, near x
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    const double free = siteStep(x, d, i, t, candidates);
    if (!(free < BlockedStepFraction * t))
    {
      continue;
    }
    ++changed;
    const Point2 xi(x[2 * i], x[2 * i + 1]);
    const Point2 di(d[2 * i], d[2 * i + 1]);
    Domain.wallsNear(xi, reach, walls);
    Point2 next = Point2::Zero();
    if (!walls.empty())
    {
      // On the boundary: slide along it (its tangential gradient must
      // vanish too), with a slight inward tilt so that rounding does not
      // take the path out of the closed domain; in a corner, wait. The
      // tilt against a wall that d_i presses into costs d_i . n of descent
      // per unit: it is kept below a tenth of the slide's |t|^2, or a
      // site nearly at rest along its wall would point uphill and stall
      // the whole line search.
      const Point2 slide = tangentialPart(di, walls);
      const double length = slide.norm();
      next = slide;
      for (const PolygonDomain::NearbyWall& w : walls)
      {
        const double pressing = di.dot(w.OutwardNormal);
        // ... and it may not carry the site (at the trial step t) farther
        // than half the on-boundary distance from the wall, or the site
        // would leave the boundary's reach and its normal force count again.
        double tilt = std::min(1e-3 * length, 0.5 * (reach - w.Distance) / t);
        if (pressing > 0.0)
        {
          tilt = std::min(tilt, 0.1 * length * length / (pressing * static_cast<double>(walls.size())));
        }
        next -= tilt * w.OutwardNormal;
      }
    }
    else if (c.size() == x.size() &&
      pathStep(xi, Point2(c[2 * i], c[2 * i + 1]) - xi, 1.0, candidates) < 1.0)
    {
      // Short of a boundary that the Lloyd step would cross too: half the
      // way to it, so that the site comes to rest on it geometrically.
      next = (0.5 * free / t) * di;
    }
    // Otherwise a long quasi-Newton step runs into a boundary the site has
    // no reason to reach: it waits (LBFGSOptimizer falls back to the
    // gradient when what remains does not descend).
    if (!next.isZero())
    {
      // Sliding into a corner: the next wall ahead stops the slide. Half
      // the way to it, as above, so that the site comes to rest in the
      // corner (where the walls' cone decides) instead of stopping short.
      const double slide = pathStep(xi, next, t, candidates);
      if (slide < BlockedStepFraction * t)
      {
        next *= 0.5 * slide / t;
      }
    }
    d[2 * i] = next.x();
    d[2 * i + 1] = next.y();
  }
  return changed;
}

void PlanarCVTObjective::feasibleGradient(
  const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) const
{
  out = g;
  const double reach = onBoundaryDistance();
  const Point2 margin(reach, reach);
  std::vector<PolygonDomain::NearbyWall> walls;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    const Point2 xi(x[2 * i], x[2 * i + 1]);
    if (Domain.containsBox(xi - margin, xi + margin))
    {
      continue;
    }
    Domain.wallsNear(xi, reach, walls);
    const Point2 descent = tangentialPart(Point2(-g[2 * i], -g[2 * i + 1]), walls);
    out[2 * i] = -descent.x();
    out[2 * i + 1] = -descent.y();
  }
}

double PlanarCVTObjective::stationarity(const Eigen::VectorXd& x, const Eigen::VectorXd& g) const
{
  Eigen::VectorXd feasible;
  feasibleGradient(x, g, feasible);
  return feasible.norm();
}

bool PlanarCVTObjective::isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const
{
  return Domain.contains(Point2(x[2 * site], x[2 * site + 1]));
}

} // namespace cvt
