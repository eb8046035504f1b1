#include "Voronoi/ConvexPolytope.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace cvt
{

void ConvexPolytope::clear()
{
  Vertices.clear();
  FaceVertices.clear();
  FaceOffsets.assign(1, 0);
  FaceLabels.clear();
}

void ConvexPolytope::setBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int label)
{
  clear();
  for (int k = 0; k < 8; ++k)
  {
    Vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  static const int quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 },
    { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (const auto& q : quads)
  {
    addFace(q, 4, label);
  }
}

int ConvexPolytope::addVertex(const Eigen::Vector3d& p)
{
  Vertices.push_back(p);
  return static_cast<int>(Vertices.size()) - 1;
}

void ConvexPolytope::addFace(const int* vertices, int count, int label)
{
  FaceVertices.insert(FaceVertices.end(), vertices, vertices + count);
  FaceOffsets.push_back(static_cast<int>(FaceVertices.size()));
  FaceLabels.push_back(label);
}

Eigen::Vector3d ConvexPolytope::vertexMean() const
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& v : Vertices)
  {
    sum += v;
  }
  return Vertices.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(Vertices.size()));
}

void ConvexPolytope::bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const
{
  lo = Eigen::Vector3d::Constant(INFINITY);
  hi = -lo;
  for (const auto& v : Vertices)
  {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

bool ConvexPolytope::chainCap(const Eigen::Vector3d& normal, const std::vector<Eigen::Vector3d>& points)
{
  const std::size_t n = Cap.size();
  if (CapEdges.size() != n)
  {
    return false;
  }
  // Every cap vertex on exactly two cap edges.
  for (int v : Cap)
  {
    int uses = 0;
    for (const auto& e : CapEdges)
    {
      uses += (e[0] == v) + (e[1] == v);
    }
    if (uses != 2)
    {
      return false;
    }
  }
  const std::size_t start = NextFaceVertices.size();
  int previousEdge = -1, current = CapEdges[0][0];
  for (std::size_t step = 0; step < n; ++step)
  {
    NextFaceVertices.push_back(current);
    int next = -1;
    for (int e = 0; e < static_cast<int>(CapEdges.size()) && next < 0; ++e)
    {
      if (e != previousEdge && (CapEdges[e][0] == current || CapEdges[e][1] == current))
      {
        next = CapEdges[e][0] == current ? CapEdges[e][1] : CapEdges[e][0];
        previousEdge = e;
      }
    }
    current = next;
  }
  if (current != CapEdges[0][0])
  {
    NextFaceVertices.resize(start); // not one cycle through all
    return false;
  }
  // Counter-clockwise about the outward normal, as the angle sort gives.
  Eigen::Vector3d newell = Eigen::Vector3d::Zero();
  for (std::size_t k = start; k < NextFaceVertices.size(); ++k)
  {
    const std::size_t l = k + 1 < NextFaceVertices.size() ? k + 1 : start;
    newell += points[NextFaceVertices[k]].cross(points[NextFaceVertices[l]]);
  }
  if (newell.dot(normal) < 0.0)
  {
    std::reverse(NextFaceVertices.begin() + static_cast<std::ptrdiff_t>(start), NextFaceVertices.end());
  }
  return true;
}

bool ConvexPolytope::isClosed() const
{
  std::vector<std::pair<int, int>> edges;
  for (int f = 0; f < numberOfFaces(); ++f)
  {
    for (int k = FaceOffsets[f]; k < FaceOffsets[f + 1]; ++k)
    {
      const int a = FaceVertices[k], b = FaceVertices[k + 1 < FaceOffsets[f + 1] ? k + 1 : FaceOffsets[f]];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size(); i += 2)
  {
    if (i + 1 >= edges.size() || edges[i] != edges[i + 1] ||
      (i + 2 < edges.size() && edges[i + 2] == edges[i]))
    {
      return false;
    }
  }
  return !edges.empty();
}

double ConvexPolytope::volume() const
{
  const Eigen::Vector3d r = vertexMean();
  double sum = 0.0;
  for (int f = 0; f < numberOfFaces(); ++f)
  {
    const int begin = FaceOffsets[f], end = FaceOffsets[f + 1];
    const Eigen::Vector3d a = Vertices[FaceVertices[begin]] - r;
    for (int k = begin + 1; k + 1 < end; ++k)
    {
      // |det| / 6: faces are cycles of either orientation; r is inside.
      sum += std::abs(a.dot((Vertices[FaceVertices[k]] - r).cross(Vertices[FaceVertices[k + 1]] - r)));
    }
  }
  return sum / 6.0;
}

bool ConvexPolytope::clip(const Eigen::Vector3d& normal, double offset, int label, double snap)
{
  if (empty())
  {
    return false;
  }
  const int n = numberOfVertices();
  Distance.resize(n);
  int outside = 0;
  for (int v = 0; v < n; ++v)
  {
    Distance[v] = normal.dot(Vertices[v]) - offset;
    if (std::abs(Distance[v]) <= snap)
    {
      Distance[v] = 0.0;
    }
    outside += Distance[v] > 0.0;
  }
  if (outside == 0)
  {
    return true;
  }
  if (outside == n)
  {
    clear();
    return false;
  }

  NextVertices.clear();
  NewIndex.assign(n, -1);
  for (int v = 0; v < n; ++v)
  {
    if (Distance[v] <= 0.0)
    {
      NewIndex[v] = static_cast<int>(NextVertices.size());
      NextVertices.push_back(Vertices[v]);
    }
  }
  CutEdges.clear();
  Cap.clear();
  CapEdges.clear();
  // The vertex where the plane cuts the edge (a, b), a inside, b outside;
  // computed once per edge, from the (min, max) ordered pair.
  const auto cut = [&](int a, int b)
  {
    if (Distance[a] == 0.0)
    {
      Cap.push_back(NewIndex[a]);
      return NewIndex[a];
    }
    const int lo = std::min(a, b), hi = std::max(a, b);
    for (const auto& e : CutEdges)
    {
      if (e[0] == lo && e[1] == hi)
      {
        return e[2];
      }
    }
    const double t = Distance[lo] / (Distance[lo] - Distance[hi]);
    const int created = static_cast<int>(NextVertices.size());
    NextVertices.push_back(Vertices[lo] + t * (Vertices[hi] - Vertices[lo]));
    CutEdges.push_back({ lo, hi, created });
    Cap.push_back(created);
    return created;
  };

  NextFaceVertices.clear();
  NextFaceOffsets.assign(1, 0);
  NextFaceLabels.clear();
  for (int f = 0; f < numberOfFaces(); ++f)
  {
    const int begin = FaceOffsets[f], end = FaceOffsets[f + 1];
    const std::size_t start = NextFaceVertices.size();
    const auto emit = [&](int v)
    {
      if (NextFaceVertices.size() == start || NextFaceVertices.back() != v)
      {
        NextFaceVertices.push_back(v);
      }
    };
    int exitVertex = -1, entryVertex = -1;
    for (int k = begin; k < end; ++k)
    {
      const int a = FaceVertices[k], b = FaceVertices[k + 1 < end ? k + 1 : begin];
      const bool aIn = Distance[a] <= 0.0, bIn = Distance[b] <= 0.0;
      if (aIn)
      {
        emit(NewIndex[a]);
      }
      if (aIn != bIn)
      {
        const int c = aIn ? cut(a, b) : cut(b, a);
        emit(c);
        (aIn ? exitVertex : entryVertex) = c;
      }
    }
    // The face leaves the kept side at exitVertex and comes back at
    // entryVertex (a convex face crosses the plane at most twice): the
    // segment between them is an edge of the cut face.
    if (exitVertex >= 0 && entryVertex >= 0 && exitVertex != entryVertex)
    {
      CapEdges.push_back({ exitVertex, entryVertex });
    }
    if (NextFaceVertices.size() - start > 1 && NextFaceVertices.back() == NextFaceVertices[start])
    {
      NextFaceVertices.pop_back();
    }
    if (NextFaceVertices.size() - start >= 3)
    {
      NextFaceOffsets.push_back(static_cast<int>(NextFaceVertices.size()));
      NextFaceLabels.push_back(FaceLabels[f]);
    }
    else
    {
      NextFaceVertices.resize(start);
    }
  }

  // The cut face: the cycle of the edges the cut faces gave, so that it
  // agrees with them even where cut vertices nearly coincide; sorting by
  // angle about the mean is the fallback when they do not form one cycle.
  std::sort(Cap.begin(), Cap.end());
  Cap.erase(std::unique(Cap.begin(), Cap.end()), Cap.end());
  if (Cap.size() >= 3 && chainCap(normal, NextVertices))
  {
    NextFaceOffsets.push_back(static_cast<int>(NextFaceVertices.size()));
    NextFaceLabels.push_back(label);
  }
  else if (Cap.size() >= 3)
  {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : Cap)
    {
      centre += NextVertices[v];
    }
    centre /= static_cast<double>(Cap.size());
    const Eigen::Vector3d u = normal.unitOrthogonal(), w = normal.cross(u);
    CapAngles.clear();
    for (int v : Cap)
    {
      const Eigen::Vector3d r = NextVertices[v] - centre;
      CapAngles.emplace_back(std::atan2(r.dot(w), r.dot(u)), v);
    }
    std::sort(CapAngles.begin(), CapAngles.end());
    for (const auto& a : CapAngles)
    {
      NextFaceVertices.push_back(a.second);
    }
    NextFaceOffsets.push_back(static_cast<int>(NextFaceVertices.size()));
    NextFaceLabels.push_back(label);
  }

  std::swap(Vertices, NextVertices);
  std::swap(FaceVertices, NextFaceVertices);
  std::swap(FaceOffsets, NextFaceOffsets);
  std::swap(FaceLabels, NextFaceLabels);
  if (numberOfFaces() < 4)
  {
    clear(); // flat remains enclose nothing
    return false;
  }
  return true;
}

} // namespace cvt
