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

bool ConvexPolytope::clip(const Eigen::Vector3d& normal, double offset, int label)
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
        emit(aIn ? cut(a, b) : cut(b, a));
      }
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

  // The cut face: its vertices sorted by angle about their mean.
  std::sort(Cap.begin(), Cap.end());
  Cap.erase(std::unique(Cap.begin(), Cap.end()), Cap.end());
  if (Cap.size() >= 3)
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
