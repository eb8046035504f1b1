// triangulatePolygon: k - 2 triangles that cover the polygon once, keep its
// orientation, and exist where ear cutting gives up (sliver corners,
// non-planar quads); collinear corners are an error.
#include "Common/Errors.h"
#include "Domain/PolygonTriangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace cvt;

namespace
{
// Vector area of the triangles: for a triangulation of a closed polyline it
// equals the polyline's vector area 1/2 sum p_k x p_{k+1}, whatever the
// triangulation, when every triangle keeps the polygon's orientation.
Eigen::Vector3d vectorArea(const std::vector<Point3>& p, const std::vector<Triangle>& t)
{
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (const Triangle& tri : t)
  {
    a += 0.5 * (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]);
  }
  return a;
}

Eigen::Vector3d polylineArea(const std::vector<Point3>& p)
{
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < p.size(); ++k)
  {
    a += 0.5 * p[k].cross(p[(k + 1) % p.size()]);
  }
  return a;
}

// Every polygon edge is used by exactly one triangle, in the polygon's
// direction; every diagonal by two, once each way.
void expectTriangulationOf(const std::vector<Point3>& p, const std::vector<Triangle>& t)
{
  const int k = static_cast<int>(p.size());
  ASSERT_EQ(t.size(), p.size() - 2);
  std::multiset<std::pair<int, int>> edges;
  for (const Triangle& tri : t)
  {
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_GE(tri[c], 0);
      ASSERT_LT(tri[c], k);
      edges.insert({ tri[c], tri[(c + 1) % 3] });
    }
  }
  for (const auto& [a, b] : edges)
  {
    const bool boundary = b == (a + 1) % k;
    const bool reversedBoundary = a == (b + 1) % k;
    EXPECT_FALSE(reversedBoundary) << "edge " << a << "-" << b << " runs against the polygon";
    if (!boundary)
    {
      EXPECT_EQ(edges.count({ b, a }), 1u) << "diagonal " << a << "-" << b;
    }
  }
  const Eigen::Vector3d expected = polylineArea(p);
  EXPECT_LT((vectorArea(p, t) - expected).norm(), 1e-12 * expected.norm());
}
} // namespace

TEST(PolygonTriangulation, NonConvexPlanarPolygon)
{
  // An L-shaped hexagon, tilted out of the coordinate planes.
  const Eigen::Matrix3d r =
    Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Point3> p;
  for (const auto& q : { Point3(0, 0, 0), Point3(2, 0, 0), Point3(2, 1, 0), Point3(1, 1, 0),
         Point3(1, 2, 0), Point3(0, 2, 0) })
  {
    p.push_back(r * q);
  }
  expectTriangulationOf(p, triangulatePolygon(p));
}

TEST(PolygonTriangulation, SliverCornerOfARealMesh)
{
  // Face 1 of libcgal-demo's double-torus-example.off: planar to 2e-6, a
  // corner almost on the line through its neighbours (VTK's ear cutting
  // rejects it).
  const std::vector<Point3> p = { Point3(-2.08027, 1.27659, 2.23891), Point3(-1.89394, 0.627623, 2.6022),
    Point3(-1.32934, 0.452132, 2.1346), Point3(-1.35435, 0.467997, 2.14823),
    Point3(-1.90141, 1.221, 2.09078) };
  expectTriangulationOf(p, triangulatePolygon(p));
}

TEST(PolygonTriangulation, NonPlanarQuad)
{
  // A quad folded along a diagonal: two triangles either way.
  const std::vector<Point3> p = { Point3(0, 0, 0), Point3(1, 0, 0.3), Point3(1, 1, 0), Point3(0, 1, 0.3) };
  const std::vector<Triangle> t = triangulatePolygon(p);
  ASSERT_EQ(t.size(), 2u);
  std::set<int> corners;
  for (const Triangle& tri : t)
  {
    corners.insert(tri.begin(), tri.end());
  }
  EXPECT_EQ(corners.size(), 4u);
}

TEST(PolygonTriangulation, BadPolygons)
{
  EXPECT_THROW(triangulatePolygon({ Point3(0, 0, 0), Point3(1, 0, 0) }), InvalidDomainError);
  EXPECT_THROW(
    triangulatePolygon({ Point3(0, 0, 0), Point3(1, 0, 0), Point3(2, 0, 0), Point3(3, 0, 0) }),
    InvalidDomainError);
}
