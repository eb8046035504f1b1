// PolyhedronDomain: validation of surfaces and tetrahedral meshes, exact
// convexity, tetrahedralisation (sum of tetrahedron volumes = enclosed
// volume, also for the Stanford bunny), containment, step control; and the
// random sites in a volume.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Density/Density.h"
#include "Domain/NearbyTriangles.h" // closestPointOnTriangle, the oracle
#include "Domain/PolyhedronDomain.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Sampling/RandomSitesInVolume.h"

#include "ExpectError.h"
#include "SurfaceTestShapes.h"
#include "VolumeTestChecks.h"
#include "VolumeTestShapes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <string>


// Non-convex surfaces are tetrahedralised by TetGen, optional at build time.
#define CVT_REQUIRE_TETGEN()                                                                      \
  if (!cvt::PolyhedronDomain::canTetrahedralize())                                               \
  GTEST_SKIP() << "built without TetGen (libtet1.5-dev): non-convex surfaces are rejected"

using cvt::Density;
using cvt::InvalidDomainError;
using cvt::InvalidSitesError;
using cvt::Point3;
using cvt::PolyhedronDomain;
using cvt::RandomGenerator;
using namespace cvt::testing;

namespace
{

// Expects `make` to throw InvalidDomainError whose message contains `text`.
template <typename Make>
void expectDomainError(Make&& make, const std::string& text)
{
  expectErrorContaining<InvalidDomainError>(make, text);
}

template <typename Make>
void expectSitesError(Make&& make, const std::string& text)
{
  expectErrorContaining<InvalidSitesError>(make, text);
}

void expectOutwardNormals(const PolyhedronDomain& d, const Point3& inside)
{
  // For a star-shaped domain around `inside`, every outward normal points away.
  for (const auto& t : d.boundaryTriangles())
  {
    const auto& v = d.vertices();
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    EXPECT_GT(n.dot(v[t[0]] - inside), 0.0);
  }
}

} // namespace

TEST(PolyhedronDomain, ConvexBoxSurface)
{
  const Surface s = boxSurface(Point3(-1, 0, 0), Point3(2, 1, 0.5));
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  EXPECT_NEAR(d.volume(), 1.5, 1e-14);
  EXPECT_TRUE(d.isConvex());
  EXPECT_EQ(d.facePlanes().size(), 6u);
  EXPECT_NEAR(tetrahedraVolume(d), 1.5, 1e-14);
  EXPECT_EQ(d.lowerCorner(), Point3(-1, 0, 0));
  EXPECT_EQ(d.upperCorner(), Point3(2, 1, 0.5));
  EXPECT_TRUE(d.contains(Point3(0, 0.5, 0.25)));
  EXPECT_TRUE(d.contains(Point3(2, 1, 0.5)));  // a corner: closed domain
  EXPECT_TRUE(d.contains(Point3(0, 0, 0.2)));  // on a face
  EXPECT_FALSE(d.contains(Point3(0, 0, 0.5000000000000001)));
  EXPECT_FALSE(d.contains(Point3(0, -1e-300, 0.2)));
  for (const auto& plane : d.facePlanes())
  {
    EXPECT_NEAR(plane.Normal.norm(), 1.0, 1e-15);
    EXPECT_LT(plane.Normal.dot(Point3(0, 0.5, 0.25)), plane.Offset);
  }
  expectOutwardNormals(d, Point3(0.5, 0.5, 0.25));
}

// contains() of a convex domain decides by a floating-point plane test
// where it is certain and by the exact predicate otherwise: points within
// rounding of tilted face planes (an octahedron under a rotation with
// inexact coordinates) must get the exact answer, here CGAL's exact
// orientation against every boundary triangle.
// The definitions, by brute force with exact predicates: convex when no
// boundary vertex is strictly outside any boundary triangle's plane; the
// distinct planes are the classes of exactly coplanar triangles. The domain
// decides by edges and flat patches (linear time); both must agree.
TEST(PolyhedronDomain, ConvexityAndPlanesAgreeWithTheDefinitions)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto orientation = [](const Point3& a, const Point3& b, const Point3& c, const Point3& p)
  {
    const auto q = [](const Point3& x) { return K::Point_3(x.x(), x.y(), x.z()); };
    return CGAL::orientation(q(a), q(b), q(c), q(p));
  };
  const auto check = [&](const PolyhedronDomain& d, const std::string& name)
  {
    const auto& v = d.vertices();
    const auto& triangles = d.boundaryTriangles();
    bool convex = true;
    for (const auto& t : triangles)
    {
      for (const auto& t2 : triangles)
      {
        for (int w : t2)
        {
          convex = convex && orientation(v[t[0]], v[t[1]], v[t[2]], v[w]) != CGAL::POSITIVE;
        }
      }
    }
    EXPECT_EQ(d.isConvex(), convex) << name;
    if (!convex)
    {
      return;
    }
    std::vector<cvt::Triangle> planes;
    for (const auto& t : triangles)
    {
      const bool known = std::any_of(planes.begin(), planes.end(), [&](const cvt::Triangle& r)
        {
          return std::all_of(t.begin(), t.end(), [&](int w)
            { return orientation(v[r[0]], v[r[1]], v[r[2]], v[w]) == CGAL::COPLANAR; });
        });
      if (!known)
      {
        planes.push_back(t);
      }
    }
    EXPECT_EQ(d.facePlanes().size(), planes.size()) << name;
  };

  const Surface box = boxSurface(Point3(-1, 0, 0), Point3(2, 1, 0.5));
  check(PolyhedronDomain::fromSurface(box.Points, box.Triangles), "box");
  // The icosahedron, each face cut into 4 coplanar triangles: 20 planes.
  TriangleSurface ico = icosphere(0);
  {
    std::vector<cvt::Triangle> finer;
    for (const auto& t : ico.Triangles)
    {
      int m[3];
      for (int k = 0; k < 3; ++k)
      {
        ico.Points.push_back(0.5 * (ico.Points[t[k]] + ico.Points[t[(k + 1) % 3]]));
        m[k] = static_cast<int>(ico.Points.size()) - 1;
      }
      finer.push_back({ t[0], m[0], m[2] });
      finer.push_back({ t[1], m[1], m[0] });
      finer.push_back({ t[2], m[2], m[1] });
      finer.push_back({ m[0], m[1], m[2] });
    }
    ico.Triangles = finer; // each edge midpoint made once per face: weld them
    std::vector<Point3> welded;
    std::vector<int> index(ico.Points.size());
    for (std::size_t i = 0; i < ico.Points.size(); ++i)
    {
      const auto found = std::find(welded.begin(), welded.end(), ico.Points[i]);
      index[i] = static_cast<int>(found - welded.begin());
      if (found == welded.end())
      {
        welded.push_back(ico.Points[i]);
      }
    }
    for (auto& t : ico.Triangles)
    {
      for (int& w : t)
      {
        w = index[w];
      }
    }
    ico.Points = welded;
  }
  const auto icosahedron = PolyhedronDomain::fromSurface(ico.Points, ico.Triangles);
  EXPECT_EQ(icosahedron.facePlanes().size(), 20u);
  check(icosahedron, "icosahedron of 80 triangles");
  const TriangleSurface sphere = icosphere(2, 2.0);
  check(PolyhedronDomain::fromSurface(sphere.Points, sphere.Triangles), "icosphere");
  if (PolyhedronDomain::canTetrahedralize())
  {
    // A box with one corner pushed in (reflex edges), the L-shaped prism.
    Surface dent = box;
    dent.Points[7] = Point3(1.5, 0.8, 0.4);
    check(PolyhedronDomain::fromSurface(dent.Points, dent.Triangles), "dented box");
    const Surface l = lShapedPrism();
    check(PolyhedronDomain::fromSurface(l.Points, l.Triangles), "L-shaped prism");
    // Two disjoint boxes: every edge convex, yet not a convex domain.
    Surface two = box;
    const Surface other = boxSurface(Point3(3, 0, 0), Point3(4, 1, 1));
    for (auto t : other.Triangles)
    {
      for (int& w : t)
      {
        w += static_cast<int>(box.Points.size());
      }
      two.Triangles.push_back(t);
    }
    two.Points.insert(two.Points.end(), other.Points.begin(), other.Points.end());
    const auto twoBoxes = PolyhedronDomain::fromSurface(two.Points, two.Triangles);
    EXPECT_FALSE(twoBoxes.isConvex());
    check(twoBoxes, "two boxes");
  }
  // A box as tetrahedra, each face a 2 x 2 grid of squares: 6 planes.
  const TetrahedralMesh m = boxTetrahedra(Point3(0, 0, 0), Point3(2, 1, 1), 2);
  check(PolyhedronDomain::fromTetrahedra(m.Points, m.Tetrahedra), "box of tetrahedra");
}

TEST(PolyhedronDomain, ConvexContainsIsExactNearTiltedFaces)
{
  const Eigen::Matrix3d rotation =
    (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
  const Point3 centre(0.3, -0.2, 0.1);
  std::vector<Point3> points;
  for (int k = 0; k < 6; ++k)
  {
    Point3 e = Point3::Zero();
    e[k / 2] = k % 2 == 0 ? 1.7 : -1.7;
    points.push_back(centre + rotation * e);
  }
  // Faces of the octahedron +-x, +-y, +-z, outward.
  std::vector<cvt::Triangle> triangles;
  for (int sx = 0; sx < 2; ++sx)
  {
    for (int sy = 0; sy < 2; ++sy)
    {
      for (int sz = 0; sz < 2; ++sz)
      {
        const int a = sx, b = 2 + sy, c = 4 + sz;
        triangles.push_back((sx + sy + sz) % 2 == 0 ? cvt::Triangle{ a, b, c } : cvt::Triangle{ a, c, b });
      }
    }
  }
  const auto d = PolyhedronDomain::fromSurface(points, triangles);
  ASSERT_TRUE(d.isConvex());
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto exact = [&](const Point3& p)
  {
    const auto q = [](const Point3& x) { return Kernel::Point_3(x.x(), x.y(), x.z()); };
    for (const auto& t : d.boundaryTriangles())
    {
      const auto& v = d.vertices();
      if (CGAL::orientation(q(v[t[0]]), q(v[t[1]]), q(v[t[2]]), q(p)) == CGAL::POSITIVE)
      {
        return false;
      }
    }
    return true;
  };
  RandomGenerator random(7);
  int inside = 0, outside = 0;
  const double offsets[] = { 0.0, 1e-17, 1e-16, 4e-16, 1e-15, 3e-15, 1e-14, 3e-14, 1e-13, 1e-12, 1e-6 };
  for (const auto& t : d.boundaryTriangles())
  {
    const auto& v = d.vertices();
    const Point3 normal = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
    for (int sample = 0; sample < 200; ++sample)
    {
      double a = random.uniform(), b = random.uniform();
      if (a + b > 1.0)
      {
        a = 1.0 - a;
        b = 1.0 - b;
      }
      const Point3 onFace = v[t[0]] + a * (v[t[1]] - v[t[0]]) + b * (v[t[2]] - v[t[0]]);
      for (double offset : offsets)
      {
        for (double sign : { -1.0, 1.0 })
        {
          const Point3 p = onFace + sign * offset * normal;
          const bool expected = exact(p);
          EXPECT_EQ(d.contains(p), expected) << p.transpose();
          (expected ? inside : outside) += 1;
        }
      }
    }
  }
  for (const Point3& corner : points)
  {
    EXPECT_TRUE(d.contains(corner));
  }
  // Both answers occur close to the planes (not only far from them).
  EXPECT_GT(inside, 4000);
  EXPECT_GT(outside, 4000);
}

TEST(PolyhedronDomain, OrientationIsNormalised)
{
  Surface s = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  // All inward, then some flipped back: inconsistent input.
  for (std::size_t t = 0; t < s.Triangles.size(); ++t)
  {
    if (t % 3 != 1)
    {
      std::swap(s.Triangles[t][1], s.Triangles[t][2]);
    }
  }
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  EXPECT_NEAR(d.volume(), 1.0, 1e-15);
  expectOutwardNormals(d, Point3(0.5, 0.5, 0.5));
}

TEST(PolyhedronDomain, NonConvexLShapedPrism)
{
  CVT_REQUIRE_TETGEN();
  const Surface s = lShapedPrism(0.5);
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  EXPECT_FALSE(d.isConvex());
  EXPECT_TRUE(d.facePlanes().empty());
  EXPECT_NEAR(d.volume(), 1.5, 1e-14);
  EXPECT_NEAR(tetrahedraVolume(d), 1.5, 1e-14);
  EXPECT_TRUE(d.contains(Point3(0.5, 1.5, 0.25)));
  EXPECT_TRUE(d.contains(Point3(1.5, 0.5, 0.25)));
  EXPECT_TRUE(d.contains(Point3(1, 1, 0.25))); // the reflex edge
  EXPECT_FALSE(d.contains(Point3(1.5, 1.5, 0.25)));
  EXPECT_FALSE(d.contains(Point3(0.5, 0.5, 0.6)));
}

TEST(PolyhedronDomain, StanfordBunnyIsTetrahedralisedExactly)
{
  CVT_REQUIRE_TETGEN();
  const Surface s = bunny();
  ASSERT_EQ(s.Points.size(), 1839u);
  ASSERT_EQ(s.Triangles.size(), 3674u);
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  EXPECT_FALSE(d.isConvex());
  EXPECT_NEAR(d.volume(), 194.288, 5e-4);
  EXPECT_NEAR(tetrahedraVolume(d), d.volume(), 1e-11 * d.volume());
  // Surface points keep their indices; the boundary is the input surface.
  for (std::size_t i = 0; i < s.Points.size(); ++i)
  {
    ASSERT_EQ(d.vertices()[i], s.Points[i]);
  }
  EXPECT_EQ(d.boundaryTriangles().size(), s.Triangles.size());
}

TEST(PolyhedronDomain, BadSurfaces)
{
  const Surface box = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  expectDomainError([] { PolyhedronDomain::fromSurface({}, {}); }, "no points");
  expectDomainError([&] { PolyhedronDomain::fromSurface(box.Points, {}); }, "no triangles");
  {
    Surface s = box;
    s.Points[3].y() = std::nan("");
    expectDomainError(
      [&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); }, "non-finite coordinates, the first is point 3");
  }
  {
    Surface s = box;
    s.Triangles[4][1] = 8;
    expectDomainError([&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); }, "refers to point 8");
  }
  {
    Surface s = box;
    s.Triangles.erase(s.Triangles.begin() + 5);
    expectDomainError([&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); },
      "not closed: 3 boundary edge(s)");
  }
  {
    Surface s = box;
    s.Triangles[2] = { 0, 0, 5 };
    expectDomainError([&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); },
      "1 degenerate (zero-area) triangle(s), the first is triangle 2");
  }
  {
    // Collinear corners without a repeated index.
    Surface s = box;
    s.Points.emplace_back(0.5, 0, 0);
    s.Triangles.push_back({ 0, 8, 1 });
    expectDomainError([&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); }, "degenerate");
  }
  {
    // Two tetrahedra glued along the edge (0, 1): four triangles share it.
    const std::vector<Point3> p = { Point3(0, 0, 0), Point3(1, 0, 0), Point3(0.5, 1, 0),
      Point3(0.5, 0.5, 1), Point3(0.5, -1, 0), Point3(0.5, -0.5, -1) };
    const std::vector<cvt::Triangle> t = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 2 },
      { 0, 1, 4 }, { 0, 5, 1 }, { 1, 5, 4 }, { 0, 4, 5 } };
    expectDomainError([&] { PolyhedronDomain::fromSurface(p, t); }, "edge(s) shared by more than two triangles");
  }
  {
    // Two tetrahedra touching at vertex 0 only.
    const std::vector<Point3> p = { Point3(0, 0, 0), Point3(1, 0, 0), Point3(0, 1, 0),
      Point3(0, 0, 1), Point3(-1, 0, 0), Point3(0, -1, 0), Point3(0, 0, -1) };
    const std::vector<cvt::Triangle> t = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 2 },
      { 0, 4, 5 }, { 0, 6, 4 }, { 4, 6, 5 }, { 0, 5, 6 } };
    expectDomainError([&] { PolyhedronDomain::fromSurface(p, t); }, "vertex(es) where separate sheets meet, the first is point 0");
  }
  // Surfaces of several components (parts, cavities) are accepted and
  // their errors tested in TestMultiShellDomain.cpp.
  {
    // A flat double-sided triangle encloses nothing.
    const std::vector<Point3> p = { Point3(0, 0, 0), Point3(1, 0, 0), Point3(0, 1, 0) };
    expectDomainError([&] { PolyhedronDomain::fromSurface(p, { { 0, 1, 2 }, { 0, 2, 1 } }); }, "zero volume");
  }
  {
    // A box corner pushed through the opposite face.
    Surface s = box;
    s.Points[7] = Point3(0.6, 0.7, -0.5);
    expectDomainError([&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); }, "intersects itself");
  }
  {
    // The bunny with one vertex pulled through the body.
    Surface s = bunny();
    s.Points[100] = Point3(0, 0, 0) + 3.0 * (Point3(-0.3, 1.0, 0.6) - s.Points[100]);
    expectDomainError([&] { PolyhedronDomain::fromSurface(s.Points, s.Triangles); }, "intersects itself");
  }
}

TEST(PolyhedronDomain, TetrahedralMesh)
{
  CVT_REQUIRE_TETGEN();
  TetrahedralMesh m = boxTetrahedra(Point3(0, 0, 0), Point3(2, 1, 1), 2);
  // Invert every other tetrahedron: they must be re-oriented.
  for (std::size_t t = 0; t < m.Tetrahedra.size(); t += 2)
  {
    std::swap(m.Tetrahedra[t][0], m.Tetrahedra[t][1]);
  }
  const auto d = PolyhedronDomain::fromTetrahedra(m.Points, m.Tetrahedra);
  EXPECT_TRUE(d.hasUserTetrahedra());
  EXPECT_TRUE(d.isConvex());
  EXPECT_EQ(d.facePlanes().size(), 6u);
  EXPECT_NEAR(d.volume(), 2.0, 1e-14);
  EXPECT_NEAR(tetrahedraVolume(d), 2.0, 1e-14);
  EXPECT_EQ(d.tetrahedra().size(), m.Tetrahedra.size());
  EXPECT_EQ(d.boundaryTriangles().size(), 6u * 2u * 4u);
  expectOutwardNormals(d, Point3(1, 0.5, 0.5));
  EXPECT_TRUE(d.contains(Point3(1.9, 0.1, 0.9)));
  EXPECT_FALSE(d.contains(Point3(2.1, 0.1, 0.9)));
  const int t = d.locateTetrahedron(Point3(0.3, 0.2, 0.1));
  ASSERT_GE(t, 0);
  std::vector<int> near;
  d.tetrahedraOverlapping(Point3(0.3, 0.2, 0.1), Point3(0.3, 0.2, 0.1), near);
  EXPECT_NE(std::find(near.begin(), near.end(), t), near.end());

  // Non-convex tet mesh: the L-shaped prism as its user tetrahedra.
  const Surface l = lShapedPrism();
  const auto fromSurface = PolyhedronDomain::fromSurface(l.Points, l.Triangles);
  const auto fromTets =
    PolyhedronDomain::fromTetrahedra(fromSurface.vertices(), fromSurface.tetrahedra());
  EXPECT_FALSE(fromTets.isConvex());
  EXPECT_NEAR(fromTets.volume(), 3.0, 1e-14);
  EXPECT_FALSE(fromTets.contains(Point3(1.5, 1.5, 0.5)));
  EXPECT_TRUE(fromTets.contains(Point3(0.5, 1.5, 0.5)));
}

TEST(PolyhedronDomain, BadTetrahedralMeshes)
{
  const TetrahedralMesh m = boxTetrahedra(Point3(0, 0, 0), Point3(1, 1, 1));
  expectDomainError([&] { PolyhedronDomain::fromTetrahedra(m.Points, {}); }, "no tetrahedra");
  {
    auto tets = m.Tetrahedra;
    tets[3][2] = -1;
    expectDomainError([&] { PolyhedronDomain::fromTetrahedra(m.Points, tets); }, "tetrahedron 3 refers to point -1");
  }
  {
    auto points = m.Points;
    points.emplace_back(0.5, 0.5, 0.0); // coplanar with 0, 1, 2 (z = 0)
    auto tets = m.Tetrahedra;
    tets.push_back({ 0, 1, 2, 8 });
    expectDomainError([&] { PolyhedronDomain::fromTetrahedra(points, tets); },
      "1 degenerate (zero-volume) tetrahedra, the first is tetrahedron 6");
  }
  {
    auto tets = m.Tetrahedra;
    tets.push_back(tets[0]);
    tets.push_back(tets[0]);
    expectDomainError([&] { PolyhedronDomain::fromTetrahedra(m.Points, tets); }, "not conforming");
  }
  {
    auto points = m.Points;
    points[0].x() = INFINITY;
    expectDomainError([&] { PolyhedronDomain::fromTetrahedra(points, m.Tetrahedra); }, "non-finite");
  }
}

TEST(PolyhedronDomain, AdmissibleStep)
{
  CVT_REQUIRE_TETGEN();
  const Surface box = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  const auto cube = PolyhedronDomain::fromSurface(box.Points, box.Triangles);
  const Point3 c(0.5, 0.5, 0.5);
  const double t = cube.admissibleStep(c, Point3(1, 0, 0), 10.0);
  EXPECT_NEAR(t, 0.5, 1e-12);
  EXPECT_TRUE(cube.contains(c + t * Point3(1, 0, 0)));
  EXPECT_EQ(cube.admissibleStep(c, Point3(0.1, 0, 0), 1.0), 1.0);
  EXPECT_EQ(cube.admissibleStep(Point3(1, 0.5, 0.5), Point3(1, 0, 0), 1.0), 0.0);

  const Surface l = lShapedPrism();
  const auto ell = PolyhedronDomain::fromSurface(l.Points, l.Triangles);
  const Point3 start(0.5, 0.5, 0.5), d(1.0, 0.5, 0.0);
  const double s = ell.admissibleStep(start, d, 5.0);
  EXPECT_NEAR(s, 1.0, 1e-9); // leaves through y = 1 at x = 1.5
  EXPECT_TRUE(ell.contains(start + s * d));
  EXPECT_NEAR(ell.admissibleStep(start, Point3(0, 1, 0), 5.0), 1.5, 1e-9);
  EXPECT_EQ(ell.closestPoint(Point3(0.5, 0.5, 0.5)), Point3(0.5, 0.5, 0.5));
  EXPECT_NEAR((ell.closestPoint(Point3(1.5, 1.25, 0.5)) - Point3(1.5, 1.0, 0.5)).norm(), 0.0, 1e-14);
}

TEST(PolyhedronDomain, SearchesAgreeWithBruteForceOnTheBunny)
{
  // The grid queries (each element reported once) and the AABB-tree
  // closest point against loops over every element.
  CVT_REQUIRE_TETGEN();
  const Surface s = bunny();
  const auto d = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
  const auto& v = d.vertices();
  const Point3 lo = d.lowerCorner(), hi = d.upperCorner();
  RandomGenerator random(7);
  const auto randomPoint = [&](double margin)
  {
    Point3 p;
    for (int k = 0; k < 3; ++k)
    {
      const double pad = margin * (hi[k] - lo[k]);
      p[k] = random.uniform(lo[k] - pad, hi[k] + pad);
    }
    return p;
  };
  const auto meets = [](const Point3& a, const Point3& b, const Point3& lo, const Point3& hi)
  { return (a.array() <= hi.array()).all() && (b.array() >= lo.array()).all(); };
  std::vector<int> found, expected;
  for (int q = 0; q < 40; ++q)
  {
    // Boxes from a point to a tenth of the domain, some reaching outside it.
    const Point3 a = randomPoint(0.1);
    const Point3 b = a + (q % 4 == 0 ? 0.0 : 0.1) * (randomPoint(0.0) - lo).cwiseAbs();
    d.tetrahedraOverlapping(a, b, found);
    expected.clear();
    for (std::size_t t = 0; t < d.tetrahedra().size(); ++t)
    {
      const auto& c = d.tetrahedra()[t];
      const Point3 tlo = v[c[0]].cwiseMin(v[c[1]]).cwiseMin(v[c[2]]).cwiseMin(v[c[3]]);
      const Point3 thi = v[c[0]].cwiseMax(v[c[1]]).cwiseMax(v[c[2]]).cwiseMax(v[c[3]]);
      if (meets(tlo, thi, a, b))
      {
        expected.push_back(static_cast<int>(t));
      }
    }
    EXPECT_EQ(found, expected) << "query " << q;
    d.boundaryTrianglesOverlapping(a, b, found);
    expected.clear();
    for (std::size_t t = 0; t < d.boundaryTriangles().size(); ++t)
    {
      const auto& c = d.boundaryTriangles()[t];
      const Point3 tlo = v[c[0]].cwiseMin(v[c[1]]).cwiseMin(v[c[2]]);
      const Point3 thi = v[c[0]].cwiseMax(v[c[1]]).cwiseMax(v[c[2]]);
      if (meets(tlo, thi, a, b))
      {
        expected.push_back(static_cast<int>(t));
      }
    }
    EXPECT_EQ(found, expected) << "query " << q;
    EXPECT_EQ(d.boundaryMayMeet(a, b), !expected.empty());
  }
  const PolyhedronDomain copy = d; // shares the closest-point tree
  for (int q = 0; q < 60; ++q)
  {
    const Point3 p = randomPoint(0.3);
    const Point3 c = (q % 2 ? copy : d).closestPoint(p);
    if (d.contains(p))
    {
      EXPECT_EQ(c, p);
      continue;
    }
    double best = INFINITY;
    for (const auto& t : d.boundaryTriangles())
    {
      best = std::min(best, (cvt::closestPointOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]) - p).norm());
    }
    EXPECT_NEAR((c - p).norm(), best, 1e-12 * (hi - lo).norm()) << "point " << q;
  }
}

TEST(PolyhedronDomain, AdmissibleStepMatchesMarchingOnNonConvexDomains)
{
  // The first exit along x + t d against an independent search: march
  // with contains() in small steps, then bisect. Boundary triangles behind
  // the site (met at t < 0) must not block it.
  CVT_REQUIRE_TETGEN();
  for (const Surface& s : { lShapedPrism(), bunny() })
  {
    const auto domain = PolyhedronDomain::fromSurface(s.Points, s.Triangles);
    const double size = (domain.upperCorner() - domain.lowerCorner()).norm();
    const Eigen::VectorXd x = randomSitesInVolume(domain, Density(), 300, 11);
    RandomGenerator random(4);
    int blocked = 0;
    for (Eigen::Index i = 0; i < x.size() / 3; ++i)
    {
      const Point3 p = x.segment<3>(3 * i);
      Point3 d(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
      d *= 0.1 * size / d.norm();
      const double t = domain.admissibleStep(p, d, 1.0);
      double inside = 0.0, outside = 1.0;
      const int steps = 2000;
      for (int k = 1; k <= steps; ++k)
      {
        if (!domain.contains(p + (static_cast<double>(k) / steps) * d))
        {
          outside = static_cast<double>(k) / steps;
          break;
        }
        inside = static_cast<double>(k) / steps;
      }
      if (outside < 1.0 || inside < 1.0)
      {
        for (int k = 0; k < 60; ++k)
        {
          const double mid = 0.5 * (inside + outside);
          (domain.contains(p + mid * d) ? inside : outside) = mid;
        }
      }
      EXPECT_TRUE(domain.contains(p + t * d)) << "site " << i;
      EXPECT_NEAR(t, inside, 1e-9) << "site " << i;
      blocked += t == 0.0;
    }
    EXPECT_EQ(blocked, 0);
  }
}

TEST(RandomSitesInVolume, UniformAndDeterministic)
{
  CVT_REQUIRE_TETGEN();
  const Surface l = lShapedPrism();
  const auto d = PolyhedronDomain::fromSurface(l.Points, l.Triangles);
  const Eigen::VectorXd a = cvt::randomSitesInVolume(d, cvt::Density(), 3000, 42);
  const Eigen::VectorXd b = cvt::randomSitesInVolume(d, cvt::Density(), 3000, 42);
  const Eigen::VectorXd c = cvt::randomSitesInVolume(d, cvt::Density(), 3000, 43);
  ASSERT_EQ(a.size(), 9000);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NO_THROW(cvt::checkSitesInVolume(d, a));
  // Uniform in the L: 1/3 of the volume in each unit square column.
  int upperArm = 0;
  for (Eigen::Index i = 0; i < 3000; ++i)
  {
    upperArm += a[3 * i + 1] > 1.0;
  }
  EXPECT_NEAR(upperArm / 3000.0, 1.0 / 3.0, 0.03);
}

TEST(RandomSitesInVolume, FollowsTheDensity)
{
  const Surface box = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  const auto cube = PolyhedronDomain::fromSurface(box.Points, box.Triangles);
  // rho = 1 + 10 z: E[z] = (1/2 + 10/3) / 6 = 23/36.
  const auto rho = cvt::Density::function([](const Point3& x) { return 1.0 + 10.0 * x.z(); });
  const Eigen::VectorXd s = cvt::randomSitesInVolume(cube, rho, 20000, 7);
  double mean = 0.0;
  for (Eigen::Index i = 0; i < 20000; ++i)
  {
    mean += s[3 * i + 2] / 20000.0;
  }
  EXPECT_NEAR(mean, 23.0 / 36.0, 0.01);

  // The same density, piecewise linear on a tetrahedral mesh.
  const TetrahedralMesh m = boxTetrahedra(Point3(0, 0, 0), Point3(1, 1, 1), 2);
  std::vector<double> values;
  for (const auto& p : m.Points)
  {
    values.push_back(1.0 + 10.0 * p.z());
  }
  const auto mesh = PolyhedronDomain::fromTetrahedra(m.Points, m.Tetrahedra);
  const Eigen::VectorXd t =
    cvt::randomSitesInVolume(mesh, cvt::Density::piecewiseLinear(values), 20000, 7);
  mean = 0.0;
  for (Eigen::Index i = 0; i < 20000; ++i)
  {
    mean += t[3 * i + 2] / 20000.0;
  }
  EXPECT_NEAR(mean, 23.0 / 36.0, 0.01);
  EXPECT_THROW(cvt::randomSitesInVolume(cube, cvt::Density::piecewiseLinear(values), 10, 1),
    cvt::InvalidDensityError);
}

TEST(RandomSitesInVolume, BadSites)
{
  const Surface box = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  const auto cube = PolyhedronDomain::fromSurface(box.Points, box.Triangles);
  expectSitesError([&] { cvt::randomSitesInVolume(cube, cvt::Density(), 0, 1); }, "number of sites");
  Eigen::VectorXd s(9);
  s << 0.1, 0.2, 0.3, 0.5, 0.5, 0.5, 0.9, 0.9, 0.9;
  EXPECT_NO_THROW(cvt::checkSitesInVolume(cube, s));
  Eigen::VectorXd outside = s;
  outside[4] = 1.5;
  expectSitesError([&] { cvt::checkSitesInVolume(cube, outside); }, "1 site(s) lie outside the domain, the first is site 1");
  Eigen::VectorXd twice = s;
  twice.segment<3>(6) = s.segment<3>(0);
  expectSitesError([&] { cvt::checkSitesInVolume(cube, twice); }, "sites 0 and 2 coincide");
  Eigen::VectorXd nan = s;
  nan[8] = std::nan("");
  expectSitesError([&] { cvt::checkSitesInVolume(cube, nan); }, "site 2 has a non-finite coordinate");
  expectSitesError([&] { cvt::checkSitesInVolume(cube, Eigen::VectorXd(4)); }, "triples");
}
