// RestrictedVoronoiSurface: partition of the surface, agreement with a
// brute-force clipping by every site, gradient against finite differences,
// degenerate (co-spherical, coplanar) sites, determinism.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Integration/QuadratureRules.h"
#include "Sampling/SurfaceSites.h"
#include "Voronoi/RestrictedVoronoiSurface.h"

#include "SurfaceTestShapes.h"
#include "VolumeTestShapes.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

using namespace cvt;
using namespace cvt::testing;

namespace
{
struct Reference
{
  Eigen::VectorXd Masses, Moments, Energies;
};

// Cell i on triangle t clipped by the bisectors of *all* other sites, with
// rho = 1, integrated by the degree-5 rule (exact for the quadratic
// energy): an oracle independent of the Delaunay neighbours, the flood and
// the closed forms.
Reference bruteForce(const SurfaceDomain& domain, const Eigen::VectorXd& x)
{
  const Eigen::Index n = x.size() / 3;
  Reference r;
  r.Masses = Eigen::VectorXd::Zero(n);
  r.Moments = Eigen::VectorXd::Zero(3 * n);
  r.Energies = Eigen::VectorXd::Zero(n);
  for (std::size_t t = 0; t < domain.triangles().size(); ++t)
  {
    const Triangle& tri = domain.triangles()[t];
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const Eigen::Vector3d xi = x.segment<3>(3 * i);
      std::vector<Eigen::Vector3d> poly = { domain.vertices()[tri[0]], domain.vertices()[tri[1]],
        domain.vertices()[tri[2]] };
      for (Eigen::Index j = 0; j < n && !poly.empty(); ++j)
      {
        if (j == i)
        {
          continue;
        }
        const Eigen::Vector3d xj = x.segment<3>(3 * j);
        const auto side = [&](const Eigen::Vector3d& p) {
          return (p - xi).squaredNorm() - (p - xj).squaredNorm();
        };
        std::vector<Eigen::Vector3d> out;
        for (std::size_t k = 0; k < poly.size(); ++k)
        {
          const Eigen::Vector3d &p = poly[k], &q = poly[(k + 1) % poly.size()];
          const double sp = side(p), sq = side(q);
          if (sp <= 0)
          {
            out.push_back(p);
          }
          if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0))
          {
            out.push_back(p + sp / (sp - sq) * (q - p));
          }
        }
        poly = out.size() >= 3 ? out : std::vector<Eigen::Vector3d>();
      }
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      {
        const Eigen::Vector3d &a = poly[0], &b = poly[k], &c = poly[k + 1];
        const double area = 0.5 * (b - a).cross(c - a).norm();
        for (const TriangleQuadraturePoint& qp : triangleQuadrature7())
        {
          const Eigen::Vector3d p = qp.L0 * a + qp.L1 * b + qp.L2 * c;
          r.Masses[i] += area * qp.Weight;
          r.Moments.segment<3>(3 * i) += area * qp.Weight * p;
          r.Energies[i] += area * qp.Weight * (p - xi).squaredNorm();
        }
      }
    }
  }
  return r;
}

void expectPartition(const SurfaceDomain& domain, const Eigen::VectorXd& x, const Density& rho,
  double expectedMass, double tolerance)
{
  RestrictedVoronoiSurface rvd(domain, rho);
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), expectedMass, tolerance * expectedMass);
  EXPECT_NEAR(rvd.areas().sum(), domain.area(), tolerance * domain.area());
  EXPECT_EQ(rvd.statistics().IncompleteTriangles, 0);
  for (Eigen::Index i = 0; i < rvd.numberOfSites(); ++i)
  {
    ASSERT_GE(rvd.siteFaces()[i], 0) << "site " << i << " has no cell";
  }
}
} // namespace

TEST(RestrictedVoronoiSurface, PartitionOfTheBunny)
{
  const SurfaceDomain domain = domainOf(bunny());
  for (long long n : { 50LL, 1000LL, 5000LL })
  {
    const SurfaceSites sites = randomSurfaceSites(domain, Density(), n, 3);
    expectPartition(domain, sites.Positions, Density(), domain.area(), 1e-12);
  }
}

TEST(RestrictedVoronoiSurface, PartitionWithBoundaryAndDensity)
{
  const SurfaceDomain holes =
    domainOf(withHoles(icosphere(3), { { 1, 0, 0 }, { 0, 1, 1 }, { -1, -1, 0.2 } }, 0.5));
  ASSERT_EQ(holes.boundaryLoops().size(), 3u);
  const SurfaceSites sites = randomSurfaceSites(holes, Density(), 400, 11);
  expectPartition(holes, sites.Positions, Density(), holes.area(), 1e-12);

  // Piecewise-linear rho: the total mass is \sum_t A_t (mean of the corners).
  std::vector<double> values(holes.vertices().size());
  for (std::size_t v = 0; v < values.size(); ++v)
  {
    values[v] = 1.0 + 0.5 * holes.vertices()[v].x() + 0.25 * holes.vertices()[v].z() * holes.vertices()[v].z();
  }
  double mass = 0.0;
  for (std::size_t t = 0; t < holes.triangles().size(); ++t)
  {
    const Triangle& tri = holes.triangles()[t];
    mass += holes.areas()[t] * (values[tri[0]] + values[tri[1]] + values[tri[2]]) / 3.0;
  }
  const Density linear = Density::piecewiseLinear(values);
  expectPartition(holes, randomSurfaceSites(holes, linear, 300, 2).Positions, linear, mass, 1e-12);

  // A density function: the degree-5 rule is exact for a quadratic.
  const Density quadratic = Density::function([](const Eigen::Vector3d& p) { return 2.0 + p.y() * p.y(); });
  double exact = 0.0;
  for (std::size_t t = 0; t < holes.triangles().size(); ++t)
  {
    const Triangle& tri = holes.triangles()[t];
    for (const TriangleQuadraturePoint& qp : triangleQuadrature7())
    {
      const Point3 p = qp.L0 * holes.vertices()[tri[0]] + qp.L1 * holes.vertices()[tri[1]] +
        qp.L2 * holes.vertices()[tri[2]];
      exact += holes.areas()[t] * qp.Weight * (2.0 + p.y() * p.y());
    }
  }
  expectPartition(holes, randomSurfaceSites(holes, quadratic, 300, 5).Positions, quadratic, exact, 1e-12);
}

TEST(RestrictedVoronoiSurface, MatchesBruteForceClipping)
{
  const SurfaceDomain sphere = domainOf(icosphere(2));
  const SurfaceDomain planar = domainOf(plate(5, { 6, 18 }));
  for (const SurfaceDomain* domain : { &sphere, &planar })
  {
    for (long long n : { 1LL, 2LL, 3LL, 40LL })
    {
      // Random points of the bounding box, projected on the surface.
      RandomGenerator random(100 + n);
      Eigen::VectorXd points(3 * n);
      for (Eigen::Index k = 0; k < 3 * n; ++k)
      {
        points[k] = random.uniform(domain->lowerCorner()[k % 3] - 0.1, domain->upperCorner()[k % 3] + 0.1);
      }
      const Eigen::VectorXd x = projectedSurfaceSites(*domain, points).Positions;
      RestrictedVoronoiSurface rvd(*domain, Density());
      rvd.compute(x);
      const Reference ref = bruteForce(*domain, x);
      for (Eigen::Index i = 0; i < n; ++i)
      {
        EXPECT_NEAR(rvd.masses()[i], ref.Masses[i], 1e-12 * domain->area()) << "n " << n << " site " << i;
        EXPECT_NEAR(rvd.energies()[i], ref.Energies[i], 1e-12 * domain->area()) << "site " << i;
        if (ref.Masses[i] > 0)
        {
          EXPECT_LT((rvd.centroids().segment<3>(3 * i) - ref.Moments.segment<3>(3 * i) / ref.Masses[i]).norm(), 1e-10);
        }
      }
    }
  }
}

TEST(RestrictedVoronoiSurface, CoarseTrianglesKeepTheListsLocal)
{
  // Far more sites than triangles (CAD-like meshes): each of the cube's
  // 12 triangles holds hundreds of cells. A list found short must grow to
  // what the cell needs, not to the size of the triangle, which lists a
  // good part of all sites for every site (quadratic memory and time).
  const SurfaceDomain domain = domainOf(boxSurface(Point3(0, 0, 0), Point3(1, 1, 1)));
  const long long n = 3000;
  Eigen::VectorXd x = randomSurfaceSites(domain, Density(), n, 0).Positions;
  RestrictedVoronoiSurface rvd(domain, Density());
  for (int step = 0; step < 3; ++step)
  {
    rvd.compute(x);
    EXPECT_NEAR(rvd.masses().sum(), domain.area(), 1e-12 * domain.area());
    EXPECT_EQ(rvd.statistics().IncompleteTriangles, 0);
    // A random site's cell needs the sites within about 3 cell sizes:
    // some 30 of them; a list the size of a face would hold 250.
    EXPECT_LT(rvd.statistics().ListEntries, 40 * n) << "step " << step;
    for (Eigen::Index k = 0; k < x.size(); ++k)
    {
      x[k] += 1e-4 * std::sin(0.37 * static_cast<double>(k) + step);
    }
    x = projectedSurfaceSites(domain, x).Positions;
  }
  // The same cells as clipping by every site.
  rvd.compute(x);
  const Reference ref = bruteForce(domain, x);
  EXPECT_LT((rvd.masses() - ref.Masses).lpNorm<Eigen::Infinity>(), 1e-12 * domain.area());
  EXPECT_LT((rvd.energies() - ref.Energies).lpNorm<Eigen::Infinity>(), 1e-12 * domain.area());
}

TEST(RestrictedVoronoiSurface, SitesAtMeshVerticesAreCoSpherical)
{
  // Every site on one sphere, many of them co-circular on the surface and
  // at equal distances: ties everywhere; the diagram must still partition
  // the surface and agree with brute force.
  const SurfaceDomain domain = domainOf(icosphere(2));
  const Eigen::VectorXd x = vertexSurfaceSites(domain).Positions;
  RestrictedVoronoiSurface rvd(domain, Density());
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), domain.area(), 1e-12 * domain.area());
  const Reference ref = bruteForce(domain, x);
  EXPECT_LT((rvd.masses() - ref.Masses).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((rvd.energies() - ref.Energies).lpNorm<Eigen::Infinity>(), 1e-12);
  // Sites are on mesh vertices: their face is one of the vertex's triangles.
  for (Eigen::Index i = 0; i < rvd.numberOfSites(); ++i)
  {
    const Triangle& t = domain.triangles()[rvd.siteFaces()[i]];
    EXPECT_TRUE(t[0] == i || t[1] == i || t[2] == i);
  }
}

TEST(RestrictedVoronoiSurface, GradientMatchesFiniteDifferences)
{
  const SurfaceDomain domain = domainOf(bunny());
  const Eigen::VectorXd x = randomSurfaceSites(domain, Density(), 300, 17).Positions;
  RestrictedVoronoiSurface rvd(domain, Density());
  rvd.compute(x);
  Eigen::VectorXd g;
  rvd.gradient(g);
  RandomGenerator random(5);
  const double h = 1e-6 * domain.diagonal();
  for (int trial = 0; trial < 5; ++trial)
  {
    Eigen::VectorXd d(x.size());
    for (Eigen::Index k = 0; k < d.size(); ++k)
    {
      d[k] = random.uniform(-1, 1);
    }
    d.normalize();
    rvd.compute(x + h * d);
    const double fp = rvd.energy();
    rvd.compute(x - h * d);
    const double fm = rvd.energy();
    const double numeric = (fp - fm) / (2 * h);
    EXPECT_NEAR(numeric, g.dot(d), 1e-6 * g.norm()) << "trial " << trial;
  }
}

TEST(RestrictedVoronoiSurface, DeterministicAcrossThreadCounts)
{
  const SurfaceDomain domain = domainOf(bunny());
  const Eigen::VectorXd x = randomSurfaceSites(domain, Density(), 2000, 1).Positions;
  Eigen::VectorXd masses[2], centroids[2];
  double energy[2];
  for (int run = 0; run < 2; ++run)
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, run == 0 ? 1 : 2);
    RestrictedVoronoiSurface rvd(domain, Density());
    rvd.compute(x);
    masses[run] = rvd.masses();
    centroids[run] = rvd.centroids();
    energy[run] = rvd.energy();
  }
  EXPECT_EQ(energy[0], energy[1]);
  EXPECT_TRUE((masses[0].array() == masses[1].array()).all());
  EXPECT_TRUE((centroids[0].array() == centroids[1].array()).all());
}

TEST(RestrictedVoronoiSurface, ResultsDoNotDependOnTheHistory)
{
  // Kept neighbour lists and walk hints from other sites must not change
  // the diagram of the current sites.
  const SurfaceDomain domain = domainOf(bunny());
  const Eigen::VectorXd x = randomSurfaceSites(domain, Density(), 1500, 1).Positions;
  const Eigen::VectorXd y = randomSurfaceSites(domain, Density(), 1500, 2).Positions;
  Eigen::VectorXd near = x;
  for (Eigen::Index k = 0; k < near.size(); ++k)
  {
    near[k] += 1e-3 * std::sin(0.37 * static_cast<double>(k));
  }
  RestrictedVoronoiSurface fresh(domain, Density());
  fresh.compute(x);
  for (const Eigen::VectorXd* before : { &y, static_cast<const Eigen::VectorXd*>(&near) })
  {
    RestrictedVoronoiSurface reused(domain, Density());
    reused.compute(*before);
    reused.compute(x);
    EXPECT_EQ(reused.energy(), fresh.energy());
    EXPECT_TRUE((reused.masses().array() == fresh.masses().array()).all());
    EXPECT_TRUE((reused.centroids().array() == fresh.centroids().array()).all());
  }
}

TEST(RestrictedVoronoiSurface, CoincidentTrialKeepsTheLists)
{
  // A trial the optimizer rejects (two sites projected on one point, as
  // sites crowded on a tiny boundary loop are) throws, but the next
  // evaluation near the last good sites reuses the lists: no fresh start
  // (which cost a first evaluation each time), and the same diagram.
  const SurfaceDomain domain = domainOf(bunny());
  Eigen::VectorXd x = randomSurfaceSites(domain, Density(), 1500, 1).Positions;
  x.segment<3>(3 * 41) = x.segment<3>(3 * 40) + Eigen::Vector3d(1e-3, 0.0, 0.0); // a close pair
  Eigen::VectorXd near = x;
  for (Eigen::Index k = 0; k < near.size(); ++k)
  {
    near[k] += 1e-4 * std::sin(0.37 * static_cast<double>(k));
  }
  RestrictedVoronoiSurface rvd(domain, Density());
  rvd.compute(x);
  Eigen::VectorXd twice = near;
  twice.segment<3>(3 * 41) = twice.segment<3>(3 * 40);
  EXPECT_THROW(rvd.compute(twice), InvalidSitesError);
  rvd.compute(near);
  // The same work as without the failed trial.
  RestrictedVoronoiSurface direct(domain, Density());
  direct.compute(x);
  direct.compute(near);
  EXPECT_EQ(rvd.statistics().ListsBuilt, direct.statistics().ListsBuilt);
  EXPECT_EQ(rvd.statistics().ListRebuilds, direct.statistics().ListRebuilds);
  EXPECT_EQ(rvd.statistics().ShortListPasses, direct.statistics().ShortListPasses);
  RestrictedVoronoiSurface fresh(domain, Density());
  fresh.compute(near);
  EXPECT_EQ(rvd.energy(), fresh.energy());
  EXPECT_TRUE((rvd.masses().array() == fresh.masses().array()).all());
  EXPECT_TRUE((rvd.centroids().array() == fresh.centroids().array()).all());
  Eigen::VectorXd g, h;
  rvd.gradient(g);
  fresh.gradient(h);
  EXPECT_TRUE((g.array() == h.array()).all());
}

TEST(RestrictedVoronoiSurface, SingleSiteOnAPlate)
{
  // One site at the centre of the unit square: F = \int |x - c|^2 = 1/6.
  const SurfaceDomain domain = domainOf(plate(4));
  RestrictedVoronoiSurface rvd(domain, Density());
  rvd.compute(Eigen::Vector3d(0.5, 0.5, 0.0));
  EXPECT_NEAR(rvd.energy(), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(rvd.masses()[0], 1.0, 1e-15);
  // Two sites split it in halves.
  Eigen::VectorXd two(6);
  two << 0.25, 0.5, 0.0, 0.75, 0.5, 0.0;
  rvd.compute(two);
  EXPECT_NEAR(rvd.masses()[0], 0.5, 1e-15);
  EXPECT_NEAR(rvd.energy(), 2.0 * (1.0 / 96.0 + 1.0 / 24.0), 1e-15);
}

TEST(RestrictedVoronoiSurface, BadSites)
{
  const SurfaceDomain domain = domainOf(icosphere(1));
  RestrictedVoronoiSurface rvd(domain, Density());
  EXPECT_THROW(rvd.compute(Eigen::VectorXd()), InvalidSitesError);
  EXPECT_THROW(rvd.compute(Eigen::VectorXd::Zero(4)), InvalidSitesError);
  Eigen::VectorXd nan = vertexSurfaceSites(domain).Positions;
  nan[7] = std::nan("");
  EXPECT_THROW(rvd.compute(nan), InvalidSitesError);
  Eigen::VectorXd twice = vertexSurfaceSites(domain).Positions;
  twice.segment<3>(9) = twice.segment<3>(30);
  EXPECT_THROW(rvd.compute(twice), InvalidSitesError);
  // And it recovers.
  rvd.compute(vertexSurfaceSites(domain).Positions);
  EXPECT_NEAR(rvd.masses().sum(), domain.area(), 1e-12);
}
