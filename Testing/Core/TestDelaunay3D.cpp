// Delaunay3D: construction, the kept/repaired/rebuilt update paths (the
// result is checked with CGAL's full validity test after each), co-spherical
// grids, degenerate and bad inputs.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Delaunay/Delaunay3D.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using cvt::Delaunay3D;

namespace
{

Eigen::VectorXd randomSites(int n, std::uint64_t seed)
{
  cvt::RandomGenerator random(seed);
  Eigen::VectorXd x(3 * n);
  for (int i = 0; i < 3 * n; ++i)
  {
    x[i] = random.uniform();
  }
  return x;
}

Eigen::VectorXd gridSites(int k)
{
  Eigen::VectorXd x(3 * k * k * k);
  int i = 0;
  for (int a = 0; a < k; ++a)
  {
    for (int b = 0; b < k; ++b)
    {
      for (int c = 0; c < k; ++c, ++i)
      {
        x.segment<3>(3 * i) = Eigen::Vector3d(a + 0.5, b + 0.5, c + 0.5) / k;
      }
    }
  }
  return x;
}

// Every edge listed from both ends; each ring cell contains both ends.
void expectConsistentTopology(const Delaunay3D& dt)
{
  const auto& cells = dt.cells();
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index i = 0; i < dt.numberOfSites(); ++i)
  {
    for (int e = dt.edgeBegin(i); e < dt.edgeBegin(i + 1); ++e)
    {
      const int j = dt.edgeNeighbor(e);
      edges.insert({ static_cast<int>(i), j });
      for (int r = dt.ringBegin(e); r < dt.ringEnd(e); ++r)
      {
        const int c = dt.ringCells()[r];
        if (c >= 0)
        {
          const auto& v = cells[c];
          EXPECT_NE(std::find(v.begin(), v.end(), i), v.end());
          EXPECT_NE(std::find(v.begin(), v.end(), j), v.end());
        }
      }
      EXPECT_GE(dt.ringEnd(e) - dt.ringBegin(e), 3);
    }
  }
  for (const auto& [i, j] : edges)
  {
    EXPECT_TRUE(edges.count({ j, i })) << i << " " << j;
  }
}

} // namespace

TEST(Delaunay3D, BuildKeepRepairRebuild)
{
  Delaunay3D dt;
  Eigen::VectorXd x = randomSites(500, 1);
  EXPECT_EQ(dt.update(x), Delaunay3D::Update::Built);
  EXPECT_EQ(dt.dimension(), 3);
  EXPECT_TRUE(dt.isValid());
  expectConsistentTopology(dt);
  const auto cellCount = dt.cells().size();

  // The same sites: kept.
  EXPECT_EQ(dt.update(x), Delaunay3D::Update::Kept);
  EXPECT_EQ(dt.cells().size(), cellCount);

  // A tiny motion keeps the combinatorics.
  cvt::RandomGenerator random(2);
  Eigen::VectorXd y = x;
  for (Eigen::Index i = 0; i < y.size(); ++i)
  {
    y[i] += 1e-9 * (random.uniform() - 0.5);
  }
  EXPECT_EQ(dt.update(y), Delaunay3D::Update::Kept);
  EXPECT_TRUE(dt.isValid());

  // A few sites jump: repaired by re-insertion.
  Eigen::VectorXd z = y;
  for (int i : { 3, 77, 200 })
  {
    z.segment<3>(3 * i) = Eigen::Vector3d(random.uniform(), random.uniform(), random.uniform());
  }
  EXPECT_EQ(dt.update(z), Delaunay3D::Update::Repaired);
  EXPECT_TRUE(dt.isValid());
  expectConsistentTopology(dt);
  EXPECT_GE(dt.statistics().Moves, 3);

  // Everything moves a lot: rebuilt.
  EXPECT_EQ(dt.update(randomSites(500, 3)), Delaunay3D::Update::Built);
  EXPECT_TRUE(dt.isValid());

  // Moderate motion of all sites ends in a valid triangulation whichever
  // path it takes.
  Eigen::VectorXd w = randomSites(500, 3);
  for (int round = 0; round < 5; ++round)
  {
    for (Eigen::Index i = 0; i < w.size(); ++i)
    {
      w[i] += 0.003 * (random.uniform() - 0.5);
    }
    dt.update(w);
    EXPECT_TRUE(dt.isValid());
    expectConsistentTopology(dt);
  }
  EXPECT_EQ(dt.statistics().Builds + dt.statistics().Kept + dt.statistics().Repairs, 10);
}

TEST(Delaunay3D, CosphericalGrid)
{
  // A k^3 grid: the 8 corners of each cube are co-spherical.
  Delaunay3D dt;
  const Eigen::VectorXd x = gridSites(5);
  EXPECT_EQ(dt.update(x), Delaunay3D::Update::Built);
  EXPECT_TRUE(dt.isValid());
  expectConsistentTopology(dt);
  EXPECT_EQ(dt.update(x), Delaunay3D::Update::Kept);
  // Shifted and scaled grids keep the same triangulation.
  const Eigen::VectorXd y = 2.0 * x + Eigen::VectorXd::Constant(x.size(), 0.25);
  EXPECT_EQ(dt.update(y), Delaunay3D::Update::Kept);
  EXPECT_TRUE(dt.isValid());
}

TEST(Delaunay3D, DegenerateSites)
{
  Delaunay3D dt;
  Eigen::VectorXd planar(12);
  planar << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  dt.update(planar);
  EXPECT_EQ(dt.dimension(), 2);
  EXPECT_TRUE(dt.cells().empty());
  EXPECT_EQ(dt.edgeBegin(1) - dt.edgeBegin(0), 3);
  Eigen::VectorXd one(3);
  one << 0.5, 0.5, 0.5;
  dt.update(one);
  EXPECT_EQ(dt.dimension(), 0);
  EXPECT_EQ(dt.edgeBegin(1), dt.edgeBegin(0));
}

TEST(Delaunay3D, BadSites)
{
  Delaunay3D dt;
  Eigen::VectorXd x = randomSites(50, 5);
  x.segment<3>(3 * 20) = x.segment<3>(3 * 7);
  try
  {
    dt.update(x);
    ADD_FAILURE() << "duplicates accepted";
  }
  catch (const cvt::InvalidSitesError& e)
  {
    EXPECT_STREQ(e.what(), "sites 7 and 20 coincide");
  }
  // Recovers: the next update builds afresh.
  Eigen::VectorXd y = randomSites(50, 5);
  EXPECT_EQ(dt.update(y), Delaunay3D::Update::Built);
  // A site moved onto another while the triangulation is kept.
  Eigen::VectorXd z = y;
  z.segment<3>(3 * 3) = y.segment<3>(3 * 11);
  EXPECT_THROW(dt.update(z), cvt::InvalidSitesError);
  EXPECT_EQ(dt.update(y), Delaunay3D::Update::Built);
  EXPECT_TRUE(dt.isValid());

  Eigen::VectorXd nan = y;
  nan[5] = std::nan("");
  EXPECT_THROW(dt.update(nan), cvt::InvalidSitesError);
  EXPECT_THROW(dt.update(Eigen::VectorXd(4)), cvt::InvalidSitesError);
}
