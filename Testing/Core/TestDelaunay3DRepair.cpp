// Delaunay3D's repair path against a from-scratch triangulation: after
// every update (kept, repaired or rebuilt) of randomly moving sites, the
// cells and every site's star (neighbours, and the ring of cells around
// each edge, named by their sites) must be those of a new Delaunay3D of the
// same sites — the repair re-walks only the stars of the sites it touched.
// For a co-spherical grid the Delaunay triangulation is not unique, so
// there the restricted Voronoi diagram (unique) is compared instead; for
// generic sites the diagram updated along the path is bit for bit a fresh one.
#include "Common/Random.h"
#include "Delaunay/Delaunay3D.h"
#include "Domain/PolyhedronDomain.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <vector>

using cvt::Delaunay3D;

namespace
{

using Quadruple = std::array<int, 4>;

Quadruple sorted(Quadruple q)
{
  std::sort(q.begin(), q.end());
  return q;
}

// The finite cells as sorted site quadruples.
std::set<Quadruple> cellSet(const Delaunay3D& dt)
{
  std::set<Quadruple> cells;
  for (const Quadruple& c : dt.cells())
  {
    if (c[0] >= 0)
    {
      EXPECT_TRUE(cells.insert(sorted(c)).second);
    }
  }
  return cells;
}

// One site's star with the ring cells named by their sorted sites
// (infinite cells as {-1, -1, -1, -1}).
std::vector<std::pair<int, std::vector<Quadruple>>> namedStar(const Delaunay3D& dt, int i)
{
  const Delaunay3D::SiteStar& star = dt.star(i);
  std::vector<std::pair<int, std::vector<Quadruple>>> result;
  for (std::size_t e = 0; e < star.Neighbors.size(); ++e)
  {
    std::vector<Quadruple> ring;
    for (int r = star.RingOffsets[e]; r < star.RingOffsets[e + 1]; ++r)
    {
      const int c = star.RingCells[r];
      ring.push_back(c < 0 ? Quadruple{ -1, -1, -1, -1 } : sorted(dt.cells()[c]));
    }
    result.emplace_back(star.Neighbors[e], ring);
  }
  return result;
}

void expectSameTopology(const Delaunay3D& kept, const Eigen::VectorXd& sites)
{
  Delaunay3D fresh;
  fresh.update(sites);
  ASSERT_EQ(kept.numberOfSites(), fresh.numberOfSites());
  const std::set<Quadruple> a = cellSet(kept), b = cellSet(fresh);
  std::vector<Quadruple> onlyOne;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(onlyOne));
  EXPECT_EQ(onlyOne.size(), 0u);
  int differing = 0;
  for (int i = 0; i < static_cast<int>(sites.size() / 3); ++i)
  {
    differing += namedStar(kept, i) != namedStar(fresh, i);
  }
  EXPECT_EQ(differing, 0);
  // The flat copy lists the same stars.
  for (int i = 0; i < static_cast<int>(sites.size() / 3); ++i)
  {
    const Delaunay3D::SiteStar& star = kept.star(i);
    ASSERT_EQ(kept.edgeBegin(i + 1) - kept.edgeBegin(i), static_cast<int>(star.Neighbors.size()));
    for (std::size_t k = 0; k < star.Neighbors.size(); ++k)
    {
      const int e = kept.edgeBegin(i) + static_cast<int>(k);
      EXPECT_EQ(kept.edgeNeighbor(e), star.Neighbors[k]);
      EXPECT_EQ(std::vector<int>(kept.ringCells().begin() + kept.ringBegin(e),
                  kept.ringCells().begin() + kept.ringEnd(e)),
        std::vector<int>(star.RingCells.begin() + star.RingOffsets[k],
          star.RingCells.begin() + star.RingOffsets[k + 1]));
    }
  }
}

} // namespace

TEST(Delaunay3DRepair, RandomMovesMatchAFreshTriangulation)
{
  cvt::RandomGenerator random(11);
  const int n = 400;
  Eigen::VectorXd x(3 * n);
  for (Eigen::Index i = 0; i < x.size(); ++i)
  {
    x[i] = random.uniform();
  }
  // A quarter of the sites in a thin layer at the bottom: a nearly flat
  // part of the hull with many vertices, whose convexity the moves change.
  for (int i = 0; i < n / 4; ++i)
  {
    x[3 * i + 2] = 1e-3 * random.uniform();
  }
  Delaunay3D dt;
  // Repairs of up to 20 blamed sites (n / 20; the default limit is lower
  // now, n / 128 but at least 8), so that large repairs are exercised.
  dt.setRepairLimit(20);
  dt.update(x);
  for (int step = 0; step < 60; ++step)
  {
    // Mostly every site jitters a little (small steps of an optimizer),
    // sometimes a few sites jump (some to the hull).
    if (step % 4 != 3)
    {
      const double size = step % 2 == 0 ? 1e-3 : 3e-3;
      for (Eigen::Index i = 0; i < x.size(); ++i)
      {
        x[i] += (i < 3 * n / 4 && i % 3 == 2 ? 0.5 : 1.0) * size * (random.uniform() - 0.5);
      }
    }
    else
    {
      for (int k = 0; k < 1 + step % 5; ++k)
      {
        const int i = static_cast<int>(random.uniform() * n);
        x.segment<3>(3 * i) =
          Eigen::Vector3d(random.uniform(), random.uniform(), random.uniform(-0.2, 1.2));
      }
    }
    dt.update(x);
    ASSERT_TRUE(dt.isValid()) << "step " << step;
    expectSameTopology(dt, x);
    if (::testing::Test::HasFailure())
    {
      FAIL() << "step " << step;
    }
  }
  // The repair path was taken (and the others).
  EXPECT_GE(dt.statistics().Repairs, 15);
  EXPECT_GE(dt.statistics().Moves, 100);
}

TEST(Delaunay3DRepair, CosphericalGridRepairedGivesTheSameVoronoiDiagram)
{
  // A 6^3 grid (8 co-spherical sites around every grid cube): a few sites
  // jump, then a few move slightly; the others stay co-spherical.
  const int k = 6, n = k * k * k;
  Eigen::VectorXd x(3 * n);
  for (int i = 0; i < n; ++i)
  {
    x.segment<3>(3 * i) = Eigen::Vector3d(i % k + 0.5, (i / k) % k + 0.5, i / (k * k) + 0.5) / k;
  }
  const cvt::testing::Surface box =
    cvt::testing::boxSurface(cvt::Point3::Zero(), cvt::Point3::Ones());
  const cvt::PolyhedronDomain cube = cvt::PolyhedronDomain::fromSurface(box.Points, box.Triangles);
  cvt::RestrictedVoronoi3D kept(cube, cvt::Density());
  kept.setNeighborClipping(false); // the triangulation's path
  kept.compute(x);
  cvt::RandomGenerator random(5);
  long long repairs = 0;
  for (int step = 0; step < 6; ++step)
  {
    for (int m = 0; m < 3; ++m)
    {
      const int i = static_cast<int>(random.uniform() * n);
      const double size = step % 2 == 0 ? 0.3 / k : 0.02 / k;
      for (int c = 0; c < 3; ++c)
      {
        x[3 * i + c] = std::clamp(x[3 * i + c] + size * (random.uniform() - 0.5), 0.01, 0.99);
      }
    }
    kept.compute(x);
    cvt::RestrictedVoronoi3D fresh(cube, cvt::Density());
    fresh.setNeighborClipping(false); // the triangulation's path
    fresh.compute(x);
    repairs = kept.statistics().Repairs;
    EXPECT_NEAR(kept.masses().sum(), 1.0, 1e-13);
    for (int i = 0; i < n; ++i)
    {
      EXPECT_NEAR(kept.masses()[i], fresh.masses()[i], 1e-15) << "site " << i;
      EXPECT_NEAR(kept.energies()[i], fresh.energies()[i], 1e-16) << "site " << i;
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_NEAR(kept.centroids()[3 * i + c], fresh.centroids()[3 * i + c], 1e-13);
      }
    }
  }
  EXPECT_GE(repairs, 4);
}

TEST(Delaunay3DRepair, KeptDiagramEqualsAFreshOneBitForBit)
{
  // Cells are read in a canonical order and rings start canonically, so a
  // diagram updated along a path (kept, repaired, rebuilt) is bit for bit
  // the diagram computed afresh for the same (generic) sites.
  const cvt::testing::Surface box =
    cvt::testing::boxSurface(cvt::Point3::Zero(), cvt::Point3::Ones());
  const cvt::PolyhedronDomain cube = cvt::PolyhedronDomain::fromSurface(box.Points, box.Triangles);
  cvt::RandomGenerator random(3);
  Eigen::VectorXd x(3 * 300);
  for (Eigen::Index i = 0; i < x.size(); ++i)
  {
    x[i] = random.uniform();
  }
  cvt::RestrictedVoronoi3D kept(cube, cvt::Density());
  kept.setNeighborClipping(false); // the triangulation's path
  kept.compute(x);
  for (int step = 0; step < 24; ++step)
  {
    x += (step % 3 == 0 ? 0.3 : 1e-3) * (kept.centroids() - x);
    kept.compute(x);
    cvt::RestrictedVoronoi3D fresh(cube, cvt::Density());
    fresh.setNeighborClipping(false); // the triangulation's path
    fresh.compute(x);
    ASSERT_EQ(kept.energy(), fresh.energy()) << "step " << step;
    ASSERT_EQ(kept.centroids(), fresh.centroids()) << "step " << step;
  }
  EXPECT_GE(kept.statistics().Repairs, 4);
  EXPECT_GE(kept.statistics().Kept + kept.statistics().Repairs, 12);
}

TEST(Delaunay3DRepair, CosphericalSitesMovedBackAndForth)
{
  // Six sites, two triangles of a right prism: every five of them are
  // co-spherical. Moving one by +-1e-6 at a time on the same object used to
  // crash in CGAL's vertex removal: the kept triangulation was Delaunay
  // with co-spherical facets accepted either way, but not in the sense of
  // CGAL's symbolic perturbation, which its removal relies on.
  Eigen::VectorXd x(18);
  x << 0.5, 0.5, 0.25, 1.5, 0.5, 0.25, 0.5, 1.5, 0.25, 0.5, 0.5, 0.75, 1.5, 0.5, 0.75, 0.5, 1.5, 0.75;
  cvt::Delaunay3D delaunay;
  delaunay.update(x);
  for (int site = 0; site < 6; ++site)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      for (const double step : { 1e-6, -1e-6 })
      {
        Eigen::VectorXd y = x;
        y[3 * site + axis] += step;
        delaunay.update(y);
        ASSERT_TRUE(delaunay.isValid()) << "site " << site << " axis " << axis << " step " << step;
      }
    }
  }
}
