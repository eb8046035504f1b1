// SurfaceCVTObjective: the constrained gradient against finite differences
// along tangent directions (on the surface, along boundary loops and along
// feature lines), retraction and Lloyd map onto the surface, the boundary
// loops and the feature lines, Lloyd and L-BFGS on the bunny, the sphere oracle.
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
// of its face, or along its curve segment; none for a fixed site.
Eigen::VectorXd tangentDirection(const SurfaceCVTObjective& objective, const Eigen::VectorXd& x,
  std::uint64_t seed)
{
  RandomGenerator random(seed);
  const SurfaceDomain& domain = objective.domain();
  const ConstraintCurves& curves = objective.curves();
  Eigen::VectorXd d(x.size());
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    const Eigen::Vector3d r(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    if (objective.constraints()[i] == FixedSite)
    {
      d.segment<3>(3 * i).setZero();
    }
    else if (objective.constraints()[i] >= 0)
    {
      const CurvePoint b = curves.closestPoint(x.segment<3>(3 * i), objective.constraints()[i]);
      const Eigen::Vector3d u = curves.tangent(b.Curve, b.Segment);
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
Eigen::VectorXd awayFromEdges(
  const SurfaceDomain& domain, const ConstraintCurves& curves, const SurfaceSites& sites)
{
  Eigen::VectorXd x = sites.Positions;
  for (Eigen::Index i = 0; i < sites.size(); ++i)
  {
    if (sites.Constraints[i] == FixedSite)
    {
      continue;
    }
    if (sites.Constraints[i] >= 0)
    {
      const CurvePoint b = curves.closestPoint(x.segment<3>(3 * i), sites.Constraints[i]);
      const std::vector<int>& curve = curves.vertices(b.Curve);
      const Point3& a = domain.vertices()[curve[b.Segment]];
      const Point3& c = domain.vertices()[curve[(b.Segment + 1) % curve.size()]];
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

void checkTangentGradient(const SurfaceDomain& domain, const ConstraintCurves& curves, long long n,
  std::uint64_t seed)
{
  const SurfaceSites sites = randomSurfaceSites(domain, curves, Density(), n, seed);
  SurfaceCVTObjective objective(domain, curves, Density(), sites.Constraints);
  const Eigen::VectorXd x = awayFromEdges(domain, curves, sites);
  Eigen::VectorXd g;
  objective.evaluate(x, g);

  // The constrained gradient has no component off the constraint.
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    const Eigen::Vector3d gi = g.segment<3>(3 * i);
    if (sites.Constraints[i] == FixedSite)
    {
      EXPECT_EQ(gi.norm(), 0.0);
    }
    else if (sites.Constraints[i] >= 0)
    {
      const CurvePoint b = curves.closestPoint(x.segment<3>(3 * i), sites.Constraints[i]);
      const Eigen::Vector3d u = curves.tangent(b.Curve, b.Segment);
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
  const SurfaceDomain rabbit = domainOf(bunny());
  checkTangentGradient(rabbit, ConstraintCurves(rabbit), 400, 3);
}

TEST(SurfaceCVTObjective, TangentGradientMatchesFiniteDifferencesWithBoundary)
{
  const SurfaceDomain holes =
    domainOf(withHoles(icosphere(3), { { 1, 0, 0 }, { 0, 1, 1 } }, 0.6));
  ASSERT_EQ(holes.boundaryLoops().size(), 2u);
  checkTangentGradient(holes, ConstraintCurves(holes), 300, 8);
}

TEST(SurfaceCVTObjective, TangentGradientMatchesFiniteDifferencesAlongFeatureLines)
{
  // The cube's 12 edges are open feature lines between fixed corners; the
  // capped cylinder's two rims are closed ones.
  const SurfaceDomain box = domainOf(cube(4));
  const ConstraintCurves boxCurves(box, M_PI / 6, {});
  ASSERT_EQ(boxCurves.numberOfFeatureLines(), 12);
  checkTangentGradient(box, boxCurves, 300, 5);
  const SurfaceDomain can = domainOf(cappedCylinder(32, 8));
  const ConstraintCurves canCurves(can, M_PI / 6, {});
  ASSERT_EQ(canCurves.numberOfFeatureLines(), 2);
  checkTangentGradient(can, canCurves, 300, 6);
}

TEST(SurfaceCVTObjective, FeatureLineSitesStayOnTheirLinesAndShortOfTheirEnds)
{
  const SurfaceDomain box = domainOf(cube(3));
  const ConstraintCurves curves(box, M_PI / 6, {});
  const SurfaceSites sites = randomSurfaceSites(box, curves, Density(), 400, 2);
  long long onLines = 0, fixed = 0;
  for (int c : sites.Constraints)
  {
    onLines += c >= 0;
    fixed += c == FixedSite;
  }
  EXPECT_EQ(fixed, 8);
  // Edges of total length 24 at the spacing of 400 sites on an area of 24.
  const double spacing = std::sqrt(2.0 * 24.0 / (std::sqrt(3.0) * (400 - 8)));
  EXPECT_NEAR(static_cast<double>(onLines), 24.0 / spacing - 12.0, 12.0);
  SurfaceCVTObjective objective(box, curves, Density(), sites.Constraints);
  Eigen::VectorXd g;
  objective.evaluate(sites.Positions, g);
  // A step that would push every line site past the end it heads for is
  // cut to half the way there; the moved sites stay on their lines.
  Eigen::VectorXd d = Eigen::VectorXd::Zero(g.size());
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    if (sites.Constraints[i] >= 0)
    {
      d.segment<3>(3 * i) = curves.tangent(sites.Constraints[i], 0);
    }
  }
  const double t = objective.admissibleStep(sites.Positions, d, 10.0);
  EXPECT_GT(t, 0.0);
  Eigen::VectorXd moved = sites.Positions + t * d;
  objective.retract(moved);
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    const int c = sites.Constraints[i];
    if (c >= 0)
    {
      const CurvePoint p = curves.closestPoint(moved.segment<3>(3 * i), c);
      EXPECT_LT((p.Position - moved.segment<3>(3 * i)).norm(), 1e-14);
      EXPECT_GT(p.ArcLength, 0.0);
      EXPECT_LT(p.ArcLength, curves.length(c));
    }
  }
  // Even a retraction of a point far beyond a line's end keeps the site off
  // the fixed corner there.
  Eigen::VectorXd beyond = sites.Positions;
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    if (sites.Constraints[i] >= 0)
    {
      const int end = curves.vertices(sites.Constraints[i]).back();
      beyond.segment<3>(3 * i) = 3.0 * box.vertices()[end];
    }
  }
  objective.retract(beyond);
  for (Eigen::Index i = 0; i < objective.numberOfSites(); ++i)
  {
    if (sites.Constraints[i] >= 0)
    {
      const int end = curves.vertices(sites.Constraints[i]).back();
      EXPECT_GT((beyond.segment<3>(3 * i) - box.vertices()[end]).norm(), 0.0);
    }
  }
  // Active set: a site pressed against its line's end sits the step out.
  Eigen::VectorXd pressed = d;
  EXPECT_GT(objective.freezeBlockedSites(beyond, pressed, 1.0), 0);
}

TEST(SurfaceCVTObjective, AnEvaluationAtTheSameSitesReusesTheDiagramUnlessItChanged)
{
  const SurfaceDomain sphere = domainOf(icosphere(3));
  const SurfaceSites sites = randomSurfaceSites(sphere, Density(), 300, 5);
  SurfaceCVTObjective objective(sphere, Density(), sites.Constraints);
  const Eigen::VectorXd& x = sites.Positions;
  Eigen::VectorXd g1, g2;
  const double f1 = objective.evaluate(x, g1);
  const Eigen::VectorXd m1 = objective.masses();
  const long long computed = objective.diagram().statistics().Evaluations;
  // The same sites: the same results, without computing the diagram again.
  EXPECT_EQ(objective.evaluate(x, g2), f1);
  EXPECT_TRUE((g2.array() == g1.array()).all());
  EXPECT_EQ(objective.diagram().statistics().Evaluations, computed);
  // The diagram computed elsewhere in between: computed again, and equal
  // bit for bit (the cells are exact whatever the neighbour lists hold).
  Eigen::VectorXd y = x;
  RandomGenerator random(3);
  for (Eigen::Index k = 0; k < y.size(); ++k)
  {
    y[k] += random.uniform(-0.02, 0.02);
  }
  objective.retract(y);
  objective.diagram().compute(y);
  EXPECT_EQ(objective.evaluate(x, g2), f1);
  EXPECT_EQ(objective.diagram().statistics().Evaluations, computed + 2);
  EXPECT_TRUE((g2.array() == g1.array()).all());
  EXPECT_TRUE((objective.masses().array() == m1.array()).all());
  // More asked for (the pieces): computed again.
  RestrictedVoronoiSurface::Request pieces;
  pieces.Pieces = true;
  objective.setRequest(pieces);
  EXPECT_EQ(objective.evaluate(x, g2), f1);
  EXPECT_EQ(objective.diagram().statistics().Evaluations, computed + 3);
  EXPECT_FALSE(objective.diagram().cellPieces().empty());
  // A fresh objective agrees.
  SurfaceCVTObjective fresh(sphere, Density(), sites.Constraints);
  EXPECT_EQ(fresh.evaluate(x, g2), f1);
  EXPECT_TRUE((g2.array() == g1.array()).all());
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
