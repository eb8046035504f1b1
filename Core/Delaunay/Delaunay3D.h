// The 3D Delaunay triangulation of the sites, kept between evaluations.
//
// CGAL Delaunay_triangulation_3 (Epick: exact predicates, symbolic
// perturbation for co-spherical points, e.g. the 8 corners of every cube of
// a k^3 grid). A from-scratch construction costs 6.3 ms for 2000 sites
// (DESIGN.md), more than one CVT evaluation may, while near convergence the
// combinatorics rarely change. So update() moves the vertices to the new
// sites in place and checks exactly whether the triangulation is still
// Delaunay: every finite cell positively oriented and every facet locally
// Delaunay (the opposite vertex of each neighbour not strictly inside the
// circumsphere; across hull facets: not strictly outside the hull plane).
// Local Delaunay-ness of a valid triangulation implies global (the lifted
// surface is locally, hence globally, convex). When the check fails for a
// few vertices, they are moved back and re-inserted one by one (CGAL move),
// and the same exact tests repeated on the cells around the sites the moves
// touched (the others passed and have not changed); otherwise, or when
// that does not converge, the triangulation is rebuilt (spatially sorted
// range insertion).
//
// The combinatorics are exported for the restricted Voronoi diagram: the
// cells (their circumcentres are the Voronoi vertices) and, per site, its
// star: its Delaunay edges with the ring of cells around each (the dual
// Voronoi face). Cells keep their number while they exist, so after a
// repair only the stars of the sites whose incident cells changed (the
// moved sites and their old and new neighbours) are walked again; rings
// start and turn by the cells' sorted site quadruples, so the export, and
// every result computed from it, depends only on the triangulation, not
// on the numbering or on the path (built, kept, repaired) that led to it.
// CGAL stays inside Delaunay3D.cpp.
#ifndef CVT_DELAUNAY_DELAUNAY3D_H
#define CVT_DELAUNAY_DELAUNAY3D_H

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace cvt
{

class Delaunay3D
{
public:
  Delaunay3D();
  ~Delaunay3D();
  Delaunay3D(const Delaunay3D&) = delete;
  Delaunay3D& operator=(const Delaunay3D&) = delete;

  enum class Update
  {
    Built,    ///< constructed from scratch: new topology
    Kept,     ///< still Delaunay after moving the vertices: same topology
    Repaired  ///< some vertices re-inserted: new topology
  };

  /// Triangulates `sites` (stacked x_0, y_0, z_0, x_1, ...), reusing the
  /// previous triangulation when the number of sites is unchanged. Throws
  /// InvalidSitesError for non-finite or coincident sites.
  Update update(const Eigen::VectorXd& sites);

  /// Forgets the triangulation: the next update() builds from scratch.
  void reset();

  Eigen::Index numberOfSites() const;

  /// 3 when the sites span space; lower when they are all coplanar,
  /// collinear or fewer than 4. Then there are no cells and every site is
  /// listed as the neighbour of every other (with empty rings).
  int dimension() const;

  /// Cells by number, as site indices in ascending order but for the last
  /// two, which are swapped when needed to orient the cell positively (so
  /// the same cell reads the same whatever led to it); numbers of infinite
  /// or deleted cells (unused slots) hold {-1, -1, -1, -1}.
  const std::vector<std::array<int, 4>>& cells() const;

  /// The star of one site: its Delaunay neighbours j (ascending), and for
  /// each the cells around the edge (i, j) in circular order; -1 stands for
  /// an infinite cell (then the site is on the convex hull and its Voronoi
  /// cell is unbounded).
  struct SiteStar
  {
    std::vector<int> Neighbors;
    std::vector<int> RingOffsets = { 0 }; ///< ring k: [RingOffsets[k], RingOffsets[k + 1])
    std::vector<int> RingCells;
  };
  const SiteStar& star(Eigen::Index site) const;

  /// The same stars as one flat array (copied on first use after an
  /// update; for tests and serial readers, not for concurrent use).
  /// Delaunay edges of site i: e in [edgeBegin(i), edgeBegin(i + 1)).
  int edgeBegin(Eigen::Index site) const;
  /// The other endpoint of edge e.
  int edgeNeighbor(int e) const;
  /// The cells around edge e ([ringBegin, ringEnd) into ringCells()).
  int ringBegin(int e) const;
  int ringEnd(int e) const;
  const std::vector<int>& ringCells() const;

  /// Whether the triangulation is a valid Delaunay triangulation of the
  /// current sites (CGAL's full check; for tests).
  bool isValid() const;

  struct Statistics
  {
    long long Builds = 0;  ///< from-scratch constructions
    long long Kept = 0;    ///< updates that kept the topology
    long long Repairs = 0; ///< updates that re-inserted some vertices
    long long Moves = 0;   ///< vertices re-inserted in repairs
    long long Blamed = 0;  ///< sites the last update's check blamed (-1: stopped, over the limit)
  };
  const Statistics& statistics() const { return Stats; }

  /// The most blamed sites a repair is tried for (more: rebuilt); the
  /// default is measured (Delaunay3D.cpp). For measurements.
  void setRepairLimit(std::size_t sites) { RepairLimit = sites; }
  static std::size_t defaultRepairLimit(Eigen::Index sites);

private:
  void flattenStars() const;

  struct Impl;
  std::unique_ptr<Impl> Internals;
  Statistics Stats;
  std::size_t RepairLimit = 0; // 0: defaultRepairLimit()
  mutable bool FlatIsCurrent = false;
  mutable std::vector<int> EdgeOffsets, EdgeNeighbors, RingOffsets, RingCells;
};

} // namespace cvt

#endif
