// PolygonDomain: validation and triangulation of the loops (CGAL constrained
// Delaunay triangulation, exact predicates), the convex partition, and the
// grids that make point location and part queries O(1). This is the only
// translation unit of the 2D domain that includes CGAL.
#include "Domain/PolygonDomain.h"

#include "Common/Errors.h"
#include "Domain/EvenOddBoundary.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <queue>
#include <sstream>
#include <string>
#include <tuple>

namespace cvt
{
namespace
{

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;
using KSegment = Kernel::Segment_2;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel,
  CGAL::Constrained_triangulation_face_base_2<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// No_constraint_intersection_tag: inserting a constraint that crosses or
// overlaps another throws instead of inventing intersection points.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds,
  CGAL::No_constraint_intersection_tag>;

using Triangle = std::array<int, 3>;

inline KPoint toCgal(const Point2& p)
{
  return KPoint(p.x(), p.y());
}

/// Exact sign of the turn a -> b -> c (filtered predicate of Epick).
inline CGAL::Orientation orient(const Point2& a, const Point2& b, const Point2& c)
{
  return CGAL::orientation(toCgal(a), toCgal(b), toCgal(c));
}

/// Whether p is in the closed counter-clockwise triangle (a, b, c).
inline bool inTriangle(const Point2& a, const Point2& b, const Point2& c, const Point2& p)
{
  return orient(a, b, p) != CGAL::RIGHT_TURN && orient(b, c, p) != CGAL::RIGHT_TURN &&
    orient(c, a, p) != CGAL::RIGHT_TURN;
}

/// Whether p lies on the closed segment [a, b] (exact).
inline bool onSegment(const Point2& a, const Point2& b, const Point2& p)
{
  return orient(a, b, p) == CGAL::COLLINEAR &&
    CGAL::collinear_are_ordered_along_line(toCgal(a), toCgal(p), toCgal(b));
}

inline double cross(const Point2& u, const Point2& v)
{
  return u.x() * v.y() - u.y() * v.x();
}

std::string str(const Point2& p)
{
  std::ostringstream out;
  out.precision(12);
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

// ---------------------------------------------------------------------------
// Loop validation and triangulation

/// Loops as index lists into a point array, with the words used to name
/// their vertices in error messages.
struct IndexedLoops
{
  const std::vector<Point2>* Points = nullptr;
  std::vector<std::vector<int>> Loops;
  std::function<std::string(int loop)> NameLoop;
  std::function<std::string(int loop, int position)> NameVertex;
};

struct LoopTriangulation
{
  std::vector<bool> CounterClockwise; ///< orientation of each loop as given
  std::vector<bool> Hole;             ///< inside an odd number of other loops
  std::vector<bool> DomainOnLeft;     ///< the domain lies left of the loop as given
  std::vector<Triangle> Triangles;    ///< counter-clockwise, odd nesting depth
};

std::string nameEdge(const IndexedLoops& in, int loop, int k)
{
  const std::vector<int>& l = in.Loops[loop];
  const std::vector<Point2>& p = *in.Points;
  const int n = static_cast<int>(l.size());
  std::ostringstream out;
  out << in.NameLoop(loop) << " edge " << k << " from " << str(p[l[k]]) << " to "
      << str(p[l[(k + 1) % n]]);
  return out.str();
}

/// Whether edges (loop la, edge ka) and (lb, kb) share more than a common
/// endpoint of consecutive edges (exact).
bool edgesConflict(const IndexedLoops& in, int la, int ka, int lb, int kb)
{
  const std::vector<Point2>& p = *in.Points;
  const std::vector<int>& A = in.Loops[la];
  const std::vector<int>& B = in.Loops[lb];
  const int na = static_cast<int>(A.size()), nb = static_cast<int>(B.size());
  const Point2& a0 = p[A[ka]];
  const Point2& a1 = p[A[(ka + 1) % na]];
  const Point2& b0 = p[B[kb]];
  const Point2& b1 = p[B[(kb + 1) % nb]];
  if (la == lb && ka == kb)
  {
    return false;
  }
  // Consecutive edges of a loop meet at their shared vertex; they conflict
  // only if they fold back onto each other (collinear, same direction from
  // the shared vertex).
  auto foldsBack = [](const Point2& shared, const Point2& u, const Point2& v) {
    return orient(u, shared, v) == CGAL::COLLINEAR &&
      CGAL::angle(toCgal(u), toCgal(shared), toCgal(v)) == CGAL::ACUTE;
  };
  if (la == lb)
  {
    if ((ka + 1) % na == kb && (kb + 1) % na == ka) // a loop of two edges
    {
      return true;
    }
    if ((ka + 1) % na == kb)
    {
      return foldsBack(a1, a0, b1);
    }
    if ((kb + 1) % na == ka)
    {
      return foldsBack(b1, b0, a1);
    }
  }
  // Edges of loops touching at a shared vertex meet there, as consecutive
  // edges do.
  const int ia0 = A[ka], ia1 = A[(ka + 1) % na], ib0 = B[kb], ib1 = B[(kb + 1) % nb];
  if ((ia0 == ib0 || ia0 == ib1) != (ia1 == ib0 || ia1 == ib1))
  {
    const bool firstShared = ia0 == ib0 || ia0 == ib1;
    const Point2& shared = firstShared ? a0 : a1;
    const Point2& u = firstShared ? a1 : a0;
    const Point2& v = (ib0 == (firstShared ? ia0 : ia1)) ? b1 : b0;
    return foldsBack(shared, u, v);
  }
  return CGAL::do_intersect(KSegment(toCgal(a0), toCgal(a1)), KSegment(toCgal(b0), toCgal(b1)));
}

[[noreturn]] void throwIntersection(
  const IndexedLoops& in, int la, int ka, int lb, int kb, const char* verb)
{
  std::ostringstream out;
  if (in.NameLoop(la) == in.NameLoop(lb)) // also two pieces of one given loop
  {
    out << in.NameLoop(la) << " intersects itself: ";
  }
  else
  {
    out << in.NameLoop(lb) << " and " << in.NameLoop(la) << " intersect: ";
  }
  out << nameEdge(in, la, ka) << " " << verb << " " << nameEdge(in, lb, kb);
  throw IntersectingLoopsError(out.str());
}

/// A loop that passes one point twice, split there into two loops, until
/// no piece repeats a point; pieces of two vertices are dropped. This
/// undoes the "keyhole" encoding of a polygon with holes as one loop (the
/// outer boundary, a bridge edge to the hole, the hole, the bridge back),
/// which OBJ and GIS exports use: the bridge has no area, so the region is
/// unchanged (pieces cut off by a split with all their vertices on one line
/// are dropped too). `kept` indexes `loop` (no consecutive duplicates); the
/// pieces index it too. A loop that touches itself at a point (a figure eight) is
/// split as well, and the validation then reports its two pieces touching.
std::vector<std::vector<int>> splitAtRepeatedPoints(const PolygonLoop& loop, const std::vector<int>& kept)
{
  // Distinct points (a piece repeats none), so the first two span a line.
  const auto collinearLoop = [&loop](const std::vector<int>& piece) {
    for (std::size_t k = 2; k < piece.size(); ++k)
    {
      if (orient(loop[piece[0]], loop[piece[1]], loop[piece[k]]) != CGAL::COLLINEAR)
      {
        return false;
      }
    }
    return true;
  };
  std::vector<std::vector<int>> pieces, pending{ kept };
  while (!pending.empty())
  {
    std::vector<int> piece = std::move(pending.back());
    pending.pop_back();
    // The first repeated point: sort positions, compare neighbours.
    std::vector<int> order(piece.size());
    std::iota(order.begin(), order.end(), 0);
    const auto position = [&](int i) -> const Point2& { return loop[piece[i]]; };
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::make_tuple(position(a).x(), position(a).y(), a) <
        std::make_tuple(position(b).x(), position(b).y(), b);
    });
    int first = -1, second = -1;
    for (std::size_t k = 1; k < order.size(); ++k)
    {
      if (position(order[k]) == position(order[k - 1]) && (first < 0 || order[k - 1] < first))
      {
        first = order[k - 1];
        second = order[k];
      }
    }
    if (first < 0)
    {
      if (piece.size() >= 3 && (piece.size() == kept.size() || !collinearLoop(piece)))
      {
        pieces.push_back(std::move(piece));
      }
      continue;
    }
    // piece[first .. second) and piece[second ..] + piece[.. first).
    std::vector<int> inner(piece.begin() + first, piece.begin() + second);
    std::vector<int> outer(piece.begin() + second, piece.end());
    outer.insert(outer.end(), piece.begin(), piece.begin() + first);
    pending.push_back(std::move(outer));
    pending.push_back(std::move(inner));
  }
  std::reverse(pieces.begin(), pieces.end());
  return pieces;
}

LoopTriangulation triangulateLoopsUnguarded(const IndexedLoops& in);

/// Validates the loops (each simple, pairwise disjoint, positive area) and
/// triangulates the region of odd nesting depth. Throws InvalidDomainError,
/// also should CGAL ever fail a precondition (a safety net: the checks
/// above it are meant to exclude that).
LoopTriangulation triangulateLoops(const IndexedLoops& in)
{
  try
  {
    return triangulateLoopsUnguarded(in);
  }
  catch (const CGAL::Failure_exception& e)
  {
    throw InvalidDomainError(std::string("the loops could not be triangulated: ") + e.what());
  }
}

LoopTriangulation triangulateLoopsUnguarded(const IndexedLoops& in)
{
  const std::vector<Point2>& pts = *in.Points;
  const int numberOfLoops = static_cast<int>(in.Loops.size());

  // Zero-area loops: all vertices on one line.
  for (int l = 0; l < numberOfLoops; ++l)
  {
    const std::vector<int>& loop = in.Loops[l];
    const Point2& p0 = pts[loop[0]];
    std::size_t k = 1;
    while (k < loop.size() && pts[loop[k]] == p0)
    {
      ++k;
    }
    bool flat = true;
    for (std::size_t j = k + 1; j < loop.size() && flat; ++j)
    {
      flat = orient(p0, pts[loop[k]], pts[loop[j]]) == CGAL::COLLINEAR;
    }
    if (flat)
    {
      throw InvalidDomainError(
        in.NameLoop(l) + " has zero area: all its vertices are collinear");
    }
  }

  // Coincident vertices. Loops may share a vertex (the parts of a
  // multipolygon touching at a point, a hole touching the outer boundary, a
  // loop touching itself: the same point index at several loop positions);
  // two distinct points at one position are refused (they would make two
  // vertices of the triangulation at one place). Sort by position.
  std::vector<std::pair<int, int>> owner(pts.size(), { -1, -1 }); // point -> first (loop, position)
  std::vector<int> visits(pts.size(), 0);
  std::vector<std::pair<int, int>> all;
  for (int l = 0; l < numberOfLoops; ++l)
  {
    for (int k = 0; k < static_cast<int>(in.Loops[l].size()); ++k)
    {
      const int idx = in.Loops[l][k];
      if (visits[idx]++ == 0)
      {
        owner[idx] = { l, k };
      }
      all.emplace_back(l, k);
    }
  }
  auto position = [&](const std::pair<int, int>& v) -> const Point2& {
    return pts[in.Loops[v.first][v.second]];
  };
  std::sort(all.begin(), all.end(), [&](const std::pair<int, int>& u, const std::pair<int, int>& v) {
    const Point2& p = position(u);
    const Point2& q = position(v);
    return std::make_tuple(p.x(), p.y(), u) < std::make_tuple(q.x(), q.y(), v);
  });
  for (std::size_t i = 1; i < all.size(); ++i)
  {
    const auto [l0, k0] = all[i - 1];
    const auto [l1, k1] = all[i];
    if (position(all[i]) == position(all[i - 1]) && in.Loops[l0][k0] != in.Loops[l1][k1])
    {
      std::ostringstream out;
      if (in.NameLoop(l0) == in.NameLoop(l1))
      {
        out << in.NameLoop(l1) << " touches itself: ";
      }
      else
      {
        out << in.NameLoop(l0) << " and " << in.NameLoop(l1) << " touch: ";
      }
      out << in.NameVertex(l1, k1) << " and " << in.NameVertex(l0, k0) << " are both at "
          << str(position(all[i]));
      throw IntersectingLoopsError(out.str());
    }
  }

  // An edge used twice (two loops overlapping along it, or a loop running
  // back along its own edge): the region would depend on how the overlap is
  // read, so it is refused.
  {
    std::vector<std::tuple<int, int, int, int>> edges; // (low, high point, loop, edge)
    for (int l = 0; l < numberOfLoops; ++l)
    {
      const std::vector<int>& loop = in.Loops[l];
      const int n = static_cast<int>(loop.size());
      for (int k = 0; k < n; ++k)
      {
        const int a = loop[k], b = loop[(k + 1) % n];
        edges.emplace_back(std::min(a, b), std::max(a, b), l, k);
      }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 1; i < edges.size(); ++i)
    {
      const auto [a0, b0, l0, k0] = edges[i - 1];
      const auto [a1, b1, l1, k1] = edges[i];
      if (a0 == a1 && b0 == b1)
      {
        throwIntersection(in, l1, k1, l0, k0, "overlaps");
      }
    }
  }

  // Vertices first (spatially sorted range insertion: O(n log n) even for
  // vertices given in order along a curve, the worst case of one-by-one
  // insertion), so that no vertex is ever inserted into a constrained edge.
  Cdt cdt;
  {
    std::vector<std::pair<KPoint, int>> points;
    points.reserve(all.size());
    for (int l = 0; l < numberOfLoops; ++l)
    {
      for (int k = 0; k < static_cast<int>(in.Loops[l].size()); ++k)
      {
        if (owner[in.Loops[l][k]] == std::make_pair(l, k)) // a shared point once
        {
          points.emplace_back(toCgal(pts[in.Loops[l][k]]), in.Loops[l][k]);
        }
      }
    }
    cdt.insert(points.begin(), points.end());
  }
  std::vector<Cdt::Vertex_handle> vertexOf(pts.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
  {
    vertexOf[v->info()] = v;
  }
  std::vector<std::vector<Cdt::Vertex_handle>> handles(numberOfLoops);
  for (int l = 0; l < numberOfLoops; ++l)
  {
    for (int idx : in.Loops[l])
    {
      handles[l].push_back(vertexOf[idx]);
    }
  }

  // Constraints: a crossing or overlap throws; name both edges.
  std::vector<std::pair<int, int>> inserted;
  for (int l = 0; l < numberOfLoops; ++l)
  {
    const int n = static_cast<int>(in.Loops[l].size());
    for (int k = 0; k < n; ++k)
    {
      try
      {
        cdt.insert_constraint(handles[l][k], handles[l][(k + 1) % n]);
      }
      catch (const Cdt::Intersection_of_constraints_exception&)
      {
        for (const auto& [lb, kb] : inserted)
        {
          if (edgesConflict(in, l, k, lb, kb))
          {
            const std::vector<int>& B = in.Loops[lb];
            const Point2& b0 = pts[B[kb]];
            const Point2& b1 = pts[B[(kb + 1) % B.size()]];
            const Point2& a0 = pts[in.Loops[l][k]];
            const Point2& a1 = pts[in.Loops[l][(k + 1) % n]];
            const bool collinear =
              orient(a0, a1, b0) == CGAL::COLLINEAR && orient(a0, a1, b1) == CGAL::COLLINEAR;
            throwIntersection(in, l, k, lb, kb, collinear ? "overlaps" : "crosses");
          }
        }
        throw IntersectingLoopsError(nameEdge(in, l, k) + " intersects another edge");
      }
      inserted.emplace_back(l, k);
    }
  }

  // A constraint through another loop's vertex does not throw but splits at
  // that vertex: every vertex of loops that meet only at shared vertices has
  // exactly two constrained edges per loop visit.
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
  {
    int constrained = 0;
    Cdt::Edge_circulator e = cdt.incident_edges(v), end = e;
    do
    {
      if (!cdt.is_infinite(e) && cdt.is_constrained(*e))
      {
        ++constrained;
      }
    } while (++e != end);
    if (constrained == 2 * visits[v->info()])
    {
      continue;
    }
    const auto [lv, kv] = owner[v->info()];
    const Point2& p = pts[v->info()];
    for (int l = 0; l < numberOfLoops; ++l)
    {
      const std::vector<int>& loop = in.Loops[l];
      const int n = static_cast<int>(loop.size());
      for (int k = 0; k < n; ++k)
      {
        if (loop[k] == v->info() || loop[(k + 1) % n] == v->info())
        {
          continue;
        }
        if (onSegment(pts[loop[k]], pts[loop[(k + 1) % n]], p))
        {
          std::ostringstream out;
          if (in.NameLoop(l) == in.NameLoop(lv))
          {
            out << in.NameLoop(l) << " touches itself: ";
          }
          else
          {
            out << in.NameLoop(l) << " and " << in.NameLoop(lv) << " touch: ";
          }
          out << in.NameVertex(lv, kv) << " at " << str(p) << " lies on " << nameEdge(in, l, k);
          throw IntersectingLoopsError(out.str());
        }
      }
    }
    throw IntersectingLoopsError(
      in.NameVertex(lv, kv) + " at " + str(p) + " is where loop edges meet or overlap");
  }

  // Nesting depth of every face: flood fill from the unbounded face, one
  // more each time a loop (constrained edge) is crossed.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
  {
    f->info() = -1;
  }
  std::vector<Cdt::Edge> border;
  std::vector<Cdt::Face_handle> stack;
  auto fill = [&](Cdt::Face_handle start, int depth) {
    stack.push_back(start);
    while (!stack.empty())
    {
      Cdt::Face_handle f = stack.back();
      stack.pop_back();
      if (f->info() != -1)
      {
        continue;
      }
      f->info() = depth;
      for (int i = 0; i < 3; ++i)
      {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info() == -1)
        {
          if (f->is_constrained(i))
          {
            border.emplace_back(f, i);
          }
          else
          {
            stack.push_back(n);
          }
        }
      }
    }
  };
  fill(cdt.infinite_face(), 0);
  while (!border.empty())
  {
    const Cdt::Edge e = border.back();
    border.pop_back();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info() == -1)
    {
      fill(n, e.first->info() + 1);
    }
  }

  LoopTriangulation result;
  result.CounterClockwise.resize(numberOfLoops);
  result.Hole.resize(numberOfLoops);
  result.DomainOnLeft.resize(numberOfLoops);
  // Whether the domain (odd depth) lies left of the constrained edge u -> v.
  auto domainLeftOf = [&](Cdt::Vertex_handle u, Cdt::Vertex_handle v) {
    Cdt::Face_handle f;
    int i = 0;
    cdt.is_edge(u, v, f, i);
    Cdt::Face_handle left = f->vertex(Cdt::ccw(i)) == u ? f : f->neighbor(i);
    return left->info() % 2 == 1;
  };
  for (int l = 0; l < numberOfLoops; ++l)
  {
    const std::vector<int>& loop = in.Loops[l];
    const int n = static_cast<int>(loop.size());
    // The lexicographically smallest vertex of a simple polygon is convex
    // and never collinear with its neighbours: its turn is the orientation.
    // A loop through that point twice (touching itself there) is oriented
    // by the sign of its shoelace area instead.
    int m = 0;
    for (int k = 1; k < n; ++k)
    {
      const Point2& a = pts[loop[k]];
      const Point2& b = pts[loop[m]];
      if (a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()))
      {
        m = k;
      }
    }
    if (std::count(loop.begin(), loop.end(), loop[m]) == 1)
    {
      result.CounterClockwise[l] = orient(pts[loop[(m + n - 1) % n]], pts[loop[m]],
                                     pts[loop[(m + 1) % n]]) == CGAL::LEFT_TURN;
    }
    else
    {
      long double twiceArea = 0;
      for (int k = 0; k < n; ++k)
      {
        const Point2& a = pts[loop[k]];
        const Point2& b = pts[loop[(k + 1) % n]];
        twiceArea += static_cast<long double>(a.x()) * b.y() - static_cast<long double>(a.y()) * b.x();
      }
      result.CounterClockwise[l] = twiceArea > 0;
    }
    // Loops that meet only where they touch have the domain on the same
    // side all along each of them; a change of side happens where a loop
    // crosses itself or another one at a shared vertex (crossings elsewhere
    // were refused above): the vertex where it changes is named.
    result.DomainOnLeft[l] = domainLeftOf(handles[l][0], handles[l][1 % n]);
    for (int k = 1; k < n; ++k)
    {
      if (domainLeftOf(handles[l][k], handles[l][(k + 1) % n]) != result.DomainOnLeft[l])
      {
        const int idx = loop[k];
        std::ostringstream out;
        out << in.NameLoop(l) << " crosses ";
        int other = -1;
        for (int j = 0; j < numberOfLoops && other < 0; ++j)
        {
          if (j != l && std::find(in.Loops[j].begin(), in.Loops[j].end(), idx) != in.Loops[j].end())
          {
            other = j;
          }
        }
        out << (other < 0 ? std::string("itself") : in.NameLoop(other)) << " at "
            << in.NameVertex(l, k) << " " << str(pts[idx])
            << " (loops may touch at a shared vertex, not cross there)";
        throw IntersectingLoopsError(out.str());
      }
    }
    result.Hole[l] = result.DomainOnLeft[l] != result.CounterClockwise[l];
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
  {
    if (f->info() % 2 == 1)
    {
      result.Triangles.push_back({ f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info() });
    }
  }
  // Deterministic order independent of CGAL's face storage.
  std::sort(result.Triangles.begin(), result.Triangles.end());
  return result;
}

// ---------------------------------------------------------------------------
// Adjacency

/// neighbors[t][k] = the triangle across edge k (vertex k -> k+1) of t, or -1.
/// Throws when an edge has more than two triangles or two triangles on the
/// same side (triangles must be counter-clockwise already).
std::vector<Triangle> buildAdjacency(
  const std::vector<Point2>& points, const std::vector<Triangle>& triangles)
{
  struct HalfEdge
  {
    int Low, High, Triangle, Edge;
  };
  std::vector<HalfEdge> edges;
  edges.reserve(3 * triangles.size());
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      edges.push_back({ std::min(a, b), std::max(a, b), t, k });
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.Low, x.High, x.Triangle, x.Edge) < std::tie(y.Low, y.High, y.Triangle, y.Edge);
  });
  std::vector<Triangle> neighbors(triangles.size(), Triangle{ -1, -1, -1 });
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].Low == edges[i].Low && edges[j].High == edges[i].High)
    {
      ++j;
    }
    const HalfEdge& e0 = edges[i];
    if (j - i > 2)
    {
      std::ostringstream out;
      out << "the triangulation is not edge-manifold: the edge from point " << e0.Low << " "
          << str(points[e0.Low]) << " to point " << e0.High << " " << str(points[e0.High])
          << " belongs to " << (j - i) << " triangles (" << e0.Triangle << ", "
          << edges[i + 1].Triangle << ", " << edges[i + 2].Triangle << ", ...)";
      throw InvalidDomainError(out.str());
    }
    if (j - i == 2)
    {
      const HalfEdge& e1 = edges[i + 1];
      if (triangles[e0.Triangle][e0.Edge] == triangles[e1.Triangle][e1.Edge])
      {
        std::ostringstream out;
        out << "triangles " << e0.Triangle << " and " << e1.Triangle
            << " overlap: they lie on the same side of their common edge from point " << e0.Low
            << " " << str(points[e0.Low]) << " to point " << e0.High << " "
            << str(points[e0.High]);
        throw InvalidDomainError(out.str());
      }
      neighbors[e0.Triangle][e0.Edge] = e1.Triangle;
      neighbors[e1.Triangle][e1.Edge] = e0.Triangle;
    }
    i = j;
  }
  return neighbors;
}

/// A convex part from its vertex indices and per-edge boundary flags.
PolygonDomain::ConvexPart makePart(const std::vector<Point2>& V, const std::vector<int>& ids,
  const std::vector<char>& boundary, std::vector<int> triangles)
{
  PolygonDomain::ConvexPart part;
  part.Lower = part.Upper = V[ids[0]];
  for (std::size_t k = 0; k < ids.size(); ++k)
  {
    const Point2& x = V[ids[k]];
    part.Vertices.push_back(x);
    part.BoundaryEdge.push_back(boundary[k] != 0);
    part.Lower = part.Lower.cwiseMin(x);
    part.Upper = part.Upper.cwiseMax(x);
  }
  part.Triangles = std::move(triangles);
  return part;
}

/// Fills Neighbor and Diagonal: an interior edge u -> v of one part is the
/// edge v -> u of exactly one other part.
void linkParts(std::vector<PolygonDomain::ConvexPart>& parts, const std::vector<std::vector<int>>& ids)
{
  struct DirectedEdge
  {
    int From, To, Part, Edge;
  };
  std::vector<DirectedEdge> edges;
  for (std::size_t q = 0; q < parts.size(); ++q)
  {
    const std::size_t n = ids[q].size();
    parts[q].Neighbor.assign(n, -1);
    parts[q].Diagonal.assign(n, -1);
    for (std::size_t k = 0; k < n; ++k)
    {
      if (!parts[q].BoundaryEdge[k])
      {
        edges.push_back({ ids[q][k], ids[q][(k + 1) % n], static_cast<int>(q), static_cast<int>(k) });
      }
    }
  }
  std::vector<DirectedEdge> sorted = edges;
  auto less = [](const DirectedEdge& x, const DirectedEdge& y) {
    return std::tie(x.From, x.To) < std::tie(y.From, y.To);
  };
  std::sort(sorted.begin(), sorted.end(), less);
  int diagonals = 0;
  for (const DirectedEdge& e : edges) // in part order: ids by first appearance
  {
    if (parts[e.Part].Diagonal[e.Edge] >= 0)
    {
      continue;
    }
    const DirectedEdge key{ e.To, e.From, -1, -1 };
    const auto twin = std::lower_bound(sorted.begin(), sorted.end(), key, less);
    if (twin == sorted.end() || twin->From != e.To || twin->To != e.From)
    {
      throw NumericalError("convex partition lost the twin of an interior diagonal");
    }
    parts[e.Part].Neighbor[e.Edge] = twin->Part;
    parts[twin->Part].Neighbor[twin->Edge] = e.Part;
    parts[e.Part].Diagonal[e.Edge] = parts[twin->Part].Diagonal[twin->Edge] = diagonals++;
  }
}

// ---------------------------------------------------------------------------
// Convex partition (Hertel-Mehlhorn): start from the triangles and remove a
// diagonal whenever the union of the two parts it separates stays convex.
// Every part is then convex and the number of parts is at most four times
// the minimum. Merges are done smallest result first (then longest diagonal
// first), so that parts grow evenly and the vertex cap does not leave
// fragments beside a few full parts. A merge refused once stays refused
// (angles and sizes of parts only grow), so each diagonal is decided once
// after its last re-evaluation.

std::vector<PolygonDomain::ConvexPart> mergeConvexParts(const std::vector<Point2>& V,
  const std::vector<Triangle>& T, const std::vector<Triangle>& N, int maximumVertices)
{
  const int nt = static_cast<int>(T.size());
  struct Polygon
  {
    std::vector<int> Vertex;
    std::vector<char> Boundary; // edge from Vertex[k] to Vertex[k+1]
    std::vector<int> Triangles;
  };
  std::vector<Polygon> poly(nt);
  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int t) {
    while (parent[t] != t)
    {
      parent[t] = parent[parent[t]];
      t = parent[t];
    }
    return t;
  };
  struct Diagonal
  {
    double Length2;
    int Triangle, Edge;
  };
  std::vector<Diagonal> diagonals;
  for (int t = 0; t < nt; ++t)
  {
    poly[t].Vertex.assign(T[t].begin(), T[t].end());
    poly[t].Boundary = { N[t][0] < 0, N[t][1] < 0, N[t][2] < 0 };
    poly[t].Triangles = { t };
    for (int k = 0; k < 3; ++k)
    {
      if (N[t][k] > t)
      {
        diagonals.push_back({ (V[T[t][k]] - V[T[t][(k + 1) % 3]]).squaredNorm(), t, k });
      }
    }
  }

  // What removing a diagonal would do; Size < 0 when it is not allowed.
  struct Merge
  {
    int Size = -1;
    int P = -1, Q = -1, Ia = 0, Jb = 0;
    bool DropA = false, DropB = false;
  };
  auto plan = [&](const Diagonal& d) {
    Merge m;
    const int a = T[d.Triangle][d.Edge], b = T[d.Triangle][(d.Edge + 1) % 3];
    m.P = find(d.Triangle);
    m.Q = find(N[d.Triangle][d.Edge]);
    if (m.P == m.Q)
    {
      return Merge();
    }
    const Polygon& P = poly[m.P];
    const Polygon& Q = poly[m.Q];
    const int np = static_cast<int>(P.Vertex.size()), nq = static_cast<int>(Q.Vertex.size());
    while (!(P.Vertex[m.Ia] == a && P.Vertex[(m.Ia + 1) % np] == b)) // a -> b is edge Ia of P
    {
      ++m.Ia;
    }
    while (!(Q.Vertex[m.Jb] == b && Q.Vertex[(m.Jb + 1) % nq] == a)) // b -> a is edge Jb of Q
    {
      ++m.Jb;
    }
    const int prevPa = (m.Ia + np - 1) % np, nextPb = (m.Ia + 2) % np; // positions in P
    const int nextQa = (m.Jb + 2) % nq, prevQb = (m.Jb + nq - 1) % nq; // positions in Q
    // Convex at a (edge prev_P(a) -> a, then a -> next_Q(a)) and at b. A
    // straight angle is accepted only between two boundary edges, which then
    // become one edge: diagonals stay whole edges of both parts.
    const CGAL::Orientation oa = orient(V[P.Vertex[prevPa]], V[a], V[Q.Vertex[nextQa]]);
    if (oa == CGAL::RIGHT_TURN ||
      (oa == CGAL::COLLINEAR && !(P.Boundary[prevPa] && Q.Boundary[(m.Jb + 1) % nq])))
    {
      return Merge();
    }
    const CGAL::Orientation ob = orient(V[Q.Vertex[prevQb]], V[b], V[P.Vertex[nextPb]]);
    if (ob == CGAL::RIGHT_TURN ||
      (ob == CGAL::COLLINEAR && !(Q.Boundary[prevQb] && P.Boundary[(m.Ia + 1) % np])))
    {
      return Merge();
    }
    m.DropA = oa == CGAL::COLLINEAR;
    m.DropB = ob == CGAL::COLLINEAR;
    m.Size = np + nq - 2 - int(m.DropA) - int(m.DropB);
    if (m.Size > maximumVertices)
    {
      return Merge();
    }
    return m;
  };
  auto apply = [&](const Merge& m) {
    const Polygon& P = poly[m.P];
    const Polygon& Q = poly[m.Q];
    const int np = static_cast<int>(P.Vertex.size()), nq = static_cast<int>(Q.Vertex.size());
    const int a = P.Vertex[m.Ia], b = P.Vertex[(m.Ia + 1) % np];
    Polygon merged;
    merged.Vertex.reserve(m.Size);
    // P from b round to a, then Q after a round to before b.
    for (int s = 0; s < np; ++s)
    {
      const int idx = (m.Ia + 1 + s) % np;
      const int v = P.Vertex[idx];
      if ((v == a && m.DropA) || (v == b && m.DropB))
      {
        continue; // its two boundary edges become one; the previous flag stays true
      }
      merged.Vertex.push_back(v);
      merged.Boundary.push_back(s == np - 1 ? Q.Boundary[(m.Jb + 1) % nq] : P.Boundary[idx]);
    }
    for (int s = 0; s < nq - 2; ++s)
    {
      const int idx = (m.Jb + 2 + s) % nq;
      merged.Vertex.push_back(Q.Vertex[idx]);
      merged.Boundary.push_back(Q.Boundary[idx]);
    }
    merged.Triangles = P.Triangles;
    merged.Triangles.insert(merged.Triangles.end(), Q.Triangles.begin(), Q.Triangles.end());
    const int root = std::min(m.P, m.Q);
    const int other = std::max(m.P, m.Q);
    parent[other] = root;
    poly[root] = std::move(merged);
    poly[other] = Polygon();
  };

  struct Candidate
  {
    int Size;
    int Diagonal;
  };
  auto after = [&diagonals](const Candidate& x, const Candidate& y) {
    if (x.Size != y.Size)
    {
      return x.Size > y.Size;
    }
    const Diagonal& dx = diagonals[x.Diagonal];
    const Diagonal& dy = diagonals[y.Diagonal];
    if (dx.Length2 != dy.Length2)
    {
      return dx.Length2 < dy.Length2;
    }
    return x.Diagonal > y.Diagonal;
  };
  std::priority_queue<Candidate, std::vector<Candidate>, decltype(after)> queue(after);
  for (int d = 0; d < static_cast<int>(diagonals.size()); ++d)
  {
    const Merge m = plan(diagonals[d]);
    if (m.Size > 0)
    {
      queue.push({ m.Size, d });
    }
  }
  while (!queue.empty())
  {
    const Candidate c = queue.top();
    queue.pop();
    const Merge m = plan(diagonals[c.Diagonal]);
    if (m.Size < 0)
    {
      continue;
    }
    if (m.Size > c.Size)
    {
      queue.push({ m.Size, c.Diagonal }); // its parts grew meanwhile
      continue;
    }
    apply(m);
  }

  std::vector<std::vector<int>> vertexIds;
  std::vector<PolygonDomain::ConvexPart> parts;
  for (int t = 0; t < nt; ++t)
  {
    if (find(t) != t)
    {
      continue;
    }
    Polygon& p = poly[t];
    // Start at the smallest vertex index: deterministic and readable.
    const auto start = std::min_element(p.Vertex.begin(), p.Vertex.end()) - p.Vertex.begin();
    std::rotate(p.Vertex.begin(), p.Vertex.begin() + start, p.Vertex.end());
    std::rotate(p.Boundary.begin(), p.Boundary.begin() + start, p.Boundary.end());
    std::sort(p.Triangles.begin(), p.Triangles.end());
    parts.push_back(makePart(V, p.Vertex, p.Boundary, std::move(p.Triangles)));
    vertexIds.push_back(std::move(p.Vertex));
  }
  linkParts(parts, vertexIds);
  return parts;
}

std::vector<PolygonDomain::ConvexPart> triangleParts(
  const std::vector<Point2>& V, const std::vector<Triangle>& T, const std::vector<Triangle>& N)
{
  std::vector<PolygonDomain::ConvexPart> parts;
  std::vector<std::vector<int>> vertexIds;
  parts.reserve(T.size());
  vertexIds.reserve(T.size());
  for (std::size_t t = 0; t < T.size(); ++t)
  {
    vertexIds.push_back({ T[t][0], T[t][1], T[t][2] });
    parts.push_back(makePart(V, vertexIds.back(),
      { N[t][0] < 0, N[t][1] < 0, N[t][2] < 0 }, { static_cast<int>(t) }));
  }
  linkParts(parts, vertexIds);
  return parts;
}

// ---------------------------------------------------------------------------
// Uniform grids

/// A uniform grid over a box. cellX/cellY are monotone in their argument
/// (floating-point subtraction, multiplication and truncation are), so the
/// cells of a box's corners bracket the cell of every point in the box.
struct GridFrame
{
  Point2 Lo = Point2::Zero();
  double InvX = 1, InvY = 1, CellX = 1, CellY = 1;
  int Nx = 1, Ny = 1;

  void setup(const Point2& lo, const Point2& hi, long long targetCells)
  {
    Lo = lo;
    const double w = hi.x() > lo.x() ? hi.x() - lo.x() : 1.0;
    const double h = hi.y() > lo.y() ? hi.y() - lo.y() : 1.0;
    targetCells = std::max<long long>(1, targetCells);
    const double cap = static_cast<double>(targetCells);
    Nx = static_cast<int>(std::clamp(std::round(std::sqrt(cap * w / h)), 1.0, cap));
    Ny = static_cast<int>(std::clamp(std::round(cap / Nx), 1.0, cap));
    CellX = w / Nx;
    CellY = h / Ny;
    InvX = Nx / w;
    InvY = Ny / h;
  }
  int cellX(double x) const
  {
    const double t = (x - Lo.x()) * InvX;
    if (!(t > 0))
    {
      return 0; // also NaN
    }
    return t >= Nx ? Nx - 1 : static_cast<int>(t);
  }
  int cellY(double y) const
  {
    const double t = (y - Lo.y()) * InvY;
    if (!(t > 0))
    {
      return 0;
    }
    return t >= Ny ? Ny - 1 : static_cast<int>(t);
  }
  std::size_t cells() const { return static_cast<std::size_t>(Nx) * Ny; }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * Nx + ix; }
  Point2 cellLower(int ix, int iy) const { return Lo + Point2(ix * CellX, iy * CellY); }
  Point2 cellUpper(int ix, int iy) const { return Lo + Point2((ix + 1) * CellX, (iy + 1) * CellY); }
};

/// Point location: every cell lists the triangles that may meet it, and is
/// known to be entirely inside, entirely outside, or crossed by the boundary.
struct TriangleGrid
{
  enum State : std::uint8_t
  {
    Outside = 0,
    Inside = 1,
    Mixed = 2
  };
  GridFrame Frame;
  std::vector<int> CellStart;
  std::vector<int> CellTriangles;
  std::vector<std::uint8_t> CellState;
  /// Per cell: how many cells from it on, in +x along its row, are Inside
  /// (saturating at 255), so that a box is tested in one look-up per row.
  std::vector<std::uint8_t> InsideRun;

  void build(const std::vector<Point2>& V, const std::vector<Triangle>& T,
    const std::vector<std::array<int, 2>>& boundary, const Point2& lo, const Point2& hi)
  {
    Frame.setup(lo, hi, std::clamp<long long>(4 * static_cast<long long>(T.size()), 1 << 14, 1 << 22));
    // Margin of the conservative tests: far above rounding, far below a cell.
    const double scale = std::max({ std::abs(lo.x()), std::abs(lo.y()), std::abs(hi.x()), std::abs(hi.y()) });
    const double margin = 1e-3 * std::min(Frame.CellX, Frame.CellY) + 1e-12 * scale;
    // Conservative rasterisation of a convex polygon (triangle or segment):
    // row by row, the x-extent of its intersection with the row's band,
    // widened by the margin. Cost ~ cells covered, not bounding-box cells.
    auto forCellsOf = [&](const Point2* const* p, int n, auto&& visit) {
      double ylo = p[0]->y(), yhi = p[0]->y();
      for (int k = 1; k < n; ++k)
      {
        ylo = std::min(ylo, p[k]->y());
        yhi = std::max(yhi, p[k]->y());
      }
      for (int iy = Frame.cellY(ylo - margin); iy <= Frame.cellY(yhi + margin); ++iy)
      {
        const double lo = std::max(ylo, Frame.cellLower(0, iy).y() - margin);
        const double hi = std::min(yhi, Frame.cellUpper(0, iy).y() + margin);
        double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
        for (int k = 0; k < n; ++k)
        {
          const Point2& a = *p[k];
          const Point2& b = *p[(k + 1) % n];
          if (std::max(a.y(), b.y()) < lo || std::min(a.y(), b.y()) > hi)
          {
            continue;
          }
          double t0 = 0, t1 = 1;
          if (a.y() != b.y())
          {
            t0 = std::clamp((lo - a.y()) / (b.y() - a.y()), 0.0, 1.0);
            t1 = std::clamp((hi - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          }
          for (const double t : { t0, t1 })
          {
            const double x = a.x() + t * (b.x() - a.x());
            xlo = std::min(xlo, x);
            xhi = std::max(xhi, x);
          }
        }
        if (!(xlo <= xhi))
        {
          continue;
        }
        for (int ix = Frame.cellX(xlo - margin); ix <= Frame.cellX(xhi + margin); ++ix)
        {
          visit(Frame.index(ix, iy));
        }
      }
    };
    auto forCellsOfTriangle = [&](int t, auto&& visit) {
      const Point2* corners[3] = { &V[T[t][0]], &V[T[t][1]], &V[T[t][2]] };
      forCellsOf(corners, 3, visit);
    };
    CellStart.assign(Frame.cells() + 1, 0);
    for (int t = 0; t < static_cast<int>(T.size()); ++t)
    {
      forCellsOfTriangle(t, [&](std::size_t cell) { ++CellStart[cell + 1]; });
    }
    std::partial_sum(CellStart.begin(), CellStart.end(), CellStart.begin());
    CellTriangles.resize(CellStart.back());
    std::vector<int> fill(CellStart.begin(), CellStart.end() - 1);
    for (int t = 0; t < static_cast<int>(T.size()); ++t)
    {
      forCellsOfTriangle(t, [&](std::size_t cell) { CellTriangles[fill[cell]++] = t; });
    }

    CellState.assign(Frame.cells(), Outside);
    std::vector<char> crossed(Frame.cells(), 0);
    for (const auto& e : boundary)
    {
      const Point2* ends[2] = { &V[e[0]], &V[e[1]] };
      forCellsOf(ends, 2, [&](std::size_t cell) { crossed[cell] = 1; });
    }
    for (int iy = 0; iy < Frame.Ny; ++iy)
    {
      for (int ix = 0; ix < Frame.Nx; ++ix)
      {
        const std::size_t cell = Frame.index(ix, iy);
        const Point2 center = 0.5 * (Frame.cellLower(ix, iy) + Frame.cellUpper(ix, iy));
        // No boundary meets the cell: it is on one side, that of its centre.
        if (crossed[cell] || Frame.cellX(center.x()) != ix || Frame.cellY(center.y()) != iy)
        {
          CellState[cell] = Mixed;
          continue;
        }
        for (int k = CellStart[cell]; k < CellStart[cell + 1]; ++k)
        {
          const Triangle& t = T[CellTriangles[k]];
          if (inTriangle(V[t[0]], V[t[1]], V[t[2]], center))
          {
            CellState[cell] = Inside;
            break;
          }
        }
      }
    }
    InsideRun.assign(Frame.cells(), 0);
    for (int iy = 0; iy < Frame.Ny; ++iy)
    {
      int run = 0;
      for (int ix = Frame.Nx - 1; ix >= 0; --ix)
      {
        const std::size_t cell = Frame.index(ix, iy);
        run = CellState[cell] == Inside ? std::min(run + 1, 255) : 0;
        InsideRun[cell] = static_cast<std::uint8_t>(run);
      }
    }
  }
};

/// Part queries: every cell lists the parts whose box meets it. A part is
/// reported from the first grid cell (in x and y) shared by its box and the
/// query, so no duplicates arise and no scratch state is needed.
struct PartGrid
{
  GridFrame Frame;
  std::vector<int> CellStart;
  std::vector<int> CellParts;
  std::vector<std::array<int, 2>> FirstCell; // per part

  void build(const std::vector<PolygonDomain::ConvexPart>& parts, const Point2& lo, const Point2& hi)
  {
    Frame.setup(lo, hi, std::min<long long>(2 * static_cast<long long>(parts.size()), 1 << 22));
    FirstCell.resize(parts.size());
    CellStart.assign(Frame.cells() + 1, 0);
    for (std::size_t q = 0; q < parts.size(); ++q)
    {
      FirstCell[q] = { Frame.cellX(parts[q].Lower.x()), Frame.cellY(parts[q].Lower.y()) };
      for (int iy = FirstCell[q][1]; iy <= Frame.cellY(parts[q].Upper.y()); ++iy)
      {
        for (int ix = FirstCell[q][0]; ix <= Frame.cellX(parts[q].Upper.x()); ++ix)
        {
          ++CellStart[Frame.index(ix, iy) + 1];
        }
      }
    }
    std::partial_sum(CellStart.begin(), CellStart.end(), CellStart.begin());
    CellParts.resize(CellStart.back());
    std::vector<int> fill(CellStart.begin(), CellStart.end() - 1);
    for (std::size_t q = 0; q < parts.size(); ++q)
    {
      for (int iy = FirstCell[q][1]; iy <= Frame.cellY(parts[q].Upper.y()); ++iy)
      {
        for (int ix = FirstCell[q][0]; ix <= Frame.cellX(parts[q].Upper.x()); ++ix)
        {
          CellParts[fill[Frame.index(ix, iy)]++] = static_cast<int>(q);
        }
      }
    }
  }
};

struct PartIndex
{
  std::vector<PolygonDomain::ConvexPart> Parts;
  PartGrid Grid;
};

} // namespace

// ---------------------------------------------------------------------------

struct PolygonDomain::Impl
{
  std::vector<PolygonLoop> Loops;
  double Area = 0.0;
  Point2 Lower = Point2::Zero(), Upper = Point2::Zero();
  std::vector<Point2> Vertices;
  std::vector<Triangle> Triangles;
  std::vector<Triangle> Neighbors;
  std::vector<VertexSource> Sources;
  std::string RepairReport;
  std::vector<std::array<int, 2>> BoundaryEdges; ///< directed, domain on the left
  PartIndex Merged;
  TriangleGrid Locator;

  // One part per triangle, built on first use (can be large for meshes).
  mutable std::once_flag TrianglePartsBuilt;
  mutable std::unique_ptr<PartIndex> TriangleParts;

  /// Builds everything derived from Vertices, Triangles (CCW) and Loops.
  void finish();
  const PartIndex& parts(bool trianglesOnly) const;
};

void PolygonDomain::Impl::finish()
{
  Neighbors = buildAdjacency(Vertices, Triangles);
  Area = 0.0;
  bool first = true;
  for (std::size_t t = 0; t < Triangles.size(); ++t)
  {
    const Point2& a = Vertices[Triangles[t][0]];
    const Point2& b = Vertices[Triangles[t][1]];
    const Point2& c = Vertices[Triangles[t][2]];
    Area += 0.5 * cross(b - a, c - a);
    for (const Point2* p : { &a, &b, &c })
    {
      Lower = first ? *p : Lower.cwiseMin(*p);
      Upper = first ? *p : Upper.cwiseMax(*p);
      first = false;
    }
    for (int k = 0; k < 3; ++k)
    {
      if (Neighbors[t][k] < 0)
      {
        BoundaryEdges.push_back({ Triangles[t][k], Triangles[t][(k + 1) % 3] });
      }
    }
  }
  if (!std::isfinite(Area) || !(Area > 0.0) || !Lower.allFinite() || !Upper.allFinite())
  {
    std::ostringstream out;
    out << "the domain area " << Area
        << " is not a positive finite number (coordinates too large or too small)";
    throw InvalidDomainError(out.str());
  }
  Merged.Parts = mergeConvexParts(Vertices, Triangles, Neighbors, MaximumConvexPartVertices);
  Merged.Grid.build(Merged.Parts, Lower, Upper);
  Locator.build(Vertices, Triangles, BoundaryEdges, Lower, Upper);
}

const PartIndex& PolygonDomain::Impl::parts(bool trianglesOnly) const
{
  if (!trianglesOnly)
  {
    return Merged;
  }
  std::call_once(TrianglePartsBuilt, [this]() {
    auto index = std::make_unique<PartIndex>();
    index->Parts = triangleParts(Vertices, Triangles, Neighbors);
    index->Grid.build(index->Parts, Lower, Upper);
    TriangleParts = std::move(index);
  });
  return *TriangleParts;
}

PolygonDomain::PolygonDomain() = default;
PolygonDomain::PolygonDomain(const PolygonDomain&) = default;
// Moves share like copies (the data is immutable), so a moved-from domain
// stays valid.
PolygonDomain::PolygonDomain(PolygonDomain&& other) noexcept : Internals(other.Internals) {}
PolygonDomain& PolygonDomain::operator=(const PolygonDomain&) = default;
PolygonDomain& PolygonDomain::operator=(PolygonDomain&& other) noexcept
{
  Internals = other.Internals;
  return *this;
}
PolygonDomain::~PolygonDomain() = default;

namespace
{
/// Removes the spikes of a loop (positions `kept` into `loop`, cyclic, no
/// two consecutive equal): a vertex q whose edges p -> q -> r run back along
/// each other (collinear, r on the side of p; r = p included) is the tip of
/// a zero-width spike, and p -> r bounds the same region of odd winding
/// depth. Rounded coordinates make many (Natural Earth at 1:10m in
/// world-atlas: an island's coast going out and back along one edge).
void removeSpikes(const PolygonLoop& loop, std::vector<int>& kept)
{
  auto spike = [&loop](int p, int q, int r) {
    return orient(loop[p], loop[q], loop[r]) == CGAL::COLLINEAR &&
      CGAL::angle(toCgal(loop[p]), toCgal(loop[q]), toCgal(loop[r])) == CGAL::ACUTE;
  };
  for (bool changed = true; changed && kept.size() >= 3;)
  {
    changed = false;
    std::vector<int> out;
    out.reserve(kept.size());
    for (int k : kept)
    {
      out.push_back(k);
      while (out.size() >= 3 && spike(out[out.size() - 3], out[out.size() - 2], out.back()))
      {
        out.erase(out.end() - 2);
        if (loop[out[out.size() - 2]] == loop[out.back()])
        {
          out.pop_back();
        }
        changed = true;
      }
    }
    while (out.size() > 1 && loop[out.back()] == loop[out.front()])
    {
      out.pop_back();
      changed = true;
    }
    const std::size_t n = out.size();
    if (n >= 3 && spike(out[n - 2], out[n - 1], out[0]))
    {
      out.pop_back();
      changed = true;
    }
    else if (n >= 3 && spike(out[n - 1], out[0], out[1]))
    {
      out.erase(out.begin());
      changed = true;
    }
    kept = std::move(out);
  }
}
} // namespace

PolygonDomain::PolygonDomain(const std::vector<PolygonLoop>& loops, LoopReading reading)
{
  try
  {
    Internals = buildFromLoops(loops);
  }
  catch (const IntersectingLoopsError& strict)
  {
    if (reading == LoopReading::Strict)
    {
      throw;
    }
    std::string report = std::string("the loops were read as the boundary of their even-odd region (") +
      strict.what() + ")";
    std::shared_ptr<Impl> impl;
    try
    {
      const EvenOddBoundary boundary = evenOddBoundary(loops);
      impl = buildFromLoops(boundary.Loops);
      report += "; vertices added where edges cross: " + std::to_string(boundary.CrossingVertices) +
        ", edges covered an even number of times and left out: " +
        std::to_string(boundary.CancelledEdges);
    }
    catch (const InvalidDomainError& evenOdd)
    {
      throw InvalidDomainError(std::string(strict.what()) +
        "; nor can they be read as the boundary of their even-odd region: " + evenOdd.what());
    }
    // The vertices' sources are the given loops, not the boundary's: the
    // first given vertex at each position; crossing vertices have none.
    std::map<std::pair<double, double>, VertexSource> given;
    for (int l = 0; l < static_cast<int>(loops.size()); ++l)
    {
      for (int k = 0; k < static_cast<int>(loops[l].size()); ++k)
      {
        given.emplace(std::make_pair(loops[l][k].x(), loops[l][k].y()), VertexSource{ l, k });
      }
    }
    for (std::size_t v = 0; v < impl->Vertices.size(); ++v)
    {
      const auto it = given.find(std::make_pair(impl->Vertices[v].x(), impl->Vertices[v].y()));
      impl->Sources[v] = it != given.end() ? it->second : VertexSource{};
    }
    impl->RepairReport = std::move(report);
    Internals = std::move(impl);
  }
}

std::shared_ptr<PolygonDomain::Impl> PolygonDomain::buildFromLoops(const std::vector<PolygonLoop>& loops)
{
  if (loops.empty())
  {
    throw InvalidDomainError("the domain has no loops");
  }
  auto impl = std::make_shared<Impl>();
  IndexedLoops in;
  in.Points = &impl->Vertices;
  std::vector<int> inputLoop;                  // kept loop -> loop given
  std::vector<std::vector<int>> inputVertex;   // kept loop, position -> vertex given
  std::map<std::pair<double, double>, int> at; // position -> vertex index (shared points)
  std::string firstDegenerate;
  for (int l = 0; l < static_cast<int>(loops.size()); ++l)
  {
    const PolygonLoop& loop = loops[l];
    for (int k = 0; k < static_cast<int>(loop.size()); ++k)
    {
      if (!loop[k].allFinite())
      {
        std::ostringstream out;
        out << "loop " << l << " vertex " << k << " has a non-finite coordinate " << str(loop[k]);
        throw InvalidDomainError(out.str());
      }
    }
    std::vector<int> kept; // positions in `loop`
    for (int k = 0; k < static_cast<int>(loop.size()); ++k)
    {
      if (!kept.empty() && loop[kept.back()] == loop[k])
      {
        continue; // consecutive duplicate
      }
      kept.push_back(k);
    }
    while (kept.size() > 1 && loop[kept.back()] == loop[kept.front()])
    {
      kept.pop_back(); // closing duplicate
    }
    // A loop of fewer than 3 distinct vertices or with all of them on one
    // line encloses no area: it changes the region of odd winding depth
    // nowhere but on a null set, so it is left out (real multipolygons
    // have such rings where a small island collapsed when the coordinates
    // were rounded). Only when every loop is so is the domain refused.
    std::ostringstream degenerate;
    std::vector<std::vector<int>> pieces;
    if (kept.size() < 3)
    {
      degenerate << "loop " << l << " has " << kept.size() << " distinct vertices ("
                 << loop.size() << " given), at least 3 are needed";
    }
    else
    {
      std::size_t j = 2;
      while (j < kept.size() && orient(loop[kept[0]], loop[kept[1]], loop[kept[j]]) == CGAL::COLLINEAR)
      {
        ++j;
      }
      if (j == kept.size())
      {
        degenerate << "loop " << l << " has zero area: all its vertices are collinear";
      }
      else
      {
        removeSpikes(loop, kept);
        if (kept.size() < 3)
        {
          degenerate << "loop " << l << " has zero area: its edges run back along each other";
        }
        else
        {
          pieces = splitAtRepeatedPoints(loop, kept);
          if (pieces.empty())
          {
            degenerate << "loop " << l << " has zero area: it only goes back and forth between its points";
          }
        }
      }
    }
    if (!degenerate.str().empty())
    {
      if (firstDegenerate.empty())
      {
        firstDegenerate = degenerate.str();
      }
      continue;
    }
    // Equal positions become one vertex, so that loops sharing a vertex
    // touch there (validated by triangulateLoops).
    for (std::vector<int>& piece : pieces)
    {
      std::vector<int> indices;
      for (int k : piece)
      {
        const auto [it, added] =
          at.emplace(std::make_pair(loop[k].x(), loop[k].y()), static_cast<int>(impl->Vertices.size()));
        if (added)
        {
          impl->Vertices.push_back(loop[k]);
          impl->Sources.push_back({ l, k });
        }
        indices.push_back(it->second);
      }
      in.Loops.push_back(std::move(indices));
      inputLoop.push_back(l);
      inputVertex.push_back(std::move(piece));
    }
  }
  if (in.Loops.empty())
  {
    throw InvalidDomainError(firstDegenerate);
  }
  // Named as given: a split loop's pieces keep their input loop's number.
  in.NameLoop = [&inputLoop](int l) { return "loop " + std::to_string(inputLoop[l]); };
  in.NameVertex = [&inputLoop, &inputVertex](int l, int k) {
    return "loop " + std::to_string(inputLoop[l]) + " vertex " + std::to_string(inputVertex[l][k]);
  };
  LoopTriangulation lt = triangulateLoops(in);

  for (std::size_t l = 0; l < in.Loops.size(); ++l)
  {
    PolygonLoop loop;
    for (int idx : in.Loops[l])
    {
      loop.push_back(impl->Vertices[idx]);
    }
    // Outer boundaries counter-clockwise, holes clockwise: the domain on the
    // left (first vertex kept).
    if (!lt.DomainOnLeft[l])
    {
      std::reverse(loop.begin() + 1, loop.end());
    }
    impl->Loops.push_back(std::move(loop));
  }
  impl->Triangles = std::move(lt.Triangles);
  impl->finish();
  return impl;
}

PolygonDomain PolygonDomain::fromTriangulation(
  const std::vector<Point2>& points, const std::vector<std::array<int, 3>>& triangles)
{
  if (points.empty() || triangles.empty())
  {
    throw InvalidDomainError("the triangulation is empty (" + std::to_string(points.size()) +
      " points, " + std::to_string(triangles.size()) + " triangles)");
  }
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    if (!points[k].allFinite())
    {
      throw InvalidDomainError(
        "point " + std::to_string(k) + " has a non-finite coordinate " + str(points[k]));
    }
  }
  auto impl = std::make_shared<Impl>();
  impl->Vertices = points;
  impl->Triangles = triangles;
  const int n = static_cast<int>(points.size());
  double meshArea = 0.0, roundingBound = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    Triangle& tri = impl->Triangles[t];
    for (int k = 0; k < 3; ++k)
    {
      if (tri[k] < 0 || tri[k] >= n)
      {
        std::ostringstream out;
        out << "triangle " << t << " refers to point " << tri[k] << ", but there are " << n
            << " points";
        throw InvalidDomainError(out.str());
      }
    }
    const Point2& a = points[tri[0]];
    const Point2& b = points[tri[1]];
    const Point2& c = points[tri[2]];
    const CGAL::Orientation o = orient(a, b, c);
    if (o == CGAL::COLLINEAR)
    {
      std::ostringstream out;
      out << "triangle " << t << " (points " << tri[0] << ", " << tri[1] << ", " << tri[2]
          << ") is degenerate: its corners " << str(a) << ", " << str(b) << ", " << str(c)
          << " are collinear or coincide";
      throw InvalidDomainError(out.str());
    }
    if (o == CGAL::RIGHT_TURN)
    {
      std::swap(tri[1], tri[2]);
    }
    meshArea += 0.5 * std::abs(cross(b - a, c - a));
    roundingBound += (b - a).norm() * (c - a).norm();
  }
  // Boundary: directed edges without a twin; each boundary vertex must have
  // exactly one outgoing boundary edge, else the boundary pinches there.
  std::vector<Triangle> neighbors = buildAdjacency(impl->Vertices, impl->Triangles);
  std::vector<int> next(points.size(), -1);
  std::vector<int> starts;
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (neighbors[t][k] >= 0)
      {
        continue;
      }
      const int a = impl->Triangles[t][k], b = impl->Triangles[t][(k + 1) % 3];
      if (next[a] != -1)
      {
        std::ostringstream out;
        out << "the boundary of the triangulation is not simple at point " << a << " "
            << str(points[a]) << ": several boundary loops or parts of one meet there";
        throw InvalidDomainError(out.str());
      }
      next[a] = b;
      starts.push_back(a);
    }
  }
  IndexedLoops in;
  in.Points = &impl->Vertices;
  std::vector<char> visited(points.size(), 0);
  for (int s : starts)
  {
    if (visited[s])
    {
      continue;
    }
    std::vector<int> loop;
    for (int v = s; !visited[v]; v = next[v])
    {
      visited[v] = 1;
      loop.push_back(v);
    }
    in.Loops.push_back(std::move(loop));
  }
  in.NameLoop = [](int l) { return "boundary loop " + std::to_string(l); };
  in.NameVertex = [&in](int l, int k) {
    return "boundary point " + std::to_string(in.Loops[l][k]);
  };
  LoopTriangulation lt = triangulateLoops(in);
  double enclosedArea = 0.0;
  for (const Triangle& t : lt.Triangles)
  {
    const Point2& a = points[t[0]];
    const Point2& b = points[t[1]];
    const Point2& c = points[t[2]];
    enclosedArea += 0.5 * cross(b - a, c - a);
    roundingBound += (b - a).norm() * (c - a).norm();
  }
  for (std::size_t l = 0; l < in.Loops.size(); ++l)
  {
    if (!lt.DomainOnLeft[l])
    {
      throw InvalidDomainError("the triangles overlap: " + in.NameLoop(static_cast<int>(l)) +
        " runs the wrong way round for a " + (lt.Hole[l] ? "hole" : "outer boundary"));
    }
  }
  // Non-overlapping triangles cover exactly the region their boundary encloses.
  if (std::abs(meshArea - enclosedArea) > 64 * std::numeric_limits<double>::epsilon() * roundingBound)
  {
    std::ostringstream out;
    out.precision(15);
    out << "the triangles overlap: their total area " << meshArea
        << " differs from the area " << enclosedArea << " enclosed by their boundary";
    throw InvalidDomainError(out.str());
  }
  for (const std::vector<int>& loop : in.Loops)
  {
    PolygonLoop l;
    for (int v : loop)
    {
      l.push_back(points[v]);
    }
    impl->Loops.push_back(std::move(l));
  }
  impl->Sources.resize(points.size());
  for (int k = 0; k < n; ++k)
  {
    impl->Sources[k] = { -1, k };
  }
  impl->finish();
  PolygonDomain domain;
  domain.Internals = std::move(impl);
  return domain;
}

const std::string& PolygonDomain::repairReport() const
{
  return Internals->RepairReport;
}

const std::vector<PolygonLoop>& PolygonDomain::loops() const
{
  return Internals->Loops;
}

double PolygonDomain::area() const
{
  return Internals->Area;
}

const Point2& PolygonDomain::lowerCorner() const
{
  return Internals->Lower;
}

const Point2& PolygonDomain::upperCorner() const
{
  return Internals->Upper;
}

bool PolygonDomain::isConvex() const
{
  return Internals->Merged.Parts.size() == 1;
}

const std::vector<Point2>& PolygonDomain::triangulationVertices() const
{
  return Internals->Vertices;
}

const std::vector<std::array<int, 3>>& PolygonDomain::triangles() const
{
  return Internals->Triangles;
}

const std::vector<PolygonDomain::VertexSource>& PolygonDomain::triangulationVertexSources() const
{
  return Internals->Sources;
}

const std::vector<PolygonDomain::ConvexPart>& PolygonDomain::convexParts(bool trianglesOnly) const
{
  return Internals->parts(trianglesOnly).Parts;
}

void PolygonDomain::partsOverlapping(
  const Point2& lo, const Point2& hi, std::vector<int>& result, bool trianglesOnly) const
{
  result.clear();
  const PartIndex& index = Internals->parts(trianglesOnly);
  const std::vector<ConvexPart>& parts = index.Parts;
  auto meets = [&](const ConvexPart& part) {
    return part.Lower.x() <= hi.x() && lo.x() <= part.Upper.x() && part.Lower.y() <= hi.y() &&
      lo.y() <= part.Upper.y();
  };
  if (parts.size() == 1)
  {
    if (meets(parts[0]))
    {
      result.push_back(0);
    }
    return;
  }
  if (!(lo.x() <= Internals->Upper.x() && Internals->Lower.x() <= hi.x() &&
        lo.y() <= Internals->Upper.y() && Internals->Lower.y() <= hi.y()))
  {
    return;
  }
  const PartGrid& grid = index.Grid;
  const int x0 = grid.Frame.cellX(lo.x()), x1 = grid.Frame.cellX(hi.x());
  const int y0 = grid.Frame.cellY(lo.y()), y1 = grid.Frame.cellY(hi.y());
  for (int iy = y0; iy <= y1; ++iy)
  {
    for (int ix = x0; ix <= x1; ++ix)
    {
      const std::size_t cell = grid.Frame.index(ix, iy);
      for (int k = grid.CellStart[cell]; k < grid.CellStart[cell + 1]; ++k)
      {
        const int q = grid.CellParts[k];
        if (std::max(grid.FirstCell[q][0], x0) == ix && std::max(grid.FirstCell[q][1], y0) == iy &&
          meets(parts[q]))
        {
          result.push_back(q);
        }
      }
    }
  }
  std::sort(result.begin(), result.end());
}

bool PolygonDomain::contains(const Point2& p) const
{
  const Impl& d = *Internals;
  if (!(p.x() >= d.Lower.x() && p.x() <= d.Upper.x() && p.y() >= d.Lower.y() &&
        p.y() <= d.Upper.y()))
  {
    return false;
  }
  const TriangleGrid& g = d.Locator;
  const std::size_t cell = g.Frame.index(g.Frame.cellX(p.x()), g.Frame.cellY(p.y()));
  switch (g.CellState[cell])
  {
    case TriangleGrid::Inside:
      return true;
    case TriangleGrid::Outside:
      return false;
    default:
      break;
  }
  for (int k = g.CellStart[cell]; k < g.CellStart[cell + 1]; ++k)
  {
    const Triangle& t = d.Triangles[g.CellTriangles[k]];
    if (inTriangle(d.Vertices[t[0]], d.Vertices[t[1]], d.Vertices[t[2]], p))
    {
      return true;
    }
  }
  return false;
}

bool PolygonDomain::containsBox(const Point2& lo, const Point2& hi) const
{
  const Impl& d = *Internals;
  if (!(lo.x() >= d.Lower.x() && hi.x() <= d.Upper.x() && lo.y() >= d.Lower.y() &&
        hi.y() <= d.Upper.y() && lo.x() <= hi.x() && lo.y() <= hi.y()))
  {
    return false;
  }
  // Every point of the box maps into this range of grid cells; cells known
  // to be entirely inside cover it, row by row.
  const TriangleGrid& g = d.Locator;
  const int x0 = g.Frame.cellX(lo.x()), x1 = g.Frame.cellX(hi.x());
  const int y0 = g.Frame.cellY(lo.y()), y1 = g.Frame.cellY(hi.y());
  const int width = x1 - x0 + 1;
  if (width > 255 || y1 - y0 >= 256)
  {
    return false;
  }
  for (int iy = y0; iy <= y1; ++iy)
  {
    if (g.InsideRun[g.Frame.index(x0, iy)] < width)
    {
      return false;
    }
  }
  return true;
}

int PolygonDomain::locateTriangle(const Point2& p, int hint) const
{
  const Impl& d = *Internals;
  if (!(p.x() >= d.Lower.x() && p.x() <= d.Upper.x() && p.y() >= d.Lower.y() &&
        p.y() <= d.Upper.y()))
  {
    return -1;
  }
  // Visibility walk from the hint, a few steps; the grid is the fallback
  // (the walk may leave a non-convex domain or, rarely, cycle).
  if (hint >= 0 && hint < static_cast<int>(d.Triangles.size()))
  {
    int t = hint;
    for (int step = 0; step < 16 && t >= 0; ++step)
    {
      const Triangle& tri = d.Triangles[t];
      int exit = -1;
      for (int j = 0; j < 3; ++j)
      {
        const int k = (j + step) % 3; // rotating start avoids cycles
        if (orient(d.Vertices[tri[k]], d.Vertices[tri[(k + 1) % 3]], p) == CGAL::RIGHT_TURN)
        {
          exit = k;
          break;
        }
      }
      if (exit < 0)
      {
        return t;
      }
      t = d.Neighbors[t][exit];
    }
  }
  const TriangleGrid& g = d.Locator;
  const std::size_t cell = g.Frame.index(g.Frame.cellX(p.x()), g.Frame.cellY(p.y()));
  if (g.CellState[cell] == TriangleGrid::Outside)
  {
    return -1;
  }
  for (int k = g.CellStart[cell]; k < g.CellStart[cell + 1]; ++k)
  {
    const int t = g.CellTriangles[k];
    const Triangle& tri = d.Triangles[t];
    if (inTriangle(d.Vertices[tri[0]], d.Vertices[tri[1]], d.Vertices[tri[2]], p))
    {
      return t;
    }
  }
  return -1;
}

Point2 PolygonDomain::closestPoint(const Point2& p) const
{
  if (contains(p))
  {
    return p;
  }
  const Impl& d = *Internals;
  double best = std::numeric_limits<double>::infinity();
  Point2 nearest = d.Vertices[d.BoundaryEdges.front()[0]];
  int bestEdge = 0;
  for (std::size_t e = 0; e < d.BoundaryEdges.size(); ++e)
  {
    const Point2& a = d.Vertices[d.BoundaryEdges[e][0]];
    const Point2& b = d.Vertices[d.BoundaryEdges[e][1]];
    const Point2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Point2 q = t == 1.0 ? b : Point2(a + t * ab);
    const double dist = (p - q).squaredNorm();
    if (dist < best)
    {
      best = dist;
      nearest = q;
      bestEdge = static_cast<int>(e);
    }
  }
  if (contains(nearest))
  {
    return nearest;
  }
  // Rounding put the projection just outside: step inward (the domain is on
  // the left of its boundary edges) until it is in, else take a vertex.
  const Point2& a = d.Vertices[d.BoundaryEdges[bestEdge][0]];
  const Point2& b = d.Vertices[d.BoundaryEdges[bestEdge][1]];
  const Point2 inward = Point2(a.y() - b.y(), b.x() - a.x()).normalized();
  double step = std::numeric_limits<double>::epsilon() *
    std::max({ std::abs(nearest.x()), std::abs(nearest.y()), (b - a).norm() });
  for (int k = 0; k < 40; ++k, step *= 2)
  {
    const Point2 q = nearest + step * inward;
    if (contains(q))
    {
      return q;
    }
  }
  return (p - a).squaredNorm() <= (p - b).squaredNorm() ? a : b;
}

void PolygonDomain::wallsNear(const Point2& p, double radius, std::vector<NearbyWall>& walls) const
{
  walls.clear();
  const Impl& d = *Internals;
  const TriangleGrid& g = d.Locator;
  const int x0 = g.Frame.cellX(p.x() - radius), x1 = g.Frame.cellX(p.x() + radius);
  const int y0 = g.Frame.cellY(p.y() - radius), y1 = g.Frame.cellY(p.y() + radius);
  const double squaredRadius = radius * radius;
  for (int iy = y0; iy <= y1; ++iy)
  {
    for (int ix = x0; ix <= x1; ++ix)
    {
      const std::size_t cell = g.Frame.index(ix, iy);
      if (g.CellState[cell] != TriangleGrid::Mixed)
      {
        continue; // no boundary edge crosses a cell wholly inside or outside
      }
      for (int k = g.CellStart[cell]; k < g.CellStart[cell + 1]; ++k)
      {
        const int t = g.CellTriangles[k];
        for (int e = 0; e < 3; ++e)
        {
          if (d.Neighbors[t][e] >= 0)
          {
            continue;
          }
          const Point2& a = d.Vertices[d.Triangles[t][e]];
          const Point2& b = d.Vertices[d.Triangles[t][(e + 1) % 3]];
          const Point2 ab = b - a;
          const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          const double squaredDistance = (p - (a + s * ab)).squaredNorm();
          if (squaredDistance > squaredRadius)
          {
            continue;
          }
          // Triangles are counter-clockwise: the domain is on the left of
          // a -> b, the outward normal on the right.
          const Point2 outward = Point2(ab.y(), -ab.x()).normalized();
          const double distance = std::sqrt(squaredDistance);
          auto same = std::find_if(walls.begin(), walls.end(),
            [&](const NearbyWall& w) { return (w.OutwardNormal - outward).squaredNorm() < 1e-24; });
          if (same == walls.end())
          {
            walls.push_back({ outward, distance });
          }
          else
          {
            same->Distance = std::min(same->Distance, distance);
          }
        }
      }
    }
  }
}

} // namespace cvt
