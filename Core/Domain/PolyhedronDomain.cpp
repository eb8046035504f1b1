#include "Domain/PolyhedronDomain.h"

#include "Common/DisjointSets.h"
#include "Common/Errors.h"
#include "Domain/SurfaceProjection.h"
#include "Domain/SurfaceSelfIntersection.h"
#include "Domain/SurfaceShells.h"
#include "Domain/SurfaceTetrahedralization.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <string>
#include <type_traits>

namespace cvt
{
namespace
{

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = Kernel::Point_3;

CPoint toCGAL(const Point3& p)
{
  return CPoint(p.x(), p.y(), p.z());
}

// Exact sign of det(b - a, c - a, p - a): POSITIVE when p is on the side
// the normal (b - a) x (c - a) points to.
CGAL::Orientation orient(const Point3& a, const Point3& b, const Point3& c, const Point3& p)
{
  return CGAL::orientation(toCGAL(a), toCGAL(b), toCGAL(c), toCGAL(p));
}

[[noreturn]] void fail(const std::string& message)
{
  throw InvalidDomainError(message);
}

// A uniform grid over axis-aligned boxes: each item is listed in every grid
// cell its box overlaps. Queries are const and thread-safe.
class BoxGrid
{
public:
  void build(const std::vector<Eigen::AlignedBox3d>& boxes, const Point3& lo, const Point3& hi)
  {
    Lower = lo;
    const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-300);
    // About one item per grid cell, cells roughly cubic.
    const double cellVolume =
      extent.prod() / std::max<double>(1.0, static_cast<double>(boxes.size()));
    const double side = std::cbrt(cellVolume);
    for (int k = 0; k < 3; ++k)
    {
      Cells[k] = std::clamp(static_cast<int>(std::ceil(extent[k] / side)), 1, 256);
      InverseSize[k] = Cells[k] / extent[k];
    }
    std::vector<int> counts(static_cast<std::size_t>(Cells[0]) * Cells[1] * Cells[2] + 1, 0);
    for (const auto& box : boxes)
    {
      forCells(box.min(), box.max(), [&](int c) { ++counts[c + 1]; });
    }
    std::partial_sum(counts.begin(), counts.end(), counts.begin());
    Offsets = counts;
    Items.resize(Offsets.back());
    for (std::size_t i = 0; i < boxes.size(); ++i)
    {
      forCells(boxes[i].min(), boxes[i].max(),
        [&](int c) { Items[counts[c]++] = static_cast<int>(i); });
    }
  }

  // Calls visit(item) for the items of every grid cell [lo, hi] overlaps
  // (an item can be visited more than once).
  template <typename Visit>
  void query(const Point3& lo, const Point3& hi, Visit&& visit) const
  {
    if (Items.empty())
    {
      return;
    }
    forCells(lo, hi,
      [&](int c)
      {
        for (int k = Offsets[c]; k < Offsets[c + 1]; ++k)
        {
          visit(Items[k]);
        }
      });
  }

  // Calls visit(item) once for each item listed in a grid cell [lo, hi]
  // overlaps and whose box, given by boxOf(item, itemLo, itemHi), meets
  // [lo, hi]: an item is reported only from the first grid cell of the
  // overlap of its box and [lo, hi] (no duplicates to sort out).
  template <typename BoxOf, typename Visit>
  void queryOnce(const Point3& lo, const Point3& hi, BoxOf&& boxOf, Visit&& visit) const
  {
    if (Items.empty())
    {
      return;
    }
    int a[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = cellIndex(lo[k], k);
    }
    forCells(lo, hi,
      [&](int c, int i, int j, int l)
      {
        for (int k = Offsets[c]; k < Offsets[c + 1]; ++k)
        {
          const int item = Items[k];
          Point3 itemLo, itemHi;
          boxOf(item, itemLo, itemHi);
          if ((itemLo.array() <= hi.array()).all() && (itemHi.array() >= lo.array()).all() &&
            std::max(cellIndex(itemLo[0], 0), a[0]) == i &&
            std::max(cellIndex(itemLo[1], 1), a[1]) == j &&
            std::max(cellIndex(itemLo[2], 2), a[2]) == l)
          {
            visit(item);
          }
        }
      });
  }

private:
  template <typename Visit>
  void forCells(const Point3& lo, const Point3& hi, Visit&& visit) const
  {
    int a[3], b[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = cellIndex(lo[k], k);
      b[k] = cellIndex(hi[k], k);
    }
    for (int i = a[0]; i <= b[0]; ++i)
    {
      for (int j = a[1]; j <= b[1]; ++j)
      {
        for (int l = a[2]; l <= b[2]; ++l)
        {
          const int c = (i * Cells[1] + j) * Cells[2] + l;
          if constexpr (std::is_invocable_v<Visit, int, int, int, int>)
          {
            visit(c, i, j, l);
          }
          else
          {
            visit(c);
          }
        }
      }
    }
  }

  int cellIndex(double x, int axis) const
  {
    const double c = std::floor((x - Lower[axis]) * InverseSize[axis]);
    if (!(c >= 0.0))
    {
      return 0;
    }
    return std::min(static_cast<int>(std::min(c, 1e9)), Cells[axis] - 1);
  }

  Point3 Lower = Point3::Zero();
  Eigen::Vector3d InverseSize = Eigen::Vector3d::Ones();
  int Cells[3] = { 1, 1, 1 };
  std::vector<int> Offsets, Items;
};

} // namespace

struct PolyhedronDomain::Impl
{
  std::vector<Point3> Vertices;
  std::vector<Tetrahedron> Tetrahedra;
  std::vector<std::array<int, 4>> TetrahedronNeighbors; // across face f (opposite vertex f)
  std::vector<Triangle> Boundary;
  std::vector<Plane> Planes;
  std::vector<Triangle> PlaneTriangles; // a boundary triangle on each plane (exact tests)
  // Per plane triangle (a, b, c): a, n = (b - a) x (c - a) in floating
  // point, and the bound terms of its cofactors (convexSide()).
  struct PlaneFilter
  {
    Eigen::Vector3d Origin, Normal, Cofactors;
  };
  std::vector<PlaneFilter> Filters;
  double Volume = 0.0;
  Point3 Lower = Point3::Zero(), Upper = Point3::Zero();
  bool Convex = false;
  bool UserTetrahedra = false;
  BoxGrid TetrahedronGrid, BoundaryGrid;
  // closestPoint(): an AABB tree over the boundary triangles, built on the
  // first query (only the Lloyd map of a centroid outside a non-convex
  // domain needs it); copies of the domain share it (they are immutable).
  struct Projection
  {
    std::once_flag Built;
    std::unique_ptr<SurfaceProjection> Tree;
  };
  std::shared_ptr<Projection> BoundaryProjection = std::make_shared<Projection>();

  // The sign of orient(a, b, c, p) for the k-th plane triangle, with a
  // floating-point filter: det(b - a, c - a, p - a) = (p - a) . n computed
  // as Shewchuk's orient3dfast computes it (a cofactor expansion with
  // rounded differences) is off by at most (7 + 56 eps) eps times the
  // permanent |p - a| . (|u_y v_z| + |u_z v_y|, ...) (Shewchuk 1997, bound
  // A; the order of the last sum does not matter to it). With ten times
  // that margin the sign is certain; inside it, or should the products
  // underflow, the exact predicate decides. Far from the boundary, where
  // nearly every query of the optimizer falls, this is a dozen flops
  // instead of CGAL's filtered predicate on four constructed points.
  CGAL::Orientation convexSide(std::size_t k, const Point3& p) const
  {
    const PlaneFilter& f = Filters[k];
    const Eigen::Vector3d w = p - f.Origin;
    const double det = w.x() * f.Normal.x() + w.y() * f.Normal.y() + w.z() * f.Normal.z();
    const double permanent = std::abs(w.x()) * f.Cofactors.x() +
      std::abs(w.y()) * f.Cofactors.y() + std::abs(w.z()) * f.Cofactors.z();
    const double bound = 1e-14 * permanent;
    if (bound > 1e-280 && std::abs(det) > bound)
    {
      return det > 0.0 ? CGAL::POSITIVE : CGAL::NEGATIVE;
    }
    const Triangle& t = PlaneTriangles[k];
    return orient(Vertices[t[0]], Vertices[t[1]], Vertices[t[2]], p);
  }

  bool inTetrahedron(int t, const Point3& p) const
  {
    const Tetrahedron& v = Tetrahedra[t];
    const Point3 &a = Vertices[v[0]], &b = Vertices[v[1]], &c = Vertices[v[2]],
                 &d = Vertices[v[3]];
    // Outward faces of a positive tetrahedron (see fromTetrahedra).
    return orient(b, c, d, p) != CGAL::POSITIVE && orient(a, d, c, p) != CGAL::POSITIVE &&
      orient(a, b, d, p) != CGAL::POSITIVE && orient(a, c, b, p) != CGAL::POSITIVE;
  }

  // Bounding box, convexity, planes, tetrahedron neighbours and the search
  // grids, from Vertices, Boundary and Tetrahedra.
  void finish();
  void findTetrahedronNeighbors();
  void detectConvexity();
};

namespace
{

// The outward faces of the positive tetrahedron (0, 1, 2, 3), face k
// opposite vertex k: orientation(face, vertex k) is NEGATIVE for each.
constexpr int OutwardFaces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };

} // namespace

// A closed, embedded, outward surface bounds a convex solid exactly when it
// is connected and every edge is convex or flat: the vertex of the
// neighbouring triangle across it is not strictly outside the triangle's
// plane (the solid is then locally convex everywhere, and a connected
// locally convex closed set is convex: Tietze-Nakajima). Exact predicates,
// one per edge side: linear, where testing every boundary vertex against
// every triangle was quadratic (an image's 40k boundary triangles: 10^9
// predicates). The faces of a convex solid are edge-connected, so the
// distinct planes are the flat patches, found by flooding across flat
// edges; each is represented by its first triangle in the boundary's
// order, and the planes come in that order.
void PolyhedronDomain::Impl::detectConvexity()
{
  Convex = false;
  Planes.clear();
  PlaneTriangles.clear();
  Filters.clear();
  // Each edge as (lower vertex, upper vertex, triangle); a closed
  // manifold boundary has every edge twice.
  struct Side
  {
    int Low, High, Triangle;
    bool operator<(const Side& o) const
    {
      return Low != o.Low ? Low < o.Low : High != o.High ? High < o.High : Triangle < o.Triangle;
    }
  };
  const int count = static_cast<int>(Boundary.size());
  std::vector<Side> sides;
  sides.reserve(3 * Boundary.size());
  for (int t = 0; t < count; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = Boundary[t][k], b = Boundary[t][(k + 1) % 3];
      sides.push_back({ std::min(a, b), std::max(a, b), t });
    }
  }
  std::sort(sides.begin(), sides.end());
  // The vertex of triangle t that is neither a nor b.
  const auto apex = [&](int t, int a, int b)
  {
    const Triangle& v = Boundary[t];
    return v[0] != a && v[0] != b ? v[0] : v[1] != a && v[1] != b ? v[1] : v[2];
  };
  const auto side = [&](int t, int v)
  {
    const Triangle& f = Boundary[t];
    return orient(Vertices[f[0]], Vertices[f[1]], Vertices[f[2]], Vertices[v]);
  };
  std::vector<std::array<int, 3>> across(count); // the neighbour across edge (k, k + 1)
  DisjointSets shells(static_cast<std::size_t>(count));
  for (std::size_t e = 0; e < sides.size(); e += 2)
  {
    const Side& s = sides[e];
    if (e + 1 >= sides.size() || sides[e + 1].Low != s.Low || sides[e + 1].High != s.High ||
      (e + 2 < sides.size() && sides[e + 2].Low == s.Low && sides[e + 2].High == s.High))
    {
      return; // an edge of one or of more than two triangles: not a convex solid's boundary
    }
    const int t = s.Triangle, u = sides[e + 1].Triangle;
    if (side(t, apex(u, s.Low, s.High)) == CGAL::POSITIVE ||
      side(u, apex(t, s.Low, s.High)) == CGAL::POSITIVE)
    {
      return; // a reflex edge
    }
    for (const auto& [from, to] : { std::pair<int, int>(t, u), std::pair<int, int>(u, t) })
    {
      const Triangle& f = Boundary[from];
      for (int k = 0; k < 3; ++k)
      {
        if (std::min(f[k], f[(k + 1) % 3]) == s.Low && std::max(f[k], f[(k + 1) % 3]) == s.High)
        {
          across[from][k] = to;
        }
      }
    }
    shells.unite(t, u);
  }
  for (int t = 0; t < count; ++t)
  {
    if (shells.find(t) != shells.find(0))
    {
      return; // several shells
    }
  }
  Convex = true;
  std::vector<char> reached(count, 0);
  std::vector<int> stack;
  for (int t = 0; t < count; ++t)
  {
    if (reached[t])
    {
      continue;
    }
    PlaneTriangles.push_back(Boundary[t]);
    reached[t] = 1;
    stack.assign(1, t);
    while (!stack.empty())
    {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
      {
        const int g = across[f][k];
        if (!reached[g] &&
          side(t, apex(g, Boundary[f][k], Boundary[f][(k + 1) % 3])) == CGAL::COPLANAR)
        {
          reached[g] = 1;
          stack.push_back(g);
        }
      }
    }
  }
  for (const Triangle& t : PlaneTriangles)
  {
    const Point3 &a = Vertices[t[0]], &b = Vertices[t[1]], &c = Vertices[t[2]];
    Plane plane;
    plane.Normal = (b - a).cross(c - a).normalized();
    plane.Offset = plane.Normal.dot((a + b + c) / 3.0);
    Planes.push_back(plane);
    const Eigen::Vector3d u = b - a, v = c - a;
    Filters.push_back({ a,
      Eigen::Vector3d(u.y() * v.z() - u.z() * v.y(), u.z() * v.x() - u.x() * v.z(),
        u.x() * v.y() - u.y() * v.x()),
      Eigen::Vector3d(std::abs(u.y() * v.z()) + std::abs(u.z() * v.y()),
        std::abs(u.z() * v.x()) + std::abs(u.x() * v.z()),
        std::abs(u.x() * v.y()) + std::abs(u.y() * v.x())) });
  }
}

void PolyhedronDomain::Impl::finish()
{
  Lower = Point3::Constant(std::numeric_limits<double>::infinity());
  Upper = -Lower;
  for (const Triangle& t : Boundary)
  {
    for (int v : t)
    {
      Lower = Lower.cwiseMin(Vertices[v]);
      Upper = Upper.cwiseMax(Vertices[v]);
    }
  }
  detectConvexity();
  findTetrahedronNeighbors();

  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(Tetrahedra.size());
  for (const Tetrahedron& t : Tetrahedra)
  {
    Eigen::AlignedBox3d box(Vertices[t[0]]);
    for (int k = 1; k < 4; ++k)
    {
      box.extend(Vertices[t[k]]);
    }
    boxes.push_back(box);
  }
  TetrahedronGrid.build(boxes, Lower, Upper);
  boxes.clear();
  for (const Triangle& t : Boundary)
  {
    Eigen::AlignedBox3d box(Vertices[t[0]]);
    box.extend(Vertices[t[1]]);
    box.extend(Vertices[t[2]]);
    boxes.push_back(box);
  }
  BoundaryGrid.build(boxes, Lower, Upper);
}

void PolyhedronDomain::Impl::findTetrahedronNeighbors()
{
  // Faces as sorted vertex triples; equal keys are adjacent after sorting.
  // The meshes are conforming (checked by fromTetrahedra, guaranteed by the
  // fan and TetGen), so a key occurs once (boundary) or twice.
  struct FaceKey
  {
    std::array<int, 3> Key;
    int Tetrahedron, Face;
  };
  std::vector<FaceKey> faces;
  faces.reserve(4 * Tetrahedra.size());
  for (std::size_t t = 0; t < Tetrahedra.size(); ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      std::array<int, 3> key;
      for (int k = 0, m = 0; k < 4; ++k)
      {
        if (k != f)
        {
          key[m++] = Tetrahedra[t][k];
        }
      }
      std::sort(key.begin(), key.end());
      faces.push_back({ key, static_cast<int>(t), f });
    }
  }
  std::sort(faces.begin(), faces.end(), [](const FaceKey& a, const FaceKey& b) {
    return a.Key != b.Key ? a.Key < b.Key : a.Tetrahedron < b.Tetrahedron;
  });
  TetrahedronNeighbors.assign(Tetrahedra.size(), { -1, -1, -1, -1 });
  for (std::size_t i = 0; i + 1 < faces.size(); ++i)
  {
    if (faces[i].Key == faces[i + 1].Key)
    {
      const FaceKey &a = faces[i], &b = faces[i + 1];
      TetrahedronNeighbors[a.Tetrahedron][a.Face] = b.Tetrahedron;
      TetrahedronNeighbors[b.Tetrahedron][b.Face] = a.Tetrahedron;
      ++i;
    }
  }
}

PolyhedronDomain::PolyhedronDomain() : Internals(std::make_unique<Impl>()) {}
PolyhedronDomain::PolyhedronDomain(const PolyhedronDomain& other)
  : Internals(std::make_unique<Impl>(*other.Internals))
{
}
PolyhedronDomain::PolyhedronDomain(PolyhedronDomain&&) noexcept = default;
PolyhedronDomain& PolyhedronDomain::operator=(const PolyhedronDomain& other)
{
  if (this != &other)
  {
    Internals = std::make_unique<Impl>(*other.Internals);
  }
  return *this;
}
PolyhedronDomain& PolyhedronDomain::operator=(PolyhedronDomain&&) noexcept = default;
PolyhedronDomain::~PolyhedronDomain() = default;

bool PolyhedronDomain::canTetrahedralize()
{
  return detail::haveTetrahedralizer();
}

namespace
{

void checkPoints(const std::vector<Point3>& points)
{
  if (points.empty())
  {
    fail("the domain has no points");
  }
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (!points[i].allFinite())
    {
      if (bad++ == 0)
      {
        first = i;
      }
    }
  }
  if (bad > 0)
  {
    std::ostringstream msg;
    msg << bad << " domain point(s) have non-finite coordinates, the first is point " << first;
    fail(msg.str());
  }
}

template <std::size_t N>
void checkIndices(const std::vector<std::array<int, N>>& elements, std::size_t numberOfPoints,
  const char* what)
{
  for (std::size_t e = 0; e < elements.size(); ++e)
  {
    for (int v : elements[e])
    {
      if (v < 0 || static_cast<std::size_t>(v) >= numberOfPoints)
      {
        std::ostringstream msg;
        msg << what << " " << e << " refers to point " << v << ", but there are "
            << numberOfPoints << " points";
        fail(msg.str());
      }
    }
  }
}

// The volume bounded by a single closed shell, by the divergence theorem
// about its box centre (the terms stay small); its triangles are flipped
// if needed so that they face outward and the volume is positive.
double orientSingleShell(const std::vector<Point3>& points, std::vector<Triangle>& boundary)
{
  Point3 lo = points[boundary[0][0]], hi = lo;
  for (const Triangle& t : boundary)
  {
    for (int v : t)
    {
      lo = lo.cwiseMin(points[v]);
      hi = hi.cwiseMax(points[v]);
    }
  }
  const Point3 origin = 0.5 * (lo + hi);
  double volume = 0.0;
  for (const Triangle& t : boundary)
  {
    volume += (points[t[0]] - origin).dot((points[t[1]] - origin).cross(points[t[2]] - origin));
  }
  volume /= 6.0;
  const double scale = (hi - lo).norm();
  if (!(std::abs(volume) > 1e-12 * scale * scale * scale))
  {
    std::ostringstream msg;
    msg << "the surface encloses zero volume (" << volume << ")";
    fail(msg.str());
  }
  if (volume < 0.0)
  {
    for (Triangle& t : boundary)
    {
      std::swap(t[1], t[2]);
    }
    volume = -volume;
  }
  return volume;
}

// CGAL's self-intersection test over the whole surface: it also finds
// triangles of different shells that meet (parts that overlap or touch, a
// cavity that pokes through its outer wall), which are named as such.
void checkNoSelfIntersection(const std::vector<Point3>& points,
  const std::vector<Triangle>& boundary, const detail::SurfaceShells* shells)
{
  std::pair<int, int> first;
  const std::size_t count = detail::countSelfIntersections(points, boundary, first);
  if (count == 0)
  {
    return;
  }
  std::ostringstream msg;
  const int a = shells ? shells->shellOf(first.first) : 0;
  const int b = shells ? shells->shellOf(first.second) : 0;
  if (a != b)
  {
    msg << "connected components of the surface intersect each other: " << count
        << " pair(s) of intersecting triangles, the first is triangles " << first.first
        << " (component " << a << ") and " << first.second << " (component " << b
        << "); the parts and cavities of a domain must be disjoint";
  }
  else
  {
    msg << "the surface intersects itself: " << count << " pair(s) of intersecting "
        << "triangles, the first is triangles " << first.first << " and " << first.second;
    if (shells)
    {
      msg << " (of connected component " << a << ")";
    }
  }
  fail(msg.str());
}

// A surface of several shells bounds the points inside an odd number of
// them (SurfaceShells.h). Each shell is oriented to face out of its own
// solid, checked to bound a volume and not to meet the others; then shells
// at odd depth (cavity walls) are turned to face into the cavity, so that
// every triangle faces out of the domain. Returns the domain's volume, the
// sum of the shells' signed volumes: each cavity is inside a shell of the
// depth above and disjoint from its siblings, so the sum is positive.
double orientNestedShells(const detail::SurfaceShells& shells, const std::vector<Point3>& points,
  std::vector<Triangle>& boundary)
{
  const int count = shells.count();
  std::vector<double> volume(count);
  std::vector<char> reverse(count, 0);
  for (int k = 0; k < count; ++k)
  {
    volume[k] = shells.signedVolume(k);
    const double scale = shells.diameter(k);
    if (!(std::abs(volume[k]) > 1e-12 * scale * scale * scale))
    {
      std::ostringstream msg;
      msg << "connected component " << k << " of the surface (" << shells.numberOfTriangles(k)
          << " triangles) encloses zero volume (" << volume[k] << ")";
      fail(msg.str());
    }
    reverse[k] = volume[k] < 0.0;
  }
  checkNoSelfIntersection(points, boundary, &shells);
  double total = 0.0;
  for (int k = 0; k < count; ++k)
  {
    const bool cavity = shells.depth(k) % 2 == 1;
    reverse[k] ^= cavity ? 1 : 0;
    total += cavity ? -std::abs(volume[k]) : std::abs(volume[k]);
  }
  for (std::size_t t = 0; t < boundary.size(); ++t)
  {
    if (reverse[shells.shellOf(static_cast<int>(t))])
    {
      std::swap(boundary[t][1], boundary[t][2]);
    }
  }
  if (!(total > 0.0))
  {
    // Cannot happen for disjoint shells; guards against a wrong nesting.
    std::ostringstream msg;
    msg << "the surface's " << count << " connected components bound no volume (" << total
        << ")";
    fail(msg.str());
  }
  return total;
}

} // namespace

PolyhedronDomain PolyhedronDomain::fromSurface(
  const std::vector<Point3>& points, const std::vector<Triangle>& triangles)
{
  checkPoints(points);
  if (triangles.empty())
  {
    fail("the surface has no triangles");
  }
  checkIndices(triangles, points.size(), "triangle");

  // Degenerate triangles: repeated vertex or (exactly) collinear corners.
  {
    std::size_t bad = 0, first = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t)
    {
      const Triangle& v = triangles[t];
      const bool degenerate = v[0] == v[1] || v[1] == v[2] || v[0] == v[2] ||
        CGAL::collinear(toCGAL(points[v[0]]), toCGAL(points[v[1]]), toCGAL(points[v[2]]));
      if (degenerate && bad++ == 0)
      {
        first = t;
      }
    }
    if (bad > 0)
    {
      std::ostringstream msg;
      msg << "the surface has " << bad << " degenerate (zero-area) triangle(s), the first is "
          << "triangle " << first << " (" << triangles[first][0] << ", " << triangles[first][1]
          << ", " << triangles[first][2] << ")";
      fail(msg.str());
    }
  }

  // Edges: (min, max, triangle, corner) sorted, so equal edges are adjacent.
  struct EdgeUse
  {
    int A, B, TriangleIndex;
    bool Forward; // the triangle traverses the edge from A to B
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      uses.push_back({ std::min(a, b), std::max(a, b), static_cast<int>(t), a < b });
    }
  }
  std::sort(uses.begin(), uses.end(),
    [](const EdgeUse& x, const EdgeUse& y)
    {
      return x.A != y.A ? x.A < y.A : x.B != y.B ? x.B < y.B : x.TriangleIndex < y.TriangleIndex;
    });
  std::size_t boundaryEdges = 0, nonManifoldEdges = 0;
  const EdgeUse* firstBoundary = nullptr;
  const EdgeUse* firstNonManifold = nullptr;
  std::size_t firstNonManifoldCount = 0;
  // Manifold edges as pairs of uses, for the orientation and vertex checks.
  std::vector<std::pair<const EdgeUse*, const EdgeUse*>> edges;
  for (std::size_t i = 0; i < uses.size();)
  {
    std::size_t j = i;
    while (j < uses.size() && uses[j].A == uses[i].A && uses[j].B == uses[i].B)
    {
      ++j;
    }
    const std::size_t count = j - i;
    if (count == 1)
    {
      if (boundaryEdges++ == 0)
      {
        firstBoundary = &uses[i];
      }
    }
    else if (count > 2)
    {
      if (nonManifoldEdges++ == 0)
      {
        firstNonManifold = &uses[i];
        firstNonManifoldCount = count;
      }
    }
    else
    {
      edges.emplace_back(&uses[i], &uses[i + 1]);
    }
    i = j;
  }
  if (boundaryEdges > 0)
  {
    std::ostringstream msg;
    msg << "the surface is not closed: " << boundaryEdges << " boundary edge(s) (used by one "
        << "triangle only), the first is edge (" << firstBoundary->A << ", " << firstBoundary->B
        << ") of triangle " << firstBoundary->TriangleIndex;
    fail(msg.str());
  }
  if (nonManifoldEdges > 0)
  {
    std::ostringstream msg;
    msg << "the surface is not manifold: " << nonManifoldEdges << " edge(s) shared by more "
        << "than two triangles, the first is edge (" << firstNonManifold->A << ", "
        << firstNonManifold->B << ") shared by " << firstNonManifoldCount << " triangles";
    fail(msg.str());
  }

  // Non-manifold vertices: the corners at a vertex must form one fan, i.e.
  // be connected through the edges incident to it.
  {
    auto corner = [&](int t, int v)
    {
      const Triangle& tri = triangles[t];
      return 3 * t + (tri[0] == v ? 0 : tri[1] == v ? 1 : 2);
    };
    DisjointSets fans(3 * triangles.size());
    for (const auto& e : edges)
    {
      for (int v : { e.first->A, e.first->B })
      {
        fans.unite(corner(e.first->TriangleIndex, v), corner(e.second->TriangleIndex, v));
      }
    }
    std::vector<int> fanOf(points.size(), -1);
    std::size_t bad = 0;
    int first = -1;
    for (std::size_t t = 0; t < triangles.size(); ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int v = triangles[t][k];
        const int fan = fans.find(static_cast<int>(3 * t + k));
        if (fanOf[v] < 0)
        {
          fanOf[v] = fan;
        }
        else if (fanOf[v] != fan && fanOf[v] != -2)
        {
          fanOf[v] = -2; // reported once
          if (bad++ == 0)
          {
            first = v;
          }
        }
      }
    }
    if (bad > 0)
    {
      std::ostringstream msg;
      msg << "the surface is not manifold: " << bad << " vertex(es) where separate sheets "
          << "meet, the first is point " << first;
      fail(msg.str());
    }
  }

  // Consistent orientation and connectivity: breadth-first over triangles,
  // flipping a neighbour that traverses the shared edge in the same direction.
  std::vector<std::vector<std::pair<int, bool>>> adjacency(triangles.size());
  for (const auto& e : edges)
  {
    const bool same = e.first->Forward == e.second->Forward; // same direction: inconsistent
    adjacency[e.first->TriangleIndex].emplace_back(e.second->TriangleIndex, same);
    adjacency[e.second->TriangleIndex].emplace_back(e.first->TriangleIndex, same);
  }
  // One search per connected component (shell): shellOf numbers them.
  std::vector<signed char> flip(triangles.size(), -1);
  std::vector<int> shellOf(triangles.size(), -1);
  int shells = 0;
  std::vector<int> queue;
  queue.reserve(triangles.size());
  for (std::size_t seed = 0; seed < triangles.size(); ++seed)
  {
    if (flip[seed] >= 0)
    {
      continue;
    }
    const std::size_t begin = queue.size();
    queue.push_back(static_cast<int>(seed));
    flip[seed] = 0;
    shellOf[seed] = shells;
    for (std::size_t q = begin; q < queue.size(); ++q)
    {
      const int t = queue[q];
      for (const auto& [n, same] : adjacency[t])
      {
        const signed char wanted = static_cast<signed char>(flip[t] ^ (same ? 1 : 0));
        if (flip[n] < 0)
        {
          flip[n] = wanted;
          shellOf[n] = shells;
          queue.push_back(n);
        }
        else if (flip[n] != wanted)
        {
          std::ostringstream msg;
          msg << "the surface is not orientable (triangles " << t << " and " << n
              << " cannot be oriented consistently)";
          fail(msg.str());
        }
      }
    }
    ++shells;
  }

  PolyhedronDomain domain;
  Impl& d = *domain.Internals;
  d.Vertices = points;
  d.Boundary = triangles;
  std::unique_ptr<detail::SurfaceShells> shellNesting;
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    if (flip[t])
    {
      std::swap(d.Boundary[t][1], d.Boundary[t][2]);
    }
  }

  if (shells == 1)
  {
    d.Volume = orientSingleShell(points, d.Boundary);
    checkNoSelfIntersection(points, d.Boundary, nullptr);
  }
  else
  {
    shellNesting = std::make_unique<detail::SurfaceShells>(points, d.Boundary, shellOf, shells);
    d.Volume = orientNestedShells(*shellNesting, points, d.Boundary);
  }

  d.UserTetrahedra = false;
  d.finish();

  if (d.Convex)
  {
    // A fan from one boundary vertex covers a convex solid exactly; faces
    // coplanar with that vertex give no tetrahedron.
    const int apex = d.Boundary[0][0];
    for (const Triangle& t : d.Boundary)
    {
      const Point3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
      if (orient(a, b, c, points[apex]) == CGAL::NEGATIVE)
      {
        d.Tetrahedra.push_back({ apex, t[0], t[1], t[2] });
      }
    }
  }
  else
  {
    std::string error;
    std::vector<Point3> vertices;
    std::vector<Tetrahedron> tets;
    // Several shells: TetGen keeps the tetrahedra in cavities (enclosed by
    // facets, not reached from its hull); the shells' nesting says which
    // regions are solid.
    std::function<bool(const Point3&)> inSolid;
    if (shellNesting)
    {
      inSolid = [&](const Point3& p) { return shellNesting->inSolid(p); };
    }
    if (!detail::tetrahedralizeSurface(points, d.Boundary, vertices, tets, error, inSolid))
    {
      fail("cannot tetrahedralise the non-convex surface: " + error);
    }
    d.Vertices = std::move(vertices);
    for (Tetrahedron& t : tets)
    {
      const auto o = CGAL::orientation(toCGAL(d.Vertices[t[0]]), toCGAL(d.Vertices[t[1]]),
        toCGAL(d.Vertices[t[2]]), toCGAL(d.Vertices[t[3]]));
      if (o == CGAL::COPLANAR)
      {
        continue; // a flat tetrahedron covers nothing
      }
      if (o == CGAL::NEGATIVE)
      {
        std::swap(t[2], t[3]);
      }
      d.Tetrahedra.push_back(t);
    }
  }
  // The grids depend on the tetrahedra: rebuild them now that they exist.
  d.finish();
  return domain;
}

PolyhedronDomain PolyhedronDomain::fromTetrahedra(
  const std::vector<Point3>& points, const std::vector<Tetrahedron>& tetrahedra)
{
  checkPoints(points);
  if (tetrahedra.empty())
  {
    fail("the tetrahedral mesh has no tetrahedra");
  }
  checkIndices(tetrahedra, points.size(), "tetrahedron");

  PolyhedronDomain domain;
  Impl& d = *domain.Internals;
  d.Vertices = points;
  d.Tetrahedra = tetrahedra;
  d.UserTetrahedra = true;

  std::size_t degenerate = 0, reoriented = 0, firstDegenerate = 0;
  double volume = 0.0;
  for (std::size_t t = 0; t < d.Tetrahedra.size(); ++t)
  {
    Tetrahedron& v = d.Tetrahedra[t];
    const auto o = CGAL::orientation(
      toCGAL(points[v[0]]), toCGAL(points[v[1]]), toCGAL(points[v[2]]), toCGAL(points[v[3]]));
    if (o == CGAL::COPLANAR)
    {
      if (degenerate++ == 0)
      {
        firstDegenerate = t;
      }
      continue;
    }
    if (o == CGAL::NEGATIVE)
    {
      std::swap(v[2], v[3]);
      ++reoriented;
    }
    volume += (points[v[1]] - points[v[0]])
                .cross(points[v[2]] - points[v[0]])
                .dot(points[v[3]] - points[v[0]]) /
      6.0;
  }
  if (degenerate > 0)
  {
    const Tetrahedron& v = tetrahedra[firstDegenerate];
    std::ostringstream msg;
    msg << "the tetrahedral mesh has " << degenerate << " degenerate (zero-volume) "
        << "tetrahedra, the first is tetrahedron " << firstDegenerate << " (" << v[0] << ", "
        << v[1] << ", " << v[2] << ", " << v[3] << ")";
    fail(msg.str());
  }
  (void)reoriented;
  d.Volume = volume;

  // Conformity: every face shared by at most two tetrahedra; faces used
  // once form the boundary (oriented outward).
  struct FaceUse
  {
    std::array<int, 3> Key;
    int TetrahedronIndex, Face;
  };
  std::vector<FaceUse> faces;
  faces.reserve(4 * d.Tetrahedra.size());
  for (std::size_t t = 0; t < d.Tetrahedra.size(); ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      std::array<int, 3> key = { d.Tetrahedra[t][OutwardFaces[f][0]],
        d.Tetrahedra[t][OutwardFaces[f][1]], d.Tetrahedra[t][OutwardFaces[f][2]] };
      std::sort(key.begin(), key.end());
      faces.push_back({ key, static_cast<int>(t), f });
    }
  }
  std::sort(faces.begin(), faces.end(),
    [](const FaceUse& a, const FaceUse& b)
    { return a.Key != b.Key ? a.Key < b.Key : a.TetrahedronIndex < b.TetrahedronIndex; });
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i;
    while (j < faces.size() && faces[j].Key == faces[i].Key)
    {
      ++j;
    }
    if (j - i > 2)
    {
      std::ostringstream msg;
      msg << "the tetrahedral mesh is not conforming: face (" << faces[i].Key[0] << ", "
          << faces[i].Key[1] << ", " << faces[i].Key[2] << ") is shared by " << (j - i)
          << " tetrahedra (the first are " << faces[i].TetrahedronIndex << " and "
          << faces[i + 1].TetrahedronIndex << ")";
      fail(msg.str());
    }
    if (j - i == 1)
    {
      const Tetrahedron& v = d.Tetrahedra[faces[i].TetrahedronIndex];
      const int* f = OutwardFaces[faces[i].Face];
      d.Boundary.push_back({ v[f[0]], v[f[1]], v[f[2]] });
    }
    i = j;
  }
  d.finish();
  return domain;
}

double PolyhedronDomain::volume() const
{
  return Internals->Volume;
}
const Point3& PolyhedronDomain::lowerCorner() const
{
  return Internals->Lower;
}
const Point3& PolyhedronDomain::upperCorner() const
{
  return Internals->Upper;
}
bool PolyhedronDomain::isConvex() const
{
  return Internals->Convex;
}
bool PolyhedronDomain::hasUserTetrahedra() const
{
  return Internals->UserTetrahedra;
}
const std::vector<Point3>& PolyhedronDomain::vertices() const
{
  return Internals->Vertices;
}
const std::vector<Tetrahedron>& PolyhedronDomain::tetrahedra() const
{
  return Internals->Tetrahedra;
}
const std::vector<std::array<int, 4>>& PolyhedronDomain::tetrahedronNeighbors() const
{
  return Internals->TetrahedronNeighbors;
}
const std::vector<Triangle>& PolyhedronDomain::boundaryTriangles() const
{
  return Internals->Boundary;
}
const std::vector<PolyhedronDomain::Plane>& PolyhedronDomain::facePlanes() const
{
  return Internals->Planes;
}

bool PolyhedronDomain::contains(const Point3& p) const
{
  const Impl& d = *Internals;
  if (!p.allFinite())
  {
    return false;
  }
  if (d.Convex)
  {
    for (std::size_t k = 0; k < d.PlaneTriangles.size(); ++k)
    {
      if (d.convexSide(k, p) == CGAL::POSITIVE)
      {
        return false;
      }
    }
    return true;
  }
  return locateTetrahedron(p) >= 0;
}

int PolyhedronDomain::locateTetrahedron(const Point3& p) const
{
  const Impl& d = *Internals;
  if (!p.allFinite() || (p.array() < d.Lower.array()).any() ||
    (p.array() > d.Upper.array()).any())
  {
    return -1;
  }
  int found = -1;
  d.TetrahedronGrid.query(p, p,
    [&](int t)
    {
      if ((found < 0 || t < found) && d.inTetrahedron(t, p))
      {
        found = t;
      }
    });
  return found;
}

void PolyhedronDomain::tetrahedraOverlapping(
  const Point3& lo, const Point3& hi, std::vector<int>& result) const
{
  const Impl& d = *Internals;
  result.clear();
  d.TetrahedronGrid.queryOnce(
    lo, hi,
    [&](int t, Point3& a, Point3& b)
    {
      const Tetrahedron& v = d.Tetrahedra[t];
      a = d.Vertices[v[0]];
      b = a;
      for (int k = 1; k < 4; ++k)
      {
        a = a.cwiseMin(d.Vertices[v[k]]);
        b = b.cwiseMax(d.Vertices[v[k]]);
      }
    },
    [&](int t) { result.push_back(t); });
  std::sort(result.begin(), result.end());
}

void PolyhedronDomain::boundaryTrianglesOverlapping(
  const Point3& lo, const Point3& hi, std::vector<int>& result) const
{
  const Impl& d = *Internals;
  result.clear();
  d.BoundaryGrid.queryOnce(
    lo, hi,
    [&](int t, Point3& a, Point3& b)
    {
      const Triangle& v = d.Boundary[t];
      a = d.Vertices[v[0]].cwiseMin(d.Vertices[v[1]]).cwiseMin(d.Vertices[v[2]]);
      b = d.Vertices[v[0]].cwiseMax(d.Vertices[v[1]]).cwiseMax(d.Vertices[v[2]]);
    },
    [&](int t) { result.push_back(t); });
  std::sort(result.begin(), result.end());
}

bool PolyhedronDomain::boundaryMayMeet(const Point3& lo, const Point3& hi) const
{
  const Impl& d = *Internals;
  bool meets = false;
  d.BoundaryGrid.query(lo, hi,
    [&](int t)
    {
      if (meets)
      {
        return;
      }
      const Triangle& v = d.Boundary[t];
      const Point3 a = d.Vertices[v[0]].cwiseMin(d.Vertices[v[1]]).cwiseMin(d.Vertices[v[2]]);
      const Point3 b = d.Vertices[v[0]].cwiseMax(d.Vertices[v[1]]).cwiseMax(d.Vertices[v[2]]);
      meets = (a.array() <= hi.array()).all() && (b.array() >= lo.array()).all();
    });
  return meets;
}

double PolyhedronDomain::admissibleStep(const Point3& x, const Point3& d, double tMax) const
{
  const Impl& m = *Internals;
  if (!(tMax > 0.0) || d.squaredNorm() == 0.0)
  {
    return std::max(0.0, tMax);
  }
  double t = tMax;
  if (m.Convex)
  {
    for (const Plane& plane : m.Planes)
    {
      const double nd = plane.Normal.dot(d);
      if (nd > 0.0)
      {
        t = std::min(t, (plane.Offset - plane.Normal.dot(x)) / nd);
      }
    }
  }
  else
  {
    // First exit through a boundary triangle along the segment (triangles
    // the segment enters through are ignored: x is inside).
    const Point3 end = x + tMax * d;
    m.BoundaryGrid.query(x.cwiseMin(end), x.cwiseMax(end),
      [&](int k)
      {
        const Triangle& v = m.Boundary[k];
        const Point3 &a = m.Vertices[v[0]], &b = m.Vertices[v[1]], &c = m.Vertices[v[2]];
        const Eigen::Vector3d e1 = b - a, e2 = c - a, n = e1.cross(e2);
        const double nd = n.dot(d);
        if (!(nd > 0.0))
        {
          return;
        }
        // Moller-Trumbore with a small tolerance so that edges are not missed.
        const Eigen::Vector3d pv = d.cross(e2);
        const double det = e1.dot(pv);
        if (det == 0.0)
        {
          return;
        }
        const Eigen::Vector3d tv = x - a;
        const double u = tv.dot(pv) / det;
        const Eigen::Vector3d qv = tv.cross(e1);
        const double w = d.dot(qv) / det;
        const double tol = 1e-12;
        if (u < -tol || w < -tol || u + w > 1.0 + tol)
        {
          return;
        }
        // A triangle met behind x (the domain is not convex) cannot stop
        // it; one through x itself (x on the boundary, hit ~ 0) can, and
        // the containment check below catches what rounding lets through.
        const double hit = e2.dot(qv) / det;
        if (hit >= 0.0)
        {
          t = std::min(t, hit);
        }
      });
  }
  t = std::clamp(t, 0.0, tMax);
  // The floating-point step can overshoot the plane by rounding: back off
  // until the end point is inside (exactly), giving up after a few tries.
  for (int attempt = 0; attempt < 60 && t > 0.0; ++attempt)
  {
    if (contains(x + t * d))
    {
      return t;
    }
    t *= attempt < 4 ? 1.0 - 1e-12 * std::pow(1000.0, attempt) : 0.5;
  }
  return 0.0;
}

Point3 PolyhedronDomain::closestPoint(const Point3& p) const
{
  if (contains(p))
  {
    return p;
  }
  const Impl& d = *Internals;
  Impl::Projection& projection = *d.BoundaryProjection;
  std::call_once(projection.Built,
    [&]() { projection.Tree = std::make_unique<SurfaceProjection>(d.Vertices, d.Boundary,
              std::vector<std::vector<int>>()); });
  return projection.Tree->closestPoint(p, -1).Position;
}

} // namespace cvt
