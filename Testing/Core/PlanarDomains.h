// Planar test domains and helpers shared by the 2D tests.
#ifndef CVT_TESTING_PLANARDOMAINS_H
#define CVT_TESTING_PLANARDOMAINS_H

#include "Common/Random.h"
#include "Domain/PolygonDomain.h"

#include <cmath>
#include <vector>

namespace cvt::testing
{

inline PolygonLoop rectangleLoop(double x0, double y0, double x1, double y1)
{
  return { { x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 } };
}

/// Regular k-gon with vertices at radius r, the first at angle `phase`.
inline PolygonLoop regularPolygonLoop(int k, double r, double phase = 0.0)
{
  PolygonLoop loop;
  for (int i = 0; i < k; ++i)
  {
    const double t = phase + 2.0 * M_PI * i / k;
    loop.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return loop;
}

inline PolygonDomain unitSquare()
{
  return PolygonDomain({ rectangleLoop(0, 0, 1, 1) });
}

/// The paper's Example 3 domain: regular octagon, bounding box [-2, 2]^2.
inline PolygonDomain exampleThreeOctagon()
{
  return PolygonDomain({ regularPolygonLoop(8, 2.0) });
}

/// Square [0, 4]^2 with two square holes; area 16 - 1 - 0.75.
inline PolygonDomain squareWithTwoHoles()
{
  return PolygonDomain({ rectangleLoop(0, 0, 4, 4), rectangleLoop(0.5, 0.5, 1.5, 1.5),
    rectangleLoop(2.0, 2.5, 3.5, 3.0) });
}
constexpr double squareWithTwoHolesArea = 16.0 - 1.0 - 0.75;

/// A comb with three notches: non-convex, cells fall apart into pieces.
inline PolygonDomain comb()
{
  return PolygonDomain({ { { 0, 0 }, { 3, 0 }, { 3, 1 }, { 2.6, 1 }, { 2.6, 0.3 }, { 2.2, 0.3 },
    { 2.2, 1 }, { 1.8, 1 }, { 1.8, 0.3 }, { 1.4, 0.3 }, { 1.4, 1 }, { 1.0, 1 }, { 1.0, 0.3 },
    { 0.6, 0.3 }, { 0.6, 1 }, { 0, 1 } } });
}
constexpr double combArea = 3.0 - 3 * 0.4 * 0.7;

/// n distinct sites uniformly in the domain by rejection (independent of the
/// library's sampler).
inline Eigen::VectorXd uniformSites(const PolygonDomain& domain, int n, std::uint64_t seed)
{
  RandomGenerator rng(seed);
  Eigen::VectorXd x(2 * n);
  const Point2 lo = domain.lowerCorner(), hi = domain.upperCorner();
  for (int i = 0; i < n;)
  {
    const Point2 p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
    if (domain.contains(p))
    {
      x[2 * i] = p.x();
      x[2 * i + 1] = p.y();
      ++i;
    }
  }
  return x;
}

/// k x k sites at the centres of a k x k grid of square cells of [x0, x0+s]^2.
inline Eigen::VectorXd gridSites(int k, double x0 = 0.0, double side = 1.0)
{
  Eigen::VectorXd x(2 * k * k);
  for (int r = 0; r < k; ++r)
  {
    for (int c = 0; c < k; ++c)
    {
      x[2 * (r * k + c)] = x0 + side * (c + 0.5) / k;
      x[2 * (r * k + c) + 1] = x0 + side * (r + 0.5) / k;
    }
  }
  return x;
}

inline double shoelaceArea(const std::vector<Point2>& v)
{
  double a = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k)
  {
    a += v[k].x() * v[(k + 1) % v.size()].y() - v[k].y() * v[(k + 1) % v.size()].x();
  }
  return 0.5 * a;
}

/// The density of the paper's Example 4.
inline double exampleFourDensity(const Eigen::Vector3d& p)
{
  const double s = std::sin(M_PI * p.x()) * std::sin(M_PI * p.y());
  return std::exp(-20.0 * (p.x() * p.x() + p.y() * p.y())) + 0.05 * s * s;
}

} // namespace cvt::testing

#endif
