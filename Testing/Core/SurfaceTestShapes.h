// Test surfaces: subdivided icospheres (closed, with holes), an open
// cylinder, a planar plate with holes, and the Stanford bunny from
// Testing/Data (npm bunny@1.0.1, public domain).
#ifndef CVT_TESTING_SURFACETESTSHAPES_H
#define CVT_TESTING_SURFACETESTSHAPES_H

#include "Domain/SurfaceDomain.h"

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cvt::testing
{

struct TriangleSurface
{
  std::vector<Point3> Points;
  std::vector<Triangle> Triangles;
};

/// Icosahedron subdivided `levels` times (each triangle into 4), projected
/// on the sphere of `radius`: 20 * 4^levels outward triangles.
inline TriangleSurface icosphere(int levels, double radius = 1.0)
{
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSurface s;
  s.Points = { { -1, p, 0 }, { 1, p, 0 }, { -1, -p, 0 }, { 1, -p, 0 }, { 0, -1, p }, { 0, 1, p },
    { 0, -1, -p }, { 0, 1, -p }, { p, 0, -1 }, { p, 0, 1 }, { -p, 0, -1 }, { -p, 0, 1 } };
  s.Triangles = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 },
    { 1, 5, 9 }, { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 },
    { 3, 2, 6 }, { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 },
    { 9, 8, 1 } };
  for (Point3& q : s.Points)
  {
    q.normalize();
  }
  for (int level = 0; level < levels; ++level)
  {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = midpoints.find(key);
      if (found != midpoints.end())
      {
        return found->second;
      }
      s.Points.push_back((s.Points[a] + s.Points[b]).normalized());
      return midpoints[key] = static_cast<int>(s.Points.size()) - 1;
    };
    std::vector<Triangle> finer;
    for (const Triangle& t : s.Triangles)
    {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      finer.push_back({ t[0], ab, ca });
      finer.push_back({ t[1], bc, ab });
      finer.push_back({ t[2], ca, bc });
      finer.push_back({ ab, bc, ca });
    }
    s.Triangles.swap(finer);
  }
  for (Point3& q : s.Points)
  {
    q *= radius;
  }
  return s;
}

/// Removes the triangles whose centroid lies within `angle` radians of any
/// of the unit `directions`: a closed sphere becomes one with round holes.
inline TriangleSurface withHoles(
  const TriangleSurface& closed, const std::vector<Point3>& directions, double angle)
{
  TriangleSurface s;
  s.Points = closed.Points;
  for (const Triangle& t : closed.Triangles)
  {
    const Point3 c = ((s.Points[t[0]] + s.Points[t[1]] + s.Points[t[2]]) / 3.0).normalized();
    bool keep = true;
    for (const Point3& d : directions)
    {
      keep = keep && c.dot(d.normalized()) < std::cos(angle);
    }
    if (keep)
    {
      s.Triangles.push_back(t);
    }
  }
  return s; // unused points stay: SurfaceDomain drops them
}

/// The lateral surface of a cylinder (axis z, radius r, height h): two
/// boundary loops, `around` x `along` quads split in two.
inline TriangleSurface openCylinder(int around, int along, double r = 1.0, double h = 2.0)
{
  TriangleSurface s;
  for (int j = 0; j <= along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double phi = 2.0 * M_PI * i / around;
      s.Points.emplace_back(r * std::cos(phi), r * std::sin(phi), h * j / along);
    }
  }
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = a + around, d = b + around;
      s.Triangles.push_back({ a, b, d });
      s.Triangles.push_back({ a, d, c });
    }
  }
  return s;
}

/// The unit square in the plane z = 0 as a k x k grid of split quads,
/// without the grid cells listed in `holes` (row-major cell indices).
inline TriangleSurface plate(int k, const std::vector<int>& holes = {})
{
  TriangleSurface s;
  for (int j = 0; j <= k; ++j)
  {
    for (int i = 0; i <= k; ++i)
    {
      s.Points.emplace_back(static_cast<double>(i) / k, static_cast<double>(j) / k, 0.0);
    }
  }
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      bool hole = false;
      for (int h : holes)
      {
        hole = hole || h == j * k + i;
      }
      if (hole)
      {
        continue;
      }
      const int a = j * (k + 1) + i, b = a + 1, c = a + k + 1, d = c + 1;
      s.Triangles.push_back({ a, b, d });
      s.Triangles.push_back({ a, d, c });
    }
  }
  return s;
}

/// The surface of the cube [-1, 1]^3, each face a k x k grid of split
/// quads, outward. Faces are built apart; SurfaceDomain merges their
/// common vertices (identical coordinates).
inline TriangleSurface cube(int k)
{
  TriangleSurface s;
  for (int axis = 0; axis < 3; ++axis)
  {
    for (double side : { -1.0, 1.0 })
    {
      // u x v = side * e_axis, so that the quads face outward.
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int first = static_cast<int>(s.Points.size());
      for (int j = 0; j <= k; ++j)
      {
        for (int i = 0; i <= k; ++i)
        {
          Point3 p;
          p[axis] = side;
          p[u] = -1.0 + 2.0 * i / k;
          p[v] = -1.0 + 2.0 * j / k;
          s.Points.push_back(p);
        }
      }
      for (int j = 0; j < k; ++j)
      {
        for (int i = 0; i < k; ++i)
        {
          const int a = first + j * (k + 1) + i, b = a + 1, c = a + k + 1, d = c + 1;
          if (side > 0)
          {
            s.Triangles.push_back({ a, b, d });
            s.Triangles.push_back({ a, d, c });
          }
          else
          {
            s.Triangles.push_back({ a, d, b });
            s.Triangles.push_back({ a, c, d });
          }
        }
      }
    }
  }
  return s;
}

/// A closed cylinder: openCylinder's lateral surface and two flat caps,
/// each a fan around its centre, outward. Its two rims are creases of 90
/// degrees without a junction.
inline TriangleSurface cappedCylinder(int around, int along, double r = 1.0, double h = 2.0)
{
  TriangleSurface s = openCylinder(around, along, r, h);
  const int bottom = static_cast<int>(s.Points.size());
  s.Points.emplace_back(0.0, 0.0, 0.0);
  s.Points.emplace_back(0.0, 0.0, h);
  const int top = bottom + 1, topRing = along * around;
  for (int i = 0; i < around; ++i)
  {
    const int next = (i + 1) % around;
    s.Triangles.push_back({ bottom, next, i });
    s.Triangles.push_back({ top, topRing + i, topRing + next });
  }
  return s;
}

/// Reads a triangle OFF file.
inline TriangleSurface readOff(const std::string& path)
{
  std::ifstream in(path);
  std::string header;
  in >> header;
  if (!in || header != "OFF")
  {
    throw std::runtime_error("cannot read OFF file " + path);
  }
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> nv >> nf >> ne;
  TriangleSurface s;
  s.Points.resize(nv);
  for (Point3& p : s.Points)
  {
    in >> p.x() >> p.y() >> p.z();
  }
  s.Triangles.resize(nf);
  for (Triangle& t : s.Triangles)
  {
    int count = 0;
    in >> count >> t[0] >> t[1] >> t[2];
    if (count != 3)
    {
      throw std::runtime_error("OFF file " + path + " has a non-triangle face");
    }
  }
  if (!in)
  {
    throw std::runtime_error("truncated OFF file " + path);
  }
  return s;
}

/// The Stanford bunny of npm bunny@1.0.1: 1839 vertices, 3674 triangles, closed.
inline TriangleSurface bunny()
{
  return readOff(std::string(VTKCVT_TEST_DATA_DIR) + "/bunny.off");
}

inline SurfaceDomain domainOf(const TriangleSurface& s)
{
  return SurfaceDomain::fromTriangles(s.Points, s.Triangles);
}

} // namespace cvt::testing

#endif
