#include "Sampling/SurfaceSites.h"

#include "Common/Errors.h"
#include "Common/Random.h"
#include "Integration/QuadratureRules.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace cvt
{
namespace
{
// rho at a point p of triangle t.
double densityAt(const SurfaceDomain& domain, const Density& density, int t, const Point3& p)
{
  switch (density.kind())
  {
    case Density::Kind::Constant:
      return density.constantValue();
    case Density::Kind::Function:
      return density.evaluate(p);
    case Density::Kind::PiecewiseLinear:
      break;
  }
  // Barycentric interpolation of the vertex values.
  const Triangle& tri = domain.triangles()[t];
  const std::vector<Point3>& v = domain.vertices();
  const Eigen::Vector3d& n = domain.normals()[t];
  const double twiceArea = 2.0 * domain.areas()[t];
  const double l0 = n.dot((v[tri[1]] - p).cross(v[tri[2]] - p)) / twiceArea;
  const double l1 = n.dot((v[tri[2]] - p).cross(v[tri[0]] - p)) / twiceArea;
  const std::vector<double>& values = density.vertexValues();
  return l0 * values[tri[0]] + l1 * values[tri[1]] + (1.0 - l0 - l1) * values[tri[2]];
}

double densityAtVertex(const SurfaceDomain& domain, const Density& density, int vertex)
{
  switch (density.kind())
  {
    case Density::Kind::Constant:
      return density.constantValue();
    case Density::Kind::Function:
      return density.evaluate(domain.vertices()[vertex]);
    case Density::Kind::PiecewiseLinear:
      break;
  }
  return density.vertexValues()[vertex];
}

// Mass of triangle t and the largest rho on it (exact for constant and
// piecewise-linear rho; at the corners and quadrature points otherwise).
void triangleMass(const SurfaceDomain& domain, const Density& density, int t, double& mass,
  double& rhoMax, double& sqrtRhoMass)
{
  const Triangle& tri = domain.triangles()[t];
  const std::vector<Point3>& v = domain.vertices();
  const double area = domain.areas()[t];
  double sum = 0.0, sqrtSum = 0.0;
  rhoMax = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    rhoMax = std::max(rhoMax, densityAtVertex(domain, density, tri[k]));
  }
  for (const TriangleQuadraturePoint& qp : triangleQuadrature7())
  {
    const Point3 p = qp.L0 * v[tri[0]] + qp.L1 * v[tri[1]] + qp.L2 * v[tri[2]];
    const double rho = densityAt(domain, density, t, p);
    sum += qp.Weight * rho;
    sqrtSum += qp.Weight * std::sqrt(rho);
    rhoMax = std::max(rhoMax, rho);
  }
  mass = area * sum;
  sqrtRhoMass = area * sqrtSum;
}

[[noreturn]] void throwCoincident(int a, int b, const Eigen::Vector3d& p)
{
  std::ostringstream msg;
  msg << "sites " << std::min(a, b) << " and " << std::max(a, b) << " coincide at ("
      << p.transpose() << ")";
  throw InvalidSitesError(msg.str());
}

// The first pair of equal sites, or (-1, -1).
std::pair<int, int> firstCoincidence(const Eigen::VectorXd& x)
{
  const int n = static_cast<int>(x.size() / 3);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto key = [&](int i) { return std::make_tuple(x[3 * i], x[3 * i + 1], x[3 * i + 2]); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
  for (int k = 1; k < n; ++k)
  {
    if (key(order[k - 1]) == key(order[k]))
    {
      return { order[k - 1], order[k] };
    }
  }
  return { -1, -1 };
}
/// The fixed vertices of `curves`, each split non-manifold vertex's copies
/// (SurfaceDomain::splitSource, at one position) counted once, as the
/// original: one fixed site serves them all.
std::vector<int> distinctFixedVertices(const SurfaceDomain& domain, const ConstraintCurves& curves)
{
  const std::vector<int>& source = domain.splitSource();
  std::vector<int> fixed;
  fixed.reserve(curves.fixedVertices().size());
  for (int vertex : curves.fixedVertices())
  {
    fixed.push_back(source[vertex] >= 0 ? source[vertex] : vertex);
  }
  std::sort(fixed.begin(), fixed.end());
  fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());
  return fixed;
}

} // namespace

std::vector<int> surfaceCorners(const SurfaceDomain& domain, double cornerDefect)
{
  std::vector<int> corners;
  if (!(cornerDefect > 0.0) || !std::isfinite(cornerDefect))
  {
    return corners;
  }
  const std::vector<Point3>& v = domain.vertices();
  std::vector<double> angles(v.size(), 0.0);
  for (const Triangle& t : domain.triangles())
  {
    for (int k = 0; k < 3; ++k)
    {
      const Eigen::Vector3d a = v[t[(k + 1) % 3]] - v[t[k]], b = v[t[(k + 2) % 3]] - v[t[k]];
      angles[t[k]] += std::atan2(a.cross(b).norm(), a.dot(b));
    }
  }
  std::vector<char> onBoundary(v.size(), 0);
  for (const std::vector<int>& loop : domain.boundaryLoops())
  {
    for (int vertex : loop)
    {
      onBoundary[vertex] = 1;
    }
  }
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    const double full = onBoundary[i] ? M_PI : 2.0 * M_PI;
    if (std::abs(full - angles[i]) >= cornerDefect)
    {
      corners.push_back(static_cast<int>(i));
    }
  }
  return corners;
}

SurfaceSites randomSurfaceSites(const SurfaceDomain& domain, const Density& density,
  long long count, std::uint64_t seed, double cornerDefect)
{
  return randomSurfaceSites(
    domain, ConstraintCurves(domain, 0.0, surfaceCorners(domain, cornerDefect)), density, count, seed);
}

SurfaceSites randomSurfaceSites(const SurfaceDomain& domain, const ConstraintCurves& curves,
  const Density& density, long long count, std::uint64_t seed)
{
  if (count < 1 || count > MaximumNumberOfSurfaceSites)
  {
    throw InvalidSitesError("the number of sites must be in [1, " +
      std::to_string(MaximumNumberOfSurfaceSites) + "], got " + std::to_string(count));
  }
  density.checkVertexCount(domain.vertices().size());
  const int nt = static_cast<int>(domain.numberOfTriangles());
  std::vector<double> cumulative(nt), rhoMax(nt);
  double sqrtRhoTotal = 0.0, total = 0.0;
  for (int t = 0; t < nt; ++t)
  {
    double mass, sqrtMass;
    triangleMass(domain, density, t, mass, rhoMax[t], sqrtMass);
    total += mass;
    cumulative[t] = total;
    sqrtRhoTotal += sqrtMass;
  }

  // Curve sites per curve (see the header): measure B_L = \int_L rho^(1/4),
  // spacing h = sqrt(2 S / (sqrt 3 n_eff)), S = \int rho^(1/2), where
  // boundary cells count as half cells (feature line cells are whole, on
  // both sides of the crease): n_eff = count - fixed - K_boundary / 2.
  const int nc = curves.size();
  const std::vector<Point3>& v = domain.vertices();
  std::vector<std::vector<double>> measure(static_cast<std::size_t>(nc)); // cumulative at curve vertices
  for (int c = 0; c < nc; ++c)
  {
    const std::vector<int>& curve = curves.vertices(c);
    const int segments = curves.numberOfSegments(c);
    measure[c].assign(static_cast<std::size_t>(segments) + 1, 0.0);
    for (int k = 0; k < segments; ++k)
    {
      const int a = curve[k], b = curve[(k + 1) % curve.size()];
      const double w = 0.5 *
        (std::pow(densityAtVertex(domain, density, a), 0.25) +
          std::pow(densityAtVertex(domain, density, b), 0.25));
      measure[c][k + 1] = measure[c][k] + w * (v[b] - v[a]).norm();
    }
  }
  const std::vector<int> fixedVertices = distinctFixedVertices(domain, curves);
  const long long fixedSites = static_cast<long long>(fixedVertices.size());
  std::vector<long long> perCurve(static_cast<std::size_t>(nc), 0);
  long long boundarySites = 0, curveSites = 0;
  // Boundary loops shorter than the spacing of all non-fixed sites in the
  // interior (the smallest the spacing can be; fixed, not iterated below)
  // get no sites.
  const double pinhole =
    std::sqrt(2.0 * sqrtRhoTotal / (std::sqrt(3.0) * std::max(1.0, static_cast<double>(count - fixedSites))));
  for (int iteration = 0; iteration < 4 && nc > 0; ++iteration)
  {
    const double effective =
      std::max(1.0, static_cast<double>(count - fixedSites) - 0.5 * boundarySites);
    const double spacing = std::sqrt(2.0 * sqrtRhoTotal / (std::sqrt(3.0) * effective));
    boundarySites = curveSites = 0;
    for (int c = 0; c < nc; ++c)
    {
      const long long intervals = std::llround(measure[c].back() / spacing);
      perCurve[c] = curves.isClosed(c) ? std::max<long long>(3, intervals)
                                       : std::max<long long>(1, intervals) - 1;
      if (curves.isBoundaryLoop(c) && measure[c].back() < pinhole)
      {
        perCurve[c] = 0; // a pinhole or a speck (see the header)
      }
      curveSites += perCurve[c];
      boundarySites += curves.isBoundaryLoop(c) ? perCurve[c] : 0;
    }
  }
  if (fixedSites + curveSites >= count)
  {
    std::ostringstream msg;
    msg << "too few sites: the surface's " << fixedSites
        << " fixed vertex(es) (corners, feature line junctions and ends), "
        << curves.numberOfBoundaryLoops() << " boundary loop(s) and "
        << curves.numberOfFeatureLines() << " feature line(s) take " << fixedSites + curveSites
        << " of the " << count
        << " sites (one per fixed vertex, at least 3 per closed curve) and leave none for the interior";
    if (curves.numberOfFeatureLines() > 0)
    {
      msg << ": use more sites, or fewer feature lines (a larger feature angle; 0 keeps none)";
    }
    else
    {
      msg << ": use more sites";
    }
    throw InvalidSitesError(msg.str());
  }

  RandomGenerator random(seed);
  SurfaceSites sites;
  sites.Positions.resize(3 * count);
  sites.Constraints.assign(static_cast<std::size_t>(count), FreeSite);
  long long next = 0;
  std::vector<char> isFixed(v.size(), 0);
  for (int corner : fixedVertices)
  {
    sites.Positions.segment<3>(3 * next) = v[corner];
    sites.Constraints[next++] = FixedSite;
  }
  for (int corner : curves.fixedVertices())
  {
    isFixed[corner] = 1;
  }
  for (int c = 0; c < nc; ++c)
  {
    const std::vector<int>& curve = curves.vertices(c);
    const std::vector<double>& m = measure[c];
    const bool closed = curves.isClosed(c);
    // An open line's sites divide it into equal intervals between its
    // fixed ends; a closed curve's start from a random offset.
    const double step = m.back() / static_cast<double>(closed ? perCurve[c] : perCurve[c] + 1);
    const double offset = closed ? random.uniform() * step : step;
    std::vector<double> fixedAt; // measure of the closed curve's fixed vertices
    for (std::size_t k = 0; closed && k < curve.size(); ++k)
    {
      if (isFixed[curve[k]])
      {
        fixedAt.push_back(m[k]);
      }
    }
    std::size_t segment = 0;
    for (long long k = 0; k < perCurve[c]; ++k)
    {
      const double u = offset + static_cast<double>(k) * step;
      bool nearFixed = false;
      for (double f : fixedAt)
      {
        const double gap = std::abs(u - f);
        nearFixed = nearFixed || std::min(gap, m.back() - gap) < 0.5 * step;
      }
      if (nearFixed)
      {
        continue;
      }
      while (segment + 2 < m.size() && m[segment + 1] < u)
      {
        ++segment;
      }
      const double width = m[segment + 1] - m[segment];
      const double s = width > 0.0 ? std::clamp((u - m[segment]) / width, 0.0, 1.0) : 0.0;
      const Point3& a = v[curve[segment]];
      const Point3& b = v[curve[(segment + 1) % curve.size()]];
      sites.Positions.segment<3>(3 * next) = (1.0 - s) * a + s * b;
      sites.Constraints[next] = c;
      ++next;
    }
  }

  const std::vector<Triangle>& triangles = domain.triangles();
  const auto drawInterior = [&]() -> Point3 {
    for (;;)
    {
      const double target = random.uniform() * total;
      const int t = static_cast<int>(
        std::min<std::ptrdiff_t>(nt - 1, std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin()));
      const double r1 = std::sqrt(random.uniform()), r2 = random.uniform();
      const Triangle& tri = triangles[t];
      const Point3 p = (1.0 - r1) * v[tri[0]] + r1 * (1.0 - r2) * v[tri[1]] + r1 * r2 * v[tri[2]];
      const double accept = random.uniform() * rhoMax[t];
      if (density.isConstant() || accept < densityAt(domain, density, t, p))
      {
        return p;
      }
    }
  };
  const long long firstInterior = next;
  // Boundary sites skipped near corners leave room for interior ones.
  for (; next < count; ++next)
  {
    sites.Positions.segment<3>(3 * next) = drawInterior();
  }
  // Coincident draws have probability ~0; redraw them if they happen.
  for (int attempt = 0;; ++attempt)
  {
    const std::pair<int, int> pair = firstCoincidence(sites.Positions);
    if (pair.first < 0)
    {
      break;
    }
    const int redraw = std::max(pair.first, pair.second);
    if (redraw < firstInterior || attempt > 1000)
    {
      throwCoincident(pair.first, pair.second, sites.Positions.segment<3>(3 * pair.first));
    }
    sites.Positions.segment<3>(3 * redraw) = drawInterior();
  }
  return sites;
}

SurfaceSites vertexSurfaceSites(const SurfaceDomain& domain, double cornerDefect)
{
  return vertexSurfaceSites(domain, ConstraintCurves(domain, 0.0, surfaceCorners(domain, cornerDefect)));
}

SurfaceSites vertexSurfaceSites(const SurfaceDomain& domain, const ConstraintCurves& curves)
{
  const std::vector<Point3>& v = domain.vertices();
  const std::vector<int>& source = domain.splitSource();
  // Copies of a split non-manifold vertex come last and share its position:
  // one site (the original's) for them all.
  std::size_t originals = v.size();
  while (originals > 0 && source[originals - 1] >= 0)
  {
    --originals;
  }
  const auto siteOf = [&source](int vertex) { return source[vertex] >= 0 ? source[vertex] : vertex; };
  SurfaceSites sites;
  sites.Positions.resize(3 * static_cast<Eigen::Index>(originals));
  for (std::size_t i = 0; i < originals; ++i)
  {
    sites.Positions.segment<3>(3 * static_cast<Eigen::Index>(i)) = v[i];
  }
  sites.Constraints.assign(originals, FreeSite);
  for (int c = 0; c < curves.size(); ++c)
  {
    for (int vertex : curves.vertices(c))
    {
      int& constraint = sites.Constraints[siteOf(vertex)];
      // A site on two curves (through two copies) can follow neither.
      constraint = constraint == FreeSite || constraint == c ? c : FixedSite;
    }
  }
  for (int vertex : curves.fixedVertices())
  {
    sites.Constraints[siteOf(vertex)] = FixedSite;
  }
  return sites;
}

SurfaceSites projectedSurfaceSites(const SurfaceDomain& domain, const Eigen::VectorXd& points)
{
  return projectedSurfaceSites(domain, ConstraintCurves(domain), points);
}

SurfaceSites projectedSurfaceSites(
  const SurfaceDomain& domain, const ConstraintCurves& curves, const Eigen::VectorXd& points)
{
  if (points.size() == 0 || points.size() % 3 != 0)
  {
    throw InvalidSitesError("site coordinates must come in (x, y, z) triples, got " +
      std::to_string(points.size()) + " values");
  }
  const Eigen::Index n = points.size() / 3;
  if (n > MaximumNumberOfSurfaceSites)
  {
    throw InvalidSitesError("too many sites: " + std::to_string(n));
  }
  const double tolerance = 1e-12 * domain.diagonal();
  SurfaceSites sites;
  sites.Positions.resize(3 * n);
  sites.Constraints.assign(static_cast<std::size_t>(n), FreeSite);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const Point3 p = points.segment<3>(3 * i);
    if (!p.allFinite())
    {
      throw InvalidSitesError("site " + std::to_string(i) + " has a non-finite coordinate");
    }
    const SurfacePoint s = domain.closestPoint(p);
    Point3 position = s.Position;
    // Only the curves through the triangle's corners can pass through s.
    const Triangle& tri = domain.triangles()[s.Face];
    bool placed = false;
    for (int k = 0; k < 3 && !placed; ++k)
    {
      for (int c : curves.curvesAt(tri[k]))
      {
        const CurvePoint b = curves.closestPoint(p, c);
        if ((b.Position - s.Position).norm() <= tolerance)
        {
          position = b.Position;
          sites.Constraints[i] = c;
          placed = true;
          break;
        }
      }
    }
    sites.Positions.segment<3>(3 * i) = position;
  }
  const std::pair<int, int> pair = firstCoincidence(sites.Positions);
  if (pair.first >= 0)
  {
    std::ostringstream msg;
    msg << "sites " << std::min(pair.first, pair.second) << " and "
        << std::max(pair.first, pair.second) << " coincide on the surface at ("
        << sites.Positions.segment<3>(3 * pair.first).transpose() << ")";
    throw InvalidSitesError(msg.str());
  }
  return sites;
}

void checkSurfaceSites(const SurfaceDomain& domain, const SurfaceSites& sites)
{
  checkSurfaceSites(ConstraintCurves(domain), sites);
}

void checkSurfaceSites(const ConstraintCurves& curves, const SurfaceSites& sites)
{
  if (sites.Positions.size() == 0 || sites.Positions.size() % 3 != 0)
  {
    throw InvalidSitesError("site coordinates must come in (x, y, z) triples, got " +
      std::to_string(sites.Positions.size()) + " values");
  }
  const Eigen::Index n = sites.size();
  if (static_cast<Eigen::Index>(sites.Constraints.size()) != n)
  {
    throw InvalidSitesError("got " + std::to_string(sites.Constraints.size()) +
      " site constraints for " + std::to_string(n) + " sites");
  }
  const int count = curves.size();
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!sites.Positions.segment<3>(3 * i).allFinite())
    {
      throw InvalidSitesError("site " + std::to_string(i) + " has a non-finite coordinate");
    }
    if (sites.Constraints[i] < FixedSite || sites.Constraints[i] >= count)
    {
      throw InvalidSitesError("site " + std::to_string(i) + " has constraint " +
        std::to_string(sites.Constraints[i]) + ": neither free (-1), fixed (-2) nor one of the " +
        std::to_string(count) + " constraint curves");
    }
  }
  const std::pair<int, int> pair = firstCoincidence(sites.Positions);
  if (pair.first >= 0)
  {
    throwCoincident(pair.first, pair.second, sites.Positions.segment<3>(3 * pair.first));
  }
}

} // namespace cvt
