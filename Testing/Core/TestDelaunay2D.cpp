// Delaunay2D: Voronoi cells from the CGAL triangulation, the flip repair
// against a rebuild from scratch, and bad sites.
#include "Delaunay/Delaunay2D.h"

#include "Common/Errors.h"
#include "Common/Random.h"
#include "Voronoi/LabeledPolygon2D.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using Eigen::Vector2d;

double polygonArea(const std::vector<Vector2d>& v)
{
  double a = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k)
  {
    const Vector2d& p = v[k];
    const Vector2d& q = v[(k + 1) % v.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * a;
}

Eigen::VectorXd randomSites(int n, std::uint64_t seed)
{
  cvt::RandomGenerator rng(seed);
  Eigen::VectorXd x(2 * n);
  for (int k = 0; k < 2 * n; ++k)
  {
    x[k] = rng.uniform();
  }
  return x;
}

const Vector2d unitLower(0, 0), unitUpper(1, 1);

// The part of a cell inside the unit square, where cells matter: the frame
// differs between triangulations, so cells reaching it differ far away.
double areaInUnitSquare(const std::vector<Vector2d>& cell)
{
  cvt::LabeledPolygon2D polygon, scratch;
  std::vector<double> side;
  polygon.Vertices = cell;
  polygon.Labels.assign(cell.size(), 0);
  const Vector2d corners[4] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
  for (int k = 0; k < 4; ++k)
  {
    cvt::clipByHalfPlane(polygon, corners[k], corners[(k + 1) % 4], -1, scratch, side);
  }
  return polygon.size() < 3 ? 0.0 : polygonArea(polygon.Vertices);
}

bool insideUnitSquare(const std::vector<Vector2d>& cell)
{
  for (const Vector2d& v : cell)
  {
    if (v.minCoeff() < 0.0 || v.maxCoeff() > 1.0)
    {
      return false;
    }
  }
  return true;
}
} // namespace

TEST(Delaunay2D, GridCellsAreSquaresDespiteCocircularSites)
{
  const int k = 6;
  Eigen::VectorXd x(2 * k * k);
  for (int r = 0; r < k; ++r)
  {
    for (int c = 0; c < k; ++c)
    {
      x[2 * (r * k + c)] = (c + 0.5) / k;
      x[2 * (r * k + c) + 1] = (r + 0.5) / k;
    }
  }
  cvt::Delaunay2D dt;
  dt.update(x, unitLower, unitUpper);
  std::vector<Vector2d> cell;
  std::vector<int> neighbours;
  for (int r = 1; r + 1 < k; ++r)
  {
    for (int c = 1; c + 1 < k; ++c)
    {
      const int i = r * k + c;
      dt.voronoiCell(i, cell, neighbours);
      EXPECT_NEAR(polygonArea(cell), 1.0 / (k * k), 1e-14) << "site " << i;
      // Four distinct neighbours across the square's sides.
      std::vector<int> sides;
      for (std::size_t e = 0; e < cell.size(); ++e)
      {
        if ((cell[e] - cell[(e + 1) % cell.size()]).norm() > 1e-12)
        {
          sides.push_back(neighbours[e]);
        }
      }
      std::sort(sides.begin(), sides.end());
      EXPECT_EQ(sides, (std::vector<int>{ i - k, i - 1, i + 1, i + k }));
    }
  }
}

TEST(Delaunay2D, RepairGivesTheSameCellsAsARebuild)
{
  const int n = 500;
  Eigen::VectorXd x = randomSites(n, 1);
  cvt::Delaunay2D kept;
  kept.update(x, unitLower, unitUpper);
  cvt::RandomGenerator rng(2);
  for (int step = 0; step < 20; ++step)
  {
    for (int k = 0; k < 2 * n; ++k)
    {
      x[k] += 2e-3 * (rng.uniform() - 0.5); // enough for flips, rarely an inversion
    }
    kept.update(x, unitLower, unitUpper);
    cvt::Delaunay2D fresh;
    fresh.update(x, unitLower, unitUpper);
    std::vector<Vector2d> a, b;
    std::vector<int> na, nb;
    for (int i = 0; i < n; ++i)
    {
      kept.voronoiCell(i, a, na);
      fresh.voronoiCell(i, b, nb);
      ASSERT_NEAR(areaInUnitSquare(a), areaInUnitSquare(b), 1e-12)
        << "step " << step << " site " << i;
      if (insideUnitSquare(b))
      {
        ASSERT_EQ(kept.neighbors(i), fresh.neighbors(i)) << "step " << step << " site " << i;
      }
    }
  }
  EXPECT_GT(kept.statistics().Repairs, 0);
  EXPECT_GT(kept.statistics().Flips, 0);
}

TEST(Delaunay2D, AFewLongMovesAreRelocatedNotRebuilt)
{
  const int n = 400;
  Eigen::VectorXd x = randomSites(n, 11);
  cvt::Delaunay2D kept;
  kept.update(x, unitLower, unitUpper);
  // Three sites jump across the square (their triangles invert); the others
  // move a little.
  cvt::RandomGenerator rng(12);
  for (int k = 0; k < 2 * n; ++k)
  {
    x[k] += 1e-4 * (rng.uniform() - 0.5);
  }
  for (int i : { 5, 77, 301 })
  {
    x[2 * i] = 1.0 - x[2 * i];
    x[2 * i + 1] = 1.0 - x[2 * i + 1];
  }
  kept.update(x, unitLower, unitUpper);
  EXPECT_EQ(kept.statistics().Rebuilds, 1);
  EXPECT_GE(kept.statistics().Relocations, 3);
  cvt::Delaunay2D fresh;
  fresh.update(x, unitLower, unitUpper);
  std::vector<Vector2d> a, b;
  std::vector<int> na, nb;
  for (int i = 0; i < n; ++i)
  {
    kept.voronoiCell(i, a, na);
    fresh.voronoiCell(i, b, nb);
    ASSERT_NEAR(areaInUnitSquare(a), areaInUnitSquare(b), 1e-12) << "site " << i;
  }
}

TEST(Delaunay2D, LargeMovesFallBackToRebuild)
{
  const int n = 200;
  cvt::Delaunay2D dt;
  dt.update(randomSites(n, 3), unitLower, unitUpper);
  dt.update(randomSites(n, 4), unitLower, unitUpper); // unrelated positions
  EXPECT_EQ(dt.statistics().Rebuilds, 2);
  std::vector<Vector2d> cell;
  std::vector<int> neighbours;
  double total = 0.0;
  for (int i = 0; i < n; ++i)
  {
    dt.voronoiCell(i, cell, neighbours);
    EXPECT_GT(polygonArea(cell), 0.0);
    total += polygonArea(cell);
  }
  EXPECT_GT(total, 1.0); // bounded cells covering at least the unit square
}

TEST(Delaunay2D, CollinearSitesHaveBoundedCells)
{
  Eigen::VectorXd x(2 * 5);
  for (int i = 0; i < 5; ++i)
  {
    x[2 * i] = 0.1 + 0.2 * i;
    x[2 * i + 1] = 0.5;
  }
  cvt::Delaunay2D dt;
  dt.update(x, unitLower, unitUpper);
  std::vector<Vector2d> cell;
  std::vector<int> neighbours;
  dt.voronoiCell(2, cell, neighbours);
  EXPECT_GT(polygonArea(cell), 0.0);
  EXPECT_EQ(dt.neighbors(2), (std::vector<int>{ 1, 3 }));
}

TEST(Delaunay2D, RejectsDuplicateAndNonFiniteSites)
{
  cvt::Delaunay2D dt;
  Eigen::VectorXd x = randomSites(10, 5);
  x[2 * 7] = x[2 * 3];
  x[2 * 7 + 1] = x[2 * 3 + 1];
  try
  {
    dt.update(x, unitLower, unitUpper);
    FAIL() << "duplicate sites accepted";
  }
  catch (const cvt::InvalidSitesError& e)
  {
    EXPECT_NE(std::string(e.what()).find("sites 3 and 7"), std::string::npos) << e.what();
  }
  x = randomSites(10, 5);
  x[5] = std::nan("");
  EXPECT_THROW(dt.update(x, unitLower, unitUpper), cvt::InvalidSitesError);
  // A duplicate created by moving a site onto another, after a good update.
  x = randomSites(10, 6);
  dt.update(x, unitLower, unitUpper);
  x[0] = x[2];
  x[1] = x[3];
  EXPECT_THROW(dt.update(x, unitLower, unitUpper), cvt::InvalidSitesError);
}
