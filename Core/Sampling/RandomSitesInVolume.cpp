#include "Sampling/RandomSitesInVolume.h"

#include "Common/Errors.h"
#include "Common/Random.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Sampling/RandomSites.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace cvt
{
namespace
{

// A uniform point in the tetrahedron v[0..3] from three uniforms, by
// folding the unit cube onto the unit simplex (Rocchini and Cignoni 2000).
Point3 uniformInTetrahedron(const Point3* v, RandomGenerator& random)
{
  double s = random.uniform(), t = random.uniform(), u = random.uniform();
  if (s + t > 1.0)
  {
    s = 1.0 - s;
    t = 1.0 - t;
  }
  if (t + u > 1.0)
  {
    const double tmp = u;
    u = 1.0 - s - t;
    t = 1.0 - tmp;
  }
  else if (s + t + u > 1.0)
  {
    const double tmp = u;
    u = s + t + u - 1.0;
    s = 1.0 - t - tmp;
  }
  const double a = 1.0 - s - t - u;
  return a * v[0] + s * v[1] + t * v[2] + u * v[3];
}

// Sort order used to find coincident sites.
std::vector<Eigen::Index> lexicographicOrder(const Eigen::VectorXd& sites)
{
  std::vector<Eigen::Index> order(sites.size() / 3);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
    [&](Eigen::Index a, Eigen::Index b)
    {
      for (int k = 0; k < 3; ++k)
      {
        if (sites[3 * a + k] != sites[3 * b + k])
        {
          return sites[3 * a + k] < sites[3 * b + k];
        }
      }
      return a < b;
    });
  return order;
}

bool samePoint(const Eigen::VectorXd& sites, Eigen::Index a, Eigen::Index b)
{
  return sites[3 * a] == sites[3 * b] && sites[3 * a + 1] == sites[3 * b + 1] &&
    sites[3 * a + 2] == sites[3 * b + 2];
}

} // namespace

Eigen::VectorXd randomSitesInVolume(
  const PolyhedronDomain& domain, const Density& density, long long count, std::uint64_t seed)
{
  if (count < 1 || count > MaximumNumberOfSites)
  {
    std::ostringstream msg;
    msg << "the number of sites must be in [1, " << MaximumNumberOfSites << "], got " << count;
    throw InvalidSitesError(msg.str());
  }
  const auto& vertices = domain.vertices();
  const auto& tets = domain.tetrahedra();
  if (density.kind() == Density::Kind::PiecewiseLinear)
  {
    if (!domain.hasUserTetrahedra())
    {
      throw InvalidDensityError("a piecewise-linear density needs a tetrahedral-mesh domain "
                                "(values at its vertices)");
    }
    density.checkVertexCount(vertices.size());
  }

  // Mass and density bound per tetrahedron.
  std::vector<double> cumulative(tets.size());
  std::vector<double> bound(tets.size(), 1.0);
  double total = 0.0;
  for (std::size_t t = 0; t < tets.size(); ++t)
  {
    const Point3 v[4] = { vertices[tets[t][0]], vertices[tets[t][1]], vertices[tets[t][2]],
      vertices[tets[t][3]] };
    double mass = 0.0;
    switch (density.kind())
    {
      case Density::Kind::Constant:
        mass = std::abs(tetrahedronVolume(v[0], v[1], v[2], v[3]));
        break;
      case Density::Kind::PiecewiseLinear:
      {
        double r[4];
        for (int k = 0; k < 4; ++k)
        {
          r[k] = density.vertexValues()[tets[t][k]];
        }
        mass = std::abs(tetrahedronVolume(v[0], v[1], v[2], v[3])) * (r[0] + r[1] + r[2] + r[3]) /
          4.0;
        bound[t] = *std::max_element(r, r + 4);
        break;
      }
      case Density::Kind::Function:
      {
        double largest = 0.0;
        mass = integrateOverTetrahedron(v,
          [&](const Point3& x)
          {
            const double value = density.evaluate(x);
            largest = std::max(largest, value);
            return value;
          },
          density.subdivisions());
        for (const Point3& p : v)
        {
          largest = std::max(largest, density.evaluate(p));
        }
        bound[t] = largest;
        break;
      }
    }
    total += mass;
    cumulative[t] = total;
  }
  if (!(total > 0.0) || !std::isfinite(total))
  {
    throw InvalidDensityError("the density integrates to zero or a non-finite value over the domain");
  }

  RandomGenerator random(seed);
  Eigen::VectorXd sites(3 * count);
  auto draw = [&]() -> Point3
  {
    // The tetrahedron by its mass, then rejection inside that tetrahedron
    // (drawing a new tetrahedron after a rejection would bias the result).
    const double target = random.uniform() * total;
    const std::size_t t = std::min<std::size_t>(
      std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin(),
      tets.size() - 1);
    const Point3 v[4] = { vertices[tets[t][0]], vertices[tets[t][1]], vertices[tets[t][2]],
      vertices[tets[t][3]] };
    for (;;)
    {
      const Point3 p = uniformInTetrahedron(v, random);
      if (density.kind() == Density::Kind::Constant)
      {
        return p;
      }
      double rho;
      if (density.kind() == Density::Kind::PiecewiseLinear)
      {
        // Barycentric interpolation of the vertex values.
        const double volume = tetrahedronVolume(v[0], v[1], v[2], v[3]);
        const double l1 = tetrahedronVolume(v[0], p, v[2], v[3]) / volume,
                     l2 = tetrahedronVolume(v[0], v[1], p, v[3]) / volume,
                     l3 = tetrahedronVolume(v[0], v[1], v[2], p) / volume;
        const auto& r = density.vertexValues();
        rho = (1.0 - l1 - l2 - l3) * r[tets[t][0]] + l1 * r[tets[t][1]] + l2 * r[tets[t][2]] +
          l3 * r[tets[t][3]];
      }
      else
      {
        rho = density.evaluate(p);
      }
      if (random.uniform() * bound[t] <= rho)
      {
        return p;
      }
    }
  };
  for (long long i = 0; i < count; ++i)
  {
    sites.segment<3>(3 * i) = draw();
  }
  // Coincident samples are practically impossible; redraw them anyway so
  // that the result is always valid.
  for (int round = 0; round < 100; ++round)
  {
    const auto order = lexicographicOrder(sites);
    bool duplicates = false;
    for (std::size_t k = 1; k < order.size(); ++k)
    {
      if (samePoint(sites, order[k - 1], order[k]))
      {
        sites.segment<3>(3 * order[k]) = draw();
        duplicates = true;
      }
    }
    if (!duplicates)
    {
      break;
    }
  }
  return sites;
}

void checkSitesInVolume(const PolyhedronDomain& domain, const Eigen::VectorXd& sites)
{
  if (sites.size() == 0)
  {
    throw InvalidSitesError("there are no sites");
  }
  if (sites.size() % 3 != 0)
  {
    std::ostringstream msg;
    msg << "site coordinates must come in triples (x, y, z), got " << sites.size() << " values";
    throw InvalidSitesError(msg.str());
  }
  const Eigen::Index n = sites.size() / 3;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!sites.segment<3>(3 * i).allFinite())
    {
      std::ostringstream msg;
      msg << "site " << i << " has a non-finite coordinate";
      throw InvalidSitesError(msg.str());
    }
  }
  Eigen::Index outside = 0, firstOutside = -1;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (!domain.contains(sites.segment<3>(3 * i)))
    {
      if (outside++ == 0)
      {
        firstOutside = i;
      }
    }
  }
  if (outside > 0)
  {
    std::ostringstream msg;
    msg.precision(17);
    msg << outside << " site(s) lie outside the domain, the first is site " << firstOutside
        << " at (" << sites[3 * firstOutside] << ", " << sites[3 * firstOutside + 1] << ", "
        << sites[3 * firstOutside + 2] << ")";
    throw InvalidSitesError(msg.str());
  }
  const auto order = lexicographicOrder(sites);
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    if (samePoint(sites, order[k - 1], order[k]))
    {
      std::ostringstream msg;
      msg << "sites " << std::min(order[k - 1], order[k]) << " and "
          << std::max(order[k - 1], order[k]) << " coincide";
      throw InvalidSitesError(msg.str());
    }
  }
}

} // namespace cvt
