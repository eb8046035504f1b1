// Tetrahedron integrals against analytic values: the unit tetrahedron
// (\int x^p y^q z^r = p! q! r! / (p+q+r+3)!), the unit cube split into six
// tetrahedra (\int over [0,1]^3 of a monomial is a product of 1/(k+1)), and
// consistency between the closed forms and the degree-5 quadrature.
#include "Integration/TetrahedronIntegrals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using cvt::CellMoments;
using Eigen::Vector3d;

namespace
{

double factorial(int n)
{
  double f = 1.0;
  for (int k = 2; k <= n; ++k)
  {
    f *= k;
  }
  return f;
}

// \int over the unit tetrahedron (0, e1, e2, e3) of x^p y^q z^r.
double unitTetrahedronMonomial(int p, int q, int r)
{
  return factorial(p) * factorial(q) * factorial(r) / factorial(p + q + r + 3);
}

const std::array<Vector3d, 4> UnitTetrahedron = { Vector3d(0, 0, 0), Vector3d(1, 0, 0),
  Vector3d(0, 1, 0), Vector3d(0, 0, 1) };

// The Kuhn triangulation of [0,1]^3: one tetrahedron per axis permutation.
std::vector<std::array<Vector3d, 4>> unitCubeTetrahedra()
{
  std::vector<std::array<Vector3d, 4>> tets;
  std::array<int, 3> axes = { 0, 1, 2 };
  do
  {
    Vector3d p0 = Vector3d::Zero(), p1 = p0, p2, p3 = Vector3d::Ones();
    p1[axes[0]] = 1.0;
    p2 = p1;
    p2[axes[1]] = 1.0;
    tets.push_back({ p0, p1, p2, p3 });
  } while (std::next_permutation(axes.begin(), axes.end()));
  return tets;
}

} // namespace

TEST(TetrahedronIntegrals, SignedVolume)
{
  const auto& t = UnitTetrahedron;
  EXPECT_DOUBLE_EQ(cvt::tetrahedronVolume(t[0], t[1], t[2], t[3]), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(cvt::tetrahedronVolume(t[0], t[2], t[1], t[3]), -1.0 / 6.0);
}

TEST(TetrahedronIntegrals, ConstantDensityUnitTetrahedron)
{
  const auto& t = UnitTetrahedron;
  CellMoments m;
  const double rho = 2.5;
  cvt::addConstantDensityTetrahedron(t[0], t[1], t[2], t[3], 1.0 / 6.0, rho, m);
  EXPECT_NEAR(m.Mass, rho / 6.0, 1e-15);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(m.FirstMoment[k], rho * unitTetrahedronMonomial(1, 0, 0), 1e-15);
  }
  EXPECT_NEAR(m.SecondMoment, rho * 3.0 * unitTetrahedronMonomial(2, 0, 0), 1e-15);

  // About another point p: \int |x - p|^2 = \int |x|^2 - 2 p.\int x + |p|^2 V.
  const Vector3d p(0.3, -0.7, 2.0);
  CellMoments mp;
  cvt::addConstantDensityTetrahedron(t[0] - p, t[1] - p, t[2] - p, t[3] - p, 1.0 / 6.0, 1.0, mp);
  const double expected = 3.0 * unitTetrahedronMonomial(2, 0, 0) -
    2.0 * p.sum() * unitTetrahedronMonomial(1, 0, 0) + p.squaredNorm() / 6.0;
  EXPECT_NEAR(mp.SecondMoment, expected, 1e-14);
  EXPECT_NEAR(mp.FirstMoment.x(), unitTetrahedronMonomial(1, 0, 0) - p.x() / 6.0, 1e-15);
}

TEST(TetrahedronIntegrals, ConstantDensityCubeAboutItsCentre)
{
  CellMoments m;
  const Vector3d c(0.5, 0.5, 0.5);
  for (const auto& t : unitCubeTetrahedra())
  {
    const double v = std::abs(cvt::tetrahedronVolume(t[0], t[1], t[2], t[3]));
    cvt::addConstantDensityTetrahedron(t[0] - c, t[1] - c, t[2] - c, t[3] - c, v, 1.0, m);
  }
  EXPECT_NEAR(m.Mass, 1.0, 1e-15);
  EXPECT_NEAR(m.FirstMoment.norm(), 0.0, 1e-15);
  EXPECT_NEAR(m.SecondMoment, 0.25, 1e-15); // 3 * 1/12
}

TEST(TetrahedronIntegrals, LinearDensityUnitTetrahedron)
{
  // rho = 1 + x + 2y + 3z, values at the vertices (0, e1, e2, e3).
  const double r[4] = { 1.0, 2.0, 3.0, 4.0 };
  const auto& t = UnitTetrahedron;
  CellMoments m;
  cvt::addLinearDensityTetrahedron(t.data(), r, 1.0 / 6.0, m);
  const double i000 = unitTetrahedronMonomial(0, 0, 0), i100 = unitTetrahedronMonomial(1, 0, 0),
               i200 = unitTetrahedronMonomial(2, 0, 0), i110 = unitTetrahedronMonomial(1, 1, 0),
               i300 = unitTetrahedronMonomial(3, 0, 0), i120 = unitTetrahedronMonomial(1, 2, 0);
  EXPECT_NEAR(m.Mass, i000 + 6.0 * i100, 1e-15);
  // \int rho x = \int x + x^2 + 2xy + 3xz.
  EXPECT_NEAR(m.FirstMoment.x(), i100 + i200 + 5.0 * i110, 1e-15);
  // \int rho z = \int z + xz + 2yz + 3z^2.
  EXPECT_NEAR(m.FirstMoment.z(), i100 + 3.0 * i110 + 3.0 * i200, 1e-15);
  // \int rho (x^2+y^2+z^2): each square times (1 + x + 2y + 3z).
  const double second = 3.0 * i200 + (1.0 + 2.0 + 3.0) * (i300 + 2.0 * i120);
  EXPECT_NEAR(m.SecondMoment, second, 1e-15);
}

TEST(TetrahedronIntegrals, QuadratureIsExactToDegreeFive)
{
  const auto& t = UnitTetrahedron;
  for (int p = 0; p <= 5; ++p)
  {
    for (int q = 0; p + q <= 5; ++q)
    {
      for (int r = 0; p + q + r <= 5; ++r)
      {
        const double value = cvt::integrateOverTetrahedron(t.data(),
          [=](const Vector3d& x)
          { return std::pow(x.x(), p) * std::pow(x.y(), q) * std::pow(x.z(), r); });
        EXPECT_NEAR(value, unitTetrahedronMonomial(p, q, r), 1e-15)
          << "x^" << p << " y^" << q << " z^" << r;
      }
    }
  }
}

TEST(TetrahedronIntegrals, DegreeFivePolynomialOverCube)
{
  // f = x^2 y^2 z + 3 x^5 - 2 x y z^3 + 1 over [0,1]^3:
  // 1/3 * 1/3 * 1/2 + 3/6 - 2 * 1/2 * 1/2 * 1/4 + 1.
  const auto f = [](const Vector3d& x)
  {
    return x.x() * x.x() * x.y() * x.y() * x.z() + 3.0 * std::pow(x.x(), 5) -
      2.0 * x.x() * x.y() * std::pow(x.z(), 3) + 1.0;
  };
  const double exact = 1.0 / 18.0 + 0.5 - 0.125 + 1.0;
  for (int s = 0; s <= 2; ++s)
  {
    double sum = 0.0;
    for (const auto& t : unitCubeTetrahedra())
    {
      sum += cvt::integrateOverTetrahedron(t.data(), f, s);
    }
    EXPECT_NEAR(sum, exact, 1e-14) << s << " subdivisions";
  }
}

TEST(TetrahedronIntegrals, SubdivisionConvergesForDegreeSix)
{
  // x^6 is beyond the rule's degree: the error must shrink with subdivision.
  const auto f = [](const Vector3d& x) { return std::pow(x.x() + 2.0 * x.y(), 6); };
  const Vector3d tet[4] = { Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0),
    Vector3d(0, 0, 1) };
  // \int (x + 2y)^6 over the unit tet: sum_k C(6,k) 2^k \int x^(6-k) y^k.
  double exact = 0.0;
  for (int k = 0; k <= 6; ++k)
  {
    exact += factorial(6) / (factorial(k) * factorial(6 - k)) * std::pow(2.0, k) *
      unitTetrahedronMonomial(6 - k, k, 0);
  }
  double previous = 1e300;
  for (int s = 0; s <= 3; ++s)
  {
    const double error = std::abs(cvt::integrateOverTetrahedron(tet, f, s) - exact);
    EXPECT_LT(error, previous) << s;
    EXPECT_GT(error, 0.0);
    previous = error;
  }
  EXPECT_LT(previous, 1e-5 * exact);
}

TEST(TetrahedronIntegrals, DensityKindsAgree)
{
  // An arbitrary tetrahedron and reference point: the closed forms and the
  // quadrature agree for constant and linear rho (degree <= 3 integrands).
  const Vector3d v[4] = { Vector3d(0.2, -1.0, 0.5), Vector3d(1.7, 0.1, -0.3),
    Vector3d(-0.4, 1.2, 0.9), Vector3d(0.6, 0.3, 2.1) };
  const Vector3d p(0.1, 0.4, -0.2);
  const Vector3d g(0.3, -0.2, 0.5);
  const double h = 2.0;
  const auto linear = [&](const Vector3d& x) { return h + g.dot(x); };
  const double r[4] = { linear(v[0]), linear(v[1]), linear(v[2]), linear(v[3]) };

  CellMoments closed, quadrature;
  cvt::addDensityTetrahedron(v, r, p, cvt::Density::piecewiseLinear({ 1, 1, 1, 1 }), closed);
  cvt::addDensityTetrahedron(v, nullptr, p, cvt::Density::function(linear), quadrature);
  EXPECT_NEAR(closed.Mass, quadrature.Mass, 1e-14);
  EXPECT_NEAR((closed.FirstMoment - quadrature.FirstMoment).norm(), 0.0, 1e-14);
  EXPECT_NEAR(closed.SecondMoment, quadrature.SecondMoment, 1e-13);

  CellMoments constant, constantByQuadrature;
  cvt::addDensityTetrahedron(v, nullptr, p, cvt::Density::constant(1.5), constant);
  cvt::addDensityTetrahedron(v, nullptr, p,
    cvt::Density::function([](const Vector3d&) { return 1.5; }, 1), constantByQuadrature);
  EXPECT_NEAR(constant.Mass, constantByQuadrature.Mass, 1e-14);
  EXPECT_NEAR(constant.SecondMoment, constantByQuadrature.SecondMoment, 1e-13);
  EXPECT_GT(constant.Mass, 0.0);
}
