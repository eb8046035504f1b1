// Test shapes for the 3D tests: boxes, an L-shaped prism, the Kuhn
// tetrahedra of a box, and the Stanford bunny from Testing/Data.
#ifndef CVT_TESTING_VOLUMETESTSHAPES_H
#define CVT_TESTING_VOLUMETESTSHAPES_H

#include "Domain/PolyhedronDomain.h"
#include "SurfaceTestShapes.h"

#include <algorithm>
#include <array>
#include <functional>
#include <string>
#include <vector>

namespace cvt::testing
{

/// A closed triangle surface (the reader and the bunny come from
/// SurfaceTestShapes.h).
using Surface = TriangleSurface;

/// The closed surface of the box [lo, hi], outward triangles.
inline Surface boxSurface(const Point3& lo, const Point3& hi)
{
  Surface s;
  for (int k = 0; k < 8; ++k)
  {
    s.Points.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  // Quads (counter-clockwise seen from outside), split into two triangles.
  const int quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (const auto& q : quads)
  {
    s.Triangles.push_back({ q[0], q[1], q[2] });
    s.Triangles.push_back({ q[0], q[2], q[3] });
  }
  return s;
}

/// The prism over the L-shaped polygon [0,2]x[0,1] ∪ [0,1]x[0,2], z in
/// [0, height]: volume 3 * height, not convex.
/// The cube [lo, hi]^3 as a domain (convex: clipped by its face planes).
inline PolyhedronDomain cubeDomain(double lo = 0.0, double hi = 1.0)
{
  const Surface s = boxSurface(Point3::Constant(lo), Point3::Constant(hi));
  return PolyhedronDomain::fromSurface(s.Points, s.Triangles);
}

/// k^3 sites at the centres of the cells of a k^3 grid over [lo, hi]^3:
/// an exact CVT (co-spherical: the degenerate case).
inline Eigen::VectorXd cubeGridSites(int k, double lo, double hi)
{
  Eigen::VectorXd x(3 * k * k * k);
  const double h = (hi - lo) / k;
  int i = 0;
  for (int a = 0; a < k; ++a)
  {
    for (int b = 0; b < k; ++b)
    {
      for (int c = 0; c < k; ++c, ++i)
      {
        x.segment<3>(3 * i) = Point3(lo + (a + 0.5) * h, lo + (b + 0.5) * h, lo + (c + 0.5) * h);
      }
    }
  }
  return x;
}

inline Surface lShapedPrism(double height = 1.0)
{
  const double xy[6][2] = { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } };
  Surface s;
  for (int level = 0; level < 2; ++level)
  {
    for (const auto& p : xy)
    {
      s.Points.emplace_back(p[0], p[1], level * height);
    }
  }
  // Caps: fan from the reflex vertex 3 (bottom seen from below, top from above).
  const int fan[4][2] = { { 4, 5 }, { 5, 0 }, { 0, 1 }, { 1, 2 } };
  for (const auto& f : fan)
  {
    s.Triangles.push_back({ 3, f[1], f[0] });
    s.Triangles.push_back({ 9, 6 + f[0], 6 + f[1] });
  }
  for (int k = 0; k < 6; ++k)
  {
    const int a = k, b = (k + 1) % 6;
    s.Triangles.push_back({ a, b, 6 + b });
    s.Triangles.push_back({ a, 6 + b, 6 + a });
  }
  return s;
}

struct TetrahedralMesh
{
  std::vector<Point3> Points;
  std::vector<Tetrahedron> Tetrahedra;
};

/// The box [lo, hi] cut into `n`^3 sub-boxes of 6 Kuhn tetrahedra each.
inline TetrahedralMesh boxTetrahedra(const Point3& lo, const Point3& hi, int n = 1)
{
  TetrahedralMesh m;
  auto index = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= n; ++j)
    {
      for (int i = 0; i <= n; ++i)
      {
        const Eigen::Vector3d t(double(i) / n, double(j) / n, double(k) / n);
        m.Points.push_back(lo + (hi - lo).cwiseProduct(t));
      }
    }
  }
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        std::array<int, 3> axes = { 0, 1, 2 };
        do
        {
          int c[3] = { i, j, k };
          Tetrahedron t;
          t[0] = index(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[axes[s]];
            t[s + 1] = index(c[0], c[1], c[2]);
          }
          m.Tetrahedra.push_back(t);
        } while (std::next_permutation(axes.begin(), axes.end()));
      }
    }
  }
  return m;
}

/// The Kuhn tetrahedra of the box [lo, hi] (n^3 sub-boxes) whose sub-box
/// centre `keep` accepts: a conforming mesh of a union of sub-boxes.
inline TetrahedralMesh subBoxTetrahedra(
  const Point3& lo, const Point3& hi, int n, const std::function<bool(const Point3&)>& keep)
{
  TetrahedralMesh all = boxTetrahedra(lo, hi, n);
  TetrahedralMesh m;
  m.Points = all.Points;
  for (std::size_t t = 0; t < all.Tetrahedra.size(); ++t)
  {
    // Kuhn tetrahedra come 6 per sub-box, and all six contain its centre's
    // diagonal: the first and last corners are opposite corners of it.
    const Point3 centre =
      0.5 * (all.Points[all.Tetrahedra[t][0]] + all.Points[all.Tetrahedra[t][3]]);
    if (keep(centre))
    {
      m.Tetrahedra.push_back(all.Tetrahedra[t]);
    }
  }
  return m;
}

} // namespace cvt::testing

#endif
