// The nearest-neighbour clipping path of the 3D diagram against independent
// oracles: ConvexCell against ConvexPolytope (the primal clipper) and exact
// volumes of degenerate cuts; ClippedVoronoi3D against the Delaunay path
// (CGAL triangulation, exact predicates) for random sites, sites outside the
// domain, a non-box convex domain with a density function, few and flat
// site sets; the exact CVT of a k^3 grid (co-spherical: every cut passes
// through vertices); determinism across thread counts and SIMD kernels;
// bad inputs; and RestrictedVoronoi3D's choice between the two paths (when
// it clips, when it keeps the triangulation).
#include "Common/Errors.h"
#include "Sampling/RandomSitesInVolume.h"
#include "Voronoi/ClippedVoronoi3D.h"
#include "Voronoi/ConvexCell.h"
#include "Voronoi/ConvexCellKernels.h"
#include "Voronoi/ConvexPolytope.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <random>
#include <string>

using cvt::ClippedVoronoi3D;
using cvt::ConvexCell;
using cvt::Density;
using cvt::Point3;
using cvt::PolyhedronDomain;
using cvt::RestrictedVoronoi3D;
using namespace cvt::testing;

namespace
{

// The octahedron |x| + |y| + |z| <= 1: eight planes, none of them the box's.
PolyhedronDomain octahedron()
{
  const std::vector<Point3> p = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 },
    { 0, 0, 1 }, { 0, 0, -1 } };
  const std::vector<cvt::Triangle> t = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 },
    { 2, 0, 5 }, { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  return PolyhedronDomain::fromSurface(p, t);
}

// Volume and first moment (about the origin) of a ConvexCell, by the cone
// from the origin over its faces (signed: exact wherever the origin is).
std::pair<double, Point3> moments(ConvexCell& cell)
{
  double volume = 0.0;
  Point3 first = Point3::Zero();
  cell.forEachFanTriangle(
    [&](int, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
    {
      const double tet = a.dot(b.cross(c)) / 6.0;
      volume += tet;
      first += tet * (a + b + c) / 4.0;
    });
  return { volume, first };
}

// The same by forEachEdgeTriangle: the tetrahedra (0, f, a, b) over the
// faces' edges, f the point of the face's plane nearest the origin.
std::pair<double, Point3> edgeMoments(const ConvexCell& cell)
{
  double volume = 0.0;
  Point3 first = Point3::Zero();
  cell.forEachEdgeTriangle(
    [&](const Eigen::Vector3d& f, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
    {
      const double tet = f.dot(a.cross(b)) / 6.0;
      volume += tet;
      first += tet * (f + a + b) / 4.0;
    });
  return { volume, first };
}

struct Diagram
{
  Eigen::VectorXd Masses, First, Energies;
};

Diagram clipped(const PolyhedronDomain& domain, const Density& rho, const Eigen::VectorXd& x)
{
  ClippedVoronoi3D c(domain, rho);
  Diagram d;
  EXPECT_TRUE(c.compute(x, d.Masses, d.First, d.Energies));
  return d;
}

// The Delaunay path's results, as the same moments about the sites.
Diagram delaunay(const PolyhedronDomain& domain, const Density& rho, const Eigen::VectorXd& x)
{
  RestrictedVoronoi3D rvd(domain, rho);
  rvd.setNeighborClipping(false);
  rvd.compute(x);
  Diagram d;
  d.Masses = rvd.masses();
  d.Energies = rvd.energies();
  d.First.resize(x.size());
  for (Eigen::Index i = 0; i < x.size() / 3; ++i)
  {
    d.First.segment<3>(3 * i) =
      d.Masses[i] * (rvd.centroids().segment<3>(3 * i) - x.segment<3>(3 * i));
  }
  return d;
}

void expectSameDiagram(const Diagram& a, const Diagram& b, double tolerance)
{
  const double mass = b.Masses.cwiseAbs().maxCoeff();
  const double first = std::max(b.First.cwiseAbs().maxCoeff(), 1e-300);
  const double energy = b.Energies.cwiseAbs().maxCoeff();
  EXPECT_LT((a.Masses - b.Masses).lpNorm<Eigen::Infinity>(), tolerance * mass);
  EXPECT_LT((a.First - b.First).lpNorm<Eigen::Infinity>(), tolerance * first);
  EXPECT_LT((a.Energies - b.Energies).lpNorm<Eigen::Infinity>(), tolerance * energy);
}

} // namespace

TEST(ConvexCell, MatchesConvexPolytopeUnderRandomCuts)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), h(0.05, 1.5);
  for (int trial = 0; trial < 50; ++trial)
  {
    ConvexCell cell;
    cvt::ConvexPolytope polytope;
    cell.setBox(Point3::Constant(-1.0), Point3::Constant(1.0), -1);
    polytope.setBox(Point3::Constant(-1.0), Point3::Constant(1.0), -1);
    for (int k = 0; k < 30; ++k)
    {
      const Point3 n = Point3(u(rng), u(rng), u(rng)).normalized();
      const double offset = h(rng);
      // The batch test says which of four planes would cut: this one, and
      // three that may or may not.
      double planes[4][5];
      for (int p = 0; p < 4; ++p)
      {
        const Point3 m = p == 0 ? n : Point3(u(rng), u(rng), u(rng)).normalized();
        const double o = p == 0 ? offset : 2.0 * h(rng);
        planes[p][0] = m.x();
        planes[p][1] = m.y();
        planes[p][2] = m.z();
        planes[p][3] = o;
        planes[p][4] = 0.0;
      }
      double radius2 = -1.0;
      const int beyond = cell.planesBeyond(planes, radius2);
      EXPECT_EQ(radius2, cell.squaredRadius());
      for (int p = 1; p < 4; ++p)
      {
        ConvexCell copy = cell;
        const auto r = copy.clip(Point3(planes[p][0], planes[p][1], planes[p][2]), planes[p][3], 99);
        EXPECT_EQ((beyond >> p & 1) != 0, r != ConvexCell::ClipResult::Unchanged);
      }
      const auto result = cell.clip(n, offset, k);
      EXPECT_EQ((beyond & 1) != 0, result != ConvexCell::ClipResult::Unchanged);
      ASSERT_NE(result, ConvexCell::ClipResult::Failed);
      ASSERT_NE(result, ConvexCell::ClipResult::Empty); // the origin stays inside
      polytope.clip(n, offset, k);
    }
    const auto [volume, first] = moments(cell);
    EXPECT_NEAR(volume, polytope.volume(), 1e-13);
    const auto [edgeVolume, edgeFirst] = edgeMoments(cell);
    EXPECT_NEAR(edgeVolume, volume, 1e-13);
    EXPECT_LT((edgeFirst - first).norm(), 1e-13);
    // The SIMD kernel's sums are those of the edge triangles, whichever
    // kernel (and the second moment, about the origin, that of the fans).
    double fanSecond = 0.0;
    cell.forEachFanTriangle(
      [&](int, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
      {
        const Eigen::Vector3d s = a + b + c;
        fanSecond += a.dot(b.cross(c)) *
          (a.squaredNorm() + b.squaredNorm() + c.squaredNorm() + s.squaredNorm()) / 120.0;
      });
    for (cvt::CellSimd simd : { cvt::CellSimd::Widest, cvt::CellSimd::SSE2, cvt::CellSimd::Portable })
    {
      cvt::selectCellSimd(simd);
      const cvt::ConeMoments cone = cell.coneMoments();
      EXPECT_NEAR(cone.Volume6 / 6.0, volume, 1e-13);
      EXPECT_LT((Point3(cone.First24[0], cone.First24[1], cone.First24[2]) / 24.0 - first).norm(), 1e-13);
      EXPECT_NEAR(cone.Second120 / 120.0, fanSecond, 1e-13);
    }
    cvt::selectCellSimd(cvt::CellSimd::Widest);
    // The polytope's vertices are the cell's (without repeats): same box.
    Eigen::Vector3d lo, hi, plo, phi;
    cell.bounds(lo, hi);
    polytope.bounds(plo, phi);
    EXPECT_LT((lo - plo).norm() + (hi - phi).norm(), 1e-13);
    EXPECT_GT(volume, 0.0);
    EXPECT_LT((first / volume).norm(), 1.0);
  }
}

TEST(ConvexCell, DegenerateCutsThroughVerticesAndEdges)
{
  ConvexCell cell;
  cell.setBox(Point3::Constant(-1.0), Point3::Constant(1.0), -1);
  EXPECT_EQ(cell.clip(Point3(1, 0, 0), 1.0, 0), ConvexCell::ClipResult::Unchanged); // a face
  EXPECT_EQ(cell.clip(Point3(1, 1, 0), 2.0, 0), ConvexCell::ClipResult::Unchanged); // an edge
  EXPECT_EQ(cell.clip(Point3(1, 1, 1), 3.0, 0), ConvexCell::ClipResult::Unchanged); // a vertex
  // Through two opposite edges, then through the new face's diagonal ...
  EXPECT_EQ(cell.clip(Point3(1, 1, 0), 0.0, 1), ConvexCell::ClipResult::Clipped);
  EXPECT_NEAR(moments(cell).first, 4.0, 1e-14);
  EXPECT_EQ(cell.clip(Point3(1, -1, 0), 0.0, 2), ConvexCell::ClipResult::Clipped);
  EXPECT_NEAR(moments(cell).first, 2.0, 1e-14);
  // ... through the axis where both cuts meet, and through three vertices.
  EXPECT_EQ(cell.clip(Point3(0, 0, 1), 0.0, 3), ConvexCell::ClipResult::Clipped);
  EXPECT_NEAR(moments(cell).first, 1.0, 1e-14);
  const auto [volume, first] = moments(cell);
  // The quarter-prism x <= -|y|, z <= 0: centroid (-2/3, 0, -1/2). Its
  // faces through the origin have their foot there: zero tetrahedra.
  EXPECT_LT((first / volume - Point3(-2.0 / 3.0, 0.0, -0.5)).norm(), 1e-14);
  const auto [edgeVolume, edgeFirst] = edgeMoments(cell);
  EXPECT_NEAR(edgeVolume, 1.0, 1e-14);
  EXPECT_LT((edgeFirst / edgeVolume - Point3(-2.0 / 3.0, 0.0, -0.5)).norm(), 1e-14);
  EXPECT_EQ(cell.clip(Point3(1, 0, 0), -2.0, 4), ConvexCell::ClipResult::Empty);
  EXPECT_TRUE(cell.empty());
}

TEST(ClippedVoronoi3D, MatchesTheDelaunayPathForRandomSites)
{
  const auto domain = cubeDomain();
  for (int n : { 1, 2, 5, 60, 700 })
  {
    const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), n, 3 + n);
    const Diagram a = clipped(domain, Density(), x), b = delaunay(domain, Density(), x);
    SCOPED_TRACE(n);
    expectSameDiagram(a, b, 1e-11);
    EXPECT_NEAR(a.Masses.sum(), 1.0, 1e-13);
  }
}

TEST(ClippedVoronoi3D, ClusteredSites)
{
  // 400 sites in a ball of radius 0.01 and 20 spread out: most of the
  // grid's cells are empty and one holds the cluster.
  const auto domain = cubeDomain();
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 420, 21);
  for (int i = 0; i < 400; ++i)
  {
    x.segment<3>(3 * i) = Point3(0.3, 0.6, 0.4) + 0.01 * (x.segment<3>(3 * i) - Point3::Constant(0.5));
  }
  const Diagram a = clipped(domain, Density(), x), b = delaunay(domain, Density(), x);
  expectSameDiagram(a, b, 1e-11);
  EXPECT_NEAR(a.Masses.sum(), 1.0, 1e-13);
}

TEST(ClippedVoronoi3D, SitesOutsideTheDomain)
{
  const auto domain = cubeDomain();
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 80, 11);
  // Some sites far outside (their cells in the cube may be empty) and some
  // just outside a face.
  x.segment<3>(0) = Point3(3.0, 0.5, 0.5);
  x.segment<3>(3) = Point3(-0.1, 0.2, 0.3);
  x.segment<3>(6) = Point3(0.5, 1.05, -0.02);
  x.segment<3>(9) = Point3(-5.0, -5.0, -5.0);
  const Diagram a = clipped(domain, Density(), x), b = delaunay(domain, Density(), x);
  expectSameDiagram(a, b, 1e-11);
  EXPECT_NEAR(a.Masses.sum(), 1.0, 1e-13);
  EXPECT_EQ(a.Masses[0], 0.0);
  EXPECT_EQ(a.Masses[3], 0.0);
  EXPECT_GT(a.Masses[1], 0.0);
}

TEST(ClippedVoronoi3D, ConvexDomainWithADensityFunction)
{
  const auto domain = octahedron();
  // A cubic rho: the degree-5 rule integrates rho |x - x_i|^2 exactly, so
  // both paths, over different tetrahedra of the same cells, agree to
  // rounding.
  const Density rho = Density::function([](const Point3& p)
    { return 1.0 + 0.5 * p.x() * p.x() + 0.3 * p.y() * p.z() + 0.2 * p.x() * p.y() * p.z(); });
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 150, 5);
  const Diagram a = clipped(domain, rho, x), b = delaunay(domain, rho, x);
  expectSameDiagram(a, b, 1e-11);
  // A constant density: to rounding; the octahedron's volume is 4/3.
  const Diagram c = clipped(domain, Density(), x), d = delaunay(domain, Density(), x);
  expectSameDiagram(c, d, 1e-11);
  EXPECT_NEAR(c.Masses.sum(), 4.0 / 3.0, 1e-13);
}

TEST(ClippedVoronoi3D, GridIsAnExactCVT)
{
  // Every bisector of the k^3 grid passes through cell vertices: the
  // degenerate case near convergence.
  const int k = 6;
  const double lo = -1.0, hi = 2.0, a = 27.0, n = k * k * k;
  const auto domain = cubeDomain(lo, hi);
  const Eigen::VectorXd x = cubeGridSites(k, lo, hi);
  const Diagram d = clipped(domain, Density(), x);
  const double expected = std::pow(a, 5.0 / 3.0) / (4.0 * std::pow(n, 2.0 / 3.0));
  EXPECT_NEAR(d.Energies.sum(), expected, 1e-13 * expected);
  EXPECT_LT(d.First.lpNorm<Eigen::Infinity>(), 1e-15);
  for (Eigen::Index i = 0; i < x.size() / 3; ++i)
  {
    EXPECT_NEAR(d.Masses[i], a / n, 1e-13);
  }
}

TEST(ClippedVoronoi3D, FlatSiteSets)
{
  const auto domain = cubeDomain();
  // Coplanar sites: cells are prisms through the whole height.
  Eigen::VectorXd planar(12);
  planar << 0.5, 0.5, 0.5, 0.9, 0.5, 0.5, 0.5, 0.9, 0.5, 0.8, 0.8, 0.5;
  expectSameDiagram(clipped(domain, Density(), planar), delaunay(domain, Density(), planar), 1e-11);
  // Collinear sites: slabs.
  Eigen::VectorXd line(9);
  line << 0.1, 0.5, 0.5, 0.4, 0.5, 0.5, 0.9, 0.5, 0.5;
  const Diagram d = clipped(domain, Density(), line);
  EXPECT_NEAR(d.Masses[0], 0.25, 1e-14);
  EXPECT_NEAR(d.Masses[1], 0.4, 1e-14);
  EXPECT_NEAR(d.Masses[2], 0.35, 1e-14);
}

TEST(ClippedVoronoi3D, DeterministicAcrossThreadCounts)
{
  const auto domain = cubeDomain();
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 3000, 2);
  Diagram one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = clipped(domain, Density(), x);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = clipped(domain, Density(), x);
  }
  EXPECT_EQ(one.Masses, two.Masses);
  EXPECT_EQ(one.First, two.First);
  EXPECT_EQ(one.Energies, two.Energies);
}

TEST(ClippedVoronoi3D, EverySimdKernelGivesTheSameBits)
{
  // Random sites, and a grid (every cut through vertices: the snap
  // decides), with the widest kernels, SSE2 and plain C++.
  const auto domain = cubeDomain();
  for (const Eigen::VectorXd& x :
    { Eigen::VectorXd(cvt::randomSitesInVolume(domain, Density(), 700, 9)), cubeGridSites(6, 0.0, 1.0) })
  {
    const Diagram widest = clipped(domain, Density(), x);
    for (cvt::CellSimd simd : { cvt::CellSimd::SSE2, cvt::CellSimd::Portable })
    {
      cvt::selectCellSimd(simd);
      const Diagram narrow = clipped(domain, Density(), x);
      EXPECT_TRUE(narrow.Masses == widest.Masses);
      EXPECT_TRUE(narrow.First == widest.First);
      EXPECT_TRUE(narrow.Energies == widest.Energies);
    }
    cvt::selectCellSimd(cvt::CellSimd::Widest);
  }
}

TEST(ClippedVoronoi3D, CountsTheCellsWhoseNeighboursChanged)
{
  const auto domain = cubeDomain();
  ClippedVoronoi3D c(domain, Density());
  Eigen::VectorXd m, f, e;
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 200, 5);
  ASSERT_TRUE(c.compute(x, m, f, e));
  EXPECT_EQ(c.statistics().ChangedCells, 200); // nothing to compare with
  ASSERT_TRUE(c.compute(x, m, f, e));
  EXPECT_EQ(c.statistics().ChangedCells, 0);
  // One site jumps across the cube: its cell, and the cells it left and
  // joins, change; the far ones do not.
  x.segment<3>(0) = Point3::Constant(1.0) - x.segment<3>(0);
  ASSERT_TRUE(c.compute(x, m, f, e));
  EXPECT_GE(c.statistics().ChangedCells, 10);
  EXPECT_LE(c.statistics().ChangedCells, 60);
  ASSERT_TRUE(c.compute(x, m, f, e));
  EXPECT_EQ(c.statistics().ChangedCells, 0);
}

TEST(ClippedVoronoi3D, BadInputs)
{
  const auto domain = cubeDomain();
  ClippedVoronoi3D c(domain, Density());
  Eigen::VectorXd m, f, e;
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 10, 1);
  x.segment<3>(12) = x.segment<3>(21);
  try
  {
    c.compute(x, m, f, e);
    FAIL() << "coincident sites accepted";
  }
  catch (const cvt::InvalidSitesError& error)
  {
    EXPECT_NE(std::string(error.what()).find("sites 4 and 7 coincide"), std::string::npos)
      << error.what();
  }
  x[0] = std::nan("");
  EXPECT_THROW(c.compute(x, m, f, e), cvt::InvalidSitesError);
  EXPECT_THROW(c.compute(Eigen::VectorXd(4), m, f, e), cvt::InvalidSitesError);
  // Non-convex domains and piecewise-linear densities are the Delaunay path's.
  const Surface l = lShapedPrism();
  if (PolyhedronDomain::canTetrahedralize())
  {
    const auto prism = PolyhedronDomain::fromSurface(l.Points, l.Triangles);
    EXPECT_THROW(ClippedVoronoi3D(prism, Density()), cvt::InvalidDomainError);
  }
  EXPECT_THROW(ClippedVoronoi3D(domain, Density::piecewiseLinear({ 1.0 })), cvt::InvalidDensityError);
}

TEST(RestrictedVoronoi3D, EvaluatesByClippingAndTriangulatesOnDemand)
{
  const auto domain = cubeDomain();
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 200, 9);
  RestrictedVoronoi3D rvd(domain, Density());
  rvd.compute(x);
  EXPECT_EQ(rvd.statistics().NeighborClipped, 1);
  EXPECT_EQ(rvd.statistics().Builds, 0);
  const double energy = rvd.energy();
  // The Hessian, the neighbours and the output polyhedra triangulate.
  const auto neighbors = rvd.neighbors();
  EXPECT_EQ(rvd.statistics().Builds, 1);
  double volume = 0.0;
  for (const auto& piece : rvd.cellPieces())
  {
    volume += piece.Mass;
  }
  EXPECT_NEAR(volume, 1.0, 1e-13);
  rvd.compute(x, true);
  EXPECT_NEAR(rvd.energy(), energy, 1e-14 * energy);
  EXPECT_EQ(rvd.statistics().NeighborClipped, 1);
  EXPECT_EQ(rvd.hessian().rows(), x.size());
}

TEST(RestrictedVoronoi3D, WithADensityFunctionKeepsToTheTriangulation)
{
  // Its quadrature and the clipping path's differ by the rule's error: an
  // optimization must not see the energy jump between evaluations.
  const auto domain = cubeDomain();
  const Density rho = Density::function(
    [](const Point3& p) { return std::exp(-50.0 * (p - Point3::Constant(0.5)).squaredNorm()); });
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, rho, 300, 4);
  RestrictedVoronoi3D rvd(domain, rho), delaunayOnly(domain, rho);
  delaunayOnly.setNeighborClipping(false);
  for (int k = 0; k < 3; ++k)
  {
    rvd.compute(x);
  }
  delaunayOnly.compute(x);
  EXPECT_EQ(rvd.statistics().NeighborClipped, 0);
  EXPECT_EQ(rvd.energy(), delaunayOnly.energy());
  // The clipping path's own quadrature agrees to the rule's error.
  const Diagram clippedCells = clipped(domain, rho, x);
  EXPECT_NEAR(clippedCells.Energies.sum(), rvd.energy(), 1e-2 * rvd.energy());
}

TEST(RestrictedVoronoi3D, ClipsWhileTheTriangulationWouldBeRebuiltAndKeepsItOtherwise)
{
  const auto domain = cubeDomain();
  RestrictedVoronoi3D rvd(domain, Density());
  RestrictedVoronoi3D clipOnly(domain, Density());
  // New random sites at every evaluation: every cell's neighbours change,
  // so the triangulation is never tried (a try would rebuild it).
  for (int k = 0; k < 30; ++k)
  {
    const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 300, 100 + k);
    rvd.compute(x);
    clipOnly.compute(x);
    EXPECT_NEAR(rvd.energy(), clipOnly.energy(), 1e-14 * clipOnly.energy());
  }
  EXPECT_EQ(rvd.statistics().NeighborClipped, 30);
  EXPECT_EQ(rvd.statistics().Builds, 0);
  // The same sites from evaluation 31 on: 31 clips (its cells differ from
  // 30's), 32 clips and finds no cell changed, the try at 33-34 keeps the
  // triangulation, and it stays (34-60).
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 300, 7);
  for (int k = 0; k < 30; ++k)
  {
    rvd.compute(x);
  }
  EXPECT_EQ(rvd.statistics().NeighborClipped, 30 + 2);
  EXPECT_EQ(rvd.statistics().Builds, 1);
  EXPECT_EQ(rvd.statistics().Kept, 27);
  clipOnly.compute(x);
  EXPECT_NEAR(rvd.energy(), clipOnly.energy(), 1e-14 * clipOnly.energy());
  // Without clipping, every evaluation takes the triangulation.
  RestrictedVoronoi3D delaunay(domain, Density());
  delaunay.setNeighborClipping(false);
  delaunay.compute(x);
  delaunay.compute(x);
  EXPECT_EQ(delaunay.statistics().NeighborClipped, 0);
  EXPECT_EQ(delaunay.statistics().Kept, 1);
}
