// Thin walls: where two sheets of a surface are closer than the spacing of
// the sites, a cell reaches through to the other sheet. Its component there
// (not holding the site) must not make triangles joining the two sheets:
// the restricted Voronoi diagram gives it to a neighbour on that sheet
// (Voronoi/RestrictedVoronoiSurface.h). Checked on a configuration whose
// stray component is known in closed form, and by remeshing a thin closed
// slab and a thin-walled hollow box: closed manifolds of the right Euler
// characteristic, no triangle across a wall.
#include "Remesh/RestrictedDelaunaySurface.h"
#include "Remesh/SurfaceRemesher.h"
#include "Voronoi/RestrictedVoronoiSurface.h"

#include "SurfaceTestShapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace cvt;
using namespace cvt::testing;

namespace
{
// The closed surface of a hollow box: the cube [-1, 1]^3 outward and the
// cube [-1 + t, 1 - t]^3 inward (facing the cavity between them), two
// components of genus 0.
TriangleSurface hollowBox(int k, double t)
{
  TriangleSurface s = cube(k);
  const TriangleSurface inner = cube(k);
  const int first = static_cast<int>(s.Points.size());
  for (const Point3& p : inner.Points)
  {
    s.Points.push_back((1.0 - t) * p);
  }
  for (const Triangle& t3 : inner.Triangles)
  {
    s.Triangles.push_back({ first + t3[0], first + t3[2], first + t3[1] });
  }
  return s;
}

std::vector<Point3> pointsOf(const SurfaceSites& sites)
{
  std::vector<Point3> points(static_cast<std::size_t>(sites.size()));
  for (Eigen::Index i = 0; i < sites.size(); ++i)
  {
    points[i] = sites.Positions.segment<3>(3 * i);
  }
  return points;
}

// V - E + F of a closed triangle mesh (E = 3F / 2) on `sites` vertices.
long long eulerCharacteristic(const SurfaceRemeshResult& r)
{
  return r.Sites.size() - static_cast<long long>(r.Triangles.size()) / 2;
}

// Both test shapes are two sheets star-shaped about the origin, the outer
// facing away from it and the inner towards it: triangles of the outer
// sheet (all vertices farther than `middle` in the shape's norm) whose
// normal n has n . centre <= 0, and of the inner with n . centre >= 0.
template <typename Norm>
long long trianglesFacingAgainst(const SurfaceRemeshResult& r, double middle, const Norm& norm)
{
  const std::vector<Point3> points = pointsOf(r.Sites);
  long long against = 0;
  for (const Triangle& t : r.Triangles)
  {
    const Eigen::Vector3d n = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    const Point3 centre = (points[t[0]] + points[t[1]] + points[t[2]]) / 3.0;
    const bool outer = norm(points[t[0]]) > middle;
    against += outer ? n.dot(centre) <= 0.0 : n.dot(centre) >= 0.0;
  }
  return against;
}
} // namespace

// Sheet A, the unit square z = 0, holds four sites around q = (0.53, 0.46):
// A_0..A_2 at q + (-a, -a), q + (a, -a), q + (a, a) and A_3 farther out at
// q + (-a', a'); sheet B, a small square at height d over q, holds one site
// x_B = q + (0, 0, d). Where |p - x_B| < |p - A_k| for all k, i.e. for p =
// q + (u, v) with |u + v| < c and -c' < u - v < c, c = (2a^2 - d^2) / (2a),
// c' = (2a'^2 - d^2) / (2a'), sheet A is in B's cell: a rectangle of area
// c (c + c') not connected to B's own piece. Without B the four A cells
// meet there in two RVD vertices, the circumcentres of A_0 A_1 A_2 (q) and
// of A_0 A_2 A_3: the dual triangles are those two (A_3 is outside the
// circle through the others), never one with B, which the whole cells give
// at the rectangle's corners.
TEST(ThinWalls, StrayComponentIsSharedByTheSheetsSites)
{
  const double a = 0.25, b = 0.3, d = 0.1;
  const double c = (2 * a * a - d * d) / (2 * a), cb = (2 * b * b - d * d) / (2 * b);
  const Point3 q(0.53, 0.46, 0.0); // no mesh edge through the RVD vertices
  const auto sheetsAt = [&](double height) {
    TriangleSurface sheets = plate(7);
    const int first = static_cast<int>(sheets.Points.size());
    for (const Point3 corner : { Point3(-0.1, -0.1, height), Point3(0.1, -0.1, height),
           Point3(0.1, 0.1, height), Point3(-0.1, 0.1, height) })
    {
      sheets.Points.push_back(q + corner);
    }
    sheets.Triangles.push_back({ first, first + 1, first + 2 });
    sheets.Triangles.push_back({ first, first + 2, first + 3 });
    return domainOf(sheets);
  };
  Eigen::VectorXd x(15);
  x.segment<3>(0) = q + Point3(-a, -a, 0);
  x.segment<3>(3) = q + Point3(a, -a, 0);
  x.segment<3>(6) = q + Point3(a, a, 0);
  x.segment<3>(9) = q + Point3(-b, b, 0);
  x.segment<3>(12) = q + Point3(0, 0, d);
  RestrictedVoronoiSurface rvd(sheetsAt(d), Density());
  RestrictedVoronoiSurface::Request request;
  request.DualTriangles = true;
  rvd.compute(x, request);

  ASSERT_EQ(rvd.strayComponents().size(), 1u);
  EXPECT_EQ(rvd.statistics().StrayComponents, 1);
  EXPECT_EQ(rvd.statistics().SitesWithSeveralComponents, 1);
  const RestrictedVoronoiSurface::StrayComponent& stray = rvd.strayComponents().front();
  EXPECT_EQ(stray.Site, 4);
  EXPECT_NEAR(stray.Area, c * (c + cb), 1e-14);
  EXPECT_NEAR(stray.Mass, c * (c + cb), 1e-14);
  // Its centre: u + v = 0, u - v = (c - c') / 2.
  EXPECT_LT((stray.Centroid - (q + Point3(0.25 * (c - cb), -0.25 * (c - cb), 0.0))).norm(), 1e-14);
  // B's cell in the energy is all of it: its own square and the stray part.
  EXPECT_NEAR(rvd.masses()[4], 0.04 + c * (c + cb), 1e-14);
  EXPECT_GE(stray.Owner, 0);
  EXPECT_LT(stray.Owner, 4);
  const std::set<std::array<int, 3>> expected = { { 0, 1, 2 }, { 0, 2, 3 } };
  const std::set<std::array<int, 3>> got(rvd.dualTriangles().begin(), rvd.dualTriangles().end());
  EXPECT_EQ(got, expected);

  // With B's sheet so high that its cell does not reach A (d^2 > 2 a^2):
  // no stray.
  const double high = 0.36;
  x[14] = high;
  RestrictedVoronoiSurface far(sheetsAt(high), Density());
  far.compute(x, request);
  EXPECT_TRUE(far.strayComponents().empty());
  EXPECT_EQ(far.statistics().SitesWithSeveralComponents, 0);
  EXPECT_EQ(far.statistics().StrayComponents, 0);
}

// A spherical shell: the unit sphere outward and the sphere of radius 0.97
// inward, 1000 sites (spacing about 0.17, 5.6 times the thickness): smooth,
// no creases, cells reach through everywhere. The remesh is two closed
// spheres (V - E + F = 4), oriented like the input, no triangle joins them.
TEST(ThinWalls, ThinSphericalShellRemeshIsTwoClosedSpheres)
{
  const double inner = 0.97;
  TriangleSurface shell = icosphere(4);
  const TriangleSurface in = icosphere(4, inner);
  const int first = static_cast<int>(shell.Points.size());
  shell.Points.insert(shell.Points.end(), in.Points.begin(), in.Points.end());
  for (const Triangle& t : in.Triangles)
  {
    shell.Triangles.push_back({ first + t[0], first + t[2], first + t[1] });
  }
  const SurfaceDomain domain = domainOf(shell);
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 1000;
  parameters.MaximumIterations = 60;
  const SurfaceRemeshResult result = remeshSurface(domain, Density(), parameters);
  EXPECT_GT(result.StrayCellComponents, 100) << "the test needs cells that reach through the shell";
  EXPECT_TRUE(result.Mesh.isClosedManifold()) << result.Mesh.describe();
  EXPECT_EQ(result.Mesh.IsolatedSites, 0) << result.Mesh.describe();
  EXPECT_EQ(eulerCharacteristic(result), 4);
  EXPECT_EQ(trianglesFacingAgainst(result, 0.5 * (1.0 + inner), [](const Point3& p) { return p.norm(); }), 0);
  const std::vector<Point3> points = pointsOf(result.Sites);
  long long joining = 0;
  for (const Triangle& t : result.Triangles)
  {
    int outer = 0;
    for (int v : t)
    {
      outer += points[v].norm() > 0.5 * (1.0 + inner);
    }
    joining += outer != 0 && outer != 3;
  }
  EXPECT_EQ(joining, 0);
}

// A hollow box with walls 0.05 thick and 1600 sites (spacing about 0.15):
// the outer and inner surfaces come out as two closed spheres (V - E + F =
// 4), no triangle joins them.
TEST(ThinWalls, HollowBoxRemeshIsTwoClosedSpheres)
{
  const double t = 0.05;
  const SurfaceDomain domain = domainOf(hollowBox(12, t));
  SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = 1600;
  parameters.MaximumIterations = 60;
  const SurfaceRemeshResult result = remeshSurface(domain, Density(), parameters);
  EXPECT_GT(result.StrayCellComponents, 0) << "the test needs cells that reach through the walls";
  EXPECT_TRUE(result.Mesh.isClosedManifold()) << result.Mesh.describe();
  EXPECT_EQ(result.Mesh.IsolatedSites, 0) << result.Mesh.describe();
  EXPECT_EQ(eulerCharacteristic(result), 4);
  EXPECT_EQ(trianglesFacingAgainst(result, 1.0 - 0.5 * t, [](const Point3& p) { return p.cwiseAbs().maxCoeff(); }), 0);
  const std::vector<Point3> points = pointsOf(result.Sites);
  long long joining = 0;
  for (const Triangle& tri : result.Triangles)
  {
    int outer = 0;
    for (int v : tri)
    {
      outer += points[v].cwiseAbs().maxCoeff() > 1.0 - 0.5 * t;
    }
    joining += outer != 0 && outer != 3;
  }
  EXPECT_EQ(joining, 0);
}
