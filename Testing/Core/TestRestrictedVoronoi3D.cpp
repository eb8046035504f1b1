// RestrictedVoronoi3D against independent oracles: central finite
// differences of F (gradient) and of the gradient (Hessian), in a cube, a
// non-convex L-shaped prism and a tetrahedral-mesh domain, with constant,
// non-constant and piecewise-linear rho; the exact CVT of a k^3 grid in a
// cube (co-spherical sites: grad F = 0, F = A^{5/3} / (4 n^{2/3})); the
// partition property sum m_i = \int rho, also for the Stanford bunny; the
// output polyhedra; determinism across thread counts; bad inputs.
#include "Common/Errors.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Objective/VolumeCVTObjective.h"
#include "Sampling/RandomSitesInVolume.h"
#include "Voronoi/ConvexPolytope.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include "VolumeTestChecks.h"
#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <Eigen/Dense>

#include <cmath>


// Non-convex surfaces are tetrahedralised by TetGen, optional at build time.
#define CVT_REQUIRE_TETGEN()                                                                      \
  if (!cvt::PolyhedronDomain::canTetrahedralize())                                               \
  GTEST_SKIP() << "built without TetGen (libtet1.5-dev): non-convex surfaces are rejected"

using cvt::Density;
using cvt::Point3;
using cvt::PolyhedronDomain;
using cvt::RestrictedVoronoi3D;
using namespace cvt::testing;

namespace
{

PolyhedronDomain lPrism()
{
  const Surface s = lShapedPrism();
  return PolyhedronDomain::fromSurface(s.Points, s.Triangles);
}

// A box as a tetrahedral mesh, with rho = 1 + x + 2y + 3z at its vertices.
struct MeshCase
{
  TetrahedralMesh Mesh = boxTetrahedra(Point3(0, 0, 0), Point3(1, 2, 1), 3);
  PolyhedronDomain Domain = PolyhedronDomain::fromTetrahedra(Mesh.Points, Mesh.Tetrahedra);
  Density linearDensity() const
  {
    std::vector<double> values;
    for (const auto& p : Mesh.Points)
    {
      values.push_back(1.0 + p.x() + 2.0 * p.y() + 3.0 * p.z());
    }
    return Density::piecewiseLinear(values);
  }
};

// A cubic rho: the degree-5 rules integrate rho |x - x_i|^2 (cells) and
// rho (x_i - x)(x_j - x)^T (faces) exactly, so F is computed exactly and
// finite differences are a fair oracle.
Density cubicDensity()
{
  return Density::function([](const Point3& x)
    { return 1.0 + 0.5 * x.x() * x.x() + 0.3 * x.y() * x.z() + 0.2 * x.x() * x.y() * x.z(); });
}

// A smooth non-polynomial rho (for the determinism test).
Density wavyDensity()
{
  return Density::function(
    [](const Point3& x) { return 1.0 + 0.5 * std::sin(3.0 * x.x()) * std::cos(2.0 * x.y()) + x.z() * x.z(); });
}

// \int_Omega rho, by the domain's tetrahedra (closed form or quadrature).
double domainMass(const PolyhedronDomain& d, const Density& rho)
{
  cvt::CellMoments m;
  const auto& v = d.vertices();
  for (const auto& t : d.tetrahedra())
  {
    const Point3 corners[4] = { v[t[0]], v[t[1]], v[t[2]], v[t[3]] };
    double values[4] = { 0, 0, 0, 0 };
    if (rho.kind() == Density::Kind::PiecewiseLinear)
    {
      for (int k = 0; k < 4; ++k)
      {
        values[k] = rho.vertexValues()[t[k]];
      }
    }
    if (rho.kind() == Density::Kind::Function)
    {
      cvt::addFunctionDensityTetrahedron(corners, Point3::Zero(), rho, 3, m);
    }
    else
    {
      cvt::addDensityTetrahedron(corners, values, Point3::Zero(), rho, m);
    }
  }
  return m.Mass;
}

// Relative Frobenius error of the Hessian against central differences of
// the gradient.
double hessianError(RestrictedVoronoi3D& rvd, const Eigen::VectorXd& x, double h)
{
  rvd.compute(x, true);
  const Eigen::MatrixXd hessian = Eigen::MatrixXd(rvd.hessian());
  Eigen::MatrixXd fd(x.size(), x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    Eigen::VectorXd a = x, b = x, ga, gb;
    a[k] += h;
    b[k] -= h;
    rvd.compute(a);
    rvd.gradient(ga);
    rvd.compute(b);
    rvd.gradient(gb);
    fd.col(k) = (ga - gb) / (2.0 * h);
  }
  EXPECT_LT((hessian - hessian.transpose()).norm(), 1e-10 * hessian.norm());
  return (hessian - fd).norm() / hessian.norm();
}

// Volume of an output polyhedron by the divergence theorem.
double polyhedronVolume(const RestrictedVoronoi3D::CellPiece& p)
{
  double volume = 0.0;
  for (const auto& f : p.Faces)
  {
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
    {
      volume += p.Vertices[f[0]].dot(p.Vertices[f[k]].cross(p.Vertices[f[k + 1]]));
    }
  }
  return volume / 6.0;
}

// Largest distance of a vertex outside the plane of a face (Newell normal
// through the face's first vertex): 0 up to rounding for a convex polyhedron
// with outward faces.
double convexityDefect(const RestrictedVoronoi3D::CellPiece& p)
{
  double worst = 0.0;
  for (const auto& f : p.Faces)
  {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < f.size(); ++k)
    {
      normal += p.Vertices[f[k]].cross(p.Vertices[f[(k + 1) % f.size()]]);
    }
    normal.normalize();
    for (const Point3& v : p.Vertices)
    {
      worst = std::max(worst, normal.dot(v - p.Vertices[f[0]]));
    }
  }
  return worst;
}

// The volume of cell i ∩ domain by brute force: every domain tetrahedron
// cut by the bisectors of site i with every other site.
double bruteForceCellVolume(const PolyhedronDomain& d, const Eigen::VectorXd& x, int i)
{
  const int n = static_cast<int>(x.size() / 3);
  const Point3 xi = x.segment<3>(3 * i);
  double volume = 0.0;
  for (const auto& t : d.tetrahedra())
  {
    cvt::ConvexPolytope p;
    for (int k = 0; k < 4; ++k)
    {
      p.addVertex(d.vertices()[t[k]]);
    }
    const int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    for (const auto& f : faces)
    {
      p.addFace(f, 3, -1);
    }
    bool nonEmpty = true;
    for (int j = 0; j < n && nonEmpty; ++j)
    {
      if (j != i)
      {
        const Point3 xj = x.segment<3>(3 * j), normal = xj - xi;
        nonEmpty = p.clip(normal, normal.dot(0.5 * (xi + xj)), j);
      }
    }
    volume += nonEmpty ? p.volume() : 0.0;
  }
  return volume;
}

} // namespace

TEST(RestrictedVoronoi3D, GradientInCube)
{
  const auto domain = cubeDomain();
  for (const Density& rho : { Density(), cubicDensity() })
  {
    RestrictedVoronoi3D rvd(domain, rho);
    const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, rho, 40, 11);
    rvd.compute(x);
    EXPECT_NEAR(rvd.masses().sum(), domainMass(domain, rho), 1e-12);
    EXPECT_LT(gradientError(rvd, x, 1e-6), 1e-6);
  }
}

TEST(RestrictedVoronoi3D, GradientInNonConvexPrism)
{
  CVT_REQUIRE_TETGEN();
  const auto domain = lPrism();
  for (const Density& rho : { Density(), cubicDensity() })
  {
    RestrictedVoronoi3D rvd(domain, rho);
    const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, rho, 40, 12);
    rvd.compute(x);
    EXPECT_NEAR(rvd.masses().sum(), domainMass(domain, rho), 1e-9 * rvd.masses().sum());
    EXPECT_LT(gradientError(rvd, x, 1e-6), 1e-6);
  }
}

TEST(RestrictedVoronoi3D, GradientInTetrahedralMesh)
{
  const MeshCase c;
  for (const Density& rho : { Density::constant(2.0), c.linearDensity() })
  {
    RestrictedVoronoi3D rvd(c.Domain, rho);
    const Eigen::VectorXd x = cvt::randomSitesInVolume(c.Domain, rho, 40, 13);
    rvd.compute(x);
    EXPECT_NEAR(rvd.masses().sum(), domainMass(c.Domain, rho), 1e-12 * rvd.masses().sum());
    EXPECT_LT(gradientError(rvd, x, 1e-6), 1e-6);
  }
}

TEST(RestrictedVoronoi3D, HessianAgainstFiniteDifferences)
{
  CVT_REQUIRE_TETGEN();
  {
    const auto domain = cubeDomain();
    RestrictedVoronoi3D rvd(domain, Density());
    EXPECT_LT(hessianError(rvd, cvt::randomSitesInVolume(domain, Density(), 15, 21), 1e-6), 1e-5);
  }
  {
    const auto domain = lPrism();
    RestrictedVoronoi3D rvd(domain, cubicDensity());
    EXPECT_LT(hessianError(rvd, cvt::randomSitesInVolume(domain, Density(), 15, 22), 1e-6), 1e-5);
  }
  {
    const MeshCase c;
    RestrictedVoronoi3D rvd(c.Domain, c.linearDensity());
    EXPECT_LT(hessianError(rvd, cvt::randomSitesInVolume(c.Domain, Density(), 15, 23), 1e-6), 1e-5);
  }
}

TEST(RestrictedVoronoi3D, GridIsAnExactCVT)
{
  // k^3 sites at the cell centres of a cube of side 3: every cell is a cube
  // of side h, F = n h^5 / 4 = A^{5/3} / (4 n^{2/3}).
  const int k = 5;
  const double lo = -1.0, hi = 2.0, a = 27.0, n = k * k * k;
  const double expected = std::pow(a, 5.0 / 3.0) / (4.0 * std::pow(n, 2.0 / 3.0));
  const auto domain = cubeDomain(lo, hi);
  const TetrahedralMesh mesh = boxTetrahedra(Point3::Constant(lo), Point3::Constant(hi), 2);
  const auto meshDomain = PolyhedronDomain::fromTetrahedra(mesh.Points, mesh.Tetrahedra);
  const Eigen::VectorXd x = cubeGridSites(k, lo, hi);
  for (const PolyhedronDomain* d : { &domain, &meshDomain })
  {
    RestrictedVoronoi3D rvd(*d, Density());
    rvd.compute(x);
    EXPECT_NEAR(rvd.energy(), expected, 1e-13 * expected);
    Eigen::VectorXd g;
    rvd.gradient(g);
    EXPECT_LT(g.lpNorm<Eigen::Infinity>(), 1e-14);
    for (Eigen::Index i = 0; i < x.size() / 3; ++i)
    {
      EXPECT_NEAR(rvd.masses()[i], a / n, 1e-13);
    }
    // Evaluating again keeps the (co-spherical) triangulation (the
    // Delaunay path: in the cube, energy and gradient alone clip by
    // neighbours, TestClippedVoronoi3D).
    rvd.setNeighborClipping(false);
    rvd.compute(x);
    rvd.compute(x);
    EXPECT_EQ(rvd.statistics().Builds, 1);
    EXPECT_NEAR(rvd.energy(), expected, 1e-13 * expected);
  }
}

TEST(RestrictedVoronoi3D, CellsMeetingTheDomainInSeveralPartsCountEachPart)
{
  // A C-shaped slab, [0,3]^2 without [1,3]x[1,2], z in [0,1]. The cell of
  // the site at the tip of the upper arm also holds the tip of the lower
  // arm (the sites in the spine are nearer everything between): its
  // intersection with the domain has two parts, each found and counted.
  const TetrahedralMesh mesh = subBoxTetrahedra(Point3(0, 0, 0), Point3(3, 3, 1), 3,
    [](const Point3& c) { return !(c.x() > 1.0 && c.y() > 1.0 && c.y() < 2.0); });
  const auto domain = PolyhedronDomain::fromTetrahedra(mesh.Points, mesh.Tetrahedra);
  ASSERT_FALSE(domain.isConvex());
  ASSERT_NEAR(domain.volume(), 7.0, 1e-13);
  Eigen::VectorXd x(12);
  x << 2.5, 2.5, 0.5, 0.5, 1.5, 0.2, 0.5, 1.5, 0.8, 0.3, 0.3, 0.5;
  RestrictedVoronoi3D rvd(domain, Density());
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), 7.0, 1e-12);
  for (int i = 0; i < 4; ++i)
  {
    EXPECT_NEAR(rvd.masses()[i], bruteForceCellVolume(domain, x, i), 1e-12) << "site " << i;
  }
  EXPECT_LT(gradientError(rvd, x, 1e-6), 1e-6);
  // The output has pieces of the first cell in both arms, of that mass.
  double upper = 0.0, lower = 0.0;
  for (const auto& p : rvd.cellPieces())
  {
    if (p.Site == 0)
    {
      (p.Centroid.y() > 2.0 ? upper : lower) += p.Mass;
      EXPECT_TRUE(p.Centroid.y() > 2.0 || p.Centroid.y() < 1.0);
    }
  }
  EXPECT_GT(upper, 0.5);
  EXPECT_GT(lower, 0.1);
  EXPECT_NEAR(upper + lower, rvd.masses()[0], 1e-12);
}

TEST(RestrictedVoronoi3D, HessianWhereCellFacesLieOnTetrahedronFaces)
{
  // An L-shaped slab of Kuhn tetrahedra (sub-boxes of 1/4 x 1/4 x 1/8) and
  // two sites mirrored across x = 3/2: their common face lies exactly in
  // faces of tetrahedra, which then lie wholly inside one cell or the
  // other; its integral must still enter the Hessian. The other sites are
  // random (no other coincidence), so F is smooth here and central
  // differences of the gradient are the oracle.
  const TetrahedralMesh mesh = subBoxTetrahedra(Point3(0, 0, 0), Point3(2, 2, 1), 8,
    [](const Point3& c) { return !(c.x() > 1.0 && c.y() > 1.0); });
  const auto domain = PolyhedronDomain::fromTetrahedra(mesh.Points, mesh.Tetrahedra);
  ASSERT_FALSE(domain.isConvex());
  const Eigen::VectorXd others = cvt::randomSitesInVolume(domain, Density(), 6, 31);
  Eigen::VectorXd x(6 + others.size());
  x << 1.2, 0.4, 0.3, 1.8, 0.4, 0.3, others;
  RestrictedVoronoi3D rvd(domain, Density());
  EXPECT_LT(hessianError(rvd, x, 1e-6), 1e-6);
}

TEST(RestrictedVoronoi3D, StanfordBunnyPartition)
{
  CVT_REQUIRE_TETGEN();
  const Surface s = bunny();
  const auto domain = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  RestrictedVoronoi3D rvd(domain, Density());
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 500, 5);
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), domain.volume(), 1e-10 * domain.volume());
  EXPECT_GT(rvd.statistics().InteriorCells, 0);
  EXPECT_GT(rvd.statistics().ClippedCells, 0);
  for (Eigen::Index i = 0; i < 500; ++i)
  {
    EXPECT_GE(rvd.masses()[i], 0.0);
  }
}

TEST(RestrictedVoronoi3D, CellPiecesArePolyhedraThatPartitionTheDomain)
{
  CVT_REQUIRE_TETGEN();
  for (const PolyhedronDomain& domain : { cubeDomain(), lPrism() })
  {
    RestrictedVoronoi3D rvd(domain, Density());
    const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 60, 3);
    rvd.compute(x);
    const auto pieces = rvd.cellPieces();
    double total = 0.0;
    Eigen::VectorXd perSite = Eigen::VectorXd::Zero(60);
    for (const auto& p : pieces)
    {
      const double v = polyhedronVolume(p);
      EXPECT_GT(v, -1e-15); // outward faces
      EXPECT_NEAR(v, p.Mass, 1e-12);
      EXPECT_GE(p.Faces.size(), 4u);
      total += v;
      perSite[p.Site] += p.Mass;
    }
    EXPECT_NEAR(total, domain.volume(), 1e-12 * domain.volume());
    EXPECT_LT((perSite - rvd.masses()).norm(), 1e-13);
  }
}

TEST(RestrictedVoronoi3D, CellPiecesAgainstACurvedBoundaryAreNoMoreThanTheirTetrahedra)
{
  // Eight cells of the bunny each meet hundreds of boundary triangles and
  // many slightly reflex edges: merging (bounded work) must not leave more
  // pieces than the tetrahedra they come from, and the pieces stay convex
  // and exact.
  CVT_REQUIRE_TETGEN();
  const Surface s = bunny();
  const auto domain = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  RestrictedVoronoi3D rvd(domain, Density());
  const int n = 8;
  rvd.compute(cvt::randomSitesInVolume(domain, Density(), n, 2));
  const auto pieces = rvd.cellPieces();
  const double diameter = (domain.upperCorner() - domain.lowerCorner()).norm();
  std::vector<std::vector<int>> tetrahedra(n);
  std::vector<std::size_t> count(n, 0);
  double volume = 0.0;
  Eigen::VectorXd perSite = Eigen::VectorXd::Zero(n);
  for (const auto& p : pieces)
  {
    ++count[p.Site];
    tetrahedra[p.Site].insert(tetrahedra[p.Site].end(), p.Tetrahedra.begin(), p.Tetrahedra.end());
    EXPECT_LT(convexityDefect(p), 1e-12 * diameter);
    EXPECT_NEAR(polyhedronVolume(p), p.Mass, 1e-12 * domain.volume());
    volume += p.Mass;
    perSite[p.Site] += p.Mass;
  }
  for (int i = 0; i < n; ++i)
  {
    std::sort(tetrahedra[i].begin(), tetrahedra[i].end());
    tetrahedra[i].erase(std::unique(tetrahedra[i].begin(), tetrahedra[i].end()), tetrahedra[i].end());
    EXPECT_LE(count[i], tetrahedra[i].size()) << "site " << i;
  }
  EXPECT_NEAR(volume, domain.volume(), 1e-10 * domain.volume());
  EXPECT_LT((perSite - rvd.masses()).lpNorm<Eigen::Infinity>(), 1e-10 * domain.volume());
}

TEST(RestrictedVoronoi3D, CellPiecesAreMergedAcrossTetrahedraWhereConvex)
{
  // A convex box meshed in 162 tetrahedra with piecewise-linear rho: cells
  // are clipped tetrahedron by tetrahedron, yet every cell ∩ box is convex,
  // so each site must come back as exactly one convex polyhedron.
  {
    const MeshCase c;
    RestrictedVoronoi3D rvd(c.Domain, c.linearDensity());
    const Eigen::VectorXd x = cvt::randomSitesInVolume(c.Domain, Density(), 40, 11);
    rvd.compute(x);
    const auto pieces = rvd.cellPieces();
    ASSERT_EQ(pieces.size(), 40u);
    double volume = 0.0;
    std::size_t spanning = 0;
    for (std::size_t k = 0; k < pieces.size(); ++k)
    {
      EXPECT_EQ(pieces[k].Site, static_cast<int>(k));
      EXPECT_LT(convexityDefect(pieces[k]), 1e-12);
      EXPECT_NEAR(pieces[k].Mass, rvd.masses()[k], 1e-14);
      volume += polyhedronVolume(pieces[k]);
      spanning += pieces[k].Tetrahedra.size() > 1;
    }
    EXPECT_NEAR(volume, 2.0, 1e-12);
    EXPECT_GT(spanning, 30u);
  }
  // The L-shaped prism (TetGen): a cell ∩ prism is convex unless it meets
  // the reflex edge x = y = 1, so every other cell must be one piece; the
  // pieces are convex and add up to the volume.
  {
    CVT_REQUIRE_TETGEN();
    const PolyhedronDomain domain = lPrism();
    RestrictedVoronoi3D rvd(domain, Density());
    const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 80, 4);
    rvd.compute(x);
    const auto pieces = rvd.cellPieces();
    std::vector<int> count(80, 0);
    std::vector<char> onReflexEdge(80, 0);
    std::size_t tetrahedronParts = 0;
    double volume = 0.0;
    for (const auto& p : pieces)
    {
      ++count[p.Site];
      tetrahedronParts += std::max<std::size_t>(1, p.Tetrahedra.size());
      for (const Point3& v : p.Vertices)
      {
        onReflexEdge[p.Site] |= std::abs(v.x() - 1.0) < 1e-9 && std::abs(v.y() - 1.0) < 1e-9;
      }
      const double v = polyhedronVolume(p);
      EXPECT_NEAR(v, p.Mass, 1e-12);
      EXPECT_LT(convexityDefect(p), 1e-12);
      volume += v;
    }
    EXPECT_NEAR(volume, 3.0, 1e-12);
    int split = 0;
    for (int i = 0; i < 80; ++i)
    {
      EXPECT_GE(count[i], 1) << "site " << i;
      if (!onReflexEdge[i])
      {
        EXPECT_EQ(count[i], 1) << "site " << i << " is convex but was left in pieces";
      }
      split += count[i] > 1;
    }
    EXPECT_GT(split, 0); // the cells around the reflex edge stay split
    EXPECT_GT(tetrahedronParts, pieces.size()); // some were merged
  }
}

TEST(RestrictedVoronoi3D, DeterministicAcrossThreadCounts)
{
  CVT_REQUIRE_TETGEN();
  const auto domain = lPrism();
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 400, 8);
  Eigen::VectorXd one, two;
  double e1, e2;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    RestrictedVoronoi3D rvd(domain, wavyDensity());
    rvd.compute(x);
    rvd.gradient(one);
    e1 = rvd.energy();
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    RestrictedVoronoi3D rvd(domain, wavyDensity());
    rvd.compute(x);
    rvd.gradient(two);
    e2 = rvd.energy();
  }
  EXPECT_EQ(e1, e2);
  EXPECT_EQ(one, two);
}

TEST(RestrictedVoronoi3D, FewAndDegenerateSites)
{
  CVT_REQUIRE_TETGEN();
  const auto domain = lPrism();
  RestrictedVoronoi3D rvd(domain, Density());
  Eigen::VectorXd one(3);
  one << 0.5, 0.5, 0.5;
  rvd.compute(one);
  EXPECT_NEAR(rvd.masses()[0], 3.0, 1e-13);
  // Four coplanar sites: the cells are prisms through the whole height.
  Eigen::VectorXd planar(12);
  planar << 0.5, 0.5, 0.5, 1.5, 0.5, 0.5, 0.5, 1.5, 0.5, 0.9, 0.9, 0.5;
  rvd.compute(planar);
  EXPECT_NEAR(rvd.masses().sum(), 3.0, 1e-13);
  EXPECT_LT(gradientError(rvd, planar, 1e-6), 1e-6);
}

TEST(RestrictedVoronoi3D, BadInputs)
{
  const auto domain = cubeDomain();
  RestrictedVoronoi3D rvd(domain, Density());
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 10, 1);
  x.segment<3>(3) = x.segment<3>(24);
  EXPECT_THROW(rvd.compute(x), cvt::InvalidSitesError);
  x[0] = std::nan("");
  EXPECT_THROW(rvd.compute(x), cvt::InvalidSitesError);
  // A piecewise-linear density needs mesh values.
  EXPECT_THROW(RestrictedVoronoi3D(domain, Density::piecewiseLinear({ 1.0, 2.0 })),
    cvt::InvalidDensityError);
  const MeshCase c;
  EXPECT_THROW(RestrictedVoronoi3D(c.Domain, Density::piecewiseLinear({ 1.0, 2.0 })),
    cvt::InvalidDensityError);
}

TEST(VolumeCVTObjective, StepControlAndLloydMap)
{
  CVT_REQUIRE_TETGEN();
  const auto domain = lPrism();
  cvt::VolumeCVTObjective objective(domain, Density(), 30);
  const Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 30, 4);
  Eigen::VectorXd g;
  const double f = objective.evaluate(x, g);
  EXPECT_GT(f, 0.0);
  EXPECT_EQ(objective.dimension(), 3);
  EXPECT_EQ(objective.size(), 90);
  // Far along -grad, some site leaves: the step stops at the boundary.
  const Eigen::VectorXd d = -g / g.norm();
  const double t = objective.admissibleStep(x, d, 100.0);
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 100.0);
  const Eigen::VectorXd y = x + t * d;
  for (Eigen::Index i = 0; i < 30; ++i)
  {
    EXPECT_TRUE(domain.contains(y.segment<3>(3 * i)));
  }
  // The Lloyd map lowers F (Lloyd's method is a descent method).
  Eigen::VectorXd next;
  objective.lloydMap(x, next);
  for (Eigen::Index i = 0; i < 30; ++i)
  {
    EXPECT_TRUE(domain.contains(next.segment<3>(3 * i)));
  }
  EXPECT_LT(objective.evaluate(next, g), f);
  EXPECT_THROW(objective.evaluate(Eigen::VectorXd(5), g), cvt::InvalidArgumentError);
}
