#include "Sampling/RandomSites.h"

#include "Common/Errors.h"
#include "Common/Random.h"
#include "Integration/QuadratureRules.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numeric>
#include <queue>
#include <sstream>
#include <string>
#include <vector>

namespace cvt
{
namespace
{

std::string str(double x, double y)
{
  std::ostringstream out;
  out.precision(17);
  out << "(" << x << ", " << y << ")";
  return out.str();
}

struct SampleTriangle
{
  Point2 A, B, C;
};

/// Picks an index with probability proportional to its weight, from the
/// running sums of the weights.
class WeightedChoice
{
public:
  explicit WeightedChoice(const std::vector<double>& weights)
  {
    Cumulative.resize(weights.size());
    std::partial_sum(weights.begin(), weights.end(), Cumulative.begin());
    for (std::size_t i = weights.size(); i-- > 0;)
    {
      if (weights[i] > 0)
      {
        LastPositive = i;
        break;
      }
    }
  }
  double total() const { return Cumulative.empty() ? 0.0 : Cumulative.back(); }
  std::size_t draw(RandomGenerator& random) const
  {
    const double u = random.uniform() * Cumulative.back();
    const std::size_t i = std::upper_bound(Cumulative.begin(), Cumulative.end(), u) - Cumulative.begin();
    return std::min(i, LastPositive);
  }

private:
  std::vector<double> Cumulative;
  std::size_t LastPositive = 0;
};

/// Uniform point in the triangle (a, b, c): s = sqrt(u) is distributed as
/// the distance ratio from a, 2s ds, and v places the point on the segment.
Point2 uniformInTriangle(const Point2& a, const Point2& b, const Point2& c, RandomGenerator& random)
{
  const double s = std::sqrt(random.uniform());
  const double v = random.uniform();
  return (1.0 - s) * a + (s * (1.0 - v)) * b + (s * v) * c;
}

/// Point with density proportional to the barycentric coordinate of `a`:
/// then s = 1 - lambda_a has density 6 s (1 - s), the law of the median of
/// three uniforms.
Point2 linearInTriangle(const Point2& a, const Point2& b, const Point2& c, RandomGenerator& random)
{
  const double u1 = random.uniform(), u2 = random.uniform(), u3 = random.uniform();
  const double s = std::max(std::min(u1, u2), std::min(std::max(u1, u2), u3));
  const double v = random.uniform();
  return (1.0 - s) * a + (s * (1.0 - v)) * b + (s * v) * c;
}

double triangleArea(const Point2& a, const Point2& b, const Point2& c)
{
  const Point2 u = b - a, w = c - a;
  return 0.5 * (u.x() * w.y() - u.y() * w.x());
}

/// Sub-triangles of the domain triangles, largest split first, until there
/// are at least `target` (or no more than `cap`).
std::vector<SampleTriangle> refinedTriangles(const PolygonDomain& domain, std::size_t target)
{
  const std::vector<Point2>& V = domain.triangulationVertices();
  std::vector<SampleTriangle> tris;
  for (const auto& t : domain.triangles())
  {
    tris.push_back({ V[t[0]], V[t[1]], V[t[2]] });
  }
  using Entry = std::pair<double, std::size_t>; // (area, index): largest area, then smallest index
  auto later = [](const Entry& x, const Entry& y) {
    return x.first != y.first ? x.first < y.first : x.second > y.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> queue(later);
  for (std::size_t i = 0; i < tris.size(); ++i)
  {
    queue.push({ triangleArea(tris[i].A, tris[i].B, tris[i].C), i });
  }
  while (tris.size() + 3 <= target)
  {
    const auto [area, i] = queue.top();
    queue.pop();
    const SampleTriangle t = tris[i];
    const Point2 ab = 0.5 * (t.A + t.B), bc = 0.5 * (t.B + t.C), ca = 0.5 * (t.C + t.A);
    tris[i] = { ab, bc, ca };
    tris.push_back({ t.A, ab, ca });
    tris.push_back({ ab, t.B, bc });
    tris.push_back({ ca, bc, t.C });
    for (std::size_t j : { i, tris.size() - 3, tris.size() - 2, tris.size() - 1 })
    {
      queue.push({ 0.25 * area, j });
    }
  }
  return tris;
}

/// Draws one point of the domain given the sampling scheme; retries a draw
/// that rounding puts outside the closed domain.
class SiteDrawer
{
public:
  SiteDrawer(const PolygonDomain& domain, const Density& density, long long count)
    : Domain(domain), Rho(density)
  {
    const std::vector<Point2>& V = domain.triangulationVertices();
    std::vector<double> weights;
    switch (density.kind())
    {
      case Density::Kind::Constant:
        for (const auto& t : domain.triangles())
        {
          Triangles.push_back({ V[t[0]], V[t[1]], V[t[2]] });
          weights.push_back(triangleArea(V[t[0]], V[t[1]], V[t[2]]));
        }
        break;
      case Density::Kind::PiecewiseLinear:
      {
        density.checkVertexCount(V.size());
        const std::vector<double>& rho = density.vertexValues();
        for (const auto& t : domain.triangles())
        {
          Triangles.push_back({ V[t[0]], V[t[1]], V[t[2]] });
          Corners.push_back({ rho[t[0]], rho[t[1]], rho[t[2]] });
          weights.push_back(
            triangleArea(V[t[0]], V[t[1]], V[t[2]]) * (rho[t[0]] + rho[t[1]] + rho[t[2]]) / 3.0);
        }
        break;
      }
      case Density::Kind::Function:
      {
        constexpr std::size_t cap = std::size_t(1) << 19;
        const std::size_t target =
          std::min<std::size_t>(cap, 4 * static_cast<std::size_t>(count));
        Triangles = refinedTriangles(domain, target);
        for (const SampleTriangle& t : Triangles)
        {
          double integral = 0.0;
          double bound = std::max({ evaluate(t.A), evaluate(t.B), evaluate(t.C) });
          for (const TriangleQuadraturePoint& q : triangleQuadrature7())
          {
            const double value = evaluate(q.L0 * t.A + q.L1 * t.B + q.L2 * t.C);
            integral += q.Weight * value;
            bound = std::max(bound, value);
          }
          weights.push_back(triangleArea(t.A, t.B, t.C) * integral);
          Bounds.push_back(bound);
        }
        break;
      }
    }
    Choice = std::make_unique<WeightedChoice>(weights);
    const double total = Choice->total();
    if (!(total > 0) || !std::isfinite(total))
    {
      std::ostringstream out;
      out << "cannot sample sites: the mass of the domain is " << total;
      throw InvalidSitesError(out.str());
    }
  }

  Point2 draw(RandomGenerator& random) const
  {
    const SampleTriangle& t = Triangles[Choice->draw(random)];
    const std::size_t index = &t - Triangles.data();
    for (int attempt = 0; attempt < 100; ++attempt)
    {
      Point2 p;
      switch (Rho.kind())
      {
        case Density::Kind::Constant:
          p = uniformInTriangle(t.A, t.B, t.C, random);
          break;
        case Density::Kind::PiecewiseLinear:
        {
          const std::array<double, 3>& rho = Corners[index];
          const double u = random.uniform() * (rho[0] + rho[1] + rho[2]);
          if (u < rho[0])
          {
            p = linearInTriangle(t.A, t.B, t.C, random);
          }
          else if (u < rho[0] + rho[1])
          {
            p = linearInTriangle(t.B, t.C, t.A, random);
          }
          else
          {
            p = linearInTriangle(t.C, t.A, t.B, random);
          }
          break;
        }
        case Density::Kind::Function:
          p = rejectionInTriangle(t, Bounds[index], random);
          break;
      }
      if (Domain.contains(p))
      {
        return p;
      }
    }
    return t.A; // a corner is always in the closed domain
  }

private:
  double evaluate(const Point2& p) const { return Rho.evaluate(Eigen::Vector3d(p.x(), p.y(), 0.0)); }

  Point2 rejectionInTriangle(const SampleTriangle& t, double bound, RandomGenerator& random) const
  {
    Point2 p = uniformInTriangle(t.A, t.B, t.C, random);
    // Bounded: rho >= (its minimum) > 0 on a small triangle, so acceptance
    // is high; after many refusals the last candidate is kept.
    for (int attempt = 0; attempt < 1000; ++attempt)
    {
      if (random.uniform() * bound <= evaluate(p))
      {
        break;
      }
      p = uniformInTriangle(t.A, t.B, t.C, random);
    }
    return p;
  }

  const PolygonDomain& Domain;
  const Density& Rho;
  std::vector<SampleTriangle> Triangles;
  std::vector<std::array<double, 3>> Corners; // PL: rho at the corners
  std::vector<double> Bounds;                 // Function: rejection bound
  std::unique_ptr<WeightedChoice> Choice;
};

/// Site indices sorted by position (ties by index), so that equal sites are
/// adjacent with the earliest first.
std::vector<Eigen::Index> sortedByPosition(const Eigen::VectorXd& sites)
{
  std::vector<Eigen::Index> order(sites.size() / 2);
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::sort(order.begin(), order.end(), [&sites](Eigen::Index i, Eigen::Index j) {
    const double xi = sites[2 * i], xj = sites[2 * j];
    if (xi != xj)
    {
      return xi < xj;
    }
    const double yi = sites[2 * i + 1], yj = sites[2 * j + 1];
    if (yi != yj)
    {
      return yi < yj;
    }
    return i < j;
  });
  return order;
}

bool samePoint(const Eigen::VectorXd& sites, Eigen::Index i, Eigen::Index j)
{
  return sites[2 * i] == sites[2 * j] && sites[2 * i + 1] == sites[2 * j + 1];
}

} // namespace

Eigen::VectorXd randomSites(
  const PolygonDomain& domain, const Density& density, long long count, std::uint64_t seed)
{
  if (count < 1)
  {
    throw InvalidSitesError(
      "the number of sites must be at least 1, got " + std::to_string(count));
  }
  if (count > MaximumNumberOfSites)
  {
    throw InvalidSitesError("too many sites: at most " + std::to_string(MaximumNumberOfSites) +
      " are allowed, got " + std::to_string(count));
  }
  const SiteDrawer drawer(domain, density, count);
  RandomGenerator random(seed);
  Eigen::VectorXd sites(2 * count);
  for (long long i = 0; i < count; ++i)
  {
    const Point2 p = drawer.draw(random);
    sites[2 * i] = p.x();
    sites[2 * i + 1] = p.y();
  }
  // Re-draw every site equal to an earlier one, in index order.
  constexpr int rounds = 20;
  for (int round = 0; round <= rounds; ++round)
  {
    const std::vector<Eigen::Index> order = sortedByPosition(sites);
    std::vector<Eigen::Index> repeated;
    for (std::size_t k = 1; k < order.size(); ++k)
    {
      if (samePoint(sites, order[k - 1], order[k]))
      {
        repeated.push_back(order[k]);
      }
    }
    if (repeated.empty())
    {
      return sites;
    }
    if (round == rounds)
    {
      std::ostringstream out;
      out << "could not draw " << count << " distinct sites: after " << rounds
          << " rounds of re-drawing, " << repeated.size()
          << " still coincide with others (the domain has too few distinct floating-point "
             "positions for this many sites)";
      throw InvalidSitesError(out.str());
    }
    std::sort(repeated.begin(), repeated.end());
    for (Eigen::Index i : repeated)
    {
      const Point2 p = drawer.draw(random);
      sites[2 * i] = p.x();
      sites[2 * i + 1] = p.y();
    }
  }
  return sites;
}

void checkSites(const PolygonDomain& domain, const Eigen::VectorXd& sites)
{
  if (sites.size() % 2 != 0)
  {
    throw InvalidSitesError("sites must be stacked as (x, y) pairs, but there are " +
      std::to_string(sites.size()) + " coordinates (odd)");
  }
  if (sites.size() == 0)
  {
    throw InvalidSitesError("there are no sites");
  }
  const Eigen::Index n = sites.size() / 2;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const double x = sites[2 * i], y = sites[2 * i + 1];
    if (!std::isfinite(x) || !std::isfinite(y))
    {
      throw InvalidSitesError(
        "site " + std::to_string(i) + " has a non-finite coordinate " + str(x, y));
    }
    if (!domain.contains(Point2(x, y)))
    {
      throw InvalidSitesError("site " + std::to_string(i) + " at " + str(x, y) +
        " is outside the domain");
    }
  }
  // Report the coincidence whose later site has the smallest index.
  const std::vector<Eigen::Index> order = sortedByPosition(sites);
  Eigen::Index first = -1, later = -1;
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    if (samePoint(sites, order[k - 1], order[k]) && (later < 0 || order[k] < later))
    {
      later = order[k];
      // the earliest site of this run of equal points
      std::size_t r = k - 1;
      while (r > 0 && samePoint(sites, order[r - 1], order[k]))
      {
        --r;
      }
      first = order[r];
    }
  }
  if (later >= 0)
  {
    throw InvalidSitesError("sites " + std::to_string(first) + " and " + std::to_string(later) +
      " are both at " + str(sites[2 * later], sites[2 * later + 1]));
  }
}

} // namespace cvt
