#include "Objective/VolumeCVTObjective.h"

#include "Common/Errors.h"
#include "Domain/NearbyTriangles.h" // closestPointOnTriangle

#include <algorithm>
#include <cmath>
#include <string>

namespace cvt
{

VolumeCVTObjective::VolumeCVTObjective(
  const PolyhedronDomain& domain, const Density& density, Eigen::Index sites)
  : Domain(domain), Sites(sites), Diagram(domain, density)
{
  if (sites < 1)
  {
    throw InvalidArgumentError("a volume CVT needs at least one site, got " + std::to_string(sites));
  }
}

double VolumeCVTObjective::evaluate(
  const Eigen::VectorXd& x, Eigen::VectorXd& gradient, Eigen::SparseMatrix<double>* hessian)
{
  if (x.size() != size())
  {
    throw InvalidArgumentError("expected " + std::to_string(size()) + " coordinates, got " +
      std::to_string(x.size()));
  }
  if (hessian)
  {
    Diagram.compute(x, *hessian); // a 3D Hessian is megabytes: no copy
  }
  else
  {
    Diagram.compute(x);
  }
  Diagram.gradient(gradient);
  return Diagram.energy();
}

void VolumeCVTObjective::lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const
{
  const Eigen::VectorXd& c = Diagram.centroids();
  const Eigen::VectorXd& m = Diagram.masses();
  next.resize(x.size());
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    if (!(m[i] > 0.0) || c.size() != x.size())
    {
      next.segment<3>(3 * i) = x.segment<3>(3 * i);
      continue;
    }
    const Point3 ci = c.segment<3>(3 * i);
    next.segment<3>(3 * i) = Domain.isConvex() ? ci : Domain.closestPoint(ci);
  }
}

double VolumeCVTObjective::admissibleStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const
{
  double t = tMax;
  for (Eigen::Index i = 0; i < Sites && t > 0.0; ++i)
  {
    const Point3 direction = d.segment<3>(3 * i);
    if (direction.squaredNorm() == 0.0)
    {
      continue;
    }
    t = std::min(t, Domain.admissibleStep(x.segment<3>(3 * i), direction, t));
  }
  return std::max(0.0, t);
}

Point3 VolumeCVTObjective::tangentialPart(
  const Point3& v, const std::vector<Point3>& walls)
{
  // K = {u : u . n_k <= 0} is a polyhedral cone. Its nearest point to v
  // lies in the relative interior of a face of K, so it is v's projection
  // onto that face's span: all of space (v itself), a wall's plane n_k^T,
  // the line n_k x n_l where two walls meet, or the apex 0. Each candidate
  // p is an orthogonal projection, |v - p|^2 = |v|^2 - |p|^2: the longest
  // candidate in K is the nearest point.
  const double scale = v.norm();
  const auto inCone = [&](const Point3& u)
  {
    for (const Point3& w : walls)
    {
      if (u.dot(w) > 1e-12 * scale)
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
  Point3 best = Point3::Zero();
  const auto consider = [&](const Point3& p)
  {
    if (p.squaredNorm() > best.squaredNorm() && inCone(p))
    {
      best = p;
    }
  };
  for (std::size_t k = 0; k < walls.size(); ++k)
  {
    const Point3& n = walls[k];
    consider(v - v.dot(n) * n);
    for (std::size_t l = k + 1; l < walls.size(); ++l)
    {
      const Point3 e = n.cross(walls[l]);
      if (e.norm() > 1e-9) // walls in one plane meet in no line of their own
      {
        const Point3 u = e.normalized();
        consider(v.dot(u) * u);
      }
    }
  }
  return best;
}

void VolumeCVTObjective::wallsNear(
  const Point3& p, double radius, std::vector<NearbyWall>& walls) const
{
  walls.clear();
  const Point3 reach = Point3::Constant(radius);
  std::vector<int> near;
  Domain.boundaryTrianglesOverlapping(p - reach, p + reach, near);
  const auto& v = Domain.vertices();
  for (int t : near)
  {
    const Triangle& c = Domain.boundaryTriangles()[t];
    const double distance = (closestPointOnTriangle(p, v[c[0]], v[c[1]], v[c[2]]) - p).norm();
    if (distance <= radius)
    {
      walls.push_back(
        { Point3((v[c[1]] - v[c[0]]).cross(v[c[2]] - v[c[0]]).normalized()), distance });
    }
  }
}

Point3 VolumeCVTObjective::tangentialPart(const Point3& v, const std::vector<NearbyWall>& walls)
{
  std::vector<Point3> normals;
  normals.reserve(walls.size());
  for (const NearbyWall& w : walls)
  {
    normals.push_back(w.OutwardNormal);
  }
  return tangentialPart(v, normals);
}

double VolumeCVTObjective::onBoundaryDistance() const
{
  // Blocked sites come to rest on a wall geometrically (half the way at
  // each step); the error this admits in F is |g_i| times this length.
  return 1e-9 * (Domain.upperCorner() - Domain.lowerCorner()).norm();
}

int VolumeCVTObjective::freezeBlockedSites(
  const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const
{
  int changed = 0;
  std::vector<NearbyWall> walls;
  const double reach = onBoundaryDistance();
  const Eigen::VectorXd& c = Diagram.centroids(); // of the last evaluation, near x
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    const Point3 xi = x.segment<3>(3 * i), di = d.segment<3>(3 * i);
    if (di.squaredNorm() == 0.0)
    {
      continue;
    }
    const double free = Domain.admissibleStep(xi, di, t);
    if (!(free < BlockedStepFraction * t))
    {
      continue;
    }
    ++changed;
    wallsNear(xi, reach, walls);
    Point3 next = Point3::Zero();
    if (!walls.empty())
    {
      // On the boundary: slide along it (its tangential gradient must
      // vanish too), tilted slightly inward so that rounding does not take
      // the path out of the closed domain; in a corner, wait. The tilt
      // against a wall that d_i presses into costs d_i . n of descent per
      // unit: kept below a tenth of the slide's |t|^2, so that a site
      // nearly at rest along its wall does not point uphill.
      const Point3 slide = tangentialPart(di, walls);
      const double length = slide.norm();
      const double share = 1.0 / static_cast<double>(walls.size());
      Point3 tilt = Point3::Zero(); // outward; the site moves by -t tilt
      for (const NearbyWall& w : walls)
      {
        const double pressing = di.dot(w.OutwardNormal);
        double along = 1e-3 * length * share;
        if (pressing > 0.0)
        {
          along = std::min(along, 0.1 * length * length * share / pressing);
        }
        tilt += along * w.OutwardNormal;
      }
      // ... and it may not carry the site (at the trial step t) farther
      // from any of its walls' planes than half the reach it has left
      // (reach - distance), or the site would leave the boundary's reach
      // and its normal force count again: the measure would jump between
      // |g_i| and its tangential part every other iteration.
      double keep = 1.0;
      for (const NearbyWall& w : walls)
      {
        const double away = t * tilt.dot(w.OutwardNormal);
        if (away > 0.0)
        {
          keep = std::min(keep, 0.5 * (reach - w.Distance) / away);
        }
      }
      next = slide - std::max(0.0, keep) * tilt;
    }
    else if (c.size() == x.size() &&
      Domain.admissibleStep(xi, Point3(c.segment<3>(3 * i)) - xi, 1.0) < 1.0)
    {
      // Short of a wall that the Lloyd step would cross too: half the way
      // to it, so that the site comes to rest on it geometrically.
      next = (0.5 * free / t) * di;
    }
    // Otherwise a long quasi-Newton step runs into a wall the site has no
    // reason to reach: it waits.
    if (!next.isZero())
    {
      // Sliding into an edge or corner: the next wall ahead stops the
      // slide; half the way to it, so that the site comes to rest there.
      const double slide = Domain.admissibleStep(xi, next, t);
      if (slide < BlockedStepFraction * t)
      {
        next *= 0.5 * slide / t;
      }
    }
    d.segment<3>(3 * i) = next;
  }
  return changed;
}

void VolumeCVTObjective::feasibleGradient(
  const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& out) const
{
  out = g;
  const double reach = onBoundaryDistance();
  const Point3 margin = Point3::Constant(reach);
  std::vector<NearbyWall> walls;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    const Point3 xi = x.segment<3>(3 * i);
    if (!Domain.boundaryMayMeet(xi - margin, xi + margin))
    {
      continue;
    }
    wallsNear(xi, reach, walls);
    out.segment<3>(3 * i) = -tangentialPart(-g.segment<3>(3 * i), walls);
  }
}

double VolumeCVTObjective::stationarity(const Eigen::VectorXd& x, const Eigen::VectorXd& g) const
{
  Eigen::VectorXd feasible;
  feasibleGradient(x, g, feasible);
  return feasible.norm();
}

bool VolumeCVTObjective::isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const
{
  return Domain.contains(Point3(x[3 * site], x[3 * site + 1], x[3 * site + 2]));
}

} // namespace cvt
