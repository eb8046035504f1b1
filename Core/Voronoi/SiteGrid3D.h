// A uniform grid of the sites, for visiting a site's neighbours nearest
// first: the neighbour search of ClippedVoronoi3D.
//
// Cubic grid cells over the sites' bounding box hold about two sites each
// (counting sort: the sites' indices and positions stored cell by cell).
// Around a query site's cell, the cells within Chebyshev distance K come in
// levels of growing lower bound on their distance to any point of the
// query's cell (h |max(|o| - 1, 0)| for offset o: a ball-shaped order), then
// the rings of cells at Chebyshev distance K + 1, K + 2, ... After each
// level or ring, every site not yet seen lies at least the level's or
// ring's bound away. That bound is what lets a Voronoi cell stop clipping:
// a site farther than twice the cell's radius cannot cut it. Written by
// hand: CGAL's incremental neighbour search (kd-tree, priority queue)
// costs several times more per neighbour than this, and the bound is all
// the clipping needs.
#ifndef CVT_VORONOI_SITEGRID3D_H
#define CVT_VORONOI_SITEGRID3D_H

#include <Eigen/Core>

#include <array>
#include <limits>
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

  /// The levels of cells near a query's cell (see above).
  int numberOfLevels() const { return static_cast<int>(LevelBegin.size()) - 1; }

  /// Calls visit(k) for every slot k (site slotSite(k) at slotPoint(k)) in
  /// the cells of `level` around `cell`.
  template <typename Visit>
  void forEachInLevel(const std::array<int, 3>& cell, int level, Visit&& visit) const;

  /// A lower bound on |x_j - p| for every site j outside levels 0..level
  /// (p in the query's cell).
  double levelBound(int level) const
  {
    // Less a hair: the cell a site was sorted into was found in rounding.
    return LevelBoundInCells[level] * Spacing * (1.0 - 1e-9);
  }

  /// The first ring beyond the levels (their Chebyshev reach plus one).
  static constexpr int FirstRingAfterLevels = 5;

  /// Calls visit(k) for every slot k in the cells at Chebyshev
  /// distance exactly r from `cell`. Returns false when the ring lies wholly
  /// outside the grid (no ring beyond it holds any site).
  template <typename Visit>
  bool forEachInRing(const std::array<int, 3>& cell, int r, Visit&& visit) const;

  /// A lower bound on |x_j - p| for every site j outside rings 0..r around
  /// `cell` (p must lie in `cell`); infinity when those rings cover the grid.
  double certifiedDistance(const Eigen::Vector3d& p, const std::array<int, 3>& cell, int r) const;

  /// The sites in blocks of 8^3 cells, cell by cell inside each block: an
  /// order for visiting them whose neighbourhoods stay in cache (row by row,
  /// the rings of the next site would span 9 planes of the whole grid).
  const std::vector<int>& siteOrder() const { return BlockOrder; }
  /// Slot k holds site slotSite(k) at slotPoint(k), cell by cell (read from
  /// the slots, a neighbour's position is near the others' in memory).
  int slotSite(int k) const { return Order[k]; }
  const Eigen::Vector3d& slotPoint(int k) const { return Points[k]; }

private:
  Eigen::Vector3d Lower = Eigen::Vector3d::Zero();
  double Spacing = 1.0;
  std::array<int, 3> Size = { 1, 1, 1 };
  // Empty cells around the grid, as many as the levels reach (or none, if
  // they would outnumber the grid's cells by far, as for a line of sites):
  // then every level's cells are visited by flat index steps, without a
  // bounds check (most cells of a small grid are near its boundary).
  int Pad = 0;
  std::array<int, 3> Stored = { 1, 1, 1 }; // Size + 2 Pad
  std::vector<int> CellStart; // sites of cell c: [CellStart[c], CellStart[c + 1]) of Order
  std::vector<int> Order, BlockOrder;
  std::vector<Eigen::Vector3d> Points; // Points[k]: the position of site Order[k]
  // The offsets within Chebyshev distance FirstRingAfterLevels - 1, level
  // by level (level l: [LevelBegin[l], LevelBegin[l + 1])), and the bounds.
  std::vector<std::array<int, 3>> Offsets;
  std::vector<int> OffsetSteps; // the offsets as steps of the flat cell index
  std::vector<int> LevelBegin;
  std::vector<double> LevelBoundInCells;
  std::vector<int> SiteCell, NextSlot; // build()'s counting sort, kept to avoid allocations

  void buildLevels();

  int index(int x, int y, int z) const
  {
    return ((z + Pad) * Stored[1] + y + Pad) * Stored[0] + x + Pad;
  }
};

template <typename Visit>
void SiteGrid3D::forEachInLevel(const std::array<int, 3>& cell, int level, Visit&& visit) const
{
  const int reach = FirstRingAfterLevels - 1 - Pad;
  if (cell[0] >= reach && cell[1] >= reach && cell[2] >= reach && cell[0] + reach < Size[0] &&
    cell[1] + reach < Size[1] && cell[2] + reach < Size[2])
  {
    // Every cell of every level inside the grid or its padding: by flat
    // index steps.
    const int home = index(cell[0], cell[1], cell[2]);
    for (int o = LevelBegin[level]; o < LevelBegin[level + 1]; ++o)
    {
      const int c = home + OffsetSteps[o];
      for (int k = CellStart[c]; k < CellStart[c + 1]; ++k)
      {
        visit(k);
      }
    }
    return;
  }
  for (int o = LevelBegin[level]; o < LevelBegin[level + 1]; ++o)
  {
    const int x = cell[0] + Offsets[o][0], y = cell[1] + Offsets[o][1], z = cell[2] + Offsets[o][2];
    if (x < 0 || y < 0 || z < 0 || x >= Size[0] || y >= Size[1] || z >= Size[2])
    {
      continue;
    }
    const int c = index(x, y, z);
    for (int k = CellStart[c]; k < CellStart[c + 1]; ++k)
    {
      visit(k);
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
  const auto visitCell = [&](int x, int y, int z)
  {
    const int c = index(x, y, z);
    for (int k = CellStart[c]; k < CellStart[c + 1]; ++k)
    {
      visit(k);
    }
  };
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
        for (int x = x0; x <= x1; ++x)
        {
          visitCell(x, y, z); // a whole row of the ring's shell
        }
      }
      else
      {
        if (lo[0] >= 0)
        {
          visitCell(lo[0], y, z);
        }
        if (hi[0] < Size[0] && r > 0)
        {
          visitCell(hi[0], y, z);
        }
      }
    }
  }
  return true;
}

} // namespace cvt

#endif
