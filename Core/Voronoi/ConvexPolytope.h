// A convex polytope cut down by half-spaces: the working shape of a 3D
// restricted Voronoi cell.
//
// Faces are vertex cycles with a label (the Delaunay neighbour whose
// bisector carries the face, or -1 for the domain boundary). clip() keeps
// {x : n.x <= offset}: every vertex is classified once by the sign of
// n.x - offset, so the faces sharing an edge agree on it, and the cut edges
// share one new vertex; the new face is the cycle of the segments the cut
// faces gain (by angle around the mean only when those do not form one
// cycle). Vertices exactly on the plane are kept and
// reused (no zero-length edges). Written by hand because no library offers
// a small, allocation-free clipper with face labels (CGAL's Nef polyhedra
// and convex hulls are exact but orders of magnitude slower).
#ifndef CVT_VORONOI_CONVEXPOLYTOPE_H
#define CVT_VORONOI_CONVEXPOLYTOPE_H

#include <Eigen/Core>

#include <array>
#include <vector>

namespace cvt
{

class ConvexPolytope
{
public:
  void clear();

  /// The box [lo, hi] with 6 faces labelled `label`.
  void setBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int label);

  int addVertex(const Eigen::Vector3d& p);
  void addFace(const int* vertices, int count, int label);

  /// Keeps the part where normal . x <= offset; the cut face gets `label`.
  /// Vertices within `snap` of the plane (in units of |normal|) count as on
  /// it, so that no cut vertex is made next to them. Returns false when
  /// nothing is left.
  bool clip(const Eigen::Vector3d& normal, double offset, int label, double snap = 0.0);

  bool empty() const { return FaceOffsets.size() <= 1; }
  int numberOfVertices() const { return static_cast<int>(Vertices.size()); }
  int numberOfFaces() const { return static_cast<int>(FaceOffsets.size()) - 1; }
  const Eigen::Vector3d& vertex(int v) const { return Vertices[v]; }
  const std::vector<Eigen::Vector3d>& vertices() const { return Vertices; }
  int faceBegin(int f) const { return FaceOffsets[f]; }
  int faceEnd(int f) const { return FaceOffsets[f + 1]; }
  int faceVertex(int k) const { return FaceVertices[k]; }
  int faceLabel(int f) const { return FaceLabels[f]; }

  /// Mean of the vertices (inside the polytope: it is convex).
  Eigen::Vector3d vertexMean() const;

  /// Bounding box of the vertices.
  void bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;

  /// Volume: the fan of tetrahedra from the vertex mean over every face.
  double volume() const;

  /// Whether every edge is shared by exactly two faces (rounding in near-
  /// degenerate cuts can break this; output code checks before use).
  bool isClosed() const;

private:
  std::vector<Eigen::Vector3d> Vertices;
  std::vector<int> FaceVertices, FaceOffsets{ 0 }, FaceLabels;

  // Scratch for clip(), kept to avoid allocations.
  std::vector<double> Distance;
  std::vector<int> NewIndex;
  std::vector<Eigen::Vector3d> NextVertices;
  std::vector<int> NextFaceVertices, NextFaceOffsets, NextFaceLabels;
  std::vector<std::array<int, 3>> CutEdges; // (a, b, new vertex), a < b
  std::vector<int> Cap;
  std::vector<std::array<int, 2>> CapEdges; // the cut face's edges, from the cut faces
  std::vector<std::pair<double, int>> CapAngles;

  // Appends the cut face as the cycle of CapEdges; false if they do not
  // form one cycle through every cap vertex.
  bool chainCap(const Eigen::Vector3d& normal, const std::vector<Eigen::Vector3d>& points);
};

} // namespace cvt

#endif
