#include "Domain/ConvexPartition.h"

#include "Common/DisjointSets.h"
#include "Common/Errors.h"
#include "Domain/PlanarPredicates.h"

#include <algorithm>
#include <queue>
#include <tuple>

namespace cvt
{
namespace
{

using namespace planar;
using Triangle = std::array<int, 3>;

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

} // namespace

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
  // The triangles merged so far into one part; poly[sets.find(t)] is the
  // polygon of t's part, the other entries are empty.
  std::vector<Polygon> poly(nt);
  DisjointSets sets(static_cast<std::size_t>(nt));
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
    m.P = sets.find(d.Triangle);
    m.Q = sets.find(N[d.Triangle][d.Edge]);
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
    sets.unite(m.P, m.Q);
    const int root = sets.find(m.P);
    const int other = root == m.P ? m.Q : m.P;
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

  // The parts numbered in the order of their smallest triangle: each is
  // taken at the first of its triangles met here, whichever is its root.
  std::vector<std::vector<int>> vertexIds;
  std::vector<PolygonDomain::ConvexPart> parts;
  std::vector<char> done(static_cast<std::size_t>(nt), 0);
  for (int t = 0; t < nt; ++t)
  {
    const int root = sets.find(t);
    if (done[root])
    {
      continue;
    }
    done[root] = 1;
    Polygon& p = poly[root];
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

} // namespace cvt
