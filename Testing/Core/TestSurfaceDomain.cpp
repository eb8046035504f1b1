// SurfaceDomain: cleaning (merged vertices, skipped triangles, orientation),
// validation errors, boundary loops, closest points.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Domain/SurfaceDomain.h"

#include "SurfaceTestShapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cvt;
using namespace cvt::testing;

namespace
{
// The error message of building a domain, or "" when it builds.
std::string errorOf(const TriangleSurface& s)
{
  try
  {
    domainOf(s);
  }
  catch (const InvalidDomainError& e)
  {
    return e.what();
  }
  return "";
}

double bruteForceDistance(const SurfaceDomain& domain, const Point3& p)
{
  // Dense barycentric sampling is not exact; instead project on each
  // triangle's plane and clamp by edges (the exact closest point).
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : domain.triangles())
  {
    const Point3 &a = domain.vertices()[t[0]], &b = domain.vertices()[t[1]], &c = domain.vertices()[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Point3 q = p - n.dot(p - a) * n;
    const auto inside = [&](const Point3& u, const Point3& v) { return n.dot((v - u).cross(q - u)) >= 0; };
    double d;
    if (inside(a, b) && inside(b, c) && inside(c, a))
    {
      d = (p - q).norm();
    }
    else
    {
      const auto segment = [&](const Point3& u, const Point3& v) {
        const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
        return (p - (u + s * (v - u))).norm();
      };
      d = std::min({ segment(a, b), segment(b, c), segment(c, a) });
    }
    best = std::min(best, d);
  }
  return best;
}
} // namespace

TEST(SurfaceDomain, IcosphereIsClosedAndOutward)
{
  const SurfaceDomain domain = domainOf(icosphere(2));
  EXPECT_EQ(domain.numberOfVertices(), 162);
  EXPECT_EQ(domain.numberOfTriangles(), 320);
  EXPECT_TRUE(domain.isClosed());
  EXPECT_EQ(domain.report().Components, 1);
  EXPECT_EQ(domain.report().describe(), "");
  double area = 0.0;
  for (std::size_t t = 0; t < domain.triangles().size(); ++t)
  {
    const Triangle& tri = domain.triangles()[t];
    const Point3 c = (domain.vertices()[tri[0]] + domain.vertices()[tri[1]] + domain.vertices()[tri[2]]) / 3.0;
    EXPECT_GT(domain.normals()[t].dot(c), 0.0) << "triangle " << t << " points inward";
    EXPECT_NEAR(domain.normals()[t].norm(), 1.0, 1e-14);
    area += domain.areas()[t];
  }
  EXPECT_DOUBLE_EQ(area, domain.area());
  EXPECT_LT(domain.area(), 4.0 * M_PI);
  EXPECT_GT(domain.area(), 0.97 * 4.0 * M_PI);
  EXPECT_NEAR(domain.diagonal(), 2.0 * std::sqrt(3.0), 0.2);
  for (std::size_t t = 0; t < domain.adjacency().size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int u = domain.adjacency()[t][k];
      ASSERT_GE(u, 0);
      // u lists t across the same edge.
      const auto& back = domain.adjacency()[u];
      EXPECT_TRUE(back[0] == static_cast<int>(t) || back[1] == static_cast<int>(t) || back[2] == static_cast<int>(t));
    }
  }
}

TEST(SurfaceDomain, TriangleSoupIsMerged)
{
  const TriangleSurface mesh = icosphere(1);
  TriangleSurface soup;
  for (const Triangle& t : mesh.Triangles)
  {
    Triangle u;
    for (int k = 0; k < 3; ++k)
    {
      soup.Points.push_back(mesh.Points[t[k]]);
      u[k] = static_cast<int>(soup.Points.size()) - 1;
    }
    soup.Triangles.push_back(u);
  }
  const SurfaceDomain domain = domainOf(soup);
  EXPECT_EQ(domain.numberOfVertices(), static_cast<Eigen::Index>(mesh.Points.size()));
  EXPECT_EQ(domain.report().MergedVertices,
    static_cast<long long>(soup.Points.size() - mesh.Points.size()));
  EXPECT_TRUE(domain.isClosed());
  // 80 triangles x 3 corners = 240 soup points on the 42 vertices.
  EXPECT_NE(domain.report().describe().find("merged 198 duplicate vertices"), std::string::npos)
    << domain.report().describe();
  // Values given on the soup's vertices average over merged copies.
  std::vector<double> values(soup.Points.size());
  for (std::size_t v = 0; v < values.size(); ++v)
  {
    values[v] = static_cast<double>(v % 2);
  }
  const std::vector<double> merged = domain.valuesFromInput(values);
  ASSERT_EQ(merged.size(), mesh.Points.size());
  for (double value : merged)
  {
    EXPECT_GE(value, 0.0);
    EXPECT_LE(value, 1.0);
  }
  EXPECT_THROW(domain.valuesFromInput({ 1.0 }), InvalidArgumentError);
}

TEST(SurfaceDomain, CollapsedDuplicateAndUnusedAreSkipped)
{
  TriangleSurface s = icosphere(1);
  const std::size_t triangles = s.Triangles.size();
  s.Triangles.push_back({ 0, 0, 1 });   // collapsed
  s.Triangles.push_back(s.Triangles[3]); // duplicate
  s.Points.emplace_back(5.0, 5.0, 5.0);  // unused
  const SurfaceDomain domain = domainOf(s);
  EXPECT_EQ(domain.numberOfTriangles(), static_cast<Eigen::Index>(triangles));
  EXPECT_EQ(domain.report().CollapsedTriangles, 1);
  EXPECT_EQ(domain.report().DuplicateTriangles, 1);
  EXPECT_EQ(domain.report().UnusedVertices, 1);
  EXPECT_TRUE(domain.isClosed());
  EXPECT_EQ(domain.vertexOfInput().back(), -1);
}

TEST(SurfaceDomain, InconsistentOrientationIsRepaired)
{
  TriangleSurface s = icosphere(2);
  for (int t : { 3, 17, 101, 250 })
  {
    std::swap(s.Triangles[t][1], s.Triangles[t][2]);
  }
  const SurfaceDomain domain = domainOf(s);
  EXPECT_EQ(domain.report().ReorientedTriangles, 4);
  for (std::size_t t = 0; t < domain.triangles().size(); ++t)
  {
    const Triangle& tri = domain.triangles()[t];
    EXPECT_GT(domain.normals()[t].dot(domain.vertices()[tri[0]]), 0.0);
  }
  // The majority wins: an inside-out sphere stays inside out.
  TriangleSurface inverted = icosphere(1);
  for (Triangle& t : inverted.Triangles)
  {
    std::swap(t[1], t[2]);
  }
  const SurfaceDomain inside = domainOf(inverted);
  EXPECT_EQ(inside.report().ReorientedTriangles, 0);
  EXPECT_LT(inside.normals()[0].dot(inside.vertices()[inside.triangles()[0][0]]), 0.0);
}

TEST(SurfaceDomain, BadInputsAreReported)
{
  EXPECT_NE(errorOf(TriangleSurface()).find("empty"), std::string::npos);

  TriangleSurface outOfRange = icosphere(0);
  outOfRange.Triangles[2][1] = 99;
  EXPECT_NE(errorOf(outOfRange).find("triangle 2 refers to vertex 99"), std::string::npos);

  TriangleSurface nan = icosphere(0);
  nan.Points[4].y() = std::nan("");
  EXPECT_NE(errorOf(nan).find("vertex 4 has a non-finite coordinate"), std::string::npos);

  // A collinear triangle whose long edge three triangles share: no
  // neighbour can absorb it.
  TriangleSurface collinear;
  collinear.Points = { { 0, 0, 0 }, { 2, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 1, -1, 1 } };
  collinear.Triangles = { { 2, 0, 1 }, { 1, 0, 3 }, { 0, 1, 4 } };
  EXPECT_NE(errorOf(collinear).find("1 degenerate triangle"), std::string::npos) << errorOf(collinear);

  // One collinear triangle, alone: nothing is left once it is removed.
  TriangleSurface line;
  line.Points = { { 0, 0, 0 }, { 1, 2, 3 }, { -1, -2, -3 } };
  line.Triangles = { { 0, 1, 2 } };
  EXPECT_NE(errorOf(line).find("no area"), std::string::npos) << errorOf(line);

  TriangleSurface allCollapsed;
  allCollapsed.Points = { { 0, 0, 0 }, { 1, 0, 0 } };
  allCollapsed.Triangles = { { 0, 1, 1 } };
  EXPECT_NE(errorOf(allCollapsed).find("empty"), std::string::npos);

  // Three triangles on one edge.
  TriangleSurface fin;
  fin.Points = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 } };
  fin.Triangles = { { 0, 1, 2 }, { 1, 0, 3 }, { 0, 1, 4 } };
  EXPECT_NE(errorOf(fin).find("1 non-manifold edge"), std::string::npos) << errorOf(fin);

  // A Moebius strip.
  TriangleSurface moebius;
  const int n = 12;
  for (int i = 0; i < n; ++i)
  {
    const double phi = 2.0 * M_PI * i / n;
    for (int side : { -1, 1 })
    {
      const double w = 0.3 * side;
      moebius.Points.emplace_back((1 + w * std::cos(phi / 2)) * std::cos(phi),
        (1 + w * std::cos(phi / 2)) * std::sin(phi), w * std::sin(phi / 2));
    }
  }
  for (int i = 0; i < n; ++i)
  {
    const int a = 2 * i, b = 2 * i + 1;
    int c = 2 * ((i + 1) % n), d = c + 1;
    if (i + 1 == n)
    {
      std::swap(c, d); // the half twist
    }
    moebius.Triangles.push_back({ a, c, d });
    moebius.Triangles.push_back({ a, d, b });
  }
  EXPECT_NE(errorOf(moebius).find("not orientable"), std::string::npos) << errorOf(moebius);
}

// A zero-area sliver (three collinear vertices, as T-junction repairs in
// CAD exports leave them) is removed: the triangle across its long edge is
// split at the middle vertex, and the surface stays closed with its area.
TEST(SurfaceDomain, CollinearSliverIsAbsorbedByItsNeighbour)
{
  const SurfaceDomain clean = domainOf(cube(2));
  TriangleSurface s{ clean.vertices(), clean.triangles() };
  // Triangle 0 = (p, q, r) split at the midpoint m of p-q (exact: the cube's
  // coordinates are -1, 0, 1), and the sliver (p, q, m) between its two
  // halves and the neighbour across p-q.
  const Triangle t = s.Triangles[0];
  const int p = t[0], q = t[1], r = t[2];
  const int m = static_cast<int>(s.Points.size());
  s.Points.push_back(0.5 * (s.Points[p] + s.Points[q]));
  s.Triangles[0] = { p, m, r };
  s.Triangles.push_back({ m, q, r });
  s.Triangles.push_back({ p, q, m });
  const SurfaceDomain repaired = domainOf(s);
  EXPECT_EQ(repaired.report().RepairedDegenerateTriangles, 1);
  EXPECT_NE(repaired.report().describe().find("removed 1 zero-area triangle"), std::string::npos)
    << repaired.report().describe();
  EXPECT_EQ(repaired.numberOfTriangles(), static_cast<Eigen::Index>(s.Triangles.size()));
  EXPECT_TRUE(repaired.isClosed());
  EXPECT_EQ(repaired.report().Components, 1);
  EXPECT_EQ(repaired.report().ReorientedTriangles, 0);
  EXPECT_NEAR(repaired.area(), 24.0, 1e-12);
  for (double a : repaired.areas())
  {
    EXPECT_GT(a, 0.0);
  }
  // The same sliver on the boundary of an open surface is just dropped.
  TriangleSurface open = s;
  open.Triangles.erase(open.Triangles.begin() + 1, open.Triangles.end() - 2); // the two halves, the sliver
  const SurfaceDomain boundary = domainOf(open);
  EXPECT_EQ(boundary.report().RepairedDegenerateTriangles, 1);
  EXPECT_EQ(boundary.numberOfTriangles(), 2);
  ASSERT_EQ(boundary.boundaryLoops().size(), 1u);
  EXPECT_EQ(boundary.boundaryLoops()[0].size(), 4u); // p, m, q, r
}

// Non-manifold vertices (pinch points) are split into one vertex per fan.
TEST(SurfaceDomain, PinchedVerticesAreSplit)
{
  // Two spheres touching at one vertex.
  TriangleSurface pinch = icosphere(0);
  const TriangleSurface second = icosphere(0);
  const int offset = static_cast<int>(pinch.Points.size());
  const Point3 shift = 2.0 * pinch.Points[0];
  for (const Point3& p : second.Points)
  {
    pinch.Points.push_back(-p + shift); // point reflection: its vertex 0 lands on ours
  }
  for (Triangle t : second.Triangles)
  {
    pinch.Triangles.push_back({ t[0] + offset, t[1] + offset, t[2] + offset });
  }
  const SurfaceDomain spheres = domainOf(pinch);
  EXPECT_EQ(spheres.report().MergedVertices, 1);
  EXPECT_EQ(spheres.report().SplitVertices, 1);
  EXPECT_EQ(spheres.numberOfVertices(), 24); // merged, then split again
  EXPECT_EQ(spheres.report().Components, 2);
  EXPECT_TRUE(spheres.isClosed());
  EXPECT_NEAR(spheres.area(), 2.0 * domainOf(second).area(), 1e-12);
  EXPECT_NE(spheres.report().describe().find("split 1 non-manifold vertex"), std::string::npos)
    << spheres.report().describe();
  // Every vertex's triangles form one fan: each vertex has as many
  // incident triangles as a manifold icosahedron's (5).
  std::vector<int> incident(24, 0);
  for (const Triangle& t : spheres.triangles())
  {
    for (int v : t)
    {
      ++incident[v];
    }
  }
  for (int count : incident)
  {
    EXPECT_EQ(count, 5);
  }
  // Per-vertex input values: the copy takes the value of the vertex it copies.
  std::vector<double> values(pinch.Points.size());
  for (std::size_t v = 0; v < values.size(); ++v)
  {
    values[v] = pinch.Points[v].x() + 2.0 * pinch.Points[v].y();
  }
  const std::vector<double> mapped = spheres.valuesFromInput(values);
  for (std::size_t v = 0; v < mapped.size(); ++v)
  {
    const Point3& p = spheres.vertices()[v];
    EXPECT_NEAR(mapped[v], p.x() + 2.0 * p.y(), 1e-15) << v;
  }

  // A plate with two square holes touching at one corner: each of the
  // pinch's two fans holds one edge of each hole, so the holes' boundary is
  // one loop of 8 segments that passes the pinch point twice, once per copy.
  const SurfaceDomain holes = domainOf(plate(6, { 14, 21 }));
  EXPECT_EQ(holes.report().SplitVertices, 1);
  ASSERT_EQ(holes.boundaryLoops().size(), 2u);
  const std::vector<int>& inner = holes.boundaryLoops()[1];
  ASSERT_EQ(inner.size(), 8u);
  EXPECT_NEAR(holes.boundaryLength(1), 8.0 / 6.0, 1e-14);
  int atPinch = 0;
  for (int v : inner)
  {
    atPinch += (holes.vertices()[v] - Point3(0.5, 0.5, 0.0)).norm() < 1e-15;
  }
  EXPECT_EQ(atPinch, 2);
}

// Non-manifold edges (marching-cubes sheets touching along an edge) are
// split when their triangles pair up by orientation around them.
TEST(SurfaceDomain, TouchingSheetsAreSplitAlongTheirEdge)
{
  // Two cubes touching along an edge (x = y = 1), as two voxels that share
  // only an edge come out of marching cubes: 4 segments of 4 triangles.
  const int k = 4;
  TriangleSurface touching = cube(k);
  const TriangleSurface second = cube(k);
  const int offset = static_cast<int>(touching.Points.size());
  for (const Point3& p : second.Points)
  {
    touching.Points.push_back(p + Point3(2.0, 2.0, 0.0));
  }
  for (Triangle t : second.Triangles)
  {
    touching.Triangles.push_back({ t[0] + offset, t[1] + offset, t[2] + offset });
  }
  const SurfaceDomain cubes = domainOf(touching);
  const SurfaceDomain one = domainOf(cube(k));
  EXPECT_EQ(cubes.report().SplitEdges, k);
  EXPECT_EQ(cubes.report().SplitVertices, k + 1); // the edge's vertices, one copy each
  EXPECT_EQ(cubes.report().Components, 2);
  EXPECT_EQ(cubes.report().ReorientedTriangles, 0);
  EXPECT_EQ(cubes.numberOfVertices(), 2 * one.numberOfVertices());
  EXPECT_TRUE(cubes.isClosed());
  EXPECT_NEAR(cubes.area(), 2.0 * one.area(), 1e-12);
  EXPECT_NE(cubes.report().describe().find("split 4 non-manifold edges"), std::string::npos)
    << cubes.report().describe();
  // Each cube keeps its own vertices: no vertex is in triangles of both.
  EXPECT_EQ(cubes.numberOfTriangles(), 2 * one.numberOfTriangles());
  std::vector<int> cubeOf(cubes.numberOfVertices(), 0);
  for (const Triangle& t : cubes.triangles())
  {
    int which = 0;
    for (int v : t)
    {
      const double s = cubes.vertices()[v].x() + cubes.vertices()[v].y();
      which = s < 2.0 ? 1 : (s > 2.0 ? 2 : which);
    }
    ASSERT_NE(which, 0);
    for (int v : t)
    {
      EXPECT_TRUE(cubeOf[v] == 0 || cubeOf[v] == which) << "vertex " << v << " in both cubes";
      cubeOf[v] = which;
    }
  }

  // Triangles that do not alternate in direction around the edge (the
  // second cube turned inside out) are refused, as before.
  TriangleSurface inverted = touching;
  for (std::size_t t = one.numberOfTriangles(); t < inverted.Triangles.size(); ++t)
  {
    std::swap(inverted.Triangles[t][1], inverted.Triangles[t][2]);
  }
  try
  {
    domainOf(inverted);
    ADD_FAILURE() << "an edge of 4 triangles not alternating was accepted";
  }
  catch (const InvalidDomainError& e)
  {
    EXPECT_NE(std::string(e.what()).find("4 non-manifold edges"), std::string::npos) << e.what();
  }
}

TEST(SurfaceDomain, BoundaryLoops)
{
  const int around = 24;
  const SurfaceDomain cylinder = domainOf(openCylinder(around, 6, 1.0, 2.0));
  ASSERT_EQ(cylinder.boundaryLoops().size(), 2u);
  EXPECT_FALSE(cylinder.isClosed());
  const double perimeter = 2.0 * around * std::sin(M_PI / around);
  for (int l = 0; l < 2; ++l)
  {
    EXPECT_EQ(cylinder.boundaryLoops()[l].size(), static_cast<std::size_t>(around));
    EXPECT_NEAR(cylinder.boundaryLength(l), perimeter, 1e-12);
    for (std::size_t s = 0; s < cylinder.boundaryLoops()[l].size(); ++s)
    {
      // The loop follows its triangle: the segment is an edge of it, in its direction.
      const Triangle& t = cylinder.triangles()[cylinder.boundaryFace(l, static_cast<int>(s))];
      const int a = cylinder.boundaryLoops()[l][s];
      const int b = cylinder.boundaryLoops()[l][(s + 1) % around];
      bool found = false;
      for (int k = 0; k < 3; ++k)
      {
        found = found || (t[k] == a && t[(k + 1) % 3] == b);
      }
      EXPECT_TRUE(found);
    }
  }
  EXPECT_EQ(cylinder.report().BoundaryLoops, 2);

  // A plate with two separated holes: three loops.
  const SurfaceDomain holes = domainOf(plate(6, { 7, 28 }));
  EXPECT_EQ(holes.boundaryLoops().size(), 3u);
  EXPECT_NEAR(holes.area(), 1.0 - 2.0 / 36.0, 1e-14);
}

TEST(SurfaceDomain, ClosestPoints)
{
  const SurfaceDomain domain = domainOf(icosphere(2));
  RandomGenerator random(7);
  for (int k = 0; k < 200; ++k)
  {
    const Point3 p(random.uniform(-2, 2), random.uniform(-2, 2), random.uniform(-2, 2));
    const SurfacePoint s = domain.closestPoint(p);
    ASSERT_GE(s.Face, 0);
    EXPECT_NEAR((s.Position - p).norm(), bruteForceDistance(domain, p), 1e-12);
    // With a hint (any face), the same distance.
    const SurfacePoint h = domain.closestPoint(p, k % 320);
    EXPECT_NEAR((h.Position - p).norm(), (s.Position - p).norm(), 1e-12);
    // The point is on its face: the plane distance is zero.
    const Triangle& t = domain.triangles()[s.Face];
    EXPECT_NEAR(domain.normals()[s.Face].dot(s.Position - domain.vertices()[t[0]]), 0.0, 1e-14);
  }

  const SurfaceDomain cylinder = domainOf(openCylinder(16, 4, 1.0, 2.0));
  const int top = cylinder.vertices()[cylinder.boundaryLoops()[0][0]].z() > 1.0 ? 0 : 1;
  const BoundaryPoint b = cylinder.closestBoundaryPoint(Point3(0.5, 0.1, 1.7), top);
  EXPECT_NEAR(b.Position.z(), 2.0, 1e-14);
  EXPECT_EQ(b.Loop, top);
  const Eigen::Vector3d u = cylinder.boundaryTangent(top, b.Segment);
  EXPECT_NEAR(u.norm(), 1.0, 1e-14);
  EXPECT_NEAR(u.z(), 0.0, 1e-14);
  EXPECT_THROW(cylinder.closestBoundaryPoint(Point3::Zero(), 5), InvalidArgumentError);
}
