#include "Voronoi/SiteGrid3D.h"

#include <algorithm>
#include <cmath>

namespace cvt
{

void SiteGrid3D::build(const Eigen::VectorXd& sites)
{
  const int n = static_cast<int>(sites.size() / 3);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int i = 0; i < n; ++i)
  {
    lo = lo.cwiseMin(sites.segment<3>(3 * i));
    hi = hi.cwiseMax(sites.segment<3>(3 * i));
  }
  if (n == 0)
  {
    lo.setZero();
    hi.setZero();
  }
  // About two sites per cell (measured: fewer cells to visit pay for more
  // sites to scan, 1% to 2% fewer instructions than one per cell); flat
  // or thin site sets get fewer cells along their thin sides, never more
  // cells than 2n + 8 in all.
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-12 * std::max(1.0, (hi - lo).maxCoeff()));
  Spacing = std::cbrt(2.0 * extent.prod() / std::max(n, 1));
  const auto cells = [&](double h)
  {
    double total = 1.0;
    for (int k = 0; k < 3; ++k)
    {
      total *= std::max(1.0, std::ceil(extent[k] / h));
    }
    return total;
  };
  while (cells(Spacing) > 2.0 * n + 8.0)
  {
    Spacing *= 1.25;
  }
  for (int k = 0; k < 3; ++k)
  {
    Size[k] = static_cast<int>(std::max(1.0, std::ceil(extent[k] / Spacing)));
  }
  Lower = lo;

  const int total = Size[0] * Size[1] * Size[2];
  CellStart.assign(static_cast<std::size_t>(total) + 1, 0);
  std::vector<int>& cellOfSite = SiteCell;
  cellOfSite.resize(n);
  for (int i = 0; i < n; ++i)
  {
    const std::array<int, 3> c = cellOf(sites.segment<3>(3 * i));
    cellOfSite[i] = index(c[0], c[1], c[2]);
    ++CellStart[cellOfSite[i] + 1];
  }
  MostInCell = 0;
  for (int c = 0; c < total; ++c)
  {
    MostInCell = std::max(MostInCell, CellStart[c + 1]);
    CellStart[c + 1] += CellStart[c];
  }
  Order.resize(n);
  // Four past the last, for the kernels' blocks of four.
  X.assign(n + 4, 0.0);
  Y.assign(n + 4, 0.0);
  Z.assign(n + 4, 0.0);
  std::vector<int>& next = NextSlot;
  next.assign(CellStart.begin(), CellStart.end() - 1);
  for (int i = 0; i < n; ++i)
  {
    const int k = next[cellOfSite[i]]++;
    Order[k] = i;
    X[k] = sites[3 * i];
    Y[k] = sites[3 * i + 1];
    Z[k] = sites[3 * i + 2];
  }
  constexpr int block = 8;
  BlockOrder.clear();
  BlockOrder.reserve(n);
  for (int bz = 0; bz < Size[2]; bz += block)
  {
    for (int by = 0; by < Size[1]; by += block)
    {
      for (int bx = 0; bx < Size[0]; bx += block)
      {
        for (int z = bz; z < std::min(bz + block, Size[2]); ++z)
        {
          for (int y = by; y < std::min(by + block, Size[1]); ++y)
          {
            for (int x = bx; x < std::min(bx + block, Size[0]); ++x)
            {
              const int c = index(x, y, z);
              for (int k = CellStart[c]; k < CellStart[c + 1]; ++k)
              {
                BlockOrder.push_back(k);
              }
            }
          }
        }
      }
    }
  }
}

std::array<int, 3> SiteGrid3D::cellOf(const Eigen::Vector3d& p) const
{
  std::array<int, 3> c;
  for (int k = 0; k < 3; ++k)
  {
    const double g = std::floor((p[k] - Lower[k]) / Spacing);
    c[k] = static_cast<int>(std::clamp(g, 0.0, static_cast<double>(Size[k] - 1)));
  }
  return c;
}

double SiteGrid3D::certifiedDistance(const Eigen::Vector3d& p, const std::array<int, 3>& cell,
  int r) const
{
  double d = INFINITY;
  for (int k = 0; k < 3; ++k)
  {
    if (cell[k] - r > 0)
    {
      d = std::min(d, p[k] - (Lower[k] + (cell[k] - r) * Spacing));
    }
    if (cell[k] + r < Size[k] - 1)
    {
      d = std::min(d, Lower[k] + (cell[k] + r + 1) * Spacing - p[k]);
    }
  }
  // Less a hair: the cell a site was sorted into was found in rounding.
  return std::max(d - 1e-9 * Spacing, 0.0);
}

} // namespace cvt
