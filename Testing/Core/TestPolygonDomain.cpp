// Tests of the planar domain: validation, orientation, triangulation, convex
// partition, point location and part queries, against analytic areas and
// brute-force oracles written independently here.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Domain/PolygonDomain.h"
#include "LoopFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <iostream>
#include <thread>

using cvt::InvalidDomainError;
using cvt::Point2;
using cvt::PolygonDomain;
using cvt::PolygonLoop;

namespace
{

const double Pi = 3.14159265358979323846;

PolygonLoop regularPolygon(int n, double radius, Point2 center = Point2::Zero(), double phase = 0)
{
  PolygonLoop loop;
  for (int k = 0; k < n; ++k)
  {
    const double a = phase + 2 * Pi * k / n;
    loop.emplace_back(center.x() + radius * std::cos(a), center.y() + radius * std::sin(a));
  }
  return loop;
}

PolygonLoop box(double x0, double y0, double x1, double y1)
{
  return { { x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 } };
}

PolygonLoop reversed(PolygonLoop loop)
{
  std::reverse(loop.begin(), loop.end());
  return loop;
}

/// A star with n spikes: outer radius R, inner radius r.
PolygonLoop star(int n, double R, double r)
{
  PolygonLoop loop;
  for (int k = 0; k < 2 * n; ++k)
  {
    const double a = Pi * k / n;
    const double rad = k % 2 == 0 ? R : r;
    loop.emplace_back(rad * std::cos(a), rad * std::sin(a));
  }
  return loop;
}

double cross(const Point2& u, const Point2& v)
{
  return u.x() * v.y() - u.y() * v.x();
}

double signedArea(const PolygonLoop& loop)
{
  double a = 0;
  for (std::size_t k = 0; k < loop.size(); ++k)
  {
    a += cross(loop[k], loop[(k + 1) % loop.size()]);
  }
  return 0.5 * a;
}

double triangleArea(const Point2& a, const Point2& b, const Point2& c)
{
  return 0.5 * cross(b - a, c - a);
}

/// Even-odd ray casting, independent of the library (for points away from
/// the boundary).
bool insideByCrossings(const std::vector<PolygonLoop>& loops, const Point2& p)
{
  bool inside = false;
  for (const PolygonLoop& loop : loops)
  {
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      const Point2& a = loop[k];
      const Point2& b = loop[(k + 1) % loop.size()];
      if ((a.y() > p.y()) != (b.y() > p.y()))
      {
        const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
        if (x > p.x())
        {
          inside = !inside;
        }
      }
    }
  }
  return inside;
}

double distanceToSegment(const Point2& p, const Point2& a, const Point2& b)
{
  const Point2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double distanceToBoundary(const std::vector<PolygonLoop>& loops, const Point2& p)
{
  double d = std::numeric_limits<double>::infinity();
  for (const PolygonLoop& loop : loops)
  {
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      d = std::min(d, distanceToSegment(p, loop[k], loop[(k + 1) % loop.size()]));
    }
  }
  return d;
}

/// Checks the error type and that the message names what it should.
void expectInvalid(const std::vector<PolygonLoop>& loops, const std::vector<std::string>& words)
{
  try
  {
    PolygonDomain domain(loops);
    ADD_FAILURE() << "no InvalidDomainError; area " << domain.area();
  }
  catch (const InvalidDomainError& e)
  {
    const std::string message = e.what();
    for (const std::string& w : words)
    {
      EXPECT_NE(message.find(w), std::string::npos) << "message '" << message << "' lacks '" << w << "'";
    }
  }
}

void expectInvalidTriangulation(const std::vector<Point2>& points,
  const std::vector<std::array<int, 3>>& triangles, const std::string& word)
{
  try
  {
    PolygonDomain::fromTriangulation(points, triangles);
    ADD_FAILURE() << "no InvalidDomainError";
  }
  catch (const InvalidDomainError& e)
  {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

/// Partition invariants: every part convex (counter-clockwise, within
/// rounding), no three consecutive vertices collinear, parts partition the
/// triangles, part area = sum of its triangle areas, total = domain area,
/// boundary flags right (boundary edges lie on loops, diagonals are shared
/// whole with exactly one other part, reversed).
void checkPartition(const PolygonDomain& domain, bool trianglesOnly)
{
  const auto& parts = domain.convexParts(trianglesOnly);
  const auto& V = domain.triangulationVertices();
  const auto& T = domain.triangles();
  ASSERT_FALSE(parts.empty());
  std::vector<int> owner(T.size(), -1);
  double total = 0;
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> diagonals;
  for (std::size_t q = 0; q < parts.size(); ++q)
  {
    const auto& part = parts[q];
    const std::size_t n = part.Vertices.size();
    ASSERT_GE(n, 3u);
    ASSERT_EQ(part.BoundaryEdge.size(), n);
    if (!trianglesOnly)
    {
      EXPECT_LE(n, std::size_t(PolygonDomain::MaximumConvexPartVertices));
    }
    double area = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      const Point2& a = part.Vertices[k];
      const Point2& b = part.Vertices[(k + 1) % n];
      const Point2& c = part.Vertices[(k + 2) % n];
      const double turn = cross(b - a, c - b);
      const double scale = (b - a).norm() * (c - b).norm();
      EXPECT_GT(turn, -1e-12 * scale) << "part " << q << " is not convex at vertex " << (k + 1) % n;
      EXPECT_NE(turn, 0.0) << "part " << q << " has collinear vertices at " << (k + 1) % n;
      EXPECT_TRUE(part.Lower.x() <= a.x() && a.x() <= part.Upper.x() && part.Lower.y() <= a.y() &&
        a.y() <= part.Upper.y());
      area += 0.5 * cross(a, b);
      if (part.BoundaryEdge[k])
      {
        EXPECT_LT(distanceToBoundary(domain.loops(), 0.5 * (a + b)), 1e-12 * (1 + a.norm()))
          << "part " << q << " edge " << k << " flagged as boundary is not on a loop";
      }
      else
      {
        diagonals[{ { a.x(), a.y() }, { b.x(), b.y() } }] += 1;
      }
    }
    double trianglesArea = 0;
    for (int t : part.Triangles)
    {
      ASSERT_GE(t, 0);
      ASSERT_LT(t, int(T.size()));
      EXPECT_EQ(owner[t], -1) << "triangle " << t << " in two parts";
      owner[t] = int(q);
      trianglesArea += triangleArea(V[T[t][0]], V[T[t][1]], V[T[t][2]]);
    }
    EXPECT_NEAR(area, trianglesArea, 1e-12 * std::max(1.0, std::abs(area)));
    total += area;
  }
  for (std::size_t t = 0; t < T.size(); ++t)
  {
    EXPECT_GE(owner[t], 0) << "triangle " << t << " in no part";
  }
  EXPECT_NEAR(total, domain.area(), 1e-12 * domain.area());
  // Neighbor and Diagonal: each id names one diagonal, seen from both sides.
  std::map<int, std::vector<std::pair<int, int>>> byId;
  for (std::size_t q = 0; q < parts.size(); ++q)
  {
    const auto& part = parts[q];
    ASSERT_EQ(part.Neighbor.size(), part.Vertices.size());
    ASSERT_EQ(part.Diagonal.size(), part.Vertices.size());
    for (std::size_t k = 0; k < part.Vertices.size(); ++k)
    {
      if (part.BoundaryEdge[k])
      {
        EXPECT_EQ(part.Neighbor[k], -1);
        EXPECT_EQ(part.Diagonal[k], -1);
        continue;
      }
      ASSERT_GE(part.Neighbor[k], 0);
      ASSERT_LT(part.Neighbor[k], int(parts.size()));
      EXPECT_NE(part.Neighbor[k], int(q));
      byId[part.Diagonal[k]].push_back({ int(q), int(k) });
    }
  }
  int expectedId = 0;
  for (const auto& [id, sides] : byId)
  {
    EXPECT_EQ(id, expectedId++);
    ASSERT_EQ(sides.size(), 2u) << "diagonal " << id;
    const auto& [p, i] = sides[0];
    const auto& [r, j] = sides[1];
    EXPECT_EQ(parts[p].Neighbor[i], r);
    EXPECT_EQ(parts[r].Neighbor[j], p);
    const std::size_t np = parts[p].Vertices.size(), nr = parts[r].Vertices.size();
    EXPECT_EQ(parts[p].Vertices[i], parts[r].Vertices[(j + 1) % nr]);
    EXPECT_EQ(parts[p].Vertices[(i + 1) % np], parts[r].Vertices[j]);
  }
  for (const auto& [edge, count] : diagonals)
  {
    EXPECT_EQ(count, 1);
    const auto twin = diagonals.find({ edge.second, edge.first });
    EXPECT_TRUE(twin != diagonals.end()) << "diagonal without its twin in another part";
  }
}

/// Random points in (a slight enlargement of) the bounding box.
std::vector<Point2> randomPoints(const PolygonDomain& domain, int n, std::uint64_t seed)
{
  cvt::RandomGenerator random(seed);
  const Point2 size = domain.upperCorner() - domain.lowerCorner();
  const Point2 lo = domain.lowerCorner() - 0.05 * size;
  std::vector<Point2> points;
  for (int i = 0; i < n; ++i)
  {
    points.emplace_back(lo.x() + 1.1 * size.x() * random.uniform(), lo.y() + 1.1 * size.y() * random.uniform());
  }
  return points;
}

void checkContainsAgainstCrossings(const PolygonDomain& domain, const std::vector<PolygonLoop>& loops, int n)
{
  const double scale = (domain.upperCorner() - domain.lowerCorner()).norm();
  int checked = 0;
  for (const Point2& p : randomPoints(domain, n, 17))
  {
    if (distanceToBoundary(loops, p) < 1e-9 * scale)
    {
      continue;
    }
    ++checked;
    EXPECT_EQ(domain.contains(p), insideByCrossings(loops, p)) << p.transpose();
  }
  EXPECT_GT(checked, n / 2);
}

} // namespace

TEST(PolygonDomain, SquareAreaBoxAndOnePart)
{
  PolygonDomain d({ box(1, 2, 3, 5) });
  EXPECT_DOUBLE_EQ(d.area(), 6.0);
  EXPECT_EQ(d.lowerCorner(), Point2(1, 2));
  EXPECT_EQ(d.upperCorner(), Point2(3, 5));
  EXPECT_TRUE(d.isConvex());
  ASSERT_EQ(d.convexParts().size(), 1u);
  EXPECT_EQ(d.convexParts()[0].Vertices.size(), 4u);
  EXPECT_EQ(d.triangles().size(), 2u);
  checkPartition(d, false);
  checkPartition(d, true);
}

TEST(PolygonDomain, RegularOctagonIsOneConvexPartEqualToTheOctagon)
{
  // Example 3 of the paper: vertices at radius 2.
  const PolygonLoop octagon = regularPolygon(8, 2.0);
  PolygonDomain d({ octagon });
  EXPECT_NEAR(d.area(), 8 * std::sqrt(2.0), 1e-13);
  EXPECT_TRUE(d.isConvex());
  ASSERT_EQ(d.convexParts().size(), 1u);
  const auto& part = d.convexParts()[0];
  ASSERT_EQ(part.Vertices.size(), 8u);
  // Same cyclic sequence of vertices (counter-clockwise), every edge boundary.
  const auto start = std::find(part.Vertices.begin(), part.Vertices.end(), octagon[0]);
  ASSERT_NE(start, part.Vertices.end());
  const std::size_t s = start - part.Vertices.begin();
  for (std::size_t k = 0; k < 8; ++k)
  {
    EXPECT_EQ(part.Vertices[(s + k) % 8], octagon[k]);
    EXPECT_TRUE(part.BoundaryEdge[k]);
  }
  EXPECT_EQ(part.Triangles.size(), 6u);
  EXPECT_NEAR(part.Lower.x(), -2, 1e-15);
  EXPECT_NEAR(part.Upper.y(), 2, 1e-15);
  checkPartition(d, true);
  std::vector<int> hits;
  d.partsOverlapping(Point2(-0.1, -0.1), Point2(0.1, 0.1), hits);
  EXPECT_EQ(hits, std::vector<int>{ 0 });
  d.partsOverlapping(Point2(5, 5), Point2(6, 6), hits);
  EXPECT_TRUE(hits.empty());
}

TEST(PolygonDomain, CollinearVerticesAreDroppedFromParts)
{
  // A square with extra vertices in the middle of its sides.
  PolygonDomain d({ { { 0, 0 }, { 1, 0 }, { 2, 0 }, { 2, 1 }, { 2, 2 }, { 1, 2 }, { 0, 2 }, { 0, 1 } } });
  EXPECT_DOUBLE_EQ(d.area(), 4.0);
  EXPECT_EQ(d.triangles().size(), 6u);
  checkPartition(d, false);
  // However merged, no part keeps a straight-angle vertex between boundary edges.
  ASSERT_TRUE(d.isConvex());
  EXPECT_EQ(d.convexParts()[0].Vertices.size(), 4u);
}

TEST(PolygonDomain, LargeConvexPolygonIsSplitAtTheVertexCap)
{
  PolygonDomain d({ regularPolygon(40, 1.0) });
  EXPECT_NEAR(d.area(), 0.5 * 40 * std::sin(2 * Pi / 40), 1e-13);
  EXPECT_FALSE(d.isConvex());
  EXPECT_GE(d.convexParts().size(), 3u); // 40 vertices, at most 16 per part
  checkPartition(d, false);
}

TEST(PolygonDomain, NonConvexAreas)
{
  // L-shape: 3x3 square minus a 2x2 corner.
  PolygonDomain l({ { { 0, 0 }, { 3, 0 }, { 3, 1 }, { 1, 1 }, { 1, 3 }, { 0, 3 } } });
  EXPECT_DOUBLE_EQ(l.area(), 5.0);
  EXPECT_FALSE(l.isConvex());
  checkPartition(l, false);
  checkPartition(l, true);

  // Star: 2n triangles (0, p_k, p_{k+1}) of area R r sin(pi/n) / 2.
  const int n = 7;
  const double R = 2, r = 0.7;
  PolygonDomain s({ star(n, R, r) });
  EXPECT_NEAR(s.area(), 2 * n * 0.5 * R * r * std::sin(Pi / n), 1e-13);
  EXPECT_EQ(s.triangles().size(), std::size_t(2 * n - 2));
  EXPECT_GE(s.convexParts().size(), std::size_t(n)); // every spike needs its own part
  checkPartition(s, false);
  checkContainsAgainstCrossings(s, s.loops(), 2000);
}

TEST(PolygonDomain, HolesAndTriangleCount)
{
  // n vertices and h holes give n + 2h - 2 triangles (no Steiner points).
  const PolygonLoop outer = box(0, 0, 10, 6);
  const PolygonLoop hole1 = regularPolygon(5, 1.0, Point2(3, 3));
  const PolygonLoop hole2 = box(6, 2, 8, 4);
  PolygonDomain d({ outer, hole1, hole2 });
  const double holeArea = 0.5 * 5 * std::sin(2 * Pi / 5);
  EXPECT_NEAR(d.area(), 60 - holeArea - 4, 1e-12);
  EXPECT_EQ(d.triangles().size(), std::size_t(4 + 5 + 4 + 2 * 2 - 2));
  checkPartition(d, false);
  checkPartition(d, true);
  checkContainsAgainstCrossings(d, d.loops(), 3000);
  EXPECT_FALSE(d.contains(Point2(3, 3)));  // in hole 1
  EXPECT_FALSE(d.contains(Point2(7, 3)));  // in hole 2
  EXPECT_TRUE(d.contains(Point2(6, 3)));   // on hole 2's boundary
  EXPECT_TRUE(d.contains(Point2(8, 2)));   // a hole vertex
  EXPECT_TRUE(d.contains(Point2(5, 5)));

  PolygonDomain star1({ star(6, 3, 1), regularPolygon(6, 0.5, Point2::Zero(), 0.3) });
  EXPECT_EQ(star1.triangles().size(), std::size_t(12 + 6 + 2 - 2));
}

TEST(PolygonDomain, OrientationIsNormalised)
{
  // Outer clockwise, hole counter-clockwise, island clockwise, given in a
  // scrambled order.
  const PolygonLoop outer = reversed(box(0, 0, 10, 10));
  const PolygonLoop hole = box(2, 2, 8, 8);
  const PolygonLoop island = reversed(box(4, 4, 6, 6));
  PolygonDomain d({ hole, island, outer });
  ASSERT_EQ(d.loops().size(), 3u);
  EXPECT_LT(signedArea(d.loops()[0]), 0); // the hole: clockwise
  EXPECT_GT(signedArea(d.loops()[1]), 0); // the island: counter-clockwise
  EXPECT_GT(signedArea(d.loops()[2]), 0); // the outer boundary
  EXPECT_DOUBLE_EQ(d.area(), 100 - 36 + 4);
  // First vertex kept, same vertex set.
  EXPECT_EQ(d.loops()[0][0], hole[0]);
  EXPECT_EQ(d.loops()[2][0], outer[0]);
  // Every triangle counter-clockwise.
  for (const auto& t : d.triangles())
  {
    const auto& V = d.triangulationVertices();
    EXPECT_GT(triangleArea(V[t[0]], V[t[1]], V[t[2]]), 0);
  }
  // Island in the lake: inside; the lake: outside.
  EXPECT_TRUE(d.contains(Point2(5, 5)));
  EXPECT_FALSE(d.contains(Point2(3, 5)));
  EXPECT_TRUE(d.contains(Point2(1, 5)));
  EXPECT_TRUE(d.contains(Point2(4, 5))); // island boundary
  EXPECT_TRUE(d.contains(Point2(2, 5))); // hole boundary
  checkPartition(d, false);
  checkContainsAgainstCrossings(d, d.loops(), 2000);

  // Two separate components are fine too.
  PolygonDomain two({ box(0, 0, 1, 1), box(2, 0, 3, 1) });
  EXPECT_DOUBLE_EQ(two.area(), 2);
  EXPECT_FALSE(two.contains(Point2(1.5, 0.5)));
  EXPECT_EQ(two.convexParts().size(), 2u);
}

// A polygon with a hole written as one "keyhole" loop (outer boundary,
// bridge to the hole, the hole, the bridge back), as OBJ and GIS exports
// do: the outer loop and the hole, the bridge gone.
TEST(PolygonDomain, KeyholeLoopBecomesOuterBoundaryAndHole)
{
  const PolygonLoop keyhole = { { 0, 0 }, { 4, 0 }, { 4, 4 }, { 0, 4 }, { 0, 2 }, { 1, 2 }, { 1, 3 },
    { 3, 3 }, { 3, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } };
  const PolygonDomain domain({ keyhole });
  EXPECT_DOUBLE_EQ(domain.area(), 16.0 - 4.0);
  ASSERT_EQ(domain.loops().size(), 2u);
  EXPECT_EQ(domain.loops()[0].size(), 5u); // the square, through the bridge's end (0, 2)
  EXPECT_EQ(domain.loops()[1].size(), 5u); // the hole, through the bridge's end (1, 2)
  EXPECT_GT(signedArea(domain.loops()[0]), 0.0);
  EXPECT_LT(signedArea(domain.loops()[1]), 0.0);
  EXPECT_TRUE(domain.contains({ 0.5, 2.0 }));  // where the bridge was
  EXPECT_FALSE(domain.contains({ 2.0, 2.0 })); // in the hole
  // Sources still name the given loop's vertices.
  for (const PolygonDomain::VertexSource& source : domain.triangulationVertexSources())
  {
    EXPECT_EQ(source.Loop, 0);
    EXPECT_EQ(keyhole[source.Vertex], domain.triangulationVertices()[&source - &domain.triangulationVertexSources()[0]]);
  }
  // A spike (there and back along one line) adds nothing.
  const PolygonDomain spiked({ { { 0, 0 }, { 2, 0 }, { 3, 0 }, { 2, 0 }, { 2, 2 }, { 0, 2 } } });
  EXPECT_DOUBLE_EQ(spiked.area(), 4.0);
  EXPECT_EQ(spiked.loops().size(), 1u);
  // A figure eight: its two halves touch at (2, 1), which is allowed.
  const PolygonDomain eight({ { { 0, 0 }, { 2, 1 }, { 4, 0 }, { 4, 2 }, { 2, 1 }, { 0, 2 } } });
  EXPECT_DOUBLE_EQ(eight.area(), 4.0);
  EXPECT_EQ(eight.loops().size(), 2u);
}

TEST(PolygonDomain, DuplicateVerticesAreDroppedAndSourcesKept)
{
  PolygonDomain d({ { { 0, 0 }, { 0, 0 }, { 2, 0 }, { 2, 2 }, { 2, 2 }, { 2, 2 }, { 0, 2 }, { 0, 0 } } });
  ASSERT_EQ(d.loops()[0].size(), 4u);
  EXPECT_DOUBLE_EQ(d.area(), 4);
  const auto& sources = d.triangulationVertexSources();
  ASSERT_EQ(sources.size(), 4u);
  EXPECT_EQ(sources[0].Vertex, 0);
  EXPECT_EQ(sources[1].Vertex, 2);
  EXPECT_EQ(sources[2].Vertex, 3);
  EXPECT_EQ(sources[3].Vertex, 6);
  for (std::size_t k = 0; k < sources.size(); ++k)
  {
    EXPECT_EQ(sources[k].Loop, 0);
  }
  // Sources of a second loop, whose orientation is reversed (a hole given CCW).
  PolygonDomain h({ box(0, 0, 4, 4), box(1, 1, 2, 2) });
  const auto& V = h.triangulationVertices();
  const std::vector<PolygonLoop> input = { box(0, 0, 4, 4), box(1, 1, 2, 2) };
  for (std::size_t k = 0; k < V.size(); ++k)
  {
    const auto s = h.triangulationVertexSources()[k];
    EXPECT_EQ(V[k], input[s.Loop][s.Vertex]);
  }
}

TEST(PolygonDomain, BadInputsRaiseClearErrors)
{
  expectInvalid({}, { "no loops" });
  expectInvalid({ {} }, { "loop 0", "0 distinct" });
  expectInvalid({ { { 0, 0 }, { 1, 0 } } }, { "loop 0", "2 distinct" });
  expectInvalid({ { { 0, 0 }, { 1, 0 }, { 0, 0 } } }, { "loop 0", "2 distinct" });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectInvalid({ { { 0, 0 }, { 1, 0 }, { nan, 1 } } }, { "loop 0 vertex 2", "non-finite" });
  expectInvalid({ box(0, 0, 4, 4), { { 1, 1 }, { 2, 1 }, { 2, inf } } }, { "loop 1 vertex 2", "non-finite" });
  // Zero area.
  expectInvalid({ { { 0, 0 }, { 1, 1 }, { 2, 2 }, { 3, 3 } } }, { "loop 0", "zero area", "collinear" });
  expectInvalid({ { { 0, 0 }, { 1, 0 }, { 0, 0 }, { 1, 0 } } }, { "loop 0", "zero area" });
  // Bow tie: edge 1 crosses edge 3.
  expectInvalid({ { { 0, 0 }, { 2, 2 }, { 2, 0 }, { 0, 2 } } },
    { "loop 0 intersects itself", "crosses", "edge 0", "edge 2", "(0, 0)", "(2, 2)" });
  // Two distinct points at one position (a triangulation's boundary).
  expectInvalidTriangulation({ { 0, 0 }, { 1, 0 }, { 0, 1 }, { 1, 0 }, { 2, 0 }, { 1, 1 } },
    { { 0, 1, 2 }, { 3, 4, 5 } }, "are both at (1, 0)");
  // A vertex of the loop on one of its own edges.
  expectInvalid({ { { 0, 0 }, { 4, 0 }, { 4, 4 }, { 2, 0 }, { 0, 4 } } }, { "loop 0", "touches itself", "lies on" });
  // Two loops crossing.
  expectInvalid({ box(0, 0, 2, 2), box(1, 1, 3, 3) }, { "loop 0 and loop 1 intersect", "crosses" });
  // A hole crossing the outer boundary.
  expectInvalid({ box(0, 0, 4, 4), box(3, 1, 5, 2) }, { "intersect", "loop 1 edge" });
  // A hole vertex on an outer edge.
  expectInvalid({ box(0, 0, 4, 4), { { 2, 0 }, { 3, 1 }, { 1, 1 } } },
    { "touch", "loop 1 vertex 0", "(2, 0)", "lies on loop 0 edge 0" });
  // Two squares side by side sharing part of an edge (collinear overlap).
  expectInvalid({ box(0, 0, 1, 1), box(1, 0.5, 2, 1.5) }, { "loop 0", "loop 1" });
  // Overlapping collinear edges whose vertices do not lie on each other's... (one contains the other).
  expectInvalid({ box(0, 0, 4, 4), { { 0, 4 }, { 4, 4 }, { 2, 6 } } }, { "loop 0", "loop 1" });
  expectInvalid({ { { 0, 0 }, { 3, 0 }, { 3, 3 }, { 0, 3 } }, { { 1, 0 }, { 2, 0 }, { 1.5, -1 } } }, { "loop 0", "loop 1" });
  // The same loop twice; two squares sharing a whole edge.
  expectInvalid({ box(0, 0, 1, 1), box(0, 0, 1, 1) }, { "loop 0 and loop 1", "overlaps" });
  expectInvalid({ box(0, 0, 1, 1), box(1, 0, 2, 1) }, { "loop 0 and loop 1", "overlaps", "(1, 0)", "(1, 1)" });
  // Only loops without area.
  expectInvalid({ { { 0, 0 }, { 1, 1 }, { 2, 2 } }, { { 0, 0 }, { 1, 0 } } }, { "loop 0", "zero area" });
  // Overflowing area.
  expectInvalid({ box(-1e300, -1e300, 1e300, 1e300) }, { "area" });
}

TEST(PolygonDomain, LoopsTouchingAtSharedVerticesAndLoopsWithoutArea)
{
  // Natural Earth's countries (world-atlas 1:50m) have both: Brunei's two
  // parts meet at one point, Canada has a lake touching its shore at a
  // vertex, North Korea and Antarctica rings that collapsed to a point or a
  // line when the coordinates were rounded. Each used to be refused.
  // Two squares meeting at a corner (a multipolygon).
  {
    PolygonDomain d({ box(0, 0, 1, 1), box(1, 1, 2, 2) });
    EXPECT_DOUBLE_EQ(d.area(), 2.0);
    EXPECT_TRUE(d.contains({ 1, 1 }));
    EXPECT_TRUE(d.contains({ 0.5, 0.5 }));
    EXPECT_TRUE(d.contains({ 1.5, 1.5 }));
    EXPECT_FALSE(d.contains({ 1.5, 0.5 }));
    EXPECT_FALSE(d.contains({ 0.5, 1.5 }));
    EXPECT_EQ(d.triangulationVertices().size(), 7u); // the shared corner once
    checkPartition(d, false);
    checkPartition(d, true);
  }
  // A hole touching the outer boundary at a vertex; the hole given
  // counter-clockwise is normalised to clockwise.
  {
    PolygonDomain d({ box(0, 0, 4, 4), { { 0, 0 }, { 2, 1 }, { 1, 2 } } });
    EXPECT_DOUBLE_EQ(d.area(), 16.0 - 1.5);
    ASSERT_EQ(d.loops().size(), 2u);
    EXPECT_LT(signedArea(d.loops()[1]), 0);
    EXPECT_TRUE(d.contains({ 0, 0 }));
    EXPECT_FALSE(d.contains({ 1, 1 }));
    EXPECT_TRUE(d.contains({ 3, 1 }));
    checkPartition(d, false);
  }
  // A figure eight: one loop touching itself at (1, 1), two triangles.
  {
    PolygonDomain d({ { { 0, 0 }, { 1, 1 }, { 2, 0 }, { 2, 2 }, { 1, 1 }, { 0, 2 } } });
    EXPECT_DOUBLE_EQ(d.area(), 2.0);
    EXPECT_EQ(d.triangles().size(), 2u);
    EXPECT_FALSE(d.contains({ 1, 0.5 }));
    EXPECT_TRUE(d.contains({ 1.5, 1 }));
  }
  // A square whose boundary runs into a lobe from a vertex and back (the
  // lobe a hole, as in polygon files that draw holes that way).
  {
    PolygonDomain d({ { { 0, 0 }, { 2, 0 }, { 1, 1 }, { 2, 2 }, { 3, 1 }, { 2, 0 }, { 4, 0 }, { 4, 4 }, { 0, 4 } } });
    EXPECT_DOUBLE_EQ(d.area(), 16.0 - 2.0);
    EXPECT_FALSE(d.contains({ 2, 1 }));
    EXPECT_TRUE(d.contains({ 2, 3 }));
    checkPartition(d, false);
  }
  // Loops without area are left out: a point, a segment, a flat loop.
  {
    PolygonDomain d({ { { 5, 5 }, { 5, 5 }, { 5, 5 } }, box(0, 0, 4, 4), { { 1, 1 }, { 2, 2 }, { 1, 1 } },
      { { 6, 0 }, { 7, 0 }, { 8, 0 } } });
    EXPECT_DOUBLE_EQ(d.area(), 16.0);
    ASSERT_EQ(d.loops().size(), 1u);
    EXPECT_EQ(d.triangulationVertices().size(), 4u);
    ASSERT_EQ(d.triangulationVertexSources().size(), 4u);
    EXPECT_EQ(d.triangulationVertexSources()[0].Loop, 1);
    EXPECT_FALSE(d.contains({ 5, 5 }));
  }
  // Zero-width spikes are cut off: a folding back onto the previous edge
  // (its tip (4, 0)), a spike out and back to the same point across the
  // loop's seam, and one whose removal leaves a spike behind it.
  {
    PolygonDomain d({ { { 0, 0 }, { 4, 0 }, { 2, 0 }, { 2, 3 } } });
    EXPECT_DOUBLE_EQ(d.area(), 3.0);
    EXPECT_EQ(d.triangulationVertices().size(), 3u);
    EXPECT_FALSE(d.contains({ 3, 0 }));
  }
  {
    PolygonDomain d({ { { 5, 2 }, { 4, 2 }, { 4, 4 }, { 0, 4 }, { 0, 0 }, { 4, 0 }, { 4, 2 } } });
    EXPECT_DOUBLE_EQ(d.area(), 16.0);
    EXPECT_EQ(d.triangulationVertices().size(), 5u); // (5, 2) and one (4, 2) gone
  }
  {
    PolygonDomain d({ { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 2, 3 }, { 2, 2 }, { 2, 1 }, { 2, 2 }, { 0, 2 } } });
    EXPECT_DOUBLE_EQ(d.area(), 4.0);
    EXPECT_EQ(d.triangulationVertices().size(), 5u); // (2, 3) and then (2, 2) gone
  }
  // Names in messages are the loops as given, counting those left out.
  expectInvalid({ { { 5, 5 }, { 5, 5 }, { 5, 5 } }, box(0, 0, 2, 2), box(1, 1, 3, 3) },
    { "loop 1 and loop 2 intersect" });
}

TEST(PolygonDomain, ContainsOnBoundaryVerticesHolesAndFarAway)
{
  // Integer coordinates: edge midpoints are exactly on the edges.
  const PolygonLoop outer = { { 0, 0 }, { 8, 0 }, { 8, 4 }, { 4, 8 }, { 0, 4 } };
  const PolygonLoop hole = { { 2, 2 }, { 4, 1 }, { 6, 2 }, { 4, 4 } };
  PolygonDomain d({ outer, hole });
  for (const PolygonLoop& loop : { outer, hole })
  {
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      const Point2& a = loop[k];
      const Point2& b = loop[(k + 1) % loop.size()];
      EXPECT_TRUE(d.contains(a)) << a.transpose();
      EXPECT_TRUE(d.contains(0.5 * (a + b))) << (0.5 * (a + b)).transpose();
      EXPECT_TRUE(d.contains(0.25 * (3 * a + b)));
      EXPECT_GE(d.locateTriangle(a), 0);
      EXPECT_GE(d.locateTriangle(0.5 * (a + b)), 0);
    }
  }
  EXPECT_FALSE(d.contains(Point2(4, 2)));   // in the hole
  EXPECT_FALSE(d.contains(Point2(4, 3.5))); // in the hole
  EXPECT_TRUE(d.contains(Point2(4, 0.5)));
  EXPECT_FALSE(d.contains(Point2(4, -1e-300)));
  EXPECT_FALSE(d.contains(Point2(std::nextafter(8.0, 9.0), 2)));
  EXPECT_TRUE(d.contains(Point2(8, 2)));
  EXPECT_FALSE(d.contains(Point2(1e300, 0)));
  EXPECT_FALSE(d.contains(Point2(-1e300, -1e300)));
  EXPECT_FALSE(d.contains(Point2(std::numeric_limits<double>::quiet_NaN(), 1)));
  EXPECT_FALSE(d.contains(Point2(1, std::numeric_limits<double>::infinity())));
  EXPECT_EQ(d.locateTriangle(Point2(4, 2)), -1);
  EXPECT_EQ(d.locateTriangle(Point2(100, 2), 0), -1);
  EXPECT_DOUBLE_EQ(d.area(), 48 - 6);
  checkContainsAgainstCrossings(d, d.loops(), 4000);
  // Just inside / just outside an oblique edge (4,8)-(0,4): y = x + 4.
  EXPECT_TRUE(d.contains(Point2(1, 5)));
  EXPECT_FALSE(d.contains(Point2(1, std::nextafter(5.0, 6.0))));
  EXPECT_TRUE(d.contains(Point2(1, std::nextafter(5.0, 4.0))));
}

TEST(PolygonDomain, LocateTriangleAgreesWithContains)
{
  PolygonDomain d({ star(9, 3, 1.2), regularPolygon(7, 0.6, Point2(0.1, 0)) });
  const auto& V = d.triangulationVertices();
  const auto& T = d.triangles();
  int hint = -1, inside = 0;
  cvt::RandomGenerator random(5);
  for (const Point2& p : randomPoints(d, 5000, 3))
  {
    const int t = d.locateTriangle(p);
    const int th = d.locateTriangle(p, hint);
    const int tr = d.locateTriangle(p, int(random.index(T.size())));
    EXPECT_EQ(t >= 0, d.contains(p));
    EXPECT_EQ(th >= 0, d.contains(p));
    EXPECT_EQ(tr >= 0, d.contains(p));
    for (int found : { t, th, tr })
    {
      if (found >= 0)
      {
        const auto& tri = T[found];
        // Closed-triangle test in doubles with a rounding allowance.
        for (int k = 0; k < 3; ++k)
        {
          const Point2& a = V[tri[k]];
          const Point2& b = V[tri[(k + 1) % 3]];
          EXPECT_GE(cross(b - a, p - a), -1e-13);
        }
      }
    }
    if (t >= 0)
    {
      hint = t;
      ++inside;
    }
  }
  EXPECT_GT(inside, 1000);
}

TEST(PolygonDomain, PartsOverlappingMatchesBruteForce)
{
  PolygonDomain d({ star(11, 4, 1.5), box(-0.5, -0.5, 0.5, 0.5), regularPolygon(6, 0.3, Point2(2, 0)) });
  for (bool trianglesOnly : { false, true })
  {
    const auto& parts = d.convexParts(trianglesOnly);
    ASSERT_GT(parts.size(), 5u);
    cvt::RandomGenerator random(trianglesOnly ? 2 : 1);
    std::vector<int> hits;
    for (int trial = 0; trial < 3000; ++trial)
    {
      const double size = trial % 3 == 0 ? 2.0 : (trial % 3 == 1 ? 0.2 : 8.0);
      Point2 lo(random.uniform(-5, 5), random.uniform(-5, 5));
      Point2 hi = lo + Point2(size * random.uniform(), size * random.uniform());
      d.partsOverlapping(lo, hi, hits, trianglesOnly);
      std::vector<int> expected;
      for (std::size_t q = 0; q < parts.size(); ++q)
      {
        if (parts[q].Lower.x() <= hi.x() && lo.x() <= parts[q].Upper.x() &&
          parts[q].Lower.y() <= hi.y() && lo.y() <= parts[q].Upper.y())
        {
          expected.push_back(int(q));
        }
      }
      ASSERT_EQ(hits, expected) << "box " << lo.transpose() << " / " << hi.transpose();
    }
    // A point box on a part corner and the whole plane.
    d.partsOverlapping(parts[0].Vertices[0], parts[0].Vertices[0], hits, trianglesOnly);
    EXPECT_TRUE(std::find(hits.begin(), hits.end(), 0) != hits.end());
    d.partsOverlapping(Point2(-1e300, -1e300), Point2(1e300, 1e300), hits, trianglesOnly);
    EXPECT_EQ(hits.size(), parts.size());
  }
  // With triangles only, part k is triangle k.
  const auto& tparts = d.convexParts(true);
  ASSERT_EQ(tparts.size(), d.triangles().size());
  for (std::size_t t = 0; t < tparts.size(); ++t)
  {
    EXPECT_EQ(tparts[t].Triangles, std::vector<int>{ int(t) });
    EXPECT_EQ(tparts[t].Vertices[0], d.triangulationVertices()[d.triangles()[t][0]]);
  }
}

TEST(PolygonDomain, FromTriangulationRoundTrip)
{
  PolygonDomain d({ star(5, 3, 1), box(-0.4, -0.4, 0.4, 0.4) });
  PolygonDomain r = PolygonDomain::fromTriangulation(d.triangulationVertices(), d.triangles());
  EXPECT_NEAR(r.area(), d.area(), 1e-14 * d.area());
  EXPECT_EQ(r.triangles(), d.triangles());
  EXPECT_EQ(r.loops().size(), 2u);
  double loopArea = 0;
  for (const auto& loop : r.loops())
  {
    loopArea += signedArea(loop);
  }
  EXPECT_NEAR(loopArea, d.area(), 1e-13);
  for (const Point2& p : randomPoints(d, 2000, 9))
  {
    EXPECT_EQ(r.contains(p), d.contains(p));
  }
  checkPartition(r, false);
  EXPECT_EQ(r.triangulationVertexSources()[3].Loop, -1);
  EXPECT_EQ(r.triangulationVertexSources()[3].Vertex, 3);

  // Clockwise triangles are turned round.
  std::vector<std::array<int, 3>> cw = d.triangles();
  for (auto& t : cw)
  {
    std::swap(t[0], t[1]);
  }
  PolygonDomain c = PolygonDomain::fromTriangulation(d.triangulationVertices(), cw);
  EXPECT_NEAR(c.area(), d.area(), 1e-14 * d.area());
  for (const auto& t : c.triangles())
  {
    const auto& V = c.triangulationVertices();
    EXPECT_GT(triangleArea(V[t[0]], V[t[1]], V[t[2]]), 0);
  }
}

TEST(PolygonDomain, FromTriangulationWithInteriorVertices)
{
  // A k x k grid of squares in [0,2]^2, each split into two triangles, plus
  // an unused point: area 4, one boundary loop, interior vertices.
  const int k = 6;
  std::vector<Point2> points;
  for (int j = 0; j <= k; ++j)
  {
    for (int i = 0; i <= k; ++i)
    {
      points.emplace_back(2.0 * i / k, 2.0 * j / k);
    }
  }
  points.emplace_back(10, 10); // not used by any triangle
  std::vector<std::array<int, 3>> tris;
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      const int a = j * (k + 1) + i, b = a + 1, c = a + k + 2, e = a + k + 1;
      tris.push_back({ a, b, c });
      tris.push_back({ a, c, e });
    }
  }
  PolygonDomain d = PolygonDomain::fromTriangulation(points, tris);
  EXPECT_NEAR(d.area(), 4.0, 1e-14);
  EXPECT_EQ(d.triangulationVertices().size(), points.size());
  EXPECT_EQ(d.upperCorner(), Point2(2, 2)); // the unused point is not in the domain
  ASSERT_EQ(d.loops().size(), 1u);
  EXPECT_EQ(d.loops()[0].size(), std::size_t(4 * k));
  EXPECT_GT(signedArea(d.loops()[0]), 0);
  checkPartition(d, false);
  checkPartition(d, true);
  EXPECT_TRUE(d.contains(Point2(1, 1)));
  EXPECT_TRUE(d.contains(Point2(2, 0.5)));
  EXPECT_FALSE(d.contains(Point2(10, 10)));
  const int t = d.locateTriangle(Point2(0.05, 0.01));
  EXPECT_EQ(t, 0);
  EXPECT_EQ(d.locateTriangle(Point2(1.99, 1.995), 0), int(tris.size()) - 1);
}

TEST(PolygonDomain, BadTriangulationsRaiseClearErrors)
{
  const std::vector<Point2> p = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 }, { 2, 2 }, { 0.5, -1 }, { 0.5, 0.2 } };
  expectInvalidTriangulation({}, {}, "empty");
  expectInvalidTriangulation(p, {}, "empty");
  expectInvalidTriangulation(p, { { 0, 1, 7 } }, "triangle 0 refers to point 7");
  expectInvalidTriangulation(p, { { 0, 1, 2 }, { -1, 1, 2 } }, "triangle 1 refers to point -1");
  expectInvalidTriangulation(p, { { 0, 1, 1 } }, "triangle 0 (points 0, 1, 1) is degenerate");
  expectInvalidTriangulation({ { 0, 0 }, { 1, 1 }, { 2, 2 } }, { { 0, 1, 2 } }, "degenerate");
  expectInvalidTriangulation({ { 0, 0 }, { 1, 0 }, { std::nan(""), 1 } }, { { 0, 1, 2 } }, "point 2 has a non-finite");
  // Three triangles on one edge.
  expectInvalidTriangulation(p, { { 0, 1, 2 }, { 0, 1, 5 }, { 0, 1, 3 } }, "not edge-manifold");
  // Two triangles on the same side of their shared edge.
  expectInvalidTriangulation(p, { { 0, 1, 2 }, { 0, 1, 6 } }, "overlap");
  // Two triangles sharing only a vertex (bow tie).
  expectInvalidTriangulation({ { 0, 0 }, { 1, 0 }, { 1, 1 }, { 2, 1 }, { 2, 2 } }, { { 0, 1, 2 }, { 2, 3, 4 } },
    "not simple at point 2");
  // Two separate triangles crossing each other.
  expectInvalidTriangulation({ { 0, 0 }, { 2, 0 }, { 0, 2 }, { 1, 1.5 }, { 1, -1 }, { 3, 1 } },
    { { 0, 1, 2 }, { 3, 4, 5 } }, "intersect");
  // A triangle inside another one (consistently oriented, no shared edge):
  // the inner boundary is taken as a hole, whose orientation is wrong.
  expectInvalidTriangulation({ { 0, 0 }, { 4, 0 }, { 0, 4 }, { 1, 1 }, { 2, 1 }, { 1, 2 } },
    { { 0, 1, 2 }, { 3, 4, 5 } }, "overlap");
}

TEST(PolygonDomain, FromTriangulationFoldedMeshIsRejected)
{
  // A fan whose angles at the centre add to 720 degrees: locally consistent,
  // every edge shared by two oppositely oriented triangles, but it covers the
  // plane around the centre twice.
  std::vector<Point2> points = { { 0, 0 } };
  const int n = 10;
  for (int k = 0; k < n; ++k)
  {
    const double a = 4 * Pi * k / n; // goes round twice
    points.emplace_back((k % 2 == 0 ? 1.0 : 1.3) * std::cos(a), (k % 2 == 0 ? 1.0 : 1.3) * std::sin(a));
  }
  std::vector<std::array<int, 3>> tris;
  for (int k = 0; k < n; ++k)
  {
    tris.push_back({ 0, 1 + k, 1 + (k + 1) % n });
  }
  EXPECT_THROW(PolygonDomain::fromTriangulation(points, tris), InvalidDomainError);
}

/// Whether segment [a, b] meets the closed box (independent oracle: clip the
/// segment's parameter interval by the four slabs).
bool segmentMeetsBox(const Point2& a, const Point2& b, const Point2& lo, const Point2& hi)
{
  double t0 = 0, t1 = 1;
  for (int axis = 0; axis < 2; ++axis)
  {
    const double d = b[axis] - a[axis];
    if (d == 0)
    {
      if (a[axis] < lo[axis] || a[axis] > hi[axis])
      {
        return false;
      }
      continue;
    }
    double ta = (lo[axis] - a[axis]) / d, tb = (hi[axis] - a[axis]) / d;
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

TEST(PolygonDomain, ContainsBoxIsConservativeAndUseful)
{
  for (const auto& loops : { std::vector<PolygonLoop>{ regularPolygon(8, 2.0) },
         std::vector<PolygonLoop>{ star(9, 3, 1.2), regularPolygon(7, 0.6, Point2(0.1, 0)) } })
  {
    PolygonDomain d(loops);
    cvt::RandomGenerator random(12);
    int inside = 0, deepInside = 0;
    for (int trial = 0; trial < 20000; ++trial)
    {
      const Point2 c(random.uniform(-3.2, 3.2), random.uniform(-3.2, 3.2));
      const double h = 0.01 + 0.1 * random.uniform();
      const Point2 lo = c - Point2(h, h), hi = c + Point2(h, h);
      // Exact truth: the box is inside iff its centre is and no loop edge meets it.
      bool truth = insideByCrossings(loops, c);
      for (const PolygonLoop& loop : loops)
      {
        for (std::size_t k = 0; k < loop.size() && truth; ++k)
        {
          truth = !segmentMeetsBox(loop[k], loop[(k + 1) % loop.size()], lo, hi);
        }
      }
      const bool answer = d.containsBox(lo, hi);
      if (answer)
      {
        ++inside;
        EXPECT_TRUE(truth) << "box around " << c.transpose() << " half-size " << h;
      }
      // Useful: far from the boundary (two grid cells plus the box) it says yes.
      const double cell = (d.upperCorner() - d.lowerCorner()).maxCoeff() / 64;
      if (truth && distanceToBoundary(loops, c) > 1.5 * h + 3 * cell)
      {
        ++deepInside;
        EXPECT_TRUE(answer) << "box around " << c.transpose() << " half-size " << h;
      }
    }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(deepInside, 100); // the case was exercised
    EXPECT_FALSE(d.containsBox(d.lowerCorner(), d.upperCorner()));
    EXPECT_FALSE(d.containsBox(Point2(10, 10), Point2(11, 11)));
  }
}

TEST(PolygonDomain, ClosestPoint)
{
  PolygonDomain d({ box(0, 0, 4, 4), box(1, 1, 3, 3) });
  EXPECT_EQ(d.closestPoint(Point2(0.5, 0.5)), Point2(0.5, 0.5));
  EXPECT_EQ(d.closestPoint(Point2(-1, 2)), Point2(0, 2));
  EXPECT_EQ(d.closestPoint(Point2(5, 6)), Point2(4, 4));
  EXPECT_EQ(d.closestPoint(Point2(2, 1.25)), Point2(2, 1)); // in the hole
  PolygonDomain o({ regularPolygon(8, 2.0) });
  cvt::RandomGenerator random(4);
  for (int i = 0; i < 2000; ++i)
  {
    const Point2 p(random.uniform(-4, 4), random.uniform(-4, 4));
    const Point2 q = o.closestPoint(p);
    EXPECT_TRUE(o.contains(q));
    // No boundary point is nearer (up to rounding).
    EXPECT_LE((p - q).norm(), (o.contains(p) ? 0.0 : distanceToBoundary(o.loops(), p)) + 1e-12);
  }
}

TEST(PolygonDomain, ConcurrentQueriesAgreeWithSerial)
{
  PolygonDomain d({ star(13, 3, 1), regularPolygon(9, 0.5) });
  const std::vector<Point2> points = randomPoints(d, 4000, 21);
  std::vector<char> serial;
  for (const Point2& p : points)
  {
    serial.push_back(d.contains(p));
  }
  PolygonDomain copy = d; // shares the data
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int w = 0; w < 4; ++w)
  {
    threads.emplace_back([&, w]() {
      const PolygonDomain& dom = w % 2 ? copy : d;
      std::vector<int> hits;
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        const Point2& p = points[i];
        if (char(dom.contains(p)) != serial[i] || (dom.locateTriangle(p, int(i % 7)) >= 0) != bool(serial[i]))
        {
          ++mismatches[w];
        }
        // The first call builds the per-triangle parts: concurrently.
        dom.partsOverlapping(p, p + Point2(0.1, 0.1), hits, w < 2);
      }
    });
  }
  for (auto& t : threads)
  {
    t.join();
  }
  for (int w = 0; w < 4; ++w)
  {
    EXPECT_EQ(mismatches[w], 0);
  }
  EXPECT_EQ(&d.convexParts(true), &copy.convexParts(true));
  // A moved-from domain stays usable.
  PolygonDomain moved = std::move(copy);
  EXPECT_EQ(moved.area(), d.area());
  EXPECT_EQ(copy.area(), d.area()); // NOLINT(bugprone-use-after-move): documented behaviour
}

TEST(PolygonDomain, RealCountryOutlineWithHoleAndIsland)
{
  // South Africa (Natural Earth 1:50m): a non-convex mainland, the hole of
  // Lesotho, and the Prince Edward Islands; rings closed as stored.
  const std::vector<PolygonLoop> loops = readLoopFile(VTKCVT_TEST_DATA_DIR "/SouthAfrica.txt");
  ASSERT_EQ(loops.size(), 3u);
  PolygonDomain d(loops);
  // Shoelace areas of the rings as read (the closing vertex adds nothing).
  const double expected =
    std::abs(signedArea(loops[0])) - std::abs(signedArea(loops[1])) + std::abs(signedArea(loops[2]));
  EXPECT_NEAR(d.area(), expected, 1e-12 * expected);
  ASSERT_EQ(d.loops().size(), 3u);
  EXPECT_EQ(d.loops()[0].size(), loops[0].size() - 1); // closing duplicate dropped
  EXPECT_GT(signedArea(d.loops()[0]), 0);
  EXPECT_LT(signedArea(d.loops()[1]), 0);
  EXPECT_GT(signedArea(d.loops()[2]), 0);
  // n vertices, h holes, c components: n + 2h - 2c triangles.
  const std::size_t n = loops[0].size() + loops[1].size() + loops[2].size() - 3;
  EXPECT_EQ(d.triangles().size(), n + 2 * 1 - 2 * 2);
  EXPECT_FALSE(d.isConvex());
  checkPartition(d, false);
  checkPartition(d, true);
  EXPECT_TRUE(d.contains(Point2(28.04, -26.20)));  // Johannesburg
  EXPECT_TRUE(d.contains(Point2(26.22, -29.12)));  // Bloemfontein
  EXPECT_TRUE(d.contains(Point2(37.76, -46.90)));  // Marion Island
  EXPECT_FALSE(d.contains(Point2(28.20, -29.68))); // Lesotho
  EXPECT_FALSE(d.contains(Point2(25.91, -24.65))); // Gaborone, Botswana
  EXPECT_FALSE(d.contains(Point2(32.57, -25.97))); // Maputo, Mozambique
  for (const PolygonLoop& loop : loops)
  {
    for (const Point2& v : loop)
    {
      EXPECT_TRUE(d.contains(v));
    }
  }
  checkContainsAgainstCrossings(d, loops, 4000);
  int hint = -1;
  for (const Point2& p : randomPoints(d, 4000, 77))
  {
    const int t = d.locateTriangle(p, hint);
    EXPECT_EQ(t >= 0, d.contains(p));
    hint = t >= 0 ? t : hint;
  }
}

namespace
{
// Exact predicates for small integer coordinates (independent oracle).
long long orientInt(const Point2& a, const Point2& b, const Point2& c)
{
  const long long ux = llround(b.x() - a.x()), uy = llround(b.y() - a.y());
  const long long vx = llround(c.x() - a.x()), vy = llround(c.y() - a.y());
  const long long d = ux * vy - uy * vx;
  return (d > 0) - (d < 0);
}

bool onSegmentInt(const Point2& a, const Point2& b, const Point2& p)
{
  return orientInt(a, b, p) == 0 && std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
    std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segmentsMeetInt(const Point2& a, const Point2& b, const Point2& c, const Point2& d)
{
  const long long o1 = orientInt(a, b, c), o2 = orientInt(a, b, d);
  const long long o3 = orientInt(c, d, a), o4 = orientInt(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0)
  {
    return true;
  }
  return onSegmentInt(a, b, c) || onSegmentInt(a, b, d) || onSegmentInt(c, d, a) || onSegmentInt(c, d, b);
}

/// A loop through a point twice is two loops (PolygonDomain undoes keyhole
/// bridges so): split at the repeated point with the smallest first index,
/// recursively; split-off pieces with fewer than 3 points or all on one
/// line (a bridge, a spike) have no area and are dropped.
void splitLoop(const PolygonLoop& loop, bool whole, std::vector<PolygonLoop>& out)
{
  for (std::size_t i = 0; i < loop.size(); ++i)
  {
    for (std::size_t j = i + 1; j < loop.size(); ++j)
    {
      if (loop[i] == loop[j])
      {
        splitLoop(PolygonLoop(loop.begin() + i, loop.begin() + j), false, out);
        PolygonLoop rest(loop.begin() + j, loop.end());
        rest.insert(rest.end(), loop.begin(), loop.begin() + i);
        splitLoop(rest, false, out);
        return;
      }
    }
  }
  bool flat = loop.size() < 3;
  if (!flat && !whole)
  {
    flat = true;
    for (std::size_t k = 2; k < loop.size() && flat; ++k)
    {
      flat = orientInt(loop[0], loop[1], loop[k]) == 0;
    }
  }
  if (whole || !flat)
  {
    out.push_back(loop);
  }
}

/// Brute force, O(n^2): loops (after dropping consecutive and closing
/// duplicates and spike tips, dropping loops of < 3 vertices or flat ones,
/// and splitting at repeated points; at least one must remain) meet only at
/// shared vertices: two edges meet nowhere except at a common endpoint,
/// without folding back onto each other, and are never the same edge; at a
/// point several loop visits pass through, no two visits cross (their edge
/// pairs do not interleave around the point).
bool validByBruteForce(std::vector<PolygonLoop> input)
{
  std::vector<PolygonLoop> loops;
  for (PolygonLoop& loop : input)
  {
    PolygonLoop clean;
    for (const Point2& v : loop)
    {
      if (clean.empty() || clean.back() != v)
      {
        clean.push_back(v);
      }
    }
    while (clean.size() > 1 && clean.back() == clean.front())
    {
      clean.pop_back();
    }
    // Spike tips: cyclically, a vertex whose neighbours are collinear with
    // it on the same side goes (and a duplicate that leaves), until none.
    for (bool changed = true; changed && clean.size() >= 3;)
    {
      changed = false;
      const std::size_t n = clean.size();
      for (std::size_t k = 0; k < n; ++k)
      {
        const Point2& p = clean[(k + n - 1) % n];
        const Point2& q = clean[k];
        const Point2& r = clean[(k + 1) % n];
        if (orientInt(p, q, r) == 0 && (p - q).dot(r - q) > 0)
        {
          clean.erase(clean.begin() + long(k));
          const std::size_t m = clean.size(), at = k % m, before = (k + m - 1) % m;
          if (m > 1 && clean[at] == clean[before])
          {
            clean.erase(clean.begin() + long(at));
          }
          changed = true;
          break;
        }
      }
    }
    if (clean.size() < 3)
    {
      continue;
    }
    bool flat = true;
    for (std::size_t k = 2; k < clean.size() && flat; ++k)
    {
      flat = orientInt(clean[0], clean[1], clean[k]) == 0;
    }
    if (!flat)
    {
      splitLoop(clean, true, loops);
    }
  }
  if (loops.empty())
  {
    return false;
  }
  struct Edge
  {
    Point2 A, B;
  };
  std::vector<Edge> edges;
  for (const PolygonLoop& loop : loops)
  {
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      edges.push_back({ loop[k], loop[(k + 1) % loop.size()] });
    }
  }
  for (std::size_t i = 0; i < edges.size(); ++i)
  {
    for (std::size_t j = i + 1; j < edges.size(); ++j)
    {
      const Edge& e = edges[i];
      const Edge& f = edges[j];
      const bool a = e.A == f.A || e.A == f.B, b = e.B == f.A || e.B == f.B;
      if (a && b)
      {
        return false; // the same edge twice
      }
      if (a || b)
      {
        // A common endpoint s, others u and v: folding back is invalid.
        const Point2& shared = a ? e.A : e.B;
        const Point2& u = a ? e.B : e.A;
        const Point2& v = f.A == shared ? f.B : f.A;
        if (orientInt(u, shared, v) == 0 && (u - shared).dot(v - shared) > 0)
        {
          return false;
        }
        continue;
      }
      if (segmentsMeetInt(e.A, e.B, f.A, f.B))
      {
        return false;
      }
    }
  }
  // Crossings at shared points: each visit of a point is the pair of angles
  // of its incoming and outgoing edges (all distinct: overlaps were refused).
  struct Visit
  {
    Point2 P;
    double In, Out;
  };
  std::vector<Visit> visits;
  for (const PolygonLoop& loop : loops)
  {
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k)
    {
      const Point2& p = loop[k];
      const Point2 u = loop[(k + n - 1) % n] - p, v = loop[(k + 1) % n] - p;
      visits.push_back({ p, std::atan2(u.y(), u.x()), std::atan2(v.y(), v.x()) });
    }
  }
  const double twoPi = 2 * std::acos(-1.0);
  auto between = [twoPi](double from, double to, double x) { // x strictly inside the ccw arc from -> to
    auto wrap = [twoPi](double t) { return t < 0 ? t + twoPi : t; };
    return wrap(x - from) < wrap(to - from);
  };
  for (std::size_t i = 0; i < visits.size(); ++i)
  {
    for (std::size_t j = i + 1; j < visits.size(); ++j)
    {
      if (visits[i].P != visits[j].P)
      {
        continue;
      }
      const Visit& v = visits[i];
      const Visit& w = visits[j];
      if (between(v.In, v.Out, w.In) != between(v.In, v.Out, w.Out))
      {
        return false;
      }
    }
  }
  return true;
}
} // namespace

TEST(PolygonDomain, RandomDegenerateInputsEitherBuildOrRaiseInvalidDomainError)
{
  // Random loops on a small integer grid: full of collinear vertices,
  // repeated points, touching and overlapping edges. Every input must give
  // a valid domain or an InvalidDomainError, nothing else.
  cvt::RandomGenerator random(99);
  int built = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    std::vector<PolygonLoop> loops(1 + random.index(3));
    for (PolygonLoop& loop : loops)
    {
      const int n = 3 + int(random.index(7));
      for (int k = 0; k < n; ++k)
      {
        loop.emplace_back(double(random.index(6)), double(random.index(6)));
      }
    }
    if (trial % 3 == 0) // a valid outer box around small random loops
    {
      loops.insert(loops.begin(), box(-1, -1, 6, 6));
    }
    const bool valid = validByBruteForce(loops);
    try
    {
      PolygonDomain d(loops);
      ++built;
      EXPECT_TRUE(valid) << "accepted an invalid input, trial " << trial;
      // Area from the normalised loops' shoelace sum, the triangles, and parts.
      double shoelace = 0;
      for (const PolygonLoop& loop : d.loops())
      {
        shoelace += signedArea(loop);
      }
      EXPECT_GT(d.area(), 0);
      EXPECT_NEAR(d.area(), shoelace, 1e-12 * (1 + std::abs(shoelace)));
      checkPartition(d, false);
      for (const PolygonLoop& loop : d.loops())
      {
        for (const Point2& v : loop)
        {
          EXPECT_TRUE(d.contains(v));
        }
      }
    }
    catch (const InvalidDomainError& e)
    {
      ++refused;
      EXPECT_FALSE(valid) << "refused a valid input, trial " << trial << ": " << e.what();
    }
  }
  EXPECT_GT(built, 100);
  EXPECT_GT(refused, 100);
  std::cout << "built " << built << ", refused " << refused << "\n";
}

TEST(PolygonDomain, RandomTriangleSetsAreAcceptedOnlyWithoutOverlap)
{
  // Random triangles on a small integer grid (a 4 x 4 grid mesh with some
  // triangles dropped, flipped or replaced by random ones). Accepted sets
  // must have pairwise disjoint triangle interiors (exact separating-axis
  // test on integers) and the sum of their areas as area.
  cvt::RandomGenerator random(7);
  std::vector<Point2> points;
  for (int j = 0; j <= 4; ++j)
  {
    for (int i = 0; i <= 4; ++i)
    {
      points.emplace_back(i, j);
    }
  }
  auto separated = [](const std::array<Point2, 3>& p, const std::array<Point2, 3>& q) {
    for (int k = 0; k < 3; ++k)
    {
      bool allOut = true;
      for (int m = 0; m < 3 && allOut; ++m)
      {
        allOut = orientInt(p[k], p[(k + 1) % 3], q[m]) <= 0;
      }
      if (allOut)
      {
        return true;
      }
    }
    return false;
  };
  int built = 0, refused = 0;
  for (int trial = 0; trial < 700; ++trial)
  {
    std::vector<std::array<int, 3>> tris;
    for (int j = 0; j < 4; ++j)
    {
      for (int i = 0; i < 4; ++i)
      {
        const int a = j * 5 + i, b = a + 1, c = a + 6, e = a + 5;
        for (const std::array<int, 3>& t : { std::array<int, 3>{ a, b, c }, std::array<int, 3>{ a, c, e } })
        {
          const std::uint64_t r = random.index(60);
          if (r < 2)
          {
            continue; // dropped
          }
          if (r == 2)
          {
            tris.push_back({ int(random.index(25)), int(random.index(25)), int(random.index(25)) });
            continue;
          }
          tris.push_back(r == 3 ? std::array<int, 3>{ t[0], t[2], t[1] } : t);
        }
      }
    }
    if (tris.empty())
    {
      continue;
    }
    try
    {
      PolygonDomain d = PolygonDomain::fromTriangulation(points, tris);
      ++built;
      const auto& T = d.triangles();
      double area = 0;
      for (std::size_t s = 0; s < T.size(); ++s)
      {
        const std::array<Point2, 3> p = { points[T[s][0]], points[T[s][1]], points[T[s][2]] };
        ASSERT_GT(orientInt(p[0], p[1], p[2]), 0);
        area += triangleArea(p[0], p[1], p[2]);
        for (std::size_t u = s + 1; u < T.size(); ++u)
        {
          const std::array<Point2, 3> q = { points[T[u][0]], points[T[u][1]], points[T[u][2]] };
          EXPECT_TRUE(separated(p, q) || separated(q, p)) << "trial " << trial << ": triangles " << s << " and " << u << " overlap";
        }
      }
      EXPECT_DOUBLE_EQ(d.area(), area);
      checkPartition(d, false);
    }
    catch (const InvalidDomainError&)
    {
      ++refused;
    }
  }
  EXPECT_GT(built, 50);
  EXPECT_GT(refused, 50);
  std::cout << "built " << built << ", refused " << refused << "\n";
}
