// A convex cell as the intersection of half-spaces n . x <= h, stored by
// its dual: the hot-path shape of a Voronoi cell built by clipping with the
// bisectors of nearest neighbours (ClippedVoronoi3D).
//
// A vertex of the cell is a triangle of three planes (the faces meeting
// there; a vertex where more faces meet is several triangles at one
// point), and the triangles form a closed triangulated sphere, the dual of
// the cell's boundary: triangle t lists its planes counter-clockwise seen
// from outside and the triangle across each of its edges. clip() removes
// the triangles whose vertex lies strictly beyond the new plane (the
// conflict zone, a topological disk for a convex cell) and closes the hole
// with a fan of new triangles around the new plane, one per edge of the
// zone's boundary; each new vertex lies on the old edge it cuts, found by
// interpolating the two old vertices (always on the segment, however
// grazing the cut). A clip touches only the triangles near the cut, no
// face lists are rebuilt, nothing is allocated once the buffers have
// grown: this is what makes it cheaper than ConvexPolytope, which keeps
// face cycles (for output and for the Hessian's face integrals).
//
// The loops over all vertices (the sign pass of a clip, the batch test of
// four planes, the radius, the moments) are SIMD kernels
// (ConvexCellKernels); the rest avoids branches whose outcome
// is a coin toss to the processor (whether a neighbour is kept, where an
// index is among three): at 2000 random sites mispredicted branches, not
// instructions, were half the cost (BENCHMARKS.md).
//
// Signs are evaluated in floating point; should rounding make a conflict
// zone that is not a disk, clip() says so (Failed) and leaves the cell
// unusable: the caller recomputes that cell with ConvexPolytope. Written by
// hand: no library offers such a cell (the idea is that of Ray, Sokolov,
// Lefebvre and Lévy, "Meshless Voronoi on the GPU", 2018).
#ifndef CVT_VORONOI_CONVEXCELL_H
#define CVT_VORONOI_CONVEXCELL_H

#include "Voronoi/ConvexCellKernels.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace cvt
{

class ConvexCell
{
public:
  /// The box [lo, hi]; its six planes get `label`.
  void setBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int label);

  enum class ClipResult
  {
    Unchanged, ///< no vertex strictly beyond the plane (the plane is not kept)
    Clipped,   ///< the plane now carries a face
    Empty,     ///< every vertex was beyond: nothing is left
    Failed     ///< rounding gave an inconsistent cut: the cell is unusable
  };

  /// Keeps the part where normal . x <= offset; the new face gets `label`.
  /// Vertices less than `snap` beyond (in units of normal . x) count as on
  /// the plane: rounding's slivers are not cut.
  ClipResult clip(const Eigen::Vector3d& normal, double offset, int label, double snap = 0.0);

  /// Bit p set: clip(normal_p, offset_p, _, snap_p) would not leave the
  /// cell Unchanged, for planes[p] = { normal_p, offset_p, snap_p } (one
  /// pass over the vertices for all four, which also gives
  /// squaredRadius()). A plane beyond no vertex is beyond none of any cell
  /// clipped from this one.
  int planesBeyond(const double planes[4][5], double& squaredRadius) const
  {
    return ActiveCellKernels.PlanesBeyond({ X.data(), Y.data(), Z.data(), Slots }, planes, squaredRadius);
  }

  bool empty() const { return Alive == 0; }

  /// max |v|^2 over the vertices v.
  double squaredRadius() const;
  /// The vertices' bounding box.
  void bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;

  /// Calls triangle(label, a, b, c) for the fan of every face from its
  /// first vertex a: (a, b, c) counter-clockwise seen from outside, so the
  /// tetrahedron (0, a, b, c) has the signed volume a . (b x c) / 6 of the
  /// cone from the origin. Zero-area triangles come too (a cut through a
  /// vertex leaves a zero-length edge).
  template <typename TriangleFunction>
  void forEachFanTriangle(TriangleFunction&& triangle);

  /// Calls triangle(f, a, b) for every edge a -> b of every face, taken
  /// counter-clockwise seen from outside, with f the point of the face's
  /// plane nearest the origin: the triangles (f, a, b) of a face are a
  /// signed fan of it (f may lie outside the face), so the tetrahedra
  /// (0, f, a, b) add up to the cone from the origin, as those of
  /// forEachFanTriangle do, but without walking round the faces (3 per
  /// vertex, instead of 2 per vertex less 4).
  template <typename TriangleFunction>
  void forEachEdgeTriangle(TriangleFunction&& triangle) const;

  /// The sums of forEachEdgeTriangle's tetrahedra (0, f, a, b) that give
  /// the cone's volume, first and second moments about the origin (times
  /// 6, 24 and 120), by a SIMD kernel (ConvexCellKernels).
  ConeMoments coneMoments() const;

  /// A hash of the faces' labels, each counted once per vertex of its face:
  /// the same for cells with the same neighbours and face sizes.
  std::uint64_t faceHash() const;

  /// The mean of the vertices (inside the cell: it is convex).
  Eigen::Vector3d vertexMean() const;

private:
  struct Triangle
  {
    std::array<int, 3> Planes{ -1, -1, -1 }; // counter-clockwise seen from outside; Planes[0] < 0: free slot
    std::array<int, 3> Neighbors{};          // Neighbors[k]: across the edge (Planes[k], Planes[k + 1])
  };
  // Slots [0, Used) hold the triangles and the free slots between them;
  // every slot from Used on is free, up to Capacity; slot Capacity is
  // scratch (written for nothing, read by no kernel).
  std::vector<Triangle> Triangles;
  // The vertex of each triangle, by coordinate (a free slot holds NaN, which
  // no plane test counts as beyond): the kernels run over the first Slots
  // entries (Used rounded up to a multiple of four).
  std::vector<double> X, Y, Z;
  int Used = 0, Slots = 0, Capacity = 0;
  std::vector<int> Labels;             // per plane
  std::vector<std::uint64_t> LabelMixes; // per plane: its label, mixed (faceHash)
  std::vector<Eigen::Vector3d> Feet;   // per plane: the point nearest the origin
  std::vector<int> FreeSlots;          // a stack of the free slots below Used, from FreeSlots[1]
  int FreeTop = 0;                     // FreeSlots[FreeTop] is the top; 0: empty
  int Alive = 0;

  // Scratch, kept between calls.
  std::vector<double> Side;          // n . x - h per triangle
  std::vector<int> Conflicts, Boundary;
  std::vector<int> StartsAt;         // per plane: the new triangle whose cut edge starts there
  std::vector<int> EndsAt;           // per plane: where that cut edge ends (the next plane round the fan)
  std::vector<unsigned> StartStamp;  // StartsAt[p] is valid where StartStamp[p] == Round
  unsigned Round = 0;
  std::vector<char> FaceDone;

  void reserveSlots(int slots);
  // Where v is in a (which holds it), without a branch to mispredict.
  static int indexOf(const std::array<int, 3>& a, int v) { return (a[1] == v) + 2 * (a[2] == v); }
  Eigen::Vector3d point(int t) const { return Eigen::Vector3d(X[t], Y[t], Z[t]); }
  static std::uint64_t mixLabel(int label)
  {
    std::uint64_t m = static_cast<std::uint64_t>(static_cast<std::int64_t>(label) + 2) * 0x9E3779B97F4A7C15ull;
    return m ^ (m >> 29);
  }
};

template <typename TriangleFunction>
void ConvexCell::forEachFanTriangle(TriangleFunction&& triangle)
{
  FaceDone.assign(Labels.size(), 0);
  constexpr int previous[3] = { 2, 0, 1 };
  for (int t = 0; t < Used; ++t)
  {
    if (Triangles[t].Planes[0] < 0)
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      const int p = Triangles[t].Planes[k];
      if (FaceDone[p])
      {
        continue;
      }
      FaceDone[p] = 1;
      // Around plane p: from a triangle, cross its edge (previous plane,
      // p); the triangles are oriented alike, so this turns round p
      // counter-clockwise seen from outside.
      const Eigen::Vector3d a = point(t);
      int u = Triangles[t].Neighbors[previous[k]];
      Eigen::Vector3d b = point(u);
      for (int steps = 0; steps <= Alive; ++steps)
      {
        const auto& planes = Triangles[u].Planes;
        const int corner = indexOf(planes, p);
        const int next = Triangles[u].Neighbors[previous[corner]];
        if (next == t)
        {
          break;
        }
        const Eigen::Vector3d c = point(next);
        triangle(Labels[p], a, b, c);
        b = c;
        u = next;
      }
    }
  }
}

template <typename TriangleFunction>
void ConvexCell::forEachEdgeTriangle(TriangleFunction&& triangle) const
{
  // Across edge k of triangle t (planes k, k + 1) lies the next vertex
  // counter-clockwise round the face of plane k + 1 (see forEachFanTriangle).
  for (int t = 0; t < Used; ++t)
  {
    if (Triangles[t].Planes[0] < 0)
    {
      continue;
    }
    const Eigen::Vector3d a = point(t);
    for (int k = 0; k < 3; ++k)
    {
      triangle(Feet[Triangles[t].Planes[k == 2 ? 0 : k + 1]], a, point(Triangles[t].Neighbors[k]));
    }
  }
}

} // namespace cvt

#endif
