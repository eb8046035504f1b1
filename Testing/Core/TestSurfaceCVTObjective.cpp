// SurfaceCVTObjective: the constrained gradient against finite differences
// along tangent directions, retraction and Lloyd map onto the surface and
// the boundary loops, Lloyd and L-BFGS on the bunny, the sphere oracle.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Objective/SurfaceCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydOptimizer.h"
#include "Sampling/SurfaceSites.h"

#include "SurfaceTestShapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cvt;
using namespace cvt::testing;

namespace
{
// A random direction tangent to the constraint of every site: in the plane
// of its face, or along its boundary segment.
Eigen::VectorXd tangentDirection(const SurfaceCVTObjective& objective, const Eigen::VectorXd& x,
  std::uint64_t seed)
{
  RandomGenerator random(seed);
  const SurfaceDomain& domain = objective.domain();
  Eigen::VectorXd d(x.size());
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    const Eigen::Vector3d r(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    if (objective.constraints()[i] >= 0)
    {
      const BoundaryPoint b = domain.closestBoundaryPoint(x.segment<3>(3 * i), objective.constraints()[i]);
      const Eigen::Vector3d u = domain.boundaryTangent(b.Loop, b.Segment);
      d.segment<3>(3 * i) = r.dot(u) * u;
    }
    else
    {
      const Eigen::Vector3d& n = domain.normals()[objective.diagram().siteFaces()[i]];
      d.segment<3>(3 * i) = r - r.dot(n) * n;
    }
  }
  return d.normalized();
}

// Sites moved into the interior of their face (or segment), so that small
// tangent moves stay on it: the finite differences then see F∘retract
// without a kink.
Eigen::VectorXd awayFromEdges(const SurfaceDomain& domain, const SurfaceSites& sites)
{
  Eigen::VectorXd x = sites.Positions;
  for (Eigen::Index i = 0; i < sites.size(); ++i)
  {
    if (sites.Constraints[i] >= 0)
    {
      const BoundaryPoint b = domain.closestBoundaryPoint(x.segment<3>(3 * i), sites.Constraints[i]);
      const std::vector<int>& loop = domain.boundaryLoops()[b.Loop];
      const Point3& a = domain.vertices()[loop[b.Segment]];
      const Point3& c = domain.vertices()[loop[(b.Segment + 1) % loop.size()]];
      const double s = std::clamp((b.Position - a).dot(c - a) / (c - a).squaredNorm(), 0.2, 0.8);
      x.segment<3>(3 * i) = a + s * (c - a);
    }
    else
    {
      const SurfacePoint p = domain.closestPoint(x.segment<3>(3 * i));
      const Triangle& t = domain.triangles()[p.Face];
      const Point3 centre = (domain.vertices()[t[0]] + domain.vertices()[t[1]] + domain.vertices()[t[2]]) / 3.0;
      x.segment<3>(3 * i) = 0.5 * (p.Position + centre);
    }
  }
  return x;
}

void checkTangentGradient(const SurfaceDomain& domain, long long n, std::uint64_t seed)
{
  const SurfaceSites sites = randomSurfaceSites(domain, Density(), n, seed);
  SurfaceCVTObjective objective(domain, Density(), sites.Constraints);
  const Eigen::VectorXd x = awayFromEdges(domain, sites);
  Eigen::VectorXd g;
  objective.evaluate(x, g);

  // The constrained gradient has no component off the constraint.
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    const Eigen::Vector3d gi = g.segment<3>(3 * i);
    if (sites.Constraints[i] >= 0)
    {
      const BoundaryPoint b = domain.closestBoundaryPoint(x.segment<3>(3 * i), sites.Constraints[i]);
      const Eigen::Vector3d u = domain.boundaryTangent(b.Loop, b.Segment);
      EXPECT_LT((gi - gi.dot(u) * u).norm(), 1e-12 * (1 + gi.norm()));
    }
    else
    {
      const Eigen::Vector3d& normal = domain.normals()[objective.diagram().siteFaces()[i]];
      EXPECT_LT(std::abs(gi.dot(normal)), 1e-12 * (1 + gi.norm()));
    }
  }

  // Central differences of F∘retract along tangent directions.
  const double h = 1e-6 * std::sqrt(domain.area() / static_cast<double>(n));
  for (int trial = 0; trial < 4; ++trial)
  {
    const Eigen::VectorXd d = tangentDirection(objective, x, seed * 10 + trial);
    Eigen::VectorXd plus = x + h * d, minus = x - h * d, scratch;
    objective.retract(plus);
    objective.retract(minus);
    EXPECT_LT((plus - (x + h * d)).norm(), 1e-13 * domain.diagonal()) << "a tangent move left the constraint";
    const double fp = objective.evaluate(plus, scratch);
    const double fm = objective.evaluate(minus, scratch);
    objective.evaluate(x, scratch); // back to x for the next direction's faces
    const double numeric = (fp - fm) / (2.0 * h);
    EXPECT_NEAR(numeric, g.dot(d), 1e-6 * g.norm()) << "trial " << trial;
  }
}
} // namespace

TEST(SurfaceCVTObjective, TangentGradientMatchesFiniteDifferencesOnTheBunny)
{
  checkTangentGradient(domainOf(bunny()), 400, 3);
}

TEST(SurfaceCVTObjective, TangentGradientMatchesFiniteDifferencesWithBoundary)
{
  const SurfaceDomain holes =
    domainOf(withHoles(icosphere(3), { { 1, 0, 0 }, { 0, 1, 1 } }, 0.6));
  ASSERT_EQ(holes.boundaryLoops().size(), 2u);
  checkTangentGradient(holes, 300, 8);
}

TEST(SurfaceCVTObjective, RetractAndLloydMapStayOnTheConstraints)
{
  const SurfaceDomain cylinder = domainOf(openCylinder(32, 8, 1.0, 2.0));
  const SurfaceSites sites = randomSurfaceSites(cylinder, Density(), 200, 4);
  int onBoundary = 0;
  for (int loop : sites.Constraints)
  {
    onBoundary += loop >= 0;
  }
  // Two loops of length ~2 pi on an area of ~4 pi: about 2 * 2pi / h sites.
  EXPECT_GT(onBoundary, 20);
  EXPECT_LT(onBoundary, 60);
  SurfaceCVTObjective objective(cylinder, Density(), sites.Constraints);
  Eigen::VectorXd g;
  objective.evaluate(sites.Positions, g);
  Eigen::VectorXd next;
  objective.lloydMap(sites.Positions, next);
  Eigen::VectorXd moved = sites.Positions;
  RandomGenerator random(1);
  for (Eigen::Index k = 0; k < moved.size(); ++k)
  {
    moved[k] += random.uniform(-0.1, 0.1);
  }
  objective.retract(moved);
  for (const Eigen::VectorXd* y : { &next, &moved })
  {
    for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
    {
      const Eigen::Vector3d p = y->segment<3>(3 * i);
      // On the lateral surface of the cylinder: radius 1 (to the chords
      // of the 32-gon), 0 <= z <= 2; boundary sites at z = 0 or 2.
      const double r = std::hypot(p.x(), p.y());
      EXPECT_LE(r, 1.0 + 1e-12);
      EXPECT_GE(r, std::cos(M_PI / 32) - 1e-12);
      if (sites.Constraints[i] >= 0)
      {
        const double z = cylinder.vertices()[cylinder.boundaryLoops()[sites.Constraints[i]][0]].z();
        EXPECT_NEAR(p.z(), z, 1e-12);
      }
      else
      {
        EXPECT_GE(p.z(), -1e-12);
        EXPECT_LE(p.z(), 2.0 + 1e-12);
      }
    }
  }
  // The step limit bounds every site's move by its cell size.
  const Eigen::VectorXd d = Eigen::VectorXd::Ones(g.size());
  const double t = objective.admissibleStep(sites.Positions, d, 1e9);
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t * std::sqrt(3.0), 2.0 * std::sqrt(cylinder.area() / 200.0) + 1e-12);
  EXPECT_THROW(objective.setStepLimit(0.0), InvalidArgumentError);
  EXPECT_THROW(SurfaceCVTObjective(cylinder, Density(), { 0, 7 }), InvalidSitesError);
}

TEST(SurfaceCVTObjective, LloydDecreasesAndLBFGSIsFaster)
{
  const SurfaceDomain domain = domainOf(bunny());
  const SurfaceSites sites = randomSurfaceSites(domain, Density(), 1000, 21);

  SurfaceCVTObjective lloydObjective(domain, Density(), sites.Constraints);
  LloydOptimizer lloyd;
  lloyd.setMaximumIterations(60);
  lloyd.setGradientTolerance(0.0);
  Eigen::VectorXd xl = sites.Positions;
  const OptimizationResult rl = lloyd.minimize(lloydObjective, xl);
  for (std::size_t k = 1; k < rl.History.size(); ++k)
  {
    EXPECT_LE(rl.History[k].Energy, rl.History[k - 1].Energy * (1 + 1e-12)) << "iteration " << k;
  }

  SurfaceCVTObjective lbfgsObjective(domain, Density(), sites.Constraints);
  LBFGSOptimizer lbfgs(7);
  lbfgs.setMaximumIterations(60);
  lbfgs.setGradientTolerance(0.0);
  Eigen::VectorXd xb = sites.Positions;
  const OptimizationResult rb = lbfgs.minimize(lbfgsObjective, xb);
  EXPECT_LT(rb.final().Energy, rl.final().Energy);
  EXPECT_LT(rb.final().GradientNorm, 0.1 * rb.History.front().GradientNorm);
  EXPECT_LT(rb.final().GradientNorm, rl.final().GradientNorm);
  // The result is on the surface.
  for (Eigen::Index i = 0; i < lbfgsObjective.numberOfSites(); ++i)
  {
    const Point3 p = xb.segment<3>(3 * i);
    EXPECT_LT((domain.closestPoint(p).Position - p).norm(), 1e-12 * domain.diagonal());
  }
}

TEST(SurfaceCVTObjective, SphereOracle)
{
  // A converged constrained CVT of n = 2000 sites on a fine sphere mesh
  // (20,480 triangles, about 10 per cell) is nearly hexagonal: G_eff =
  // F n / (2 A^2) within 3% of 5 / (36 sqrt 3). (Measured: 1.3% above it
  // with the gradient reduced 200x, 0.84% above at full convergence.)
  const SurfaceDomain sphere = domainOf(icosphere(5));
  const long long n = 2000;
  const SurfaceSites sites = randomSurfaceSites(sphere, Density(), n, 2);
  SurfaceCVTObjective objective(sphere, Density(), sites.Constraints);
  Eigen::VectorXd x = sites.Positions, g;
  objective.evaluate(x, g);
  LBFGSOptimizer lbfgs(7);
  lbfgs.setMaximumIterations(200);
  lbfgs.setGradientTolerance(5e-3 * g.norm());
  const OptimizationResult result = lbfgs.minimize(objective, x);
  EXPECT_TRUE(result.converged()) << result.Message;
  const double area = sphere.area();
  const double geff = result.final().Energy * n / (2.0 * area * area);
  const double hexagon = 5.0 / (36.0 * std::sqrt(3.0));
  RecordProperty("G_eff", std::to_string(geff));
  RecordProperty("iterations", std::to_string(result.History.back().Iteration));
  EXPECT_NEAR(geff, hexagon, 0.03 * hexagon) << result.Message;
}
