// Tests of the initial-site sampler and the site checks: sites inside and
// distinct, bitwise determinism, and the empirical distribution against
// masses computed independently (analytic integrals, centroids of linear
// densities, a fine Riemann sum).
#include "Common/Errors.h"
#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Sampling/RandomSites.h"
#include "LoopFile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

using cvt::Density;
using cvt::InvalidSitesError;
using cvt::Point2;
using cvt::PolygonDomain;
using cvt::PolygonLoop;

namespace
{

const double Pi = 3.14159265358979323846;

PolygonLoop regularPolygon(int n, double radius, double phase = 0)
{
  PolygonLoop loop;
  for (int k = 0; k < n; ++k)
  {
    loop.emplace_back(radius * std::cos(phase + 2 * Pi * k / n), radius * std::sin(phase + 2 * Pi * k / n));
  }
  return loop;
}

PolygonLoop box(double x0, double y0, double x1, double y1)
{
  return { { x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 } };
}

/// Signed area of a loop clipped to the half-plane x > c (Sutherland-Hodgman;
/// for one half-plane the degenerate edges it may add along x = c cancel).
double clippedSignedArea(const PolygonLoop& loop, double c)
{
  PolygonLoop out;
  for (std::size_t k = 0; k < loop.size(); ++k)
  {
    const Point2& a = loop[k];
    const Point2& b = loop[(k + 1) % loop.size()];
    if (a.x() > c)
    {
      out.push_back(a);
    }
    if ((a.x() > c) != (b.x() > c))
    {
      const double t = (c - a.x()) / (b.x() - a.x());
      out.push_back(a + t * (b - a));
    }
  }
  double area = 0;
  for (std::size_t k = 0; k < out.size(); ++k)
  {
    const Point2& a = out[k];
    const Point2& b = out[(k + 1) % out.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * area;
}

/// Fraction of sites satisfying `inRegion`.
double fraction(const Eigen::VectorXd& sites, const std::function<bool(const Point2&)>& inRegion)
{
  const Eigen::Index n = sites.size() / 2;
  Eigen::Index hits = 0;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    hits += inRegion(Point2(sites[2 * i], sites[2 * i + 1]));
  }
  return double(hits) / double(n);
}

/// |observed - expected| within `k` binomial standard errors.
void expectFraction(double observed, double expected, Eigen::Index n, double k = 4.5)
{
  const double se = std::sqrt(expected * (1 - expected) / double(n));
  EXPECT_NEAR(observed, expected, k * se) << "expected fraction " << expected;
}

template <typename F>
void expectThrowsWith(F&& f, const std::string& word)
{
  try
  {
    f();
    ADD_FAILURE() << "no exception, expected one mentioning '" << word << "'";
  }
  catch (const cvt::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

} // namespace

TEST(RandomSites, InsideDistinctAndDeterministic)
{
  PolygonDomain octagon({ regularPolygon(8, 2.0) });
  const Eigen::VectorXd a = cvt::randomSites(octagon, Density(), 2000, 42);
  const Eigen::VectorXd b = cvt::randomSites(octagon, Density(), 2000, 42);
  const Eigen::VectorXd c = cvt::randomSites(octagon, Density(), 2000, 43);
  ASSERT_EQ(a.size(), 4000);
  EXPECT_NO_THROW(cvt::checkSites(octagon, a));
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0); // bit for bit
  int same = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
  {
    same += a[i] == c[i];
  }
  EXPECT_LT(same, 10);
  // Many sites: still all distinct and inside.
  PolygonDomain square({ box(0, 0, 1, 1) });
  const Eigen::VectorXd many = cvt::randomSites(square, Density::constant(3.0), 200000, 1);
  EXPECT_NO_THROW(cvt::checkSites(square, many));
  const Eigen::VectorXd one = cvt::randomSites(square, Density(), 1, 7);
  ASSERT_EQ(one.size(), 2);
  EXPECT_TRUE(square.contains(Point2(one[0], one[1])));
}

TEST(RandomSites, ConstantDensityIsUniform)
{
  // An L-shaped domain with a hole: area fractions of sub-regions.
  PolygonDomain d({ { { 0, 0 }, { 4, 0 }, { 4, 1 }, { 1, 1 }, { 1, 4 }, { 0, 4 } }, box(0.25, 0.25, 0.75, 0.75) });
  const double area = 7 - 0.25;
  ASSERT_NEAR(d.area(), area, 1e-14);
  const Eigen::Index n = 40000;
  const Eigen::VectorXd s = cvt::randomSites(d, Density::constant(0.5), n, 3);
  EXPECT_NO_THROW(cvt::checkSites(d, s));
  expectFraction(fraction(s, [](const Point2& p) { return p.x() > 1; }), 3.0 / area, n);
  expectFraction(fraction(s, [](const Point2& p) { return p.y() > 2; }), 2.0 / area, n);
  expectFraction(fraction(s, [](const Point2& p) { return p.x() < 1 && p.y() < 1; }), 0.75 / area, n);
  expectFraction(fraction(s, [](const Point2& p) { return (p - Point2(0.5, 2.5)).norm() < 0.4; }),
    Pi * 0.16 / area, n);
}

TEST(RandomSites, PiecewiseLinearDensityMatchesItsMasses)
{
  // rho = 1 + 3x on the unit square (linear, so the PL interpolant is exact):
  // P(x < 1/2) = (1/2 + 3/8) / (1 + 3/2) = 0.35.
  const std::vector<Point2> points = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
  PolygonDomain square = PolygonDomain::fromTriangulation(points, { { 0, 1, 2 }, { 0, 2, 3 } });
  const Density linear = Density::piecewiseLinear({ 1, 4, 4, 1 });
  const Eigen::Index n = 40000;
  const Eigen::VectorXd s = cvt::randomSites(square, linear, n, 11);
  EXPECT_NO_THROW(cvt::checkSites(square, s));
  expectFraction(fraction(s, [](const Point2& p) { return p.x() < 0.5; }), 0.35, n);
  // P(x < 1/4) = (1/4 + 3/32) / (5/2) = 0.1375.
  expectFraction(fraction(s, [](const Point2& p) { return p.x() < 0.25; }), 0.1375, n);
  // y is independent of x and uniform.
  expectFraction(fraction(s, [](const Point2& p) { return p.y() < 0.3; }), 0.3, n);

  // A genuinely piecewise density on the octagon's triangles: per triangle,
  // the share of sites is its mass A (rho_a + rho_b + rho_c) / 3 over the
  // total, and their mean is the centroid of the linear density,
  // sum_i rho_i (2 v_i + v_j + v_k) / 4 / sum_i rho_i.
  PolygonDomain octagon({ regularPolygon(8, 2.0) });
  const auto& V = octagon.triangulationVertices();
  const auto& T = octagon.triangles();
  std::vector<double> values = { 1, 5, 0.5, 3, 2, 8, 1, 0.2 };
  const Density pl = Density::piecewiseLinear(values);
  const Eigen::Index m = 60000;
  const Eigen::VectorXd t = cvt::randomSites(octagon, pl, m, 5);
  EXPECT_NO_THROW(cvt::checkSites(octagon, t));
  std::vector<double> mass(T.size());
  double total = 0;
  for (std::size_t k = 0; k < T.size(); ++k)
  {
    const Point2 &a = V[T[k][0]], &b = V[T[k][1]], &c = V[T[k][2]];
    const double area = 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    mass[k] = area * (values[T[k][0]] + values[T[k][1]] + values[T[k][2]]) / 3;
    total += mass[k];
  }
  std::vector<Eigen::Index> count(T.size(), 0);
  std::vector<Point2> sum(T.size(), Point2::Zero());
  std::vector<Point2> sum2(T.size(), Point2::Zero());
  for (Eigen::Index i = 0; i < m; ++i)
  {
    const Point2 p(t[2 * i], t[2 * i + 1]);
    const int k = octagon.locateTriangle(p);
    ASSERT_GE(k, 0);
    ++count[k];
    sum[k] += p;
    sum2[k] += p.cwiseProduct(p);
  }
  for (std::size_t k = 0; k < T.size(); ++k)
  {
    expectFraction(double(count[k]) / m, mass[k] / total, m);
    const double ra = values[T[k][0]], rb = values[T[k][1]], rc = values[T[k][2]];
    const Point2 &a = V[T[k][0]], &b = V[T[k][1]], &c = V[T[k][2]];
    const Point2 centroid =
      (ra * (2 * a + b + c) + rb * (a + 2 * b + c) + rc * (a + b + 2 * c)) / (4 * (ra + rb + rc));
    const Point2 mean = sum[k] / double(count[k]);
    const Point2 variance = sum2[k] / double(count[k]) - mean.cwiseProduct(mean);
    for (int axis = 0; axis < 2; ++axis)
    {
      EXPECT_NEAR(mean[axis], centroid[axis], 4.5 * std::sqrt(variance[axis] / double(count[k])))
        << "triangle " << k << " axis " << axis;
    }
  }
  // A wrong number of values is refused.
  EXPECT_THROW(cvt::randomSites(octagon, Density::piecewiseLinear({ 1, 2, 3 }), 10, 1),
    cvt::InvalidDensityError);
}

TEST(RandomSites, FunctionDensityMatchesItsMasses)
{
  // rho = 1 + x^2 on the unit square: P(x < 1/2) = (1/2 + 1/24) / (4/3) = 13/32.
  PolygonDomain square({ box(0, 0, 1, 1) });
  const Density quadratic = Density::function([](const Eigen::Vector3d& x) { return 1 + x.x() * x.x(); });
  const Eigen::Index n = 40000;
  const Eigen::VectorXd s = cvt::randomSites(square, quadratic, n, 8);
  EXPECT_NO_THROW(cvt::checkSites(square, s));
  expectFraction(fraction(s, [](const Point2& p) { return p.x() < 0.5; }), 13.0 / 32, n);
  expectFraction(fraction(s, [](const Point2& p) { return p.x() > 0.9; }), (0.1 + (1 - 0.729) / 3) / (4.0 / 3), n);

  // Example 4 of the paper: a sharp bump plus a small oscillation on a
  // hexagon. The mass fraction of the disc r < 0.25 from a fine midpoint
  // rule over the bounding box.
  PolygonDomain hexagon({ regularPolygon(6, 2.0) });
  auto rho = [](double x, double y) {
    const double s = std::sin(Pi * x) * std::sin(Pi * y);
    return std::exp(-20 * (x * x + y * y)) + 0.05 * s * s;
  };
  const Density example4 =
    Density::function([&rho](const Eigen::Vector3d& x) { return rho(x.x(), x.y()); });
  double all = 0, disc = 0;
  const int cells = 1500;
  const double hx = 4.0 / cells, hy = 2 * std::sqrt(3.0) / cells;
  for (int j = 0; j < cells; ++j)
  {
    for (int i = 0; i < cells; ++i)
    {
      const Point2 p(-2 + (i + 0.5) * hx, -std::sqrt(3.0) + (j + 0.5) * hy);
      if (hexagon.contains(p))
      {
        const double w = rho(p.x(), p.y());
        all += w;
        disc += p.norm() < 0.25 ? w : 0;
      }
    }
  }
  const Eigen::VectorXd t = cvt::randomSites(hexagon, example4, n, 9);
  EXPECT_NO_THROW(cvt::checkSites(hexagon, t));
  expectFraction(fraction(t, [](const Point2& p) { return p.norm() < 0.25; }), disc / all, n);
  expectFraction(fraction(t, [](const Point2& p) { return p.x() > 1; }), [&] {
    double right = 0;
    for (int j = 0; j < cells; ++j)
    {
      for (int i = 0; i < cells; ++i)
      {
        const Point2 p(-2 + (i + 0.5) * hx, -std::sqrt(3.0) + (j + 0.5) * hy);
        right += (p.x() > 1 && hexagon.contains(p)) ? rho(p.x(), p.y()) : 0;
      }
    }
    return right / all;
  }(), n);
  // Deterministic for functions too.
  const Eigen::VectorXd t2 = cvt::randomSites(hexagon, example4, n, 9);
  EXPECT_EQ(std::memcmp(t.data(), t2.data(), sizeof(double) * t.size()), 0);
}

TEST(RandomSites, BadRequestsRaiseClearErrors)
{
  PolygonDomain square({ box(0, 0, 1, 1) });
  expectThrowsWith([&] { cvt::randomSites(square, Density(), 0, 1); }, "at least 1, got 0");
  expectThrowsWith([&] { cvt::randomSites(square, Density(), -5, 1); }, "got -5");
  expectThrowsWith(
    [&] { cvt::randomSites(square, Density(), cvt::MaximumNumberOfSites + 1, 1); }, "at most 50000000");
  EXPECT_THROW(cvt::randomSites(square, Density(), 0, 1), InvalidSitesError);
  // A density that is not positive where the sampler looks.
  const Density negative = Density::function([](const Eigen::Vector3d& x) { return x.x() - 0.5; });
  EXPECT_THROW(cvt::randomSites(square, negative, 10, 1), cvt::InvalidDensityError);
  // A domain with only 15 representable points (x = 1 + i eps, y = 1 + j eps,
  // i + j <= 4) cannot hold 16 distinct sites.
  const double e = std::numeric_limits<double>::epsilon();
  PolygonDomain tiny({ { { 1, 1 }, { 1 + 4 * e, 1 }, { 1, 1 + 4 * e } } });
  expectThrowsWith([&] { cvt::randomSites(tiny, Density(), 16, 1); }, "distinct");
  EXPECT_THROW(cvt::randomSites(tiny, Density(), 16, 1), InvalidSitesError);
  const Eigen::VectorXd few = cvt::randomSites(tiny, Density(), 3, 1);
  EXPECT_NO_THROW(cvt::checkSites(tiny, few));
}

TEST(RandomSites, CheckSitesNamesTheFirstProblem)
{
  PolygonDomain d({ box(0, 0, 2, 2), box(0.5, 0.5, 1, 1) });
  Eigen::VectorXd ok(6);
  ok << 0.1, 0.1, 1.5, 1.5, 0.5, 0.75; // the last one on the hole boundary
  EXPECT_NO_THROW(cvt::checkSites(d, ok));
  expectThrowsWith([&] { cvt::checkSites(d, Eigen::VectorXd(5)); }, "odd");
  expectThrowsWith([&] { cvt::checkSites(d, Eigen::VectorXd()); }, "no sites");
  Eigen::VectorXd bad = ok;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  expectThrowsWith([&] { cvt::checkSites(d, bad); }, "site 1 has a non-finite coordinate");
  bad = ok;
  bad[4] = 0.75; // in the hole
  expectThrowsWith([&] { cvt::checkSites(d, bad); }, "site 2 at (0.75, 0.75) is outside the domain");
  bad = ok;
  bad[0] = -1e-300;
  expectThrowsWith([&] { cvt::checkSites(d, bad); }, "site 0");
  Eigen::VectorXd dup(10);
  dup << 0.1, 0.1, 1.5, 1.5, 0.2, 0.3, 1.5, 1.5, 0.2, 0.3;
  expectThrowsWith([&] { cvt::checkSites(d, dup); }, "sites 1 and 3 are both at (1.5, 1.5)");
  EXPECT_THROW(cvt::checkSites(d, dup), InvalidSitesError);
  // -0 and +0 are the same point.
  Eigen::VectorXd zero(4);
  zero << 0.0, 1.0, -0.0, 1.0;
  expectThrowsWith([&] { cvt::checkSites(d, zero); }, "sites 0 and 1");
}

TEST(RandomSites, RealCountryOutline)
{
  // South Africa with the hole of Lesotho and the Prince Edward Islands.
  const std::vector<PolygonLoop> loops = readLoopFile(VTKCVT_TEST_DATA_DIR "/SouthAfrica.txt");
  PolygonDomain d(loops);
  const Eigen::Index n = 30000;
  const Eigen::VectorXd s = cvt::randomSites(d, Density(), n, 2024);
  EXPECT_NO_THROW(cvt::checkSites(d, s));
  // Area east of 25 degrees from the normalised loops clipped independently.
  double east = 0;
  for (const PolygonLoop& loop : d.loops())
  {
    east += clippedSignedArea(loop, 25.0);
  }
  expectFraction(fraction(s, [](const Point2& p) { return p.x() > 25; }), east / d.area(), n);
  // The island: its own area fraction (mainland and Lesotho lie north of -36).
  const double island = 0.5 * std::abs([&] {
    double a = 0;
    for (std::size_t k = 0; k < loops[2].size(); ++k)
    {
      const Point2& p = loops[2][k];
      const Point2& q = loops[2][(k + 1) % loops[2].size()];
      a += p.x() * q.y() - p.y() * q.x();
    }
    return a;
  }());
  expectFraction(fraction(s, [](const Point2& p) { return p.y() < -40; }), island / d.area(), n);
  // A density peaked on Johannesburg.
  const Density peaked = Density::function([](const Eigen::Vector3d& x) {
    return 0.1 + std::exp(-((x.x() - 28.0) * (x.x() - 28.0) + (x.y() + 26.2) * (x.y() + 26.2)));
  });
  const Eigen::VectorXd t = cvt::randomSites(d, peaked, 5000, 3);
  EXPECT_NO_THROW(cvt::checkSites(d, t));
  EXPECT_GT(fraction(t, [](const Point2& p) { return (p - Point2(28.0, -26.2)).norm() < 1.0; }),
    5 * fraction(s, [](const Point2& p) { return (p - Point2(28.0, -26.2)).norm() < 1.0; }));
}
