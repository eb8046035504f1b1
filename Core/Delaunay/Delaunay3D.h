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
// and the check repeated; otherwise, or when that does not converge, the
// triangulation is rebuilt (spatially sorted range insertion).
//
// The combinatorics are exported in flat arrays for the restricted Voronoi
// diagram: the finite cells (their circumcentres are the Voronoi vertices)
// and, per site, its Delaunay edges with the ring of cells around each (the
// dual Voronoi face). CGAL stays inside Delaunay3D.cpp.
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

  /// Finite cells as site indices, positively oriented.
  const std::vector<std::array<int, 4>>& cells() const;

  /// Delaunay edges of site i: e in [edgeBegin(i), edgeBegin(i + 1)).
  int edgeBegin(Eigen::Index site) const { return EdgeOffsets[site]; }
  /// The other endpoint of edge e.
  int edgeNeighbor(int e) const { return EdgeNeighbors[e]; }
  /// The cells around edge e in circular order ([ringBegin, ringEnd) into
  /// ringCells()); -1 stands for an infinite cell (then the site is on the
  /// convex hull and its Voronoi cell is unbounded).
  int ringBegin(int e) const { return RingOffsets[EdgeRings[e]]; }
  int ringEnd(int e) const { return RingOffsets[EdgeRings[e] + 1]; }
  const std::vector<int>& ringCells() const { return RingCells; }

  /// Whether the triangulation is a valid Delaunay triangulation of the
  /// current sites (CGAL's full check; for tests).
  bool isValid() const;

  struct Statistics
  {
    long long Builds = 0;  ///< from-scratch constructions
    long long Kept = 0;    ///< updates that kept the topology
    long long Repairs = 0; ///< updates that re-inserted some vertices
    long long Moves = 0;   ///< vertices re-inserted in repairs
  };
  const Statistics& statistics() const { return Stats; }

private:
  void exportTopology();

  struct Impl;
  std::unique_ptr<Impl> Internals;
  Statistics Stats;
  std::vector<int> EdgeOffsets, EdgeNeighbors, EdgeRings, RingOffsets, RingCells;
};

} // namespace cvt

#endif
