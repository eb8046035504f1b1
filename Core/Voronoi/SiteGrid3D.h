// A uniform grid of the sites, for visiting a site's neighbours nearest
// first: the neighbour search of ClippedVoronoi3D.
//
// Cubic grid cells over the sites' bounding box hold about two sites each
// (counting sort: the sites' indices and coordinates stored cell by cell,
// by coordinate for the SIMD scan, ConvexCellKernels' NearSites).
// Around a query site's cell, the cells come as the block of Chebyshev
// distance 1, then the rings at distance 2, 3, ...; after each, every site
// not yet seen lies at least certifiedDistance() away. That bound is what
// lets a Voronoi cell stop clipping: a site farther than twice the cell's
// radius cannot cut it. A block or ring is given row by row, as slot
// ranges: the cells of a row along x are consecutive, so are their sites
// (a loop per cell, of about two sites, would end in a mispredicted branch).
// Written by hand: CGAL's incremental neighbour search (kd-tree, priority
// queue) costs several times more per neighbour than this, and the bound
// is all the clipping needs.
#ifndef CVT_VORONOI_SITEGRID3D_H
#define CVT_VORONOI_SITEGRID3D_H

#include "Voronoi/ConvexCellKernels.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <vector>

namespace cvt
{

class SiteGrid3D
{
public:
  /// Sorts `sites` (stacked x_0, y_0, z_0, x_1, ...) into the grid.
  void build(const Eigen::VectorXd& sites);

  /// The grid cell of a point (clamped to the grid).
  std::array<int, 3> cellOf(const Eigen::Vector3d& p) const;

  /// Calls visit(begin, end) for the slots k in [begin, end) (site
  /// slotSite(k) at slotPoint(k)) of every row of the cells within
  /// Chebyshev distance r of `cell`.
  template <typename Visit>
  void forEachInBlock(const std::array<int, 3>& cell, int r, Visit&& visit) const;

  /// Calls visit(begin, end) for the slots of every row of the cells at
  /// Chebyshev distance exactly r from `cell`. Returns false when the ring
  /// lies wholly outside the grid (no ring beyond it holds any site).
  template <typename Visit>
  bool forEachInRing(const std::array<int, 3>& cell, int r, Visit&& visit) const;

  /// A lower bound on |x_j - p| for every site j outside rings 0..r around
  /// `cell` (p must lie in `cell`); infinity when those rings cover the grid.
  double certifiedDistance(const Eigen::Vector3d& p, const std::array<int, 3>& cell, int r) const;

  /// The slots in blocks of 8^3 cells, cell by cell inside each block: an
  /// order for visiting the sites whose neighbourhoods stay in cache (row
  /// by row, the rings of the next site would span 9 planes of the grid).
  const std::vector<int>& slotOrder() const { return BlockOrder; }
  /// Slot k holds site slotSite(k) at slotPoint(k), cell by cell (read from
  /// the slots, a neighbour's position is near the others' in memory).
  int slotSite(int k) const { return Order[k]; }
  /// Bounds on the sites a block (forEachInBlock) or a ring
  /// (forEachInRing) of radius r holds: its cells times the most in a cell,
  /// and at most all sites. For sizing a scan's buffer.
  int mostInBlock(int r) const { return boundedCount(cube(2 * r + 1)); }
  int mostInRing(int r) const { return boundedCount(cube(2 * r + 1) - (r > 0 ? cube(2 * r - 1) : 0)); }
  Eigen::Vector3d slotPoint(int k) const { return Eigen::Vector3d(X[k], Y[k], Z[k]); }
  /// The slots' coordinates, four readable entries past the last.
  SitePoints slotPoints() const { return { X.data(), Y.data(), Z.data() }; }

private:
  Eigen::Vector3d Lower = Eigen::Vector3d::Zero();
  double Spacing = 1.0;
  std::array<int, 3> Size = { 1, 1, 1 };
  std::vector<int> CellStart; // sites of cell c: [CellStart[c], CellStart[c + 1]) of Order
  std::vector<int> Order, BlockOrder;
  std::vector<double> X, Y, Z; // (X[k], Y[k], Z[k]): the position of site Order[k]
  std::vector<int> SiteCell, NextSlot; // build()'s counting sort, kept to avoid allocations
  int MostInCell = 0;                  // the most sites in one cell

  static long long cube(long long k) { return k * k * k; }
  int boundedCount(long long cells) const
  {
    return static_cast<int>(std::min<long long>(cells * MostInCell, static_cast<long long>(Order.size())));
  }

  int index(int x, int y, int z) const { return (z * Size[1] + y) * Size[0] + x; }

  // The slots of the cells x0..x1 of row (y, z), inside the grid.
  template <typename Visit>
  void visitRow(int x0, int x1, int y, int z, Visit& visit) const
  {
    visit(CellStart[index(x0, y, z)], CellStart[index(x1, y, z) + 1]);
  }
};

template <typename Visit>
void SiteGrid3D::forEachInBlock(const std::array<int, 3>& cell, int r, Visit&& visit) const
{
  const int z0 = std::max(cell[2] - r, 0), z1 = std::min(cell[2] + r, Size[2] - 1);
  const int y0 = std::max(cell[1] - r, 0), y1 = std::min(cell[1] + r, Size[1] - 1);
  const int x0 = std::max(cell[0] - r, 0), x1 = std::min(cell[0] + r, Size[0] - 1);
  for (int z = z0; z <= z1; ++z)
  {
    for (int y = y0; y <= y1; ++y)
    {
      visitRow(x0, x1, y, z, visit);
    }
  }
}

template <typename Visit>
bool SiteGrid3D::forEachInRing(const std::array<int, 3>& cell, int r, Visit&& visit) const
{
  std::array<int, 3> lo, hi;
  bool inside = false;
  for (int k = 0; k < 3; ++k)
  {
    lo[k] = cell[k] - r;
    hi[k] = cell[k] + r;
    inside = inside || lo[k] >= 0 || hi[k] < Size[k];
  }
  if (!inside)
  {
    return false;
  }
  const int z0 = std::max(lo[2], 0), z1 = std::min(hi[2], Size[2] - 1);
  const int y0 = std::max(lo[1], 0), y1 = std::min(hi[1], Size[1] - 1);
  const int x0 = std::max(lo[0], 0), x1 = std::min(hi[0], Size[0] - 1);
  for (int z = z0; z <= z1; ++z)
  {
    const bool zFace = z == lo[2] || z == hi[2];
    for (int y = y0; y <= y1; ++y)
    {
      if (zFace || y == lo[1] || y == hi[1])
      {
        visitRow(x0, x1, y, z, visit); // a whole row of the ring's shell
      }
      else
      {
        if (lo[0] >= 0)
        {
          visitRow(lo[0], lo[0], y, z, visit);
        }
        if (hi[0] < Size[0] && r > 0)
        {
          visitRow(hi[0], hi[0], y, z, visit);
        }
      }
    }
  }
  return true;
}

} // namespace cvt

#endif
