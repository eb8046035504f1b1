// Nearest surface points from per-site triangle lists (Domain/NearbyTriangles.h)
// against the AABB tree's nearest points over the whole surface, for
// sequences of small and large moves on the bunny and a sphere with holes.
#include "Common/Errors.h"
#include "Density/Density.h"
#include "Domain/NearbyTriangles.h"
#include "Sampling/SurfaceSites.h"

#include "SurfaceTestShapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cvt;
using namespace cvt::testing;

namespace
{
void expectNearestPoints(const SurfaceDomain& domain, long long n)
{
  const SurfaceSites sites = randomSurfaceSites(domain, Density(), n, 3);
  const double cell = std::sqrt(domain.area() / static_cast<double>(n));
  NearbyTriangles nearby(domain, n, 0.5 * cell);
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Point3> x(static_cast<std::size_t>(n));
  std::vector<int> faces(static_cast<std::size_t>(n), -1);
  for (long long i = 0; i < n; ++i)
  {
    x[i] = sites.Positions.segment<3>(3 * i);
  }
  // Steps of 1e-3 to 2 cell sizes, off the surface too; hints from the
  // previous answer (as the optimizers give), none at first.
  for (double step : { 1e-3, 0.05, 0.3, 1.0, 0.01, 2.0, 0.1 })
  {
    for (int round = 0; round < 3; ++round)
    {
      for (long long i = 0; i < n; ++i)
      {
        const Point3 p = x[i] + step * cell * Point3(normal(random), normal(random), normal(random));
        const SurfacePoint got = nearby.closestPoint(i, p, faces[i]);
        const SurfacePoint expected = domain.closestPoint(p);
        ASSERT_GE(got.Face, 0);
        EXPECT_NEAR((got.Position - p).norm(), (expected.Position - p).norm(), 1e-12 * domain.diagonal())
          << "site " << i << ", step " << step;
        EXPECT_LT((got.Position - expected.Position).norm(), 1e-9 * domain.diagonal())
          << "site " << i << ", step " << step;
        x[i] = got.Position;
        faces[i] = got.Face;
      }
    }
  }
  // Lists are kept across small moves, renewed after large ones.
  EXPECT_GT(nearby.renewals(), n);
  EXPECT_LT(nearby.renewals(), 21 * n);
}
} // namespace

TEST(NearbyTriangles, NearestPointsMatchTheTreeOnTheBunny)
{
  expectNearestPoints(domainOf(bunny()), 2000);
}

TEST(NearbyTriangles, NearestPointsMatchTheTreeWithBoundary)
{
  expectNearestPoints(domainOf(withHoles(icosphere(4), { { 1, 0, 0 }, { 0, 0, 1 } }, 0.5)), 500);
}

TEST(NearbyTriangles, ClosestPointOnTriangleRegions)
{
  const Point3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_EQ(closestPointOnTriangle(Point3(-1, -1, 3), a, b, c), a);            // vertex region
  EXPECT_EQ(closestPointOnTriangle(Point3(3, -0.5, 1), a, b, c), b);           // vertex region
  EXPECT_TRUE(closestPointOnTriangle(Point3(1, -1, 1), a, b, c).isApprox(Point3(1, 0, 0))); // edge ab
  EXPECT_TRUE(closestPointOnTriangle(Point3(2, 2, -1), a, b, c).isApprox(Point3(1, 1, 0))); // edge bc
  EXPECT_TRUE(closestPointOnTriangle(Point3(0.5, 0.5, 4), a, b, c).isApprox(Point3(0.5, 0.5, 0))); // face
  EXPECT_THROW(NearbyTriangles(domainOf(bunny()), 10, 0.0), InvalidArgumentError);
}
