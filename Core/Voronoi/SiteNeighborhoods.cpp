#include "Voronoi/SiteNeighborhoods.h"

#include "Common/Errors.h"

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cvt
{
namespace
{
// nanoflann's view of the sites.
struct PointCloud
{
  const std::vector<Eigen::Vector3d>& Points;
  std::size_t kdtree_get_point_count() const { return Points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return Points[i][static_cast<Eigen::Index>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const
  {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
  PointCloud, 3, std::uint32_t>;

using Entry = std::pair<double, int>; // (squared distance, site)
} // namespace

SiteNeighborhoods::SiteNeighborhoods() = default;
SiteNeighborhoods::~SiteNeighborhoods() = default;

bool SiteNeighborhoods::built(Eigen::Index n) const
{
  return static_cast<Eigen::Index>(BuildPositions.size()) == n && !Offsets.empty();
}

void SiteNeighborhoods::rebuild(
  const std::vector<Eigen::Vector3d>& x, const std::vector<double>& radius2, int minimum)
{
  const int n = static_cast<int>(x.size());
  const PointCloud cloud{ x };
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const int k = std::min(n, minimum + 1); // + 1: the site itself
  std::vector<std::vector<Entry>> lists(static_cast<std::size_t>(n));
  std::vector<double> radius(static_cast<std::size_t>(n));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 128), [&](const tbb::blocked_range<int>& r) {
    std::vector<std::uint32_t> indices(static_cast<std::size_t>(k));
    std::vector<double> distances(static_cast<std::size_t>(k));
    std::vector<std::pair<std::uint32_t, double>> found;
    for (int i = r.begin(); i != r.end(); ++i)
    {
      const double* q = x[i].data();
      const std::size_t got = tree.knnSearch(q, static_cast<std::size_t>(k), indices.data(), distances.data());
      double r2 = std::max(radius2[i], got > 0 ? distances[got - 1] : 0.0);
      std::vector<Entry>& list = lists[i];
      list.clear();
      if (r2 > (got > 0 ? distances[got - 1] : 0.0))
      {
        found.clear();
        tree.radiusSearch(q, r2, found, nanoflann::SearchParams(32, 0.0f, false));
        for (const auto& f : found)
        {
          list.emplace_back(f.second, static_cast<int>(f.first));
        }
      }
      else
      {
        for (std::size_t m = 0; m < got; ++m)
        {
          list.emplace_back(distances[m], static_cast<int>(indices[m]));
        }
      }
      // Drop the site itself (distance 0; another site at distance 0 is a
      // coincidence, reported below).
      const auto self = std::find_if(list.begin(), list.end(), [i](const Entry& e) { return e.second == i; });
      if (self != list.end())
      {
        list.erase(self);
      }
      std::sort(list.begin(), list.end());
      radius[i] = std::sqrt(r2);
    }
  });
  for (int i = 0; i < n; ++i)
  {
    if (!lists[i].empty() && lists[i].front().first == 0.0)
    {
      const int j = lists[i].front().second;
      std::ostringstream msg;
      msg << "sites " << std::min(i, j) << " and " << std::max(i, j) << " coincide at ("
          << x[i].transpose() << ")";
      throw InvalidSitesError(msg.str());
    }
  }
  Offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i)
  {
    Offsets[i + 1] = Offsets[i] + static_cast<int>(lists[i].size());
  }
  Sites.resize(static_cast<std::size_t>(Offsets[n]));
  Distances2.resize(Sites.size());
  for (int i = 0; i < n; ++i)
  {
    int e = Offsets[i];
    for (const Entry& entry : lists[i])
    {
      Distances2[e] = entry.first;
      Sites[e++] = entry.second;
    }
  }
  BuildPositions = x;
  BuildRadius = radius;
  Guaranteed2.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    Guaranteed2[i] = end(i) - begin(i) == n - 1 ? std::numeric_limits<double>::infinity()
                                                : radius[i] * radius[i];
  }
  ++Rebuilds;
}

void SiteNeighborhoods::update(const std::vector<Eigen::Vector3d>& x)
{
  const int n = static_cast<int>(x.size());
  std::vector<double> moved(static_cast<std::size_t>(n));
  double largest = 0.0;
  for (int i = 0; i < n; ++i)
  {
    moved[i] = (x[i] - BuildPositions[i]).norm();
    largest = std::max(largest, moved[i]);
  }
  std::vector<char> coincident(static_cast<std::size_t>(n), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i)
    {
      // A site not listed was farther than r_i from x_i at the build; both
      // have moved since, by at most moved[i] and largest.
      const bool all = end(i) - begin(i) == n - 1;
      const double g = BuildRadius[i] - moved[i] - largest;
      Guaranteed2[i] = all ? std::numeric_limits<double>::infinity() : (g > 0.0 ? g * g : 0.0);
      // Re-sort by the current distances: insertion sort, as the order
      // changes little between evaluations.
      for (int e = begin(i); e < end(i); ++e)
      {
        Distances2[e] = (x[Sites[e]] - x[i]).squaredNorm();
      }
      for (int e = begin(i) + 1; e < end(i); ++e)
      {
        const double d = Distances2[e];
        const int s = Sites[e];
        int f = e;
        while (f > begin(i) && (Distances2[f - 1] > d || (Distances2[f - 1] == d && Sites[f - 1] > s)))
        {
          Distances2[f] = Distances2[f - 1];
          Sites[f] = Sites[f - 1];
          --f;
        }
        Distances2[f] = d;
        Sites[f] = s;
      }
      coincident[i] = end(i) > begin(i) && Distances2[begin(i)] == 0.0;
    }
  });
  for (int i = 0; i < n; ++i)
  {
    if (coincident[i])
    {
      const int j = Sites[begin(i)];
      std::ostringstream msg;
      msg << "sites " << std::min(i, j) << " and " << std::max(i, j) << " coincide at ("
          << x[i].transpose() << ")";
      throw InvalidSitesError(msg.str());
    }
  }
}

} // namespace cvt
