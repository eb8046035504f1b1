// The even-odd reading of loops that cross, share edges or touch edges
// (EvenOddBoundary, PolygonDomain::LoopReading::EvenOdd), against areas
// by inclusion-exclusion and points known inside or outside.
#include "Common/Errors.h"
#include "Domain/EvenOddBoundary.h"
#include "Domain/PolygonDomain.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Sampling/RandomSites.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using cvt::InvalidDomainError;
using cvt::Point2;
using cvt::PolygonDomain;
using cvt::PolygonLoop;

namespace
{

PolygonLoop rectangle(double x0, double y0, double x1, double y1)
{
  return { { x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 } };
}

PolygonLoop reversed(PolygonLoop loop)
{
  std::reverse(loop.begin(), loop.end());
  return loop;
}

PolygonDomain evenOdd(const std::vector<PolygonLoop>& loops)
{
  return PolygonDomain(loops, PolygonDomain::LoopReading::EvenOdd);
}

// Strict reading refuses, the even-odd one explains itself.
void expectRefusedThenRepaired(const std::vector<PolygonLoop>& loops, const PolygonDomain& domain)
{
  EXPECT_THROW(PolygonDomain{ loops }, InvalidDomainError);
  EXPECT_NE(domain.repairReport().find("even-odd"), std::string::npos) << domain.repairReport();
}

} // namespace

TEST(EvenOddBoundary, BowTieIsTwoTrianglesMeetingAtTheCrossing)
{
  // (0,0) -> (2,2) -> (2,0) -> (0,2): the diagonals cross at (1,1).
  const std::vector<PolygonLoop> loops = { { { 0, 0 }, { 2, 2 }, { 2, 0 }, { 0, 2 } } };
  const cvt::EvenOddBoundary boundary = cvt::evenOddBoundary(loops);
  EXPECT_EQ(boundary.CrossingVertices, 1);
  EXPECT_EQ(boundary.CancelledEdges, 0);

  const PolygonDomain domain = evenOdd(loops);
  expectRefusedThenRepaired(loops, domain);
  EXPECT_NEAR(domain.area(), 2.0, 1e-15);
  EXPECT_TRUE(domain.contains(Point2(1.6, 1.0)));
  EXPECT_TRUE(domain.contains(Point2(0.4, 1.0)));
  EXPECT_FALSE(domain.contains(Point2(1.0, 1.6)));
  EXPECT_FALSE(domain.contains(Point2(1.0, 0.4)));
  // The given vertices keep their sources; the crossing has none.
  const auto& vertices = domain.triangulationVertices();
  const auto& sources = domain.triangulationVertexSources();
  ASSERT_EQ(vertices.size(), 5u);
  for (std::size_t v = 0; v < vertices.size(); ++v)
  {
    if (vertices[v] == Point2(1.0, 1.0))
    {
      EXPECT_EQ(sources[v].Loop, -1);
    }
    else
    {
      ASSERT_EQ(sources[v].Loop, 0);
      EXPECT_EQ(loops[0][sources[v].Vertex], vertices[v]);
    }
  }
}

TEST(EvenOddBoundary, OverlappingSquaresGiveTheirSymmetricDifference)
{
  // |A| + |B| - 2 |A n B| = 4 + 4 - 2, whatever the orientations.
  for (bool flip : { false, true })
  {
    const std::vector<PolygonLoop> loops = { rectangle(0, 0, 2, 2),
      flip ? reversed(rectangle(1, 1, 3, 3)) : rectangle(1, 1, 3, 3) };
    const PolygonDomain domain = evenOdd(loops);
    expectRefusedThenRepaired(loops, domain);
    EXPECT_NEAR(domain.area(), 6.0, 1e-14);
    EXPECT_FALSE(domain.contains(Point2(1.5, 1.5)));
    EXPECT_TRUE(domain.contains(Point2(0.5, 0.5)));
    EXPECT_TRUE(domain.contains(Point2(2.5, 2.5)));
    EXPECT_EQ(cvt::evenOddBoundary(loops).CrossingVertices, 2);
  }
}

TEST(EvenOddBoundary, IslandsSharingAnEdgeAreOneRegion)
{
  // Rounded coordinates make two islands share a stretch of coast; in
  // either orientation the shared edge is covered twice and bounds nothing.
  for (bool flip : { false, true })
  {
    const std::vector<PolygonLoop> loops = { rectangle(0, 0, 1, 1),
      flip ? reversed(rectangle(1, 0, 2, 1)) : rectangle(1, 0, 2, 1) };
    const cvt::EvenOddBoundary boundary = cvt::evenOddBoundary(loops);
    EXPECT_EQ(boundary.CancelledEdges, 1);
    EXPECT_EQ(boundary.CrossingVertices, 0);
    ASSERT_EQ(boundary.Loops.size(), 1u);
    EXPECT_EQ(boundary.Loops[0].size(), 6u); // the shared edge's ends stay as vertices

    const PolygonDomain domain = evenOdd(loops);
    expectRefusedThenRepaired(loops, domain);
    EXPECT_NEAR(domain.area(), 2.0, 1e-15);
    EXPECT_EQ(domain.loops().size(), 1u);
    EXPECT_TRUE(domain.contains(Point2(1.0, 0.5)));
  }
}

TEST(EvenOddBoundary, AVertexOnAnotherLoopsEdgeSplitsIt)
{
  // The small square's left edge lies inside the big square's right edge.
  const std::vector<PolygonLoop> loops = { rectangle(0, 0, 2, 2), rectangle(2, 0.5, 3, 1.5) };
  const PolygonDomain domain = evenOdd(loops);
  expectRefusedThenRepaired(loops, domain);
  EXPECT_NEAR(domain.area(), 5.0, 1e-15);
  EXPECT_EQ(domain.loops().size(), 1u);
  EXPECT_EQ(cvt::evenOddBoundary(loops).CancelledEdges, 1);
}

TEST(EvenOddBoundary, ALoopFillingAnothersNotchSharesTwoEdges)
{
  // A 2x2 square notched up to (1,1) from its bottom edge, and the notch
  // given as a second loop: both notch edges are covered twice.
  const std::vector<PolygonLoop> loops = { { { 0, 0 }, { 1, 1 }, { 2, 0 }, { 2, 2 }, { 0, 2 } },
    { { 0, 0 }, { 2, 0 }, { 1, 1 } } };
  const PolygonDomain domain = evenOdd(loops);
  expectRefusedThenRepaired(loops, domain);
  EXPECT_NEAR(domain.area(), 4.0, 1e-15);
  EXPECT_EQ(cvt::evenOddBoundary(loops).CancelledEdges, 2);
  EXPECT_TRUE(domain.contains(Point2(1.0, 0.5)));
}

TEST(EvenOddBoundary, LoopsCrossingAtASharedVertex)
{
  // A passes (0,0) from west to east, B from south to north: their edges
  // alternate around the shared vertex. B's right edge also crosses A's
  // bottom edge at (0.5, 0). Region: A xor B, 2 + 0.75 - 2 * 0.25.
  const std::vector<PolygonLoop> loops = { { { -1, 0 }, { 0, 0 }, { 1, 0 }, { 1, 1 }, { -1, 1 } },
    { { 0, -1 }, { 0.5, -1 }, { 0.5, 0.5 }, { 0, 0.5 }, { 0, 0 } } };
  const PolygonDomain domain = evenOdd(loops);
  expectRefusedThenRepaired(loops, domain);
  EXPECT_NEAR(domain.area(), 2.25, 1e-15);
  EXPECT_EQ(cvt::evenOddBoundary(loops).CrossingVertices, 1);
  EXPECT_FALSE(domain.contains(Point2(0.25, 0.25)));
  EXPECT_TRUE(domain.contains(Point2(-0.25, 0.25)));
  EXPECT_TRUE(domain.contains(Point2(0.25, -0.25)));
  EXPECT_FALSE(domain.contains(Point2(-0.25, -0.25)));
}

TEST(EvenOddBoundary, ValidLoopsReadTheSameEitherWay)
{
  const std::vector<PolygonLoop> loops = { rectangle(0, 0, 4, 4), rectangle(1, 1, 2, 2),
    rectangle(2, 2, 3, 3) }; // two holes touching at (2,2)
  const PolygonDomain strict(loops);
  const PolygonDomain read = evenOdd(loops);
  EXPECT_TRUE(read.repairReport().empty());
  EXPECT_EQ(read.area(), strict.area());
  ASSERT_EQ(read.loops().size(), strict.loops().size());
  for (std::size_t l = 0; l < read.loops().size(); ++l)
  {
    EXPECT_EQ(read.loops()[l], strict.loops()[l]);
  }
  EXPECT_EQ(read.triangulationVertices(), strict.triangulationVertices());
}

TEST(EvenOddBoundary, BadInputIsStillRefusedByName)
{
  // A triangle given twice covers everything twice: the region is empty.
  const PolygonLoop triangle = { { 0, 0 }, { 1, 0 }, { 0, 1 } };
  try
  {
    evenOdd({ triangle, triangle });
    FAIL() << "a doubly covered triangle was accepted";
  }
  catch (const InvalidDomainError& e)
  {
    EXPECT_NE(std::string(e.what()).find("even-odd region is empty"), std::string::npos) << e.what();
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(evenOdd({ { { 0, 0 }, { 1, 0 }, { nan, 1 } } }), InvalidDomainError);
  EXPECT_THROW(evenOdd({}), InvalidDomainError);
  EXPECT_THROW(evenOdd({ { { 0, 0 }, { 1, 1 }, { 2, 2 } } }), InvalidDomainError); // collinear
}

TEST(EvenOddBoundary, CVTConvergesOnARepairedBowTie)
{
  const std::vector<PolygonLoop> loops = { { { 0, 0 }, { 2, 2 }, { 2, 0 }, { 0, 2 } } };
  const PolygonDomain domain = evenOdd(loops);
  Eigen::VectorXd x = cvt::randomSites(domain, cvt::Density(), 30, 1);
  cvt::PlanarCVTObjective objective(domain, cvt::Density(), 30);
  cvt::LBFGSOptimizer optimizer(7);
  optimizer.setGradientTolerance(1e-9);
  const cvt::OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, cvt::StopReason::GradientTolerance) << result.Message;
  for (Eigen::Index i = 0; i < 30; ++i)
  {
    EXPECT_TRUE(domain.contains(Point2(x[2 * i], x[2 * i + 1])));
  }
}
