#include "Domain/SurfaceDomain.h"

#include "Common/DisjointSets.h"
#include "Common/Errors.h"
#include "Domain/DegenerateTriangleRepair.h"
#include "Domain/SurfaceProjection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace cvt
{
namespace
{

// "1 triangle", "2 triangles"; `many` overrides the regular plural.
std::string plural(long long count, const char* one, const char* many = nullptr)
{
  return std::to_string(count) + " " +
    (count == 1 ? std::string(one) : many ? std::string(many) : std::string(one) + "s");
}

// A directed edge of a triangle: from corner Corner to Corner + 1.
struct EdgeUse
{
  int Low, High; // sorted vertex indices (the undirected edge)
  int TriangleIndex;
  int Corner;
  bool operator<(const EdgeUse& o) const
  {
    return std::tie(Low, High, TriangleIndex, Corner) <
      std::tie(o.Low, o.High, o.TriangleIndex, o.Corner);
  }
};

std::vector<EdgeUse> edgeUses(const std::vector<Triangle>& triangles)
{
  std::vector<EdgeUse> uses;
  uses.reserve(3 * triangles.size());
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      uses.push_back({ std::min(a, b), std::max(a, b), t, k });
    }
  }
  std::sort(uses.begin(), uses.end());
  return uses;
}

// The triangles of uses [i, j) (more than two, one edge) in pairs across
// the wedges inside their orientation (see fromTriangles), or none when
// they do not alternate in direction along the edge around it (an odd
// number, a fin, triangles in one plane, or an input oriented at random).
std::vector<std::pair<int, int>> pairAroundEdge(const std::vector<Point3>& v,
  const std::vector<Triangle>& triangles, const std::vector<EdgeUse>& uses, std::size_t i, std::size_t j)
{
  const std::size_t m = j - i;
  if (m % 2 != 0)
  {
    return {};
  }
  const Point3& low = v[uses[i].Low];
  const Eigen::Vector3d axis = (v[uses[i].High] - low).normalized();
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  struct Around
  {
    double Angle;
    bool Forward; // traverses Low -> High
    int Triangle;
  };
  std::vector<Around> around;
  for (std::size_t k = i; k < j; ++k)
  {
    const Triangle& t = triangles[uses[k].TriangleIndex];
    const Eigen::Vector3d w = v[t[(uses[k].Corner + 2) % 3]] - low;
    around.push_back({ std::atan2(w.dot(e2), w.dot(e1)), t[uses[k].Corner] == uses[i].Low, uses[k].TriangleIndex });
  }
  std::sort(around.begin(), around.end(),
    [](const Around& a, const Around& b) { return a.Angle < b.Angle; });
  for (std::size_t k = 0; k < m; ++k)
  {
    const Around &a = around[k], &b = around[(k + 1) % m];
    if (a.Forward == b.Forward || a.Angle == b.Angle)
    {
      return {};
    }
  }
  // A triangle going Low -> High has its normal (b - a) x (c - a) towards
  // increasing angle: the wedge from a backward one to the next forward
  // one (by angle) lies behind both, inside.
  const std::size_t first = around[0].Forward ? 1 : 0;
  std::vector<std::pair<int, int>> paired;
  for (std::size_t k = first; k < first + m; k += 2)
  {
    paired.emplace_back(around[k % m].Triangle, around[(k + 1) % m].Triangle);
  }
  return paired;
}
} // namespace

struct SurfaceDomain::Impl
{
  Report TheReport;
  std::vector<Point3> Vertices;
  std::vector<Triangle> Triangles;
  std::vector<Eigen::Vector3d> Normals;
  std::vector<double> Areas;
  double TotalArea = 0.0;
  Point3 Lower = Point3::Zero(), Upper = Point3::Zero();
  std::vector<std::array<int, 3>> Adjacency;
  std::vector<int> VertexFaces;
  std::vector<std::vector<int>> Loops;
  std::vector<std::vector<int>> LoopFaces;
  std::vector<std::array<int, 3>> EdgeLoops;
  std::vector<double> LoopLengths;
  std::vector<int> VertexOfInput;
  std::vector<int> InputMultiplicity; // input vertices merged into each domain vertex
  std::vector<int> SplitSource;       // vertex -> the pinched vertex it copies, or -1
  std::unique_ptr<SurfaceProjection> Projection;
};

std::string SurfaceDomain::Report::describe() const
{
  std::vector<std::string> parts;
  if (MergedVertices > 0)
  {
    parts.push_back("merged " + plural(MergedVertices, "duplicate vertex", "duplicate vertices") +
      " (identical coordinates)");
  }
  if (UnusedVertices > 0)
  {
    parts.push_back("dropped " + plural(UnusedVertices, "unused vertex", "unused vertices"));
  }
  if (CollapsedTriangles > 0)
  {
    parts.push_back("skipped " + plural(CollapsedTriangles, "triangle") + " with a repeated vertex");
  }
  if (DuplicateTriangles > 0)
  {
    parts.push_back("skipped " + plural(DuplicateTriangles, "duplicate triangle"));
  }
  if (RepairedDegenerateTriangles > 0)
  {
    parts.push_back("removed " + plural(RepairedDegenerateTriangles, "zero-area triangle") +
      " with three collinear vertices (its neighbour split at the middle vertex)");
  }
  if (SplitEdges > 0)
  {
    parts.push_back("split " + plural(SplitEdges, "non-manifold edge") +
      " (its triangles paired by orientation around it)");
  }
  if (SplitVertices > 0)
  {
    parts.push_back("split " + plural(SplitVertices, "non-manifold vertex", "non-manifold vertices") +
      " (one copy per fan of triangles)");
  }
  if (ReorientedTriangles > 0)
  {
    parts.push_back("reoriented " + plural(ReorientedTriangles, "triangle") +
      " to agree with their neighbours");
  }
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i)
  {
    text += (i ? "; " : "") + parts[i];
  }
  return text;
}

SurfaceDomain::SurfaceDomain() = default;
SurfaceDomain::SurfaceDomain(const SurfaceDomain&) = default;
SurfaceDomain::SurfaceDomain(SurfaceDomain&&) noexcept = default;
SurfaceDomain& SurfaceDomain::operator=(const SurfaceDomain&) = default;
SurfaceDomain& SurfaceDomain::operator=(SurfaceDomain&&) noexcept = default;
SurfaceDomain::~SurfaceDomain() = default;

SurfaceDomain SurfaceDomain::fromTriangles(
  const std::vector<Point3>& points, const std::vector<Triangle>& inputTriangles)
{
  auto d = std::make_shared<Impl>();
  Report& report = d->TheReport;
  report.InputVertices = static_cast<long long>(points.size());
  report.InputTriangles = static_cast<long long>(inputTriangles.size());
  if (inputTriangles.empty())
  {
    throw InvalidDomainError("the surface is empty: it has no triangles");
  }
  const int nInput = static_cast<int>(points.size());
  if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 4) ||
    inputTriangles.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 4))
  {
    throw InvalidDomainError("the surface is too large");
  }

  // Indices in range, coordinates finite.
  std::vector<char> used(points.size(), 0);
  for (std::size_t t = 0; t < inputTriangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int v = inputTriangles[t][k];
      if (v < 0 || v >= nInput)
      {
        std::ostringstream msg;
        msg << "triangle " << t << " refers to vertex " << v << ", but there are " << nInput
            << " vertices";
        throw InvalidDomainError(msg.str());
      }
      used[v] = 1;
    }
  }
  for (int v = 0; v < nInput; ++v)
  {
    if (used[v] && !points[v].allFinite())
    {
      std::ostringstream msg;
      msg << "vertex " << v << " has a non-finite coordinate (" << points[v].x() << ", "
          << points[v].y() << ", " << points[v].z() << ")";
      throw InvalidDomainError(msg.str());
    }
  }

  // Merge identical coordinates: sort the used vertices lexicographically;
  // each group maps to its smallest input index. Domain vertices keep the
  // order of their first input vertex.
  std::vector<int> order;
  for (int v = 0; v < nInput; ++v)
  {
    if (used[v])
    {
      order.push_back(v);
    }
  }
  report.UnusedVertices = nInput - static_cast<long long>(order.size());
  std::vector<int> representative(points.size(), -1);
  {
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end(), [&](int a, int b) {
      const Point3 &p = points[a], &q = points[b];
      return std::tie(p.x(), p.y(), p.z(), a) < std::tie(q.x(), q.y(), q.z(), b);
    });
    for (std::size_t i = 0; i < sorted.size();)
    {
      std::size_t j = i;
      while (j < sorted.size() && points[sorted[j]] == points[sorted[i]])
      {
        representative[sorted[j]] = sorted[i]; // sorted[i] is the smallest index
        ++j;
      }
      report.MergedVertices += static_cast<long long>(j - i - 1);
      i = j;
    }
  }
  d->VertexOfInput.assign(points.size(), -1);
  for (int v : order)
  {
    if (representative[v] == v)
    {
      d->VertexOfInput[v] = static_cast<int>(d->Vertices.size());
      d->Vertices.push_back(points[v]);
    }
  }
  d->InputMultiplicity.assign(d->Vertices.size(), 0);
  for (int v : order)
  {
    d->VertexOfInput[v] = d->VertexOfInput[representative[v]];
    ++d->InputMultiplicity[d->VertexOfInput[v]];
  }

  // Triangles on the merged vertices; skip collapsed and duplicated ones.
  std::vector<int> inputIndex; // domain triangle -> input triangle
  {
    std::vector<std::pair<Triangle, int>> keyed;
    keyed.reserve(inputTriangles.size());
    for (std::size_t t = 0; t < inputTriangles.size(); ++t)
    {
      Triangle tri;
      for (int k = 0; k < 3; ++k)
      {
        tri[k] = d->VertexOfInput[inputTriangles[t][k]];
      }
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      {
        ++report.CollapsedTriangles;
        continue;
      }
      Triangle key = tri;
      std::sort(key.begin(), key.end());
      keyed.emplace_back(key, static_cast<int>(t));
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<char> keep(inputTriangles.size(), 0);
    for (std::size_t i = 0; i < keyed.size(); ++i)
    {
      if (i > 0 && keyed[i].first == keyed[i - 1].first)
      {
        ++report.DuplicateTriangles;
      }
      else
      {
        keep[keyed[i].second] = 1;
      }
    }
    for (std::size_t t = 0; t < inputTriangles.size(); ++t)
    {
      if (keep[t])
      {
        Triangle tri;
        for (int k = 0; k < 3; ++k)
        {
          tri[k] = d->VertexOfInput[inputTriangles[t][k]];
        }
        d->Triangles.push_back(tri);
        inputIndex.push_back(static_cast<int>(t));
      }
    }
  }
  if (d->Triangles.empty())
  {
    throw InvalidDomainError("the surface is empty: all " +
      plural(report.InputTriangles, "triangle") + " have a repeated vertex");
  }
  // Zero-area triangles with three distinct, collinear vertices: merged
  // into their neighbour where that keeps the surface (Domain/
  // DegenerateTriangleRepair.h); the rest are reported below.
  std::vector<int> degenerate; // triangles no neighbour could absorb
  report.RepairedDegenerateTriangles =
    removeDegenerateTriangles(d->Vertices, d->Triangles, inputIndex, degenerate);
  if (d->Triangles.empty())
  {
    throw InvalidDomainError(std::string("the surface has no area: ") +
      (report.InputTriangles == 1 ? "its one triangle has"
                                  : "all its " + plural(report.InputTriangles, "triangle") + " have") +
      " three collinear vertices (or a repeated one)");
  }
  // Vertices only collapsed (or removed degenerate) triangles used are
  // unused now: drop them too.
  {
    std::vector<int> newIndex(d->Vertices.size(), -1);
    std::vector<Point3> kept;
    std::vector<int> multiplicity;
    for (const Triangle& t : d->Triangles)
    {
      for (int v : t)
      {
        newIndex[v] = 0;
      }
    }
    for (std::size_t v = 0; v < d->Vertices.size(); ++v)
    {
      if (newIndex[v] == 0)
      {
        newIndex[v] = static_cast<int>(kept.size());
        kept.push_back(d->Vertices[v]);
        multiplicity.push_back(d->InputMultiplicity[v]);
      }
      else
      {
        report.UnusedVertices += d->InputMultiplicity[v];
      }
    }
    if (kept.size() != d->Vertices.size())
    {
      for (Triangle& t : d->Triangles)
      {
        for (int& v : t)
        {
          v = newIndex[v];
        }
      }
      for (int& v : d->VertexOfInput)
      {
        v = v >= 0 ? newIndex[v] : -1;
      }
      d->Vertices.swap(kept);
      d->InputMultiplicity.swap(multiplicity);
    }
  }

  // Zero-area triangles left by the repair (the compaction above renumbered
  // vertices, not triangles).
  if (!degenerate.empty())
  {
    throw InvalidDomainError("the surface has " +
      plural(static_cast<long long>(degenerate.size()), "degenerate triangle") +
      " (zero area, three distinct collinear vertices) that no neighbour can absorb (on a "
      "non-manifold edge, or in a chain of them), the first is input triangle " +
      std::to_string(inputIndex[static_cast<std::size_t>(degenerate.front())]));
  }

  // Edges: two triangles each, or split. An edge of more (marching-cubes
  // sheets that touch along it) is split when its triangles, in the order
  // of their angle around it, alternate in direction along it: then each
  // is paired with its neighbour across the wedge they enclose (inside
  // their orientation's solid), as two solids touching along an edge
  // separate, and the vertex split below gives the edge's ends one copy
  // per sheet. Pairs[k]: the triangles paired across non-manifold edge k.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> pairs;
  {
    const std::vector<EdgeUse> uses = edgeUses(d->Triangles);
    long long unsplittable = 0;
    std::pair<int, int> firstEdge{ -1, -1 };
    for (std::size_t i = 0; i < uses.size();)
    {
      std::size_t j = i;
      while (j < uses.size() && uses[j].Low == uses[i].Low && uses[j].High == uses[i].High)
      {
        ++j;
      }
      if (j - i > 2)
      {
        std::vector<std::pair<int, int>> paired = pairAroundEdge(d->Vertices, d->Triangles, uses, i, j);
        if (paired.empty())
        {
          if (unsplittable++ == 0)
          {
            firstEdge = { uses[i].Low, uses[i].High };
          }
        }
        else
        {
          pairs[{ uses[i].Low, uses[i].High }] = std::move(paired);
        }
      }
      i = j;
    }
    if (unsplittable > 0)
    {
      std::ostringstream msg;
      msg << "the surface has " << plural(unsplittable, "non-manifold edge")
          << " (shared by more than two triangles, which do not pair up by orientation around it),"
             " the first between points ("
          << d->Vertices[firstEdge.first].transpose() << ") and ("
          << d->Vertices[firstEdge.second].transpose() << ")";
      throw InvalidDomainError(msg.str());
    }
    report.SplitEdges = static_cast<long long>(pairs.size());
  }

  // Orientation: make neighbours agree (they must traverse their common edge
  // in opposite directions), keeping the majority orientation of each
  // component. Breadth-first over edge adjacency, in triangle order.
  const auto buildAdjacency = [&d, &pairs]() {
    const std::vector<EdgeUse> uses = edgeUses(d->Triangles);
    d->Adjacency.assign(d->Triangles.size(), { -1, -1, -1 });
    for (std::size_t i = 0; i < uses.size();)
    {
      std::size_t j = i;
      while (j < uses.size() && uses[j].Low == uses[i].Low && uses[j].High == uses[i].High)
      {
        ++j;
      }
      if (j - i == 2)
      {
        const EdgeUse &a = uses[i], &b = uses[i + 1];
        d->Adjacency[a.TriangleIndex][a.Corner] = b.TriangleIndex;
        d->Adjacency[b.TriangleIndex][b.Corner] = a.TriangleIndex;
      }
      else if (j - i > 2)
      {
        // A split edge: each use's partner from the pairing.
        const std::vector<std::pair<int, int>>& paired = pairs.at({ uses[i].Low, uses[i].High });
        for (std::size_t m = i; m < j; ++m)
        {
          for (const auto& [t, u] : paired)
          {
            if (uses[m].TriangleIndex == t || uses[m].TriangleIndex == u)
            {
              d->Adjacency[uses[m].TriangleIndex][uses[m].Corner] = uses[m].TriangleIndex == t ? u : t;
            }
          }
        }
      }
      i = j;
    }
  };
  buildAdjacency();
  {
    const int nt = static_cast<int>(d->Triangles.size());
    std::vector<int> component(nt, -1);
    std::vector<char> flip(nt, 0);
    std::vector<int> queue;
    const auto traverses = [&](int t, int a, int b) {
      // Whether triangle t (with its current flip) goes from a to b.
      const Triangle& tri = d->Triangles[t];
      for (int k = 0; k < 3; ++k)
      {
        if (tri[k] == a)
        {
          return (tri[(k + 1) % 3] == b) != (flip[t] != 0);
        }
      }
      return false;
    };
    int components = 0;
    for (int seed = 0; seed < nt; ++seed)
    {
      if (component[seed] >= 0)
      {
        continue;
      }
      const int c = components++;
      queue.assign(1, seed);
      component[seed] = c;
      std::vector<int> members;
      for (std::size_t q = 0; q < queue.size(); ++q)
      {
        const int t = queue[q];
        members.push_back(t);
        for (int k = 0; k < 3; ++k)
        {
          const int u = d->Adjacency[t][k];
          if (u < 0)
          {
            continue;
          }
          const int a = d->Triangles[t][k], b = d->Triangles[t][(k + 1) % 3];
          const bool tForward = traverses(t, a, b);
          if (component[u] < 0)
          {
            component[u] = c;
            flip[u] = 0;
            // u must traverse a-b opposite to t.
            if (traverses(u, a, b) == tForward)
            {
              flip[u] = 1;
            }
            queue.push_back(u);
          }
          else if (traverses(u, a, b) == tForward)
          {
            std::ostringstream msg;
            msg << "the surface is not orientable (a Moebius-like component): triangles "
                << inputIndex[t] << " and " << inputIndex[u]
                << " cannot be oriented consistently";
            throw InvalidDomainError(msg.str());
          }
        }
      }
      long long flipped = 0;
      for (int t : members)
      {
        flipped += flip[t];
      }
      if (2 * flipped > static_cast<long long>(members.size()))
      {
        for (int t : members)
        {
          flip[t] = !flip[t];
        }
        flipped = static_cast<long long>(members.size()) - flipped;
      }
      report.ReorientedTriangles += flipped;
    }
    report.Components = components;
    if (report.ReorientedTriangles > 0)
    {
      for (int t = 0; t < nt; ++t)
      {
        if (flip[t])
        {
          std::swap(d->Triangles[t][1], d->Triangles[t][2]);
        }
      }
      buildAdjacency();
    }
  }

  // Manifold vertices: the triangles around each vertex form one fan.
  // Corners (t, k) are joined across interior edges; a vertex whose corners
  // fall into several classes is a pinch point.
  {
    const int nt = static_cast<int>(d->Triangles.size());
    DisjointSets corners(static_cast<std::size_t>(3 * nt));
    for (int t = 0; t < nt; ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int u = d->Adjacency[t][k];
        if (u <= t)
        {
          continue; // each interior edge once; boundary edges join nothing
        }
        const int a = d->Triangles[t][k], b = d->Triangles[t][(k + 1) % 3];
        for (int m = 0; m < 3; ++m)
        {
          if (d->Triangles[u][m] == a)
          {
            corners.unite(3 * t + k, 3 * u + m);
          }
          if (d->Triangles[u][m] == b)
          {
            corners.unite(3 * t + (k + 1) % 3, 3 * u + m);
          }
        }
      }
    }
    // The first fan met keeps the vertex; every other fan gets a copy.
    // Splitting is safe: the triangles and the point set stay as they
    // are, only the pinch point no longer joins fans that share no edge.
    const std::size_t nv = d->Vertices.size();
    std::vector<int> fan(nv, -1);
    std::unordered_map<int, int> copyOfFan; // fan root -> its copy, for the extra fans
    std::vector<char> pinched(nv, 0);
    d->SplitSource.assign(nv, -1);
    for (int t = 0; t < nt; ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int v = d->Triangles[t][k];
        const int root = corners.find(3 * t + k);
        if (fan[v] < 0)
        {
          fan[v] = root;
        }
        if (fan[v] == root)
        {
          continue;
        }
        if (!pinched[v])
        {
          pinched[v] = 1;
          ++report.SplitVertices;
        }
        const auto found = copyOfFan.emplace(root, static_cast<int>(d->Vertices.size()));
        if (found.second)
        {
          // Copied by value first: push_back may reallocate.
          const Point3 position = d->Vertices[v];
          d->Vertices.push_back(position);
          d->InputMultiplicity.push_back(0);
          d->SplitSource.push_back(v);
        }
        d->Triangles[t][k] = found.first->second;
      }
    }
  }

  // A split edge whose ends were not split (its sheets meet again around
  // them) is still one edge of more than two triangles.
  if (report.SplitEdges > 0)
  {
    const std::vector<EdgeUse> uses = edgeUses(d->Triangles);
    long long shared = 0;
    std::pair<int, int> firstEdge{ -1, -1 };
    for (std::size_t i = 0; i + 2 < uses.size(); ++i)
    {
      if (uses[i].Low == uses[i + 2].Low && uses[i].High == uses[i + 2].High &&
        (i == 0 || uses[i - 1].Low != uses[i].Low || uses[i - 1].High != uses[i].High))
      {
        if (shared++ == 0)
        {
          firstEdge = { uses[i].Low, uses[i].High };
        }
      }
    }
    if (shared > 0)
    {
      std::ostringstream msg;
      msg << "the surface has " << plural(shared, "non-manifold edge")
          << " (shared by more than two triangles) that could not be split: its sheets meet "
             "again around its ends; the first between points ("
          << d->Vertices[firstEdge.first].transpose() << ") and ("
          << d->Vertices[firstEdge.second].transpose() << ")";
      throw InvalidDomainError(msg.str());
    }
  }

  // Boundary loops: boundary edges in their triangle's direction; on a
  // manifold, oriented surface each boundary vertex starts exactly one.
  {
    const int nv = static_cast<int>(d->Vertices.size());
    std::vector<int> next(nv, -1), nextFace(nv, -1);
    for (int t = 0; t < static_cast<int>(d->Triangles.size()); ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        if (d->Adjacency[t][k] < 0)
        {
          const int a = d->Triangles[t][k];
          next[a] = d->Triangles[t][(k + 1) % 3];
          nextFace[a] = t;
        }
      }
    }
    std::vector<char> visited(nv, 0);
    for (int start = 0; start < nv; ++start)
    {
      if (next[start] < 0 || visited[start])
      {
        continue;
      }
      std::vector<int> loop, faces;
      double length = 0.0;
      for (int v = start; !visited[v]; v = next[v])
      {
        visited[v] = 1;
        loop.push_back(v);
        faces.push_back(nextFace[v]);
        length += (d->Vertices[next[v]] - d->Vertices[v]).norm();
      }
      d->Loops.push_back(std::move(loop));
      d->LoopFaces.push_back(std::move(faces));
      d->LoopLengths.push_back(length);
    }
    report.BoundaryLoops = static_cast<long long>(d->Loops.size());
    d->EdgeLoops.assign(d->Triangles.size(), { -1, -1, -1 });
    for (std::size_t l = 0; l < d->Loops.size(); ++l)
    {
      for (std::size_t k = 0; k < d->Loops[l].size(); ++k)
      {
        const int t = d->LoopFaces[l][k];
        for (int c = 0; c < 3; ++c)
        {
          if (d->Triangles[t][c] == d->Loops[l][k] && d->Adjacency[t][c] < 0)
          {
            d->EdgeLoops[t][c] = static_cast<int>(l);
          }
        }
      }
    }
  }

  // Geometry.
  d->Normals.resize(d->Triangles.size());
  d->Areas.resize(d->Triangles.size());
  d->Lower = d->Upper = d->Vertices.front();
  for (const Point3& p : d->Vertices)
  {
    d->Lower = d->Lower.cwiseMin(p);
    d->Upper = d->Upper.cwiseMax(p);
  }
  d->VertexFaces.assign(d->Vertices.size(), -1);
  for (std::size_t t = 0; t < d->Triangles.size(); ++t)
  {
    const Triangle& tri = d->Triangles[t];
    const Point3 &a = d->Vertices[tri[0]], &b = d->Vertices[tri[1]], &c = d->Vertices[tri[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double twiceArea = n.norm();
    d->Normals[t] = n / twiceArea;
    d->Areas[t] = 0.5 * twiceArea;
    for (int v : tri)
    {
      if (d->VertexFaces[v] < 0)
      {
        d->VertexFaces[v] = static_cast<int>(t);
      }
    }
  }
  // Summed in order: deterministic.
  d->TotalArea = std::accumulate(d->Areas.begin(), d->Areas.end(), 0.0);

  d->Projection = std::make_unique<SurfaceProjection>(d->Vertices, d->Triangles, d->Loops);

  SurfaceDomain domain;
  domain.Internals = std::move(d);
  return domain;
}

const SurfaceDomain::Report& SurfaceDomain::report() const
{
  return Internals->TheReport;
}
const std::vector<Point3>& SurfaceDomain::vertices() const
{
  return Internals->Vertices;
}
const std::vector<Triangle>& SurfaceDomain::triangles() const
{
  return Internals->Triangles;
}
const std::vector<Eigen::Vector3d>& SurfaceDomain::normals() const
{
  return Internals->Normals;
}
const std::vector<double>& SurfaceDomain::areas() const
{
  return Internals->Areas;
}
double SurfaceDomain::area() const
{
  return Internals->TotalArea;
}
const Point3& SurfaceDomain::lowerCorner() const
{
  return Internals->Lower;
}
const Point3& SurfaceDomain::upperCorner() const
{
  return Internals->Upper;
}
double SurfaceDomain::diagonal() const
{
  return (Internals->Upper - Internals->Lower).norm();
}
const std::vector<std::array<int, 3>>& SurfaceDomain::adjacency() const
{
  return Internals->Adjacency;
}
const std::vector<int>& SurfaceDomain::vertexFaces() const
{
  return Internals->VertexFaces;
}
const std::vector<std::vector<int>>& SurfaceDomain::boundaryLoops() const
{
  return Internals->Loops;
}
int SurfaceDomain::boundaryFace(int loop, int segment) const
{
  return Internals->LoopFaces.at(static_cast<std::size_t>(loop)).at(static_cast<std::size_t>(segment));
}
double SurfaceDomain::boundaryLength(int loop) const
{
  return Internals->LoopLengths.at(static_cast<std::size_t>(loop));
}
const std::vector<std::array<int, 3>>& SurfaceDomain::edgeLoops() const
{
  return Internals->EdgeLoops;
}
const std::vector<int>& SurfaceDomain::vertexOfInput() const
{
  return Internals->VertexOfInput;
}
const std::vector<int>& SurfaceDomain::splitSource() const
{
  return Internals->SplitSource;
}

std::vector<double> SurfaceDomain::valuesFromInput(const std::vector<double>& inputValues) const
{
  const Impl& d = *Internals;
  if (inputValues.size() != d.VertexOfInput.size())
  {
    throw InvalidArgumentError("got " + std::to_string(inputValues.size()) +
      " vertex values for a surface given with " + std::to_string(d.VertexOfInput.size()) +
      " vertices");
  }
  std::vector<double> values(d.Vertices.size(), 0.0);
  for (std::size_t v = 0; v < inputValues.size(); ++v)
  {
    if (d.VertexOfInput[v] >= 0)
    {
      values[d.VertexOfInput[v]] += inputValues[v];
    }
  }
  for (std::size_t v = 0; v < values.size(); ++v)
  {
    if (d.SplitSource[v] < 0)
    {
      values[v] /= d.InputMultiplicity[v];
    }
  }
  for (std::size_t v = 0; v < values.size(); ++v)
  {
    if (d.SplitSource[v] >= 0)
    {
      values[v] = values[static_cast<std::size_t>(d.SplitSource[v])];
    }
  }
  return values;
}

SurfacePoint SurfaceDomain::closestPoint(const Point3& p, int hintFace) const
{
  return Internals->Projection->closestPoint(p, hintFace);
}

BoundaryPoint SurfaceDomain::closestBoundaryPoint(const Point3& p, int loop, int hintSegment) const
{
  return Internals->Projection->closestBoundaryPoint(p, loop, hintSegment);
}

void SurfaceDomain::trianglesWithin(const Point3& center, double radius, std::vector<int>& faces) const
{
  Internals->Projection->trianglesWithin(center, radius, faces);
}

Eigen::Vector3d SurfaceDomain::boundaryTangent(int loop, int segment) const
{
  const std::vector<int>& l = Internals->Loops.at(static_cast<std::size_t>(loop));
  const std::size_t s = static_cast<std::size_t>(segment);
  const Eigen::Vector3d d = Internals->Vertices[l[(s + 1) % l.size()]] - Internals->Vertices[l.at(s)];
  return d.normalized();
}

} // namespace cvt
