// ConstraintCurves and FeatureEdges: the feature lines of a cube (12 open
// lines between 8 fixed corners), of a capped cylinder (2 closed rims, no
// fixed vertex), none on smooth or flat surfaces, boundary loops first,
// corners splitting a line, short lines left out only when they fade out,
// closest points and tangents, bad angles.
#include "Common/Errors.h"
#include "Domain/ConstraintCurves.h"
#include "Domain/FeatureEdges.h"

#include "SurfaceTestShapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cvt;
using namespace cvt::testing;

namespace
{
constexpr double Degree = M_PI / 180.0;
}

TEST(FeatureEdges, CubeEdgesAreFeaturesAtAnyAngleBelowNinetyDegrees)
{
  const SurfaceDomain box = domainOf(cube(4));
  // 12 cube edges of 4 mesh edges each; the face diagonals and grid lines are flat.
  EXPECT_EQ(featureEdges(box, 89.0 * Degree).size(), 48u);
  EXPECT_EQ(featureEdges(box, 1.0 * Degree).size(), 48u);
  EXPECT_EQ(featureEdges(box, 91.0 * Degree).size(), 0u);
  EXPECT_EQ(featureEdges(box, 0.0).size(), 0u);
  for (const std::array<int, 2>& e : featureEdges(box, 30.0 * Degree))
  {
    EXPECT_NEAR(normalAngle(box, e[0], e[1]), M_PI / 2, 1e-14);
  }
}

TEST(FeatureEdges, BadAngles)
{
  const SurfaceDomain box = domainOf(cube(2));
  EXPECT_THROW(featureEdges(box, -0.1), InvalidArgumentError);
  EXPECT_THROW(featureEdges(box, M_PI + 0.1), InvalidArgumentError);
  EXPECT_THROW(featureEdges(box, std::nan("")), InvalidArgumentError);
  EXPECT_THROW(ConstraintCurves(box, 200.0 * Degree, {}), InvalidArgumentError);
  EXPECT_THROW(ConstraintCurves(box, 30.0 * Degree, { 1000 }), InvalidArgumentError);
}

TEST(ConstraintCurves, CubeHasTwelveLinesBetweenEightCorners)
{
  const SurfaceDomain box = domainOf(cube(4));
  const ConstraintCurves curves(box, 30.0 * Degree, {});
  EXPECT_EQ(curves.numberOfBoundaryLoops(), 0);
  ASSERT_EQ(curves.size(), 12);
  EXPECT_EQ(curves.numberOfFeatureEdges(), 48);
  ASSERT_EQ(curves.fixedVertices().size(), 8u);
  for (int v : curves.fixedVertices())
  {
    EXPECT_EQ(box.vertices()[v].cwiseAbs(), Point3(1, 1, 1)) << "a fixed vertex that is no corner";
    EXPECT_EQ(curves.curvesAt(v).size(), 3u);
  }
  for (int c = 0; c < curves.size(); ++c)
  {
    EXPECT_FALSE(curves.isClosed(c));
    EXPECT_EQ(curves.numberOfSegments(c), 4);
    EXPECT_NEAR(curves.length(c), 2.0, 1e-14);
    const std::vector<int>& v = curves.vertices(c);
    // From corner to corner along one axis: the line's points differ in one coordinate.
    const Point3 a = box.vertices()[v.front()], b = box.vertices()[v.back()];
    EXPECT_EQ(a.cwiseAbs(), Point3(1, 1, 1));
    EXPECT_EQ(b.cwiseAbs(), Point3(1, 1, 1));
    EXPECT_NEAR((a - b).norm(), 2.0, 1e-15);
    const Eigen::Vector3d u = curves.tangent(c, 1);
    EXPECT_NEAR(std::abs(u.dot((b - a) / 2.0)), 1.0, 1e-15);
    // The nearest point of a point beside the line, and the point at an arc length.
    const Point3 beside = 0.3 * a + 0.7 * b + 0.1 * (a + b).normalized();
    const CurvePoint p = curves.closestPoint(beside, c);
    EXPECT_LT((p.Position - (0.3 * a + 0.7 * b)).norm(), 1e-14);
    EXPECT_NEAR(p.ArcLength, 1.4, 1e-14);
    EXPECT_LT((curves.pointAt(c, 1.4).Position - p.Position).norm(), 1e-14);
    EXPECT_EQ(curves.closestPoint(beside, c, 0).Segment, p.Segment); // a hint changes nothing
  }
  // Every edge of the lines knows its curve, from both of its triangles.
  int onCurves = 0;
  for (int t = 0; t < box.numberOfTriangles(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int c = curves.curveOfEdge(t, k);
      if (c >= 0)
      {
        ++onCurves;
        EXPECT_NEAR(normalAngle(box, t, k), M_PI / 2, 1e-14);
      }
    }
  }
  EXPECT_EQ(onCurves, 96);
  EXPECT_THROW(curves.closestPoint(Point3::Zero(), 12), InvalidArgumentError);
}

TEST(ConstraintCurves, CappedCylinderRimsAreClosedLines)
{
  const SurfaceDomain can = domainOf(cappedCylinder(48, 12));
  // Neighbouring side triangles differ by 7.5 degrees: no feature there.
  const ConstraintCurves curves(can, 30.0 * Degree, {});
  ASSERT_EQ(curves.size(), 2);
  EXPECT_TRUE(curves.fixedVertices().empty());
  for (int c = 0; c < 2; ++c)
  {
    EXPECT_TRUE(curves.isClosed(c));
    EXPECT_EQ(curves.numberOfSegments(c), 48);
    EXPECT_NEAR(curves.length(c), 96.0 * std::sin(M_PI / 48.0), 1e-12);
  }
  // A corner on a rim splits it: one open line from the corner back to it.
  const int corner = curves.vertices(0)[5];
  const ConstraintCurves split(can, 30.0 * Degree, { corner });
  ASSERT_EQ(split.size(), 2);
  EXPECT_EQ(split.fixedVertices(), std::vector<int>{ corner });
  EXPECT_FALSE(split.isClosed(0));
  EXPECT_EQ(split.vertices(0).front(), corner);
  EXPECT_EQ(split.vertices(0).back(), corner);
  EXPECT_EQ(split.numberOfSegments(0), 48);
  // Sharper than the rims: nothing.
  EXPECT_EQ(ConstraintCurves(can, 95.0 * Degree, {}).size(), 0);
}

TEST(ConstraintCurves, SmoothSurfacesHaveNoFeatureLinesAndLoopsComeFirst)
{
  EXPECT_EQ(ConstraintCurves(domainOf(icosphere(3)), 30.0 * Degree, {}).size(), 0);
  const SurfaceDomain cylinder = domainOf(openCylinder(48, 12));
  const ConstraintCurves curves(cylinder, 30.0 * Degree, {});
  ASSERT_EQ(curves.size(), 2);
  EXPECT_EQ(curves.numberOfBoundaryLoops(), 2);
  EXPECT_EQ(curves.numberOfFeatureLines(), 0);
  for (int l = 0; l < 2; ++l)
  {
    EXPECT_TRUE(curves.isBoundaryLoop(l));
    EXPECT_EQ(curves.vertices(l), cylinder.boundaryLoops()[l]);
    EXPECT_NEAR(curves.length(l), cylinder.boundaryLength(l), 1e-12);
  }
  // A plate folded along a line: one open line from boundary to boundary,
  // its ends fixed (where it meets the boundary).
  TriangleSurface folded = plate(6);
  for (Point3& p : folded.Points)
  {
    p.z() = p.x() > 0.5 ? p.x() - 0.5 : 0.0;
  }
  const SurfaceDomain fold = domainOf(folded);
  const ConstraintCurves foldCurves(fold, 30.0 * Degree, {});
  ASSERT_EQ(foldCurves.size(), 2);
  EXPECT_TRUE(foldCurves.isBoundaryLoop(0));
  EXPECT_FALSE(foldCurves.isClosed(1));
  EXPECT_EQ(foldCurves.numberOfSegments(1), 6);
  EXPECT_EQ(foldCurves.fixedVertices().size(), 2u);
  for (int v : foldCurves.fixedVertices())
  {
    EXPECT_EQ(fold.vertices()[v].x(), 0.5);
  }
}

TEST(ConstraintCurves, ShortLinesAreLeftOutOnlyWhenTheyEndInTheOpen)
{
  // The cube's edges (length 2) run between junctions: kept however short.
  EXPECT_EQ(ConstraintCurves(domainOf(cube(4)), 30.0 * Degree, {}, 3.0).size(), 12);
  // The capped cylinder's rims (length ~6.27) are closed: left out when short.
  const SurfaceDomain can = domainOf(cappedCylinder(48, 12));
  EXPECT_EQ(ConstraintCurves(can, 30.0 * Degree, {}, 6.0).size(), 2);
  const ConstraintCurves none(can, 30.0 * Degree, {}, 7.0);
  EXPECT_EQ(none.size(), 0);
  EXPECT_EQ(none.numberOfFeatureEdges(), 0);
  EXPECT_TRUE(none.fixedVertices().empty());
  // A fold across a plate (length 1) ends on the boundary: kept.
  TriangleSurface folded = plate(6);
  for (Point3& p : folded.Points)
  {
    p.z() = p.x() > 0.5 ? p.x() - 0.5 : 0.0;
  }
  EXPECT_EQ(ConstraintCurves(domainOf(folded), 30.0 * Degree, {}, 2.0).numberOfFeatureLines(), 1);
  // A crease that fades out: the plate folded along half of the line x = 0.5
  // (z rises with x - 0.5 only where y < 0.5), so the fold ends inside.
  TriangleSurface half = plate(6);
  for (Point3& p : half.Points)
  {
    p.z() = p.x() > 0.5 && p.y() < 0.5 ? (p.x() - 0.5) * (0.5 - p.y()) * 8.0 : 0.0;
  }
  const SurfaceDomain halfFold = domainOf(half);
  const ConstraintCurves all(halfFold, 20.0 * Degree, {});
  ASSERT_GT(all.numberOfFeatureLines(), 0);
  const ConstraintCurves kept(halfFold, 20.0 * Degree, {}, 5.0);
  EXPECT_LT(kept.numberOfFeatureEdges(), all.numberOfFeatureEdges());
  EXPECT_THROW(ConstraintCurves(can, 30.0 * Degree, {}, -1.0), InvalidArgumentError);
}
