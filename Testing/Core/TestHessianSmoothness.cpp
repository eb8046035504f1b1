// Paper Example 1 / Fig. 5: F is C^2 across changes of the Delaunay
// triangulation. Eight sites in [-1, 1]^2, seven on a circle, the eighth
// moving along a line through it: F''(t) = d^T H(p(t)) d sampled finely has
// no jumps — its increments are O(dt) at every sample, including where the
// moving site crosses the circle (all eight co-circular) and every other
// flip — and F'' is the derivative of F'(t) = grad F . d.
#include "Objective/PlanarCVTObjective.h"
#include "PlanarDomains.h"
#include "Voronoi/RestrictedVoronoi2D.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace cvt;
using namespace cvt::testing;

struct PathSample
{
  double T, FirstDerivative, SecondDerivative;
};

/// Samples F'(t), F''(t) at t = t0 + k dt for the moving site p(t) = a + t (b - a).
std::vector<PathSample> samplePath(double t0, double t1, int count)
{
  Eigen::VectorXd x(16);
  for (int i = 0; i < 7; ++i)
  {
    const double angle = 2.0 * M_PI * i / 7.0 + 0.3;
    x[2 * i] = 0.6 * std::cos(angle);
    x[2 * i + 1] = 0.6 * std::sin(angle);
  }
  const Eigen::Vector2d a(-0.95, -0.2), b(0.9, 0.35);
  Eigen::VectorXd direction = Eigen::VectorXd::Zero(16);
  direction.segment<2>(14) = b - a;
  PlanarCVTObjective objective(PolygonDomain({ rectangleLoop(-1, -1, 1, 1) }), Density(), 8);
  std::vector<PathSample> samples;
  Eigen::VectorXd g;
  Eigen::SparseMatrix<double> h;
  for (int k = 0; k < count; ++k)
  {
    const double t = t0 + (t1 - t0) * k / (count - 1);
    x.segment<2>(14) = a + t * (b - a);
    objective.evaluate(x, g, &h);
    samples.push_back({ t, g.dot(direction), direction.dot(h * direction) });
  }
  return samples;
}

/// Largest |F''(t_{k+1}) - F''(t_k)| over the samples.
double largestIncrement(const std::vector<PathSample>& s)
{
  double largest = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k)
  {
    largest = std::max(largest, std::abs(s[k].SecondDerivative - s[k - 1].SecondDerivative));
  }
  return largest;
}
} // namespace

TEST(HessianSmoothness, SecondDerivativeAlongExampleOnePathHasNoJumps)
{
  // The path crosses the circle of radius 0.6 twice (t ~ 0.19 and ~ 0.82),
  // passing close to circle sites, where F'' varies fast but continuously.
  const std::vector<PathSample> coarse = samplePath(0.02, 0.98, 481);
  const std::vector<PathSample> medium = samplePath(0.02, 0.98, 961);
  const std::vector<PathSample> fine = samplePath(0.02, 0.98, 1921);
  double range = 0.0;
  for (const PathSample& s : fine)
  {
    range = std::max(range, std::abs(s.SecondDerivative));
  }
  ASSERT_GT(range, 0.0);
  // C^0: the largest increment of F'' between neighbouring samples halves
  // with dt (F'' is Lipschitz, with kinks at the flips), where a jump would
  // keep it at the jump's size.
  const double coarseJump = largestIncrement(coarse), mediumJump = largestIncrement(medium),
               fineJump = largestIncrement(fine);
  EXPECT_LT(mediumJump, 0.65 * coarseJump);
  EXPECT_LT(fineJump, 0.65 * mediumJump);

  // F'' is the derivative of F': the central quotient of F' over [t - dt,
  // t + dt] is a mean of F'' there, so it is within the local variation of
  // F'' (plus the O(dt^2) term) of F''(t).
  for (std::size_t k = 1; k + 1 < fine.size(); ++k)
  {
    const double dt = fine[k + 1].T - fine[k - 1].T;
    const double quotient = (fine[k + 1].FirstDerivative - fine[k - 1].FirstDerivative) / dt;
    const double variation = std::max(std::abs(fine[k + 1].SecondDerivative - fine[k].SecondDerivative),
      std::abs(fine[k].SecondDerivative - fine[k - 1].SecondDerivative));
    EXPECT_NEAR(quotient, fine[k].SecondDerivative, variation + 1e-4 * range) << "t = " << fine[k].T;
  }
}
