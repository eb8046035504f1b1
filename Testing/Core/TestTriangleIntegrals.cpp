// Closed-form triangle integrals and the degree-5 rule against analytic
// integrals: \int_T x^a y^b over the unit right triangle = a! b! / (a+b+2)!.
#include "Integration/TriangleIntegrals.h"

#include "Common/Random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using cvt::CellMoments2D;
using Eigen::Vector2d;

double factorial(int k)
{
  return k <= 1 ? 1.0 : k * factorial(k - 1);
}

double monomialOverUnitTriangle(int a, int b)
{
  return factorial(a) * factorial(b) / factorial(a + b + 2);
}

// Integrates f with the 7-point rule on the unit right triangle.
template <typename F>
double ruleOnUnitTriangle(F f)
{
  double sum = 0.0;
  for (const auto& q : cvt::triangleQuadrature7())
  {
    const Vector2d x = q.L1 * Vector2d(1, 0) + q.L2 * Vector2d(0, 1);
    sum += 0.5 * q.Weight * f(x);
  }
  return sum;
}

Vector2d randomPoint(cvt::RandomGenerator& rng)
{
  return Vector2d(rng.uniform(-2, 2), rng.uniform(-2, 2));
}
} // namespace

TEST(TriangleQuadrature, ExactUpToDegreeFive)
{
  for (int a = 0; a <= 5; ++a)
  {
    for (int b = 0; a + b <= 5; ++b)
    {
      const double rule =
        ruleOnUnitTriangle([&](const Vector2d& x) { return std::pow(x.x(), a) * std::pow(x.y(), b); });
      EXPECT_NEAR(rule, monomialOverUnitTriangle(a, b), 1e-15) << "x^" << a << " y^" << b;
    }
  }
}

TEST(TriangleQuadrature, NotExactForDegreeSix)
{
  // Guards the stated degree: some degree-6 monomial must be off.
  double worst = 0.0;
  for (int a = 0; a <= 6; ++a)
  {
    const double rule = ruleOnUnitTriangle(
      [&](const Vector2d& x) { return std::pow(x.x(), a) * std::pow(x.y(), 6 - a); });
    worst = std::max(worst, std::abs(rule - monomialOverUnitTriangle(a, 6 - a)));
  }
  EXPECT_GT(worst, 1e-8);
}

TEST(SegmentQuadrature, ExactUpToDegreeFive)
{
  for (int k = 0; k <= 5; ++k)
  {
    double sum = 0.0;
    for (const auto& q : cvt::segmentQuadrature3())
    {
      sum += q.Weight * std::pow(q.T, k);
    }
    EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-15) << "t^" << k;
  }
}

TEST(TriangleIntegrals, ConstantDensityOnUnitTriangle)
{
  CellMoments2D m;
  cvt::integrateTriangleConstant(
    Vector2d(0, 0), Vector2d(1, 0), Vector2d(0, 1), Vector2d(0, 0), 3.0, m);
  EXPECT_NEAR(m.Mass, 3.0 * 0.5, 1e-15);
  EXPECT_NEAR(m.Moment.x(), 3.0 * monomialOverUnitTriangle(1, 0), 1e-15);
  EXPECT_NEAR(m.Moment.y(), 3.0 * monomialOverUnitTriangle(0, 1), 1e-15);
  EXPECT_NEAR(m.Energy, 3.0 * 2.0 * monomialOverUnitTriangle(2, 0), 1e-15);

  // About another point s: \int |x - s|^2 = \int |x|^2 - 2 s.\int x + |s|^2 A.
  CellMoments2D shifted;
  const Vector2d s(0.3, -0.7);
  cvt::integrateTriangleConstant(Vector2d(0, 0), Vector2d(1, 0), Vector2d(0, 1), s, 1.0, shifted);
  const double expected = 2.0 * monomialOverUnitTriangle(2, 0) -
    2.0 * (s.x() * monomialOverUnitTriangle(1, 0) + s.y() * monomialOverUnitTriangle(0, 1)) +
    s.squaredNorm() * 0.5;
  EXPECT_NEAR(shifted.Energy, expected, 1e-15);
}

TEST(TriangleIntegrals, LinearDensityMatchesAnalyticIntegrals)
{
  // rho = 1 + 2x + 3y: vertex values 1, 3, 4 on the unit right triangle.
  CellMoments2D m;
  cvt::integrateTriangleLinear(Vector2d(0, 0), Vector2d(1, 0), Vector2d(0, 1), 1.0, 3.0, 4.0,
    Vector2d(0, 0), m);
  const auto I = monomialOverUnitTriangle;
  EXPECT_NEAR(m.Mass, I(0, 0) + 2 * I(1, 0) + 3 * I(0, 1), 1e-15);
  EXPECT_NEAR(m.Moment.x(), I(1, 0) + 2 * I(2, 0) + 3 * I(1, 1), 1e-15);
  EXPECT_NEAR(m.Moment.y(), I(0, 1) + 2 * I(1, 1) + 3 * I(0, 2), 1e-15);
  const double energy = (I(2, 0) + I(0, 2)) + 2 * (I(3, 0) + I(1, 2)) + 3 * (I(2, 1) + I(0, 3));
  EXPECT_NEAR(m.Energy, energy, 1e-15);
}

TEST(TriangleIntegrals, LinearClosedFormAgreesWithQuadratureOnRandomTriangles)
{
  cvt::RandomGenerator rng(7);
  for (int trial = 0; trial < 200; ++trial)
  {
    const Vector2d a = randomPoint(rng), b = randomPoint(rng), c = randomPoint(rng);
    const Vector2d s = randomPoint(rng);
    const Eigen::Vector3d coefficients(rng.uniform(1, 2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
    auto rho = [&](const Vector2d& x) {
      return coefficients[0] + coefficients[1] * x.x() + coefficients[2] * x.y();
    };
    CellMoments2D closed;
    cvt::integrateTriangleLinear(a, b, c, rho(a), rho(b), rho(c), s, closed);
    const cvt::Density function = cvt::Density::function(
      [&](const Eigen::Vector3d& x) { return rho(Vector2d(x.x(), x.y())); });
    CellMoments2D rule;
    cvt::integrateTriangleQuadrature(a, b, c, s, function, rule);
    const double scale = std::abs(closed.Energy) + 1.0;
    EXPECT_NEAR(closed.Mass, rule.Mass, 1e-13 * scale);
    EXPECT_NEAR((closed.Moment - rule.Moment).norm(), 0.0, 1e-13 * scale);
    EXPECT_NEAR(closed.Energy, rule.Energy, 1e-13 * scale);

    // The constant formula is the linear one with equal values.
    CellMoments2D constant, linear;
    cvt::integrateTriangleConstant(a, b, c, s, 1.5, constant);
    cvt::integrateTriangleLinear(a, b, c, 1.5, 1.5, 1.5, s, linear);
    EXPECT_NEAR(constant.Energy, linear.Energy, 1e-13 * scale);
  }
}

TEST(TriangleIntegrals, SignedAreaMakesFansExact)
{
  // A square integrated as a fan from a point outside it: the clockwise
  // triangles cancel the excess exactly.
  const Vector2d o(3, 1), s(0.5, 0.5);
  const Vector2d v[4] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
  CellMoments2D m;
  for (int k = 0; k < 4; ++k)
  {
    cvt::integrateTriangleConstant(o, v[k], v[(k + 1) % 4], s, 1.0, m);
  }
  EXPECT_NEAR(m.Mass, 1.0, 1e-14);
  EXPECT_NEAR((m.Moment - Vector2d(0.5, 0.5)).norm(), 0.0, 1e-14);
  EXPECT_NEAR(m.Energy, 1.0 / 6.0, 1e-14); // square of side 1 about its centre
}

TEST(TriangleIntegrals, SubdivisionConvergesForSmoothFunction)
{
  const Vector2d a(0, 0), b(1, 0), c(0, 1), s(0.2, 0.2);
  auto rho = [](const Eigen::Vector3d& x) { return std::exp(-20.0 * (x.x() * x.x() + x.y() * x.y())); };
  CellMoments2D coarse, fine, finest;
  cvt::integrateTriangleQuadrature(a, b, c, s, cvt::Density::function(rho, 0), coarse);
  cvt::integrateTriangleQuadrature(a, b, c, s, cvt::Density::function(rho, 2), fine);
  cvt::integrateTriangleQuadrature(a, b, c, s, cvt::Density::function(rho, 5), finest);
  // Exact mass: \int_T e^{-20 r^2} ~ (pi/80)(1 - ...) ; compare errors instead.
  EXPECT_LT(std::abs(fine.Mass - finest.Mass), 0.05 * std::abs(coarse.Mass - finest.Mass));
}
