#include "Voronoi/SiteNeighborhoods.h"

#include "Common/Errors.h"

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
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
[[noreturn]] void throwCoincident(int i, int j, const Eigen::Vector3d& p)
{
  std::ostringstream msg;
  msg << "sites " << std::min(i, j) << " and " << std::max(i, j) << " coincide at (" << p.transpose()
      << ")";
  throw InvalidSitesError(msg.str());
}

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
  PointCloud, 3, std::uint32_t>;

} // namespace

SiteNeighborhoods::SiteNeighborhoods() = default;
SiteNeighborhoods::~SiteNeighborhoods() = default;

bool SiteNeighborhoods::built(Eigen::Index n) const
{
  return static_cast<Eigen::Index>(Current.size()) == n && !Offsets.empty();
}

void SiteNeighborhoods::query(const std::vector<Eigen::Vector3d>& x, const std::vector<int>& sites,
  const std::vector<double>& radius2, int minimum, std::vector<std::vector<Entry>>& lists,
  std::vector<double>& radius) const
{
  const int n = static_cast<int>(x.size());
  const PointCloud cloud{ x };
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const int k = std::min(n, minimum + 1); // + 1: the site itself
  const int count = static_cast<int>(sites.size());
  lists.assign(static_cast<std::size_t>(count), {});
  radius.assign(static_cast<std::size_t>(count), 0.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, count, 64), [&](const tbb::blocked_range<int>& r) {
    std::vector<std::uint32_t> indices(static_cast<std::size_t>(k));
    std::vector<double> distances(static_cast<std::size_t>(k));
    std::vector<std::pair<std::uint32_t, double>> found;
    for (int m = r.begin(); m != r.end(); ++m)
    {
      const int i = sites[m];
      const double* q = x[i].data();
      std::vector<Entry>& list = lists[m];
      double r2 = radius2[i];
      found.clear();
      if (r2 > 0.0)
      {
        tree.radiusSearch(q, r2, found, nanoflann::SearchParams(32, 0.0f, false));
      }
      if (r2 > 0.0 && found.size() >= static_cast<std::size_t>(k))
      {
        // One radius search suffices when it finds enough sites.
        list.reserve(found.size());
        for (const auto& f : found)
        {
          list.emplace_back(f.second, static_cast<int>(f.first));
        }
      }
      else
      {
        // Too few within the radius: the k nearest, whose farthest sets it.
        const std::size_t got =
          tree.knnSearch(q, static_cast<std::size_t>(k), indices.data(), distances.data());
        for (std::size_t e = 0; e < got; ++e)
        {
          list.emplace_back(distances[e], static_cast<int>(indices[e]));
        }
        r2 = got > 0 ? distances[got - 1] : 0.0;
      }
      // Drop the site itself (another site at distance 0 is a coincidence,
      // reported by store()).
      const auto self = std::find_if(list.begin(), list.end(), [i](const Entry& e) { return e.second == i; });
      if (self != list.end())
      {
        list.erase(self);
      }
      std::sort(list.begin(), list.end());
      radius[m] = std::sqrt(r2);
    }
  });
}

// The lists of every site as the flat arrays.
void SiteNeighborhoods::store(const std::vector<std::vector<Entry>>& lists)
{
  const int n = static_cast<int>(lists.size());
  std::vector<int> offsets(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i)
  {
    offsets[i + 1] = offsets[i] + static_cast<int>(lists[i].size());
  }
  std::vector<int> sites(static_cast<std::size_t>(offsets[n]));
  std::vector<double> distances(sites.size());
  for (int i = 0; i < n; ++i)
  {
    int e = offsets[i];
    for (const Entry& entry : lists[i])
    {
      distances[e] = entry.first;
      sites[e++] = entry.second;
    }
  }
  Offsets.swap(offsets);
  Sites.swap(sites);
  Distances2.swap(distances);
}

void SiteNeighborhoods::refreshOffsets(int i)
{
  for (int e = begin(i); e < end(i); ++e)
  {
    Offsets3[e] = Current[Sites[e]] - Current[i];
  }
}

void SiteNeighborhoods::refreshGuarantees(int i)
{
  const int n = static_cast<int>(Current.size());
  if (end(i) - begin(i) == n - 1)
  {
    Guaranteed2[i] = std::numeric_limits<double>::infinity(); // lists everyone
    return;
  }
  const double g = BuildRadius[i] - (Current[i] - BuildPositions[i]).norm() - (Drift - BuildDrift[i]);
  Guaranteed2[i] = g > 0.0 ? g * g : 0.0;
}

void SiteNeighborhoods::build(
  const std::vector<Eigen::Vector3d>& x, const std::vector<double>& radius2, int minimum)
{
  const int n = static_cast<int>(x.size());
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  std::vector<std::vector<Entry>> lists;
  std::vector<double> radius;
  query(x, all, radius2, minimum, lists, radius);
  for (int i = 0; i < n; ++i)
  {
    if (!lists[i].empty() && lists[i].front().first == 0.0)
    {
      throwCoincident(i, lists[i].front().second, x[i]);
    }
  }
  store(lists);
  Current = x;
  Offsets3.resize(Sites.size());
  for (int i = 0; i < n; ++i)
  {
    refreshOffsets(i);
  }
  BuildPositions = x;
  BuildRadius = radius;
  Drift = 0.0;
  BuildDrift.assign(static_cast<std::size_t>(n), 0.0);
  Guaranteed2.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
  {
    refreshGuarantees(i);
  }
  ListsBuilt += n;
}

void SiteNeighborhoods::rebuild(const std::vector<Eigen::Vector3d>& x, const std::vector<int>& sites,
  const std::vector<double>& radius2, int minimum)
{
  if (sites.empty())
  {
    return;
  }
  const int n = static_cast<int>(x.size());
  std::vector<std::vector<Entry>> fresh;
  std::vector<double> radius;
  query(x, sites, radius2, minimum, fresh, radius);
  // Splice the new lists into the flat arrays.
  std::vector<int> slot(static_cast<std::size_t>(n), -1);
  for (std::size_t m = 0; m < sites.size(); ++m)
  {
    const int i = sites[m];
    if (!fresh[m].empty() && fresh[m].front().first == 0.0)
    {
      throwCoincident(i, fresh[m].front().second, x[i]);
    }
    slot[i] = static_cast<int>(m);
    BuildPositions[i] = x[i];
    BuildRadius[i] = radius[m];
    BuildDrift[i] = Drift;
  }
  std::vector<int> offsets(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i)
  {
    offsets[i + 1] = offsets[i] + (slot[i] >= 0 ? static_cast<int>(fresh[slot[i]].size()) : end(i) - begin(i));
  }
  std::vector<int> flatSites(static_cast<std::size_t>(offsets[n]));
  std::vector<double> flatDistances(flatSites.size());
  for (int i = 0; i < n; ++i)
  {
    int e = offsets[i];
    if (slot[i] >= 0)
    {
      for (const Entry& entry : fresh[slot[i]])
      {
        flatDistances[e] = entry.first;
        flatSites[e++] = entry.second;
      }
    }
    else
    {
      std::copy(Sites.begin() + begin(i), Sites.begin() + end(i), flatSites.begin() + e);
      std::copy(Distances2.begin() + begin(i), Distances2.begin() + end(i), flatDistances.begin() + e);
    }
  }
  std::vector<Eigen::Vector3d> flatOffsets(flatSites.size());
  for (int i = 0; i < n; ++i)
  {
    if (slot[i] < 0)
    {
      std::copy(Offsets3.begin() + begin(i), Offsets3.begin() + end(i), flatOffsets.begin() + offsets[i]);
    }
  }
  Offsets.swap(offsets);
  Sites.swap(flatSites);
  Distances2.swap(flatDistances);
  Offsets3.swap(flatOffsets);
  for (int i : sites)
  {
    refreshOffsets(i);
  }
  for (int i : sites)
  {
    refreshGuarantees(i);
  }
  ListsBuilt += static_cast<long long>(sites.size());
}

void SiteNeighborhoods::update(const std::vector<Eigen::Vector3d>& x)
{
  const int n = static_cast<int>(x.size());
  double largest = 0.0;
  for (int i = 0; i < n; ++i)
  {
    largest = std::max(largest, (x[i] - Current[i]).norm());
  }
  Drift += largest;
  Current = x;
  std::vector<char> coincident(static_cast<std::size_t>(n), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i)
    {
      refreshGuarantees(i);
      // Re-sort by the current distances: insertion sort, as the order
      // changes little between evaluations.
      for (int e = begin(i); e < end(i); ++e)
      {
        Offsets3[e] = x[Sites[e]] - x[i];
        Distances2[e] = Offsets3[e].squaredNorm();
      }
      for (int e = begin(i) + 1; e < end(i); ++e)
      {
        const double d = Distances2[e];
        const int s = Sites[e];
        const Eigen::Vector3d o = Offsets3[e];
        int f = e;
        while (f > begin(i) && (Distances2[f - 1] > d || (Distances2[f - 1] == d && Sites[f - 1] > s)))
        {
          Distances2[f] = Distances2[f - 1];
          Sites[f] = Sites[f - 1];
          Offsets3[f] = Offsets3[f - 1];
          --f;
        }
        Distances2[f] = d;
        Sites[f] = s;
        Offsets3[f] = o;
      }
      coincident[i] = end(i) > begin(i) && Distances2[begin(i)] == 0.0;
    }
  });
  for (int i = 0; i < n; ++i)
  {
    if (coincident[i])
    {
      throwCoincident(i, Sites[begin(i)], x[i]);
    }
  }
}

} // namespace cvt
