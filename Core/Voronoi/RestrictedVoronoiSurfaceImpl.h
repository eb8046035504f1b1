// The inside of RestrictedVoronoiSurface (private to Core, not installed):
// the working types of the clipping and the Impl, shared by
// RestrictedVoronoiSurface.cpp (the diagram) and SurfaceCellComponents.cpp
// (the cells' connected components, for the dual triangles).
#ifndef CVT_VORONOI_RESTRICTEDVORONOISURFACEIMPL_H
#define CVT_VORONOI_RESTRICTEDVORONOISURFACEIMPL_H

#include "Integration/SpaceTriangleIntegrals.h"
#include "Voronoi/RestrictedVoronoiSurface.h"
#include "Voronoi/SiteNeighborhoods.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace cvt
{
namespace surfacervd
{
// Triangles per unit of parallel work. Results are gathered per block and
// summed in block order, so the partition must not depend on the threads.
constexpr int TrianglesPerBlock = 32;

// A triangle whose pieces cover less than this fraction of it (to rounding)
// is searched again with more candidate sites.
constexpr double CoverageTolerance = 1e-9;

// A vertex of a piece polygon. Label names the edge from this vertex to the
// next: a site j >= 0 for the bisector of (i, j), or -1 - k for edge k of
// the mesh triangle (from its corner k to corner k + 1).
struct PolygonVertex
{
  Eigen::Vector3d P;
  double Norm2; // |P|^2, computed once (the clip's radius and the energy use it)
  int Label;
};

// A convex polygon in storage that grows only when needed, so that clipping
// (a cut adds at most one vertex) does not allocate.
class Polygon
{
public:
  std::size_t size() const { return Size; }
  bool empty() const { return Size == 0; }
  void clear() { Size = 0; }
  /// Room for n vertices; the contents are lost.
  void prepare(std::size_t n)
  {
    Size = 0;
    if (Storage.size() < n)
    {
      Storage.resize(std::max(n, 2 * Storage.size()));
    }
  }
  /// Appends a vertex (within the room prepared).
  void push(const Eigen::Vector3d& p, int label) { push(p, p.squaredNorm(), label); }
  void push(const Eigen::Vector3d& p, double norm2, int label)
  {
    Storage[Size].P = p;
    Storage[Size].Norm2 = norm2;
    Storage[Size].Label = label;
    ++Size;
  }
  const PolygonVertex& operator[](std::size_t k) const { return Storage[k]; }
  /// The room prepared, to be filled directly and then sized by resize().
  PolygonVertex* data() { return Storage.data(); }
  void resize(std::size_t n) { Size = n; }
  const PolygonVertex* begin() const { return Storage.data(); }
  const PolygonVertex* end() const { return Storage.data() + Size; }
  void swap(Polygon& other)
  {
    Storage.swap(other.Storage);
    std::swap(Size, other.Size);
  }

private:
  std::vector<PolygonVertex> Storage;
  std::size_t Size = 0;
};

struct PieceRecord
{
  int Site;
  int Face;
  SpaceMoments Moments;
  double Area;
  double FaceDistance2; // squared distance from the site to the face
  double Needed2;       // (2R)^2: the reach of neighbours this piece needed
  int Loop;             // smallest boundary loop an edge of the piece lies on, or -1
};

// Neighbour lists are built this far beyond what the cells need, in units
// of the cell size sqrt(area), so that they survive many small moves.
constexpr double ListSkin = 0.5;
// A list is renewed before an evaluation when the reach its cell needed at
// the last one, times this margin, exceeds what the list still guarantees:
// cells grow a little between evaluations, and a list found short during
// the evaluation costs a second pass.
constexpr double ListMargin = 1.1;
// ... and with at least this many sites.
constexpr int MinimumListSize = 12;
// Before the first evaluation no cell is known: lists reach as if each
// cell needed FirstReach cell sizes sqrt(area / n) (twice the radius of a
// regular hexagon is 1.24; random sites make larger cells: from 0, the
// first evaluation of 5000 random sites on the bunny found 2716 lists
// short and computed the diagram twice).
constexpr double FirstReach = 2.5;
// A list guaranteeing more than this factor times the squared reach its
// cell needs is renewed too: a list grown for a larger cell (the first
// evaluation on a coarse mesh, a site that moved out of a gap) is re-sorted
// at every evaluation.
constexpr double OverlongFactor = 16.0;
// A list found short grows by at most this factor in squared reach per
// pass: the piece clipped by too few bisectors bounds the reach needed,
// but on a mesh coarser than the cells that bound is the whole triangle.
constexpr double ShortListGrowth = 4.0;
// Passes after which lists that keep falling short are an error (with
// ShortListGrowth, 2^60 times the first reach: never for finite input).
constexpr int MaximumShortListPasses = 60;

// An RVD vertex inside face Face where the cells Site (the piece it is a
// corner of), In and Out meet, in inside numbers.
struct DualCorner
{
  int Face, Site, In, Out;
};

// What one block of triangles produced.
struct Block
{
  std::vector<PieceRecord> Pieces;
  std::vector<int> Sites;                    // Pieces[k].Site, for a compact scan
  std::vector<std::vector<Point3>> Polygons; // parallel to Pieces, on request
  std::vector<std::array<int, 3>> Duals;
  // With the dual triangles, what separating a cell's connected components
  // needs: per piece, the mesh edges it has an edge on (bit k: edge k) and
  // its edges (label as PolygonVertex's, length), Borders[BorderBegin[k]]
  // up to the next piece's; per RVD vertex, its face and cells (inside
  // numbers).
  std::vector<unsigned char> MeshEdges;
  std::vector<int> BorderBegin;
  std::vector<std::pair<int, double>> Borders;
  std::vector<Point3> Outline; // parallel to Borders: each edge's first vertex
  std::vector<DualCorner> Corners;
  // Sites whose list did not reach twice their piece's radius, and the
  // squared radius they need: the block is computed again after a rebuild.
  std::vector<std::pair<int, double>> ShortLists;
  long long WideSearches = 0;
  long long Incomplete = 0;
};

// Per-thread working storage, reused across triangles and evaluations.
struct Scratch
{
  Polygon Current, Next;
  std::vector<double> Side;
  std::vector<int> Stack;
  std::vector<int> Visited;
  std::vector<std::uint64_t> Stamp; // Stamp[site] == StampValue: visited for this triangle
  std::uint64_t StampValue = 0;
  double Needed2 = 0.0; // (2R)^2 of the last clipped piece
  bool Certified = true; // whether its list reached 2R
};

// Clips `in` (coordinates relative to x_i) to the side of site i of its
// bisector with site j: the half-space p.n <= h, n = x_j - x_i, h = |n|^2 /
// 2. Points on the plane count as inside, so exact ties create no
// zero-length edges. Returns false when nothing is cut (then `out` is
// untouched); otherwise `out` is the clipped polygon (empty if nothing is
// left) and radius2 the largest |p|^2 of its vertices.
template <typename Normal>
bool clipByBisector(const Polygon& in, Polygon& out, std::vector<double>& sides, const Normal& n,
  double h, int j, double& radius2)
{
  const std::size_t m = in.size();
  if (sides.size() < m)
  {
    sides.resize(2 * m); // grows only: resizing each call cost 1.5% of a remesh
  }
  double* side = sides.data();
  const PolygonVertex* v = in.begin();
  bool anyOutside = false;
  for (std::size_t k = 0; k < m; ++k)
  {
    side[k] = v[k].P.dot(n) - h;
    anyOutside |= side[k] > 0.0;
  }
  if (!anyOutside)
  {
    return false;
  }
  // A convex polygon cut by a plane gains at most one vertex. Written
  // through a local pointer and count: through `out`, every store would
  // reload them.
  out.prepare(m + 1);
  PolygonVertex* o = out.data();
  std::size_t count = 0;
  double r2 = 0.0;
  const auto emit = [&](const PolygonVertex& p, const PolygonVertex& q, double t, int label) {
    PolygonVertex& w = o[count++];
    w.P = p.P + t * (q.P - p.P);
    w.Norm2 = w.P.squaredNorm();
    w.Label = label;
    r2 = std::max(r2, w.Norm2);
  };
  for (std::size_t k = 0; k < m; ++k)
  {
    const std::size_t l = k + 1 == m ? 0 : k + 1;
    const PolygonVertex& p = v[k];
    const double sp = side[k], sq = side[l];
    if (sp <= 0.0)
    {
      // Kept; where it leaves along the bisector from p itself (sp == 0),
      // its edge is the bisector's.
      PolygonVertex& w = o[count++];
      w.P = p.P;
      w.Norm2 = p.Norm2;
      w.Label = sp == 0.0 && sq > 0.0 ? j : p.Label;
      r2 = std::max(r2, p.Norm2);
      if (sp < 0.0 && sq > 0.0)
      {
        emit(p, v[l], sp / (sp - sq), j);
      }
    }
    else if (sq < 0.0)
    {
      // Enters through edge p-q, which keeps p's label; (sq == 0: q itself
      // is the entry point and is output in its own turn).
      emit(p, v[l], sp / (sp - sq), p.Label);
    }
  }
  radius2 = r2;
  out.resize(count < 3 ? 0 : count);
  return true;
}

// rho on one mesh triangle.
struct FaceDensity
{
  Density::Kind Kind = Density::Kind::Constant;
  double Value = 1.0;                                 // constant, or rho at corner 0
  Eigen::Vector3d Gradient = Eigen::Vector3d::Zero(); // in-plane slope (linear)
};

} // namespace surfacervd

struct RestrictedVoronoiSurface::Impl
{
  Impl(const SurfaceDomain& domain, const Density& density)
    : Domain(domain)
    , Rho(density)
    , Vertices(Domain.vertices())
    , Triangles(Domain.triangles())
    , Normals(Domain.normals())
    , FaceAreas(Domain.areas())
    , EdgeLoops(Domain.edgeLoops())
    , HasBoundary(!Domain.boundaryLoops().empty())
  {
  }

  const SurfaceDomain Domain; // copies share the mesh
  const Density Rho;
  // The mesh arrays, read per piece: held here, as the domain's accessors
  // are out-of-line calls.
  const std::vector<Point3>& Vertices;
  const std::vector<Triangle>& Triangles;
  const std::vector<Eigen::Vector3d>& Normals;
  const std::vector<double>& FaceAreas;
  const std::vector<std::array<int, 3>>& EdgeLoops;
  const bool HasBoundary; // no edge to look up in EdgeLoops otherwise
  std::vector<surfacervd::FaceDensity> FaceDensities;
  std::vector<int> VertexOrder, VertexParent; // breadth-first over mesh edges

  Eigen::Index N = 0;
  // Inside, sites are numbered by place (a Morton order of the sites at
  // the first evaluation): the sites a triangle's flood visits, their lists
  // and positions, then lie close in memory. In the caller's order, the
  // first read of each list and position was a cache miss, a fifth of the
  // flood's time on the bunny. Order[k] is the caller's index of site k,
  // Rank its inverse; the results are the caller's order again.
  std::vector<int> Order, Rank;
  std::vector<Eigen::Vector3d> X; // by inside number
  std::vector<Eigen::Vector3d> PreviousX; // X of the compute before
  SiteNeighborhoods Lists;
  std::vector<double> Needed2; // per site: (2R)^2 of its largest piece, last evaluation
  std::vector<int> VertexSeeds;
  // Whether VertexSeeds[v] is certainly the nearest site: its list reaches
  // twice the distance (then a nearer site would be listed, and the walk
  // would have gone on).
  std::vector<char> SeedCertain;
  bool SeedsValid = false;

  std::vector<surfacervd::Block> Blocks;
  tbb::enumerable_thread_specific<surfacervd::Scratch> Scratches;
  std::vector<std::vector<double>> GatherDistances;       // per range of gather()
  std::vector<std::vector<Eigen::Vector3d>> GatherMoments; // per range of gather()

  Eigen::VectorXd Masses, Centroids, Energies, Areas;
  std::vector<int> SiteFaces;
  std::vector<int> Contacts;
  double TotalEnergy = 0.0;
  std::vector<CellPiece> Pieces;
  std::vector<std::array<int, 3>> Duals;
  std::vector<StrayComponent> Strays;
  Statistics Stats;

  void prepareDensity();
  void prepareTopology();
  void validateSites(const Eigen::VectorXd& sites);
  void numberByPlace(const Eigen::VectorXd& sites);
  double listReach2(Eigen::Index i) const;
  void rebuildLists(const std::vector<int>& sites);
  void locateVertices();
  void computeBlocks(const Request& request, const std::vector<int>& blocks);
  int nearestSite(const Eigen::Vector3d& q, int start) const;
  void processTriangle(int t, const Request& request, surfacervd::Block& block, surfacervd::Scratch& scratch) const;
  bool clipCell(int t, int i, surfacervd::Scratch& scratch) const;
  void recordPiece(int t, int i, const surfacervd::Polygon& polygon, const Request& request, surfacervd::Block& block) const;
  void gather(const Request& request);
  void separateComponents();
};

} // namespace cvt

#endif
