#include "Domain/LoopTriangulation.h"

#include "Common/Errors.h"
#include "Domain/PlanarPredicates.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <numeric>
#include <sstream>
#include <tuple>

namespace cvt
{
namespace
{

using namespace planar;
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

std::string nameEdge(const IndexedLoops& in, int loop, int k)
{
  const std::vector<int>& l = in.Loops[loop];
  const std::vector<Point2>& p = *in.Points;
  const int n = static_cast<int>(l.size());
  std::ostringstream out;
  out << in.NameLoop(loop) << " edge " << k << " from " << formatPoint(p[l[k]]) << " to "
      << formatPoint(p[l[(k + 1) % n]]);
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
          << formatPoint(position(all[i]));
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
          out << in.NameVertex(lv, kv) << " at " << formatPoint(p) << " lies on " << nameEdge(in, l, k);
          throw IntersectingLoopsError(out.str());
        }
      }
    }
    throw IntersectingLoopsError(
      in.NameVertex(lv, kv) + " at " + formatPoint(p) + " is where loop edges meet or overlap");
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
            << in.NameVertex(l, k) << " " << formatPoint(pts[idx])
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

} // namespace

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

} // namespace cvt
