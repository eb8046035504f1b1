#include "Remesh/RestrictedDelaunaySurface.h"

#include "Common/DisjointSets.h"

#include <algorithm>
#include <tuple>

namespace cvt
{
namespace
{
struct DirectedEdge
{
  int Low, High; // sorted endpoints
  int From;      // where the triangle's edge starts
  int TriangleIndex;
  int Corner;
  bool operator<(const DirectedEdge& o) const
  {
    return std::tie(Low, High, TriangleIndex, Corner) < std::tie(o.Low, o.High, o.TriangleIndex, o.Corner);
  }
};
} // namespace

std::string RestrictedDelaunaySurface::Report::describe() const
{
  std::string text = std::to_string(Triangles) + " triangles";
  const auto add = [&text](long long count, const char* what) {
    if (count > 0)
    {
      text += ", " + std::to_string(count) + " " + what;
    }
  };
  add(BoundaryEdges, "boundary edges");
  add(BoundaryLoops, "boundary loops");
  add(NonManifoldEdges, "non-manifold edges");
  add(NonManifoldVertices, "non-manifold vertices");
  add(InconsistentEdges, "inconsistently oriented edges");
  add(IsolatedSites, "sites in no triangle");
  add(DroppedBothOrientations, "triples dropped (present in both orientations)");
  return text;
}

RestrictedDelaunaySurface::RestrictedDelaunaySurface(
  Eigen::Index sites, const std::vector<std::array<int, 3>>& duals)
{
  // Canonical triples: smallest index first (a rotation keeps the orientation).
  std::vector<Triangle> triples;
  triples.reserve(duals.size());
  for (std::array<int, 3> t : duals)
  {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    triples.push_back(t);
  }
  std::sort(triples.begin(), triples.end());
  triples.erase(std::unique(triples.begin(), triples.end()), triples.end());
  for (const Triangle& t : triples)
  {
    const Triangle reversed = { t[0], t[2], t[1] };
    if (std::binary_search(triples.begin(), triples.end(), reversed))
    {
      ++TheReport.DroppedBothOrientations;
    }
    else
    {
      Triangles.push_back(t);
    }
  }
  TheReport.Triangles = static_cast<long long>(Triangles.size());

  // Edges: boundary (one triangle), non-manifold (more than two), and
  // orientation (two triangles must traverse their edge in opposite directions).
  std::vector<DirectedEdge> edges;
  edges.reserve(3 * Triangles.size());
  for (int t = 0; t < static_cast<int>(Triangles.size()); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = Triangles[t][k], b = Triangles[t][(k + 1) % 3];
      edges.push_back({ std::min(a, b), std::max(a, b), a, t, k });
    }
  }
  std::sort(edges.begin(), edges.end());
  const int nt = static_cast<int>(Triangles.size());
  DisjointSets corners(static_cast<std::size_t>(3 * nt));
  std::vector<int> next(static_cast<std::size_t>(sites), -1); // boundary successor
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j].Low == edges[i].Low && edges[j].High == edges[i].High)
    {
      ++j;
    }
    const std::size_t count = j - i;
    if (count == 1)
    {
      ++TheReport.BoundaryEdges;
      const DirectedEdge& e = edges[i];
      next[e.From] = e.From == e.Low ? e.High : e.Low;
    }
    else if (count > 2)
    {
      ++TheReport.NonManifoldEdges;
    }
    else
    {
      const DirectedEdge &e = edges[i], &f = edges[i + 1];
      if (e.From == f.From)
      {
        ++TheReport.InconsistentEdges;
      }
      // Join the corners of the two triangles at both endpoints (fans).
      for (int m = 0; m < 3; ++m)
      {
        for (int endpoint : { e.Low, e.High })
        {
          if (Triangles[f.TriangleIndex][m] == endpoint)
          {
            for (int l = 0; l < 3; ++l)
            {
              if (Triangles[e.TriangleIndex][l] == endpoint)
              {
                corners.unite(3 * e.TriangleIndex + l, 3 * f.TriangleIndex + m);
              }
            }
          }
        }
      }
    }
    i = j;
  }

  // Vertices: in no triangle, or with several fans.
  std::vector<int> fan(static_cast<std::size_t>(sites), -1);
  std::vector<char> pinched(static_cast<std::size_t>(sites), 0);
  for (int t = 0; t < nt; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int v = Triangles[t][k];
      const int root = corners.find(3 * t + k);
      if (fan[v] < 0)
      {
        fan[v] = root;
      }
      else if (fan[v] != root && !pinched[v])
      {
        pinched[v] = 1;
        ++TheReport.NonManifoldVertices;
      }
    }
  }
  for (Eigen::Index v = 0; v < sites; ++v)
  {
    TheReport.IsolatedSites += fan[v] < 0;
  }

  // Boundary loops (meaningful when the boundary is manifold).
  std::vector<char> visited(static_cast<std::size_t>(sites), 0);
  for (Eigen::Index start = 0; start < sites; ++start)
  {
    if (next[start] < 0 || visited[start])
    {
      continue;
    }
    ++TheReport.BoundaryLoops;
    for (int v = static_cast<int>(start); v >= 0 && !visited[v]; v = next[v])
    {
      visited[v] = 1;
    }
  }
}

} // namespace cvt
