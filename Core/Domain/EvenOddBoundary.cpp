#include "Domain/EvenOddBoundary.h"

#include "Common/Errors.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <sstream>
#include <string>

namespace cvt
{
namespace
{

struct FaceState
{
  signed char Parity = -1;      // -1 not reached, 0 outside, 1 inside the region
  unsigned char Walked = 0;     // bit i: boundary edge i already in a loop
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_2<Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<FaceState, Kernel,
  CGAL::Constrained_triangulation_face_base_2<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Exact_predicates_tag: constraints may cross; CGAL splits both at the
// crossing point. The hierarchy (_plus_2) counts how many given edges
// cover each piece.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Triangulation = CGAL::Constrained_triangulation_plus_2<Cdt>;
using Face = Triangulation::Face_handle;

} // namespace

EvenOddBoundary evenOddBoundary(const std::vector<PolygonLoop>& rings)
{
  std::vector<Kernel::Point_2> points;
  for (std::size_t l = 0; l < rings.size(); ++l)
  {
    for (std::size_t k = 0; k < rings[l].size(); ++k)
    {
      const Point2& p = rings[l][k];
      if (!p.allFinite())
      {
        std::ostringstream out;
        out << "loop " << l << " vertex " << k << " has a non-finite coordinate";
        throw InvalidDomainError(out.str());
      }
      points.emplace_back(p.x(), p.y());
    }
  }

  EvenOddBoundary result;
  Triangulation t;
  try
  {
    t.insert(points.begin(), points.end()); // spatially sorted
    const std::size_t given = t.number_of_vertices();
    // One constraint per edge, so that an edge given twice (even by one
    // ring) is counted twice.
    std::size_t first = 0;
    for (const PolygonLoop& ring : rings)
    {
      const std::size_t n = ring.size();
      for (std::size_t k = 0; k < n; ++k)
      {
        const auto& a = points[first + k];
        const auto& b = points[first + (k + 1) % n];
        if (a != b)
        {
          t.insert_constraint(a, b);
        }
      }
      first += n;
    }
    result.CrossingVertices = static_cast<int>(t.number_of_vertices() - given);
  }
  catch (const CGAL::Failure_exception& e)
  {
    throw InvalidDomainError(std::string("the loops could not be triangulated: ") + e.what());
  }

  if (t.dimension() < 2)
  {
    throw InvalidDomainError("the loops' even-odd region is empty: their vertices span no area");
  }

  // Whether crossing the edge (f, i) changes the parity: the number of
  // given edges covering it is odd.
  const auto toggles = [&t](Face f, int i) {
    return t.is_constrained(std::make_pair(f, i)) &&
      t.number_of_enclosing_constraints(f->vertex(t.ccw(i)), f->vertex(t.cw(i))) % 2 == 1;
  };
  for (auto e = t.constrained_edges_begin(); e != t.constrained_edges_end(); ++e)
  {
    if (!toggles(e->first, e->second))
    {
      ++result.CancelledEdges;
    }
  }

  // Parity from outside (the infinite faces), face by face.
  std::vector<Face> stack{ t.infinite_face() };
  t.infinite_face()->info().Parity = 0;
  while (!stack.empty())
  {
    const Face f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i)
    {
      const Face g = f->neighbor(i);
      const signed char parity = static_cast<signed char>(f->info().Parity ^ (toggles(f, i) ? 1 : 0));
      if (g->info().Parity < 0)
      {
        g->info().Parity = parity;
        stack.push_back(g);
      }
      else if (g->info().Parity != parity)
      {
        // Every vertex of the covering is of even degree, so this cannot
        // happen but through a failure of the triangulation itself.
        throw InvalidDomainError("the loops' even-odd region is inconsistent (internal error)");
      }
    }
  }

  // The boundary: edges with the region on exactly one side, directed with
  // it on the left. From an edge arriving at w, the next one leaves w: turn
  // clockwise around w through the region's faces until the next face is
  // outside; so a loop never crosses another at a shared vertex.
  const auto inside = [](Face f) { return f->info().Parity == 1; };
  for (auto f0 = t.finite_faces_begin(); f0 != t.finite_faces_end(); ++f0)
  {
    for (int i0 = 0; i0 < 3; ++i0)
    {
      if (!inside(f0) || inside(f0->neighbor(i0)) || (f0->info().Walked >> i0 & 1))
      {
        continue;
      }
      PolygonLoop loop;
      Face f = f0;
      int i = i0;
      while (!(f->info().Walked >> i & 1))
      {
        f->info().Walked = static_cast<unsigned char>(f->info().Walked | 1 << i);
        const auto& p = f->vertex(t.ccw(i))->point();
        loop.emplace_back(p.x(), p.y());
        const auto w = f->vertex(t.cw(i));
        // The edge of f leaving w counter-clockwise is opposite cw(index of w).
        int e = t.cw(f->index(w));
        while (inside(f->neighbor(e)))
        {
          f = f->neighbor(e);
          e = t.cw(f->index(w));
        }
        i = e;
      }
      result.Loops.push_back(std::move(loop));
    }
  }
  if (result.Loops.empty())
  {
    throw InvalidDomainError("the loops' even-odd region is empty");
  }
  return result;
}

} // namespace cvt
