#include "Domain/ConstraintCurves.h"

#include "Common/Errors.h"
#include "Domain/FeatureEdges.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace cvt
{
namespace
{
using Kernel = CGAL::Simple_cartesian<double>;
using CPoint = Kernel::Point_3;
using CSegment = Kernel::Segment_3;
using SegmentIterator = std::vector<CSegment>::const_iterator;
using SegmentPrimitive = CGAL::AABB_segment_primitive<Kernel, SegmentIterator>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, SegmentPrimitive>>;

CPoint toCgal(const Point3& p)
{
  return CPoint(p.x(), p.y(), p.z());
}

struct Curve
{
  std::vector<int> Vertices;
  bool Closed = false;
  std::vector<double> ArcLengths;
  std::vector<CSegment> Segments;
  SegmentTree Tree; // points into Segments: a Curve is never moved
};

// A feature edge seen from one of its vertices.
struct Incidence
{
  int Other;
  int Edge;
  bool operator<(const Incidence& o) const { return Other < o.Other; }
};
} // namespace

struct ConstraintCurves::Impl
{
  SurfaceDomain Domain;
  int Loops = 0;
  std::vector<std::unique_ptr<Curve>> Curves;
  std::vector<int> Fixed;
  long long FeatureEdgeCount = 0;
  std::vector<std::array<int, 3>> EdgeCurves;
  std::vector<std::vector<int>> VertexCurves;

  explicit Impl(const SurfaceDomain& domain) : Domain(domain) {}

  // A boundary loop's closest points come from the domain's own tree
  // (SurfaceDomain::closestBoundaryPoint): only feature lines get one here.
  void add(std::vector<int> vertices, bool closed, bool withTree = true)
  {
    auto c = std::make_unique<Curve>();
    c->Vertices = std::move(vertices);
    c->Closed = closed;
    const std::vector<Point3>& v = Domain.vertices();
    const std::size_t n = c->Vertices.size();
    const std::size_t segments = closed ? n : n - 1;
    c->ArcLengths.assign(1, 0.0);
    for (std::size_t k = 0; k < segments; ++k)
    {
      const Point3& a = v[c->Vertices[k]];
      const Point3& b = v[c->Vertices[(k + 1) % n]];
      c->Segments.emplace_back(toCgal(a), toCgal(b));
      c->ArcLengths.push_back(c->ArcLengths.back() + (b - a).norm());
    }
    if (withTree)
    {
      c->Tree.insert(c->Segments.cbegin(), c->Segments.cend());
      c->Tree.build();
      // Built now, not lazily on the first query (which would race between threads).
      c->Tree.accelerate_distance_queries();
    }
    Curves.push_back(std::move(c));
  }
};

ConstraintCurves::ConstraintCurves(const SurfaceDomain& domain)
  : ConstraintCurves(domain, 0.0, {})
{
}

namespace
{
// Feature edges chained into lines (see the header), as vertex sequences
// with their closedness; `fixed` gets the fixed vertices.
void chainFeatureEdges(const SurfaceDomain& domain, const std::vector<std::array<int, 2>>& edges,
  const std::vector<char>& isCorner, std::vector<char>& fixed,
  std::vector<std::pair<std::vector<int>, bool>>& lines)
{
  const int nv = static_cast<int>(domain.numberOfVertices());
  const std::vector<Triangle>& triangles = domain.triangles();
  std::vector<std::vector<Incidence>> incident(static_cast<std::size_t>(nv));
  for (int e = 0; e < static_cast<int>(edges.size()); ++e)
  {
    const Triangle& t = triangles[edges[e][0]];
    const int a = t[edges[e][1]], b = t[(edges[e][1] + 1) % 3];
    incident[a].push_back({ b, e });
    incident[b].push_back({ a, e });
  }
  std::vector<char> onBoundary(static_cast<std::size_t>(nv), 0);
  for (const std::vector<int>& loop : domain.boundaryLoops())
  {
    for (int v : loop)
    {
      onBoundary[v] = 1;
    }
  }
  fixed = isCorner;
  std::vector<int> fixedList;
  for (int v = 0; v < nv; ++v)
  {
    std::sort(incident[v].begin(), incident[v].end());
    const std::size_t degree = incident[v].size();
    if (degree > 0 && (degree != 2 || onBoundary[v]))
    {
      fixed[v] = 1;
    }
    if (fixed[v] && degree > 0)
    {
      fixedList.push_back(v);
    }
  }
  // From each fixed vertex along each of its feature edges not yet walked,
  // through vertices of two feature edges, to the next fixed vertex. What is
  // left are closed lines through no fixed vertex, each started at its
  // smallest vertex towards its smaller neighbour. Vertices and neighbours
  // by increasing index: the lines are deterministic.
  std::vector<char> walked(edges.size(), 0);
  const auto otherEdge = [&](int v, int e) {
    return incident[v][0].Edge == e ? incident[v][1] : incident[v][0];
  };
  // A walk from v along `start` to the next fixed vertex (an open line) or
  // back to v (a closed one: no fixed vertex on it).
  const auto walk = [&](int v, const Incidence& start, bool closed) {
    std::vector<int> chain{ v };
    Incidence step = start;
    for (;;)
    {
      walked[step.Edge] = 1;
      if (closed && step.Other == v)
      {
        break;
      }
      chain.push_back(step.Other);
      if (!closed && fixed[step.Other])
      {
        break;
      }
      step = otherEdge(step.Other, step.Edge);
    }
    lines.emplace_back(std::move(chain), closed);
  };
  lines.clear();
  for (int v : fixedList)
  {
    for (const Incidence& start : incident[v])
    {
      if (!walked[start.Edge])
      {
        walk(v, start, false);
      }
    }
  }
  for (int v = 0; v < nv; ++v)
  {
    for (const Incidence& start : incident[v])
    {
      if (!walked[start.Edge])
      {
        walk(v, start, true);
      }
    }
  }
}

double polylineLength(const std::vector<Point3>& v, const std::vector<int>& line, bool closed)
{
  double length = 0.0;
  const std::size_t n = line.size();
  for (std::size_t k = 0; k + (closed ? 0 : 1) < n; ++k)
  {
    length += (v[line[(k + 1) % n]] - v[line[k]]).norm();
  }
  return length;
}
} // namespace

ConstraintCurves::ConstraintCurves(const SurfaceDomain& domain, double featureAngle,
  const std::vector<int>& corners, double minimumLength)
{
  auto d = std::make_shared<Impl>(domain);
  const int nv = static_cast<int>(domain.numberOfVertices());
  const std::vector<Triangle>& triangles = domain.triangles();
  const std::vector<std::vector<int>>& loops = domain.boundaryLoops();
  d->Loops = static_cast<int>(loops.size());
  for (const std::vector<int>& loop : loops)
  {
    d->add(loop, true, false);
  }
  d->EdgeCurves = domain.edgeLoops();

  std::vector<char> isCorner(static_cast<std::size_t>(nv), 0);
  for (int c : corners)
  {
    if (c < 0 || c >= nv)
    {
      throw InvalidArgumentError("corner " + std::to_string(c) + " is not one of the " +
        std::to_string(nv) + " vertices");
    }
    isCorner[c] = 1;
  }
  if (!(minimumLength >= 0.0) || !std::isfinite(minimumLength))
  {
    throw InvalidArgumentError("the minimum feature line length must be finite and >= 0");
  }
  // Short lines that end in the open are dropped and the rest chained again
  // (a dropped line may have made a junction of two lines that now continue
  // each other), until none is short.
  std::vector<std::array<int, 2>> edges = featureEdges(domain, featureAngle);
  std::vector<char> onBoundary(static_cast<std::size_t>(nv), 0);
  for (const std::vector<int>& loop : loops)
  {
    for (int v : loop)
    {
      onBoundary[v] = 1;
    }
  }
  std::vector<char> fixed;
  std::vector<std::pair<std::vector<int>, bool>> lines;
  for (;;)
  {
    chainFeatureEdges(domain, edges, isCorner, fixed, lines);
    std::vector<int> degree(static_cast<std::size_t>(nv), 0);
    for (const std::array<int, 2>& e : edges)
    {
      ++degree[triangles[e[0]][e[1]]];
      ++degree[triangles[e[0]][(e[1] + 1) % 3]];
    }
    // An end in the open: no other line, no corner, no boundary there.
    const auto open = [&](int v) { return degree[v] == 1 && !isCorner[v] && !onBoundary[v]; };
    std::vector<std::pair<int, int>> dropped;
    for (const auto& [line, closed] : lines)
    {
      // A short line between junctions (or the boundary) is a small part of
      // a crease network, such as a CAD chamfer; one that fades out is noise.
      const bool fadesOut = closed || open(line.front()) || open(line.back());
      if (fadesOut && polylineLength(domain.vertices(), line, closed) < minimumLength)
      {
        for (std::size_t k = 0; k + (closed ? 0 : 1) < line.size(); ++k)
        {
          const int a = line[k], b = line[(k + 1) % line.size()];
          dropped.emplace_back(std::min(a, b), std::max(a, b));
        }
      }
    }
    if (dropped.empty())
    {
      break;
    }
    std::sort(dropped.begin(), dropped.end());
    std::vector<std::array<int, 2>> kept;
    for (const std::array<int, 2>& e : edges)
    {
      const Triangle& t = triangles[e[0]];
      const int a = t[e[1]], b = t[(e[1] + 1) % 3];
      if (!std::binary_search(dropped.begin(), dropped.end(), std::make_pair(std::min(a, b), std::max(a, b))))
      {
        kept.push_back(e);
      }
    }
    edges.swap(kept);
  }
  d->FeatureEdgeCount = static_cast<long long>(edges.size());
  for (int v = 0; v < nv; ++v)
  {
    if (fixed[v])
    {
      d->Fixed.push_back(v);
    }
  }
  for (auto& [line, closed] : lines)
  {
    d->add(std::move(line), closed);
  }

  // Which curve each edge and vertex is on.
  d->VertexCurves.assign(static_cast<std::size_t>(nv), {});
  const std::vector<std::array<int, 3>>& adjacency = domain.adjacency();
  for (int c = 0; c < static_cast<int>(d->Curves.size()); ++c)
  {
    const Curve& curve = *d->Curves[c];
    for (int v : curve.Vertices)
    {
      std::vector<int>& at = d->VertexCurves[v];
      if (at.empty() || at.back() != c)
      {
        at.push_back(c);
      }
    }
  }
  // Feature edges by their sorted ends, to find each line segment's edge.
  std::vector<std::array<int, 3>> byEnds; // low, high, feature edge
  for (int e = 0; e < static_cast<int>(edges.size()); ++e)
  {
    const Triangle& t = triangles[edges[e][0]];
    const int a = t[edges[e][1]], b = t[(edges[e][1] + 1) % 3];
    byEnds.push_back({ std::min(a, b), std::max(a, b), e });
  }
  std::sort(byEnds.begin(), byEnds.end());
  for (int c = d->Loops; c < static_cast<int>(d->Curves.size()); ++c)
  {
    const std::vector<int>& cv = d->Curves[c]->Vertices;
    for (std::size_t s = 0; s < d->Curves[c]->Segments.size(); ++s)
    {
      const int a = cv[s], b = cv[(s + 1) % cv.size()];
      const std::array<int, 3> key{ std::min(a, b), std::max(a, b), -1 };
      const auto found = std::lower_bound(byEnds.begin(), byEnds.end(), key);
      const int t = edges[(*found)[2]][0], k = edges[(*found)[2]][1];
      d->EdgeCurves[t][k] = c;
      const int u = adjacency[t][k];
      for (int m = 0; m < 3; ++m)
      {
        if (adjacency[u][m] == t)
        {
          d->EdgeCurves[u][m] = c;
        }
      }
    }
  }
  Internals = std::move(d);
}

ConstraintCurves::ConstraintCurves(const ConstraintCurves&) = default;
ConstraintCurves& ConstraintCurves::operator=(const ConstraintCurves&) = default;
ConstraintCurves::~ConstraintCurves() = default;

int ConstraintCurves::size() const
{
  return static_cast<int>(Internals->Curves.size());
}
int ConstraintCurves::numberOfBoundaryLoops() const
{
  return Internals->Loops;
}
bool ConstraintCurves::isClosed(int curve) const
{
  return Internals->Curves.at(static_cast<std::size_t>(curve))->Closed;
}
const std::vector<int>& ConstraintCurves::vertices(int curve) const
{
  return Internals->Curves.at(static_cast<std::size_t>(curve))->Vertices;
}
int ConstraintCurves::numberOfSegments(int curve) const
{
  return static_cast<int>(Internals->Curves.at(static_cast<std::size_t>(curve))->Segments.size());
}
double ConstraintCurves::length(int curve) const
{
  return Internals->Curves.at(static_cast<std::size_t>(curve))->ArcLengths.back();
}
const std::vector<double>& ConstraintCurves::arcLengths(int curve) const
{
  return Internals->Curves.at(static_cast<std::size_t>(curve))->ArcLengths;
}

CurvePoint ConstraintCurves::pointAt(int curve, double s) const
{
  const Curve& c = *Internals->Curves.at(static_cast<std::size_t>(curve));
  const std::vector<double>& m = c.ArcLengths;
  s = std::clamp(s, 0.0, m.back());
  const int segment = static_cast<int>(std::clamp<std::ptrdiff_t>(
    std::upper_bound(m.begin(), m.end(), s) - m.begin() - 1, 0, static_cast<std::ptrdiff_t>(c.Segments.size()) - 1));
  const double width = m[segment + 1] - m[segment];
  const double f = width > 0.0 ? std::clamp((s - m[segment]) / width, 0.0, 1.0) : 0.0;
  const std::vector<Point3>& v = Internals->Domain.vertices();
  const Point3& a = v[c.Vertices[segment]];
  const Point3& b = v[c.Vertices[(segment + 1) % c.Vertices.size()]];
  CurvePoint p;
  p.Position = (1.0 - f) * a + f * b;
  p.Curve = curve;
  p.Segment = segment;
  p.ArcLength = s;
  return p;
}

Eigen::Vector3d ConstraintCurves::tangent(int curve, int segment) const
{
  const Curve& c = *Internals->Curves.at(static_cast<std::size_t>(curve));
  const std::vector<Point3>& v = Internals->Domain.vertices();
  const std::size_t s = static_cast<std::size_t>(segment);
  return (v[c.Vertices[(s + 1) % c.Vertices.size()]] - v[c.Vertices.at(s)]).normalized();
}

CurvePoint ConstraintCurves::closestPoint(const Point3& p, int curve, int hintSegment) const
{
  if (curve < 0 || curve >= size())
  {
    throw InvalidArgumentError("no constraint curve " + std::to_string(curve));
  }
  const Curve& c = *Internals->Curves[static_cast<std::size_t>(curve)];
  CurvePoint result;
  result.Curve = curve;
  if (curve < Internals->Loops)
  {
    const BoundaryPoint b = Internals->Domain.closestBoundaryPoint(p, curve, hintSegment);
    result.Position = b.Position;
    result.Segment = b.Segment;
    result.ArcLength =
      c.ArcLengths[b.Segment] + (b.Position - Internals->Domain.vertices()[c.Vertices[b.Segment]]).norm();
    return result;
  }
  const CPoint query = toCgal(p);
  SegmentTree::Point_and_primitive_id best;
  if (hintSegment >= 0 && hintSegment < static_cast<int>(c.Segments.size()))
  {
    const SegmentIterator hint = c.Segments.cbegin() + hintSegment;
    const CPoint onHint = Kernel::Construct_projected_point_3()(*hint, query);
    best = c.Tree.closest_point_and_primitive(query, SegmentTree::Point_and_primitive_id(onHint, hint));
  }
  else
  {
    best = c.Tree.closest_point_and_primitive(query);
  }
  result.Position = Point3(best.first.x(), best.first.y(), best.first.z());
  result.Segment = static_cast<int>(best.second - c.Segments.cbegin());
  const Point3& start = Internals->Domain.vertices()[c.Vertices[result.Segment]];
  result.ArcLength = c.ArcLengths[result.Segment] + (result.Position - start).norm();
  return result;
}

CurvePoint ConstraintCurves::closestInnerPoint(const Point3& p, int curve, int hintSegment) const
{
  const CurvePoint b = closestPoint(p, curve, hintSegment);
  if (isClosed(curve))
  {
    return b;
  }
  const std::vector<double>& s = arcLengths(curve);
  const double margin = 1e-3 * std::min(s[1] - s[0], s.back() - s[s.size() - 2]);
  return b.ArcLength < margin || b.ArcLength > s.back() - margin
    ? pointAt(curve, std::clamp(b.ArcLength, margin, s.back() - margin))
    : b;
}

const std::vector<int>& ConstraintCurves::fixedVertices() const
{
  return Internals->Fixed;
}
long long ConstraintCurves::numberOfFeatureEdges() const
{
  return Internals->FeatureEdgeCount;
}
int ConstraintCurves::curveOfEdge(int t, int k) const
{
  return Internals->EdgeCurves[t][k];
}
const std::vector<int>& ConstraintCurves::curvesAt(int v) const
{
  return Internals->VertexCurves.at(static_cast<std::size_t>(v));
}
const SurfaceDomain& ConstraintCurves::domain() const
{
  return Internals->Domain;
}

} // namespace cvt
