// PolyhedronDomain from a surface of several connected components (shells):
// a cube with a cubic cavity (either orientation of the cavity wall, either
// order of the shells), a part inside the cavity, two disjoint cubes; and
// the components that must be refused (overlapping, touching, flat). The
// oracles are exact: volumes of boxes, the grid CVT of unit cubes, finite
// differences of F.
#include "Common/Errors.h"
#include "Density/Density.h"
#include "Domain/PolyhedronDomain.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Sampling/RandomSitesInVolume.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include "ExpectError.h"
#include "VolumeTestChecks.h"
#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#define CVT_REQUIRE_TETGEN()                                                                      \
  if (!cvt::PolyhedronDomain::canTetrahedralize())                                               \
  GTEST_SKIP() << "built without TetGen (libtet1.5-dev): non-convex surfaces are rejected"

using cvt::Density;
using cvt::InvalidDomainError;
using cvt::Point3;
using cvt::PolyhedronDomain;
using cvt::RestrictedVoronoi3D;
using namespace cvt::testing;

namespace
{

// `a` followed by `b` (b's indices shifted), b's triangles reversed if asked.
Surface join(const Surface& a, const Surface& b, bool reverseB = false)
{
  Surface s = a;
  const int offset = static_cast<int>(a.Points.size());
  s.Points.insert(s.Points.end(), b.Points.begin(), b.Points.end());
  for (auto t : b.Triangles)
  {
    if (reverseB)
    {
      std::swap(t[1], t[2]);
    }
    s.Triangles.push_back({ t[0] + offset, t[1] + offset, t[2] + offset });
  }
  return s;
}

Surface box(double lo, double hi)
{
  return boxSurface(Point3::Constant(lo), Point3::Constant(hi));
}

bool strictlyInBox(const Point3& p, double lo, double hi)
{
  return (p.array() > lo).all() && (p.array() < hi).all();
}

// Every boundary triangle faces out of the domain: a point just beyond its
// centroid along the normal is outside, one just before is inside.
void expectOutwardBoundary(const PolyhedronDomain& d)
{
  for (const auto& t : d.boundaryTriangles())
  {
    const auto& v = d.vertices();
    const Point3 c = (v[t[0]] + v[t[1]] + v[t[2]]) / 3.0;
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
    EXPECT_FALSE(d.contains(c + 1e-6 * n));
    EXPECT_TRUE(d.contains(c - 1e-6 * n));
  }
}

template <typename Make>
void expectDomainError(Make&& make, const std::string& text)
{
  expectErrorContaining<InvalidDomainError>(make, text);
}

} // namespace

// The cube [0,3]^3 with the cavity [1,2]^3: volume 26, whatever the
// orientation of either shell and the order they come in.
TEST(MultiShellDomain, HollowCubeInEveryInputOrientation)
{
  CVT_REQUIRE_TETGEN();
  const Surface outer = box(0, 3), inner = box(1, 2);
  for (int variant = 0; variant < 4; ++variant)
  {
    SCOPED_TRACE(variant);
    const bool reverseInner = variant & 1, innerFirst = variant & 2;
    Surface innerShell = inner;
    if (reverseInner)
    {
      for (auto& t : innerShell.Triangles)
      {
        std::swap(t[1], t[2]);
      }
    }
    const Surface s = innerFirst ? join(innerShell, outer) : join(outer, innerShell);
    const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    EXPECT_FALSE(d.isConvex());
    EXPECT_NEAR(d.volume(), 26.0, 1e-12);
    EXPECT_NEAR(tetrahedraVolume(d), 26.0, 1e-12);
    for (const auto& t : d.tetrahedra())
    {
      const auto& v = d.vertices();
      EXPECT_FALSE(strictlyInBox((v[t[0]] + v[t[1]] + v[t[2]] + v[t[3]]) / 4.0, 1, 2));
    }
    expectOutwardBoundary(d);
    EXPECT_FALSE(d.contains(Point3(1.5, 1.5, 1.5)));
    EXPECT_FALSE(d.contains(Point3(1.01, 1.99, 1.5)));
    EXPECT_TRUE(d.contains(Point3(0.5, 1.5, 1.5)));
    EXPECT_TRUE(d.contains(Point3(1.0, 1.5, 1.5))); // on the cavity wall (closed)
    EXPECT_FALSE(d.contains(Point3(3.5, 1.5, 1.5)));
    // The nearest domain point to a point in the cavity is on its wall.
    EXPECT_LT((d.closestPoint(Point3(1.5, 1.5, 1.2)) - Point3(1.5, 1.5, 1.0)).norm(), 1e-12);
    EXPECT_LT((d.closestPoint(Point3(3.5, 1.5, 1.5)) - Point3(3.0, 1.5, 1.5)).norm(), 1e-12);
    // Random sites avoid the cavity.
    const Eigen::VectorXd x = cvt::randomSitesInVolume(d, Density(), 500, 7);
    for (Eigen::Index i = 0; i < 500; ++i)
    {
      EXPECT_FALSE(strictlyInBox(x.segment<3>(3 * i), 1, 2));
    }
  }
}

// The 26 unit cubes around the cavity, sites at their centres: an exact
// CVT (paper's fixed point, F = 26 / 4, grad F = 0), centroids = sites.
TEST(MultiShellDomain, HollowCubeGridIsAnExactCVT)
{
  CVT_REQUIRE_TETGEN();
  const Surface s = join(box(0, 3), box(1, 2));
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  Eigen::VectorXd x(3 * 26);
  int n = 0;
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      for (int c = 0; c < 3; ++c)
      {
        if (a != 1 || b != 1 || c != 1)
        {
          x.segment<3>(3 * n++) = Point3(a + 0.5, b + 0.5, c + 0.5);
        }
      }
    }
  }
  RestrictedVoronoi3D rvd(d, Density());
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), 26.0, 1e-12);
  EXPECT_NEAR(rvd.energy(), 26.0 / 4.0, 1e-12);
  Eigen::VectorXd g;
  rvd.gradient(g);
  EXPECT_LT(g.norm(), 1e-12);
  for (int i = 0; i < 26; ++i)
  {
    EXPECT_NEAR(rvd.masses()[i], 1.0, 1e-12);
    EXPECT_LT((rvd.centroids().segment<3>(3 * i) - x.segment<3>(3 * i)).norm(), 1e-12);
  }
}

TEST(MultiShellDomain, HollowCubeRandomSites)
{
  CVT_REQUIRE_TETGEN();
  const Surface s = join(box(0, 3), box(1, 2), true);
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  const Density cubic = Density::function(
    [](const Point3& p) { return 1.0 + 0.1 * p.x() * p.x() + 0.05 * p.y() * p.z(); });
  for (const Density& rho : { Density(), cubic })
  {
    const Eigen::VectorXd x = cvt::randomSitesInVolume(d, rho, 40, 3);
    RestrictedVoronoi3D rvd(d, rho);
    rvd.compute(x);
    if (rho.kind() == Density::Kind::Constant)
    {
      EXPECT_NEAR(rvd.masses().sum(), 26.0, 1e-12);
    }
    // No piece of a cell is in the cavity.
    double total = 0.0;
    for (const auto& piece : rvd.cellPieces())
    {
      Point3 mean = Point3::Zero();
      for (const Point3& v : piece.Vertices)
      {
        EXPECT_FALSE(strictlyInBox(v, 1 + 1e-12, 2 - 1e-12));
        mean += v;
      }
      EXPECT_FALSE(strictlyInBox(mean / piece.Vertices.size(), 1, 2));
      total += piece.Mass;
    }
    EXPECT_NEAR(total, rvd.masses().sum(), 1e-12 * total);
    EXPECT_LT(gradientError(rvd, x, 1e-6), 1e-6);
  }
}

// A part inside the cavity (depth 2) is solid again: 125 - 27 + 1.
TEST(MultiShellDomain, PartInsideACavity)
{
  CVT_REQUIRE_TETGEN();
  const Surface s = join(join(box(2, 3), box(0, 5), true), box(1, 4));
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  EXPECT_NEAR(d.volume(), 99.0, 1e-11);
  EXPECT_NEAR(tetrahedraVolume(d), 99.0, 1e-11);
  expectOutwardBoundary(d);
  EXPECT_TRUE(d.contains(Point3(2.5, 2.5, 2.5)));
  EXPECT_FALSE(d.contains(Point3(1.5, 2.5, 2.5)));
  EXPECT_TRUE(d.contains(Point3(0.5, 2.5, 2.5)));
  RestrictedVoronoi3D rvd(d, Density());
  rvd.compute(cvt::randomSitesInVolume(d, Density(), 60, 5));
  EXPECT_NEAR(rvd.masses().sum(), 99.0, 1e-11);
}

// [0,1]^3 and [2,3]x[0,1]x[0,2]: volume 1 + 2, sites in both by volume.
TEST(MultiShellDomain, TwoDisjointCubes)
{
  CVT_REQUIRE_TETGEN();
  const Surface s =
    join(box(0, 1), boxSurface(Point3(2, 0, 0), Point3(3, 1, 2)), true);
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  EXPECT_NEAR(d.volume(), 3.0, 1e-13);
  EXPECT_NEAR(tetrahedraVolume(d), 3.0, 1e-13);
  expectOutwardBoundary(d);
  EXPECT_FALSE(d.contains(Point3(1.5, 0.5, 0.5)));
  const int n = 300;
  const Eigen::VectorXd x = cvt::randomSitesInVolume(d, Density(), n, 9);
  int first = 0;
  for (int i = 0; i < n; ++i)
  {
    first += x[3 * i] <= 1.0 ? 1 : 0;
  }
  // Binomial(300, 1/3): mean 100, standard deviation 8.2; 5 sigma.
  EXPECT_GT(first, 59);
  EXPECT_LT(first, 141);
  RestrictedVoronoi3D rvd(d, Density());
  rvd.compute(x);
  EXPECT_NEAR(rvd.masses().sum(), 3.0, 1e-12);
  // Cells do not bridge the gap: no piece has vertices in both cubes' x ranges.
  for (const auto& piece : rvd.cellPieces())
  {
    const bool left = x[3 * piece.Site] <= 1.0;
    for (const Point3& v : piece.Vertices)
    {
      EXPECT_EQ(v.x() <= 1.0 + 1e-12, left);
    }
  }
  const Eigen::VectorXd few = x.head(30);
  RestrictedVoronoi3D small(d, Density());
  EXPECT_LT(gradientError(small, few, 1e-6), 1e-6);
}

TEST(MultiShellDomain, ComponentsThatMeetOrEncloseNothingAreRefused)
{
  // Overlapping cubes (neither inside the other).
  expectDomainError(
    [] {
      const Surface s = join(box(0, 2), box(1, 3));
      PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    },
    "connected components of the surface intersect each other");
  // A cavity poking through its outer wall.
  expectDomainError(
    [] {
      const Surface s = join(box(0, 3), boxSurface(Point3(1, 1, 1), Point3(2, 2, 3.5)));
      PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    },
    "intersect each other");
  // A cavity touching the outer wall at a corner (a separate point there).
  expectDomainError(
    [] {
      const Surface s = join(box(0, 3), box(0, 1));
      PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    },
    "intersect each other");
  // Two cubes sharing a corner point (separate vertices).
  expectDomainError(
    [] {
      const Surface s = join(box(0, 1), box(1, 2));
      PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    },
    "intersect each other");
  // A flat double-sided triangle beside a cube.
  expectDomainError(
    [] {
      Surface flat;
      flat.Points = { Point3(5, 0, 0), Point3(6, 0, 0), Point3(5, 1, 0) };
      flat.Triangles = { { 0, 1, 2 }, { 0, 2, 1 } };
      const Surface s = join(box(0, 1), flat);
      PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    },
    "connected component 1 of the surface (2 triangles) encloses zero volume");
}
