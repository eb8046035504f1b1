#include "Voronoi/SiteNeighborhoods.h"

#include "Common/Errors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace cvt
{
namespace
{
// The sites binned in a uniform grid of buckets (a counting sort, O(n)):
// the radius and nearest-k queries of the list builds. Hand-written rather
// than a kd-tree (nanoflann, used before): a rebuild renews only a few
// lists, and the kd-tree's build, serial and O(n log n), cost more than
// all their queries; the binning is a tenth of it, and a query on sites
// that sample a surface evenly reads few buckets. Bucket coordinates are
// clamped to the grid, so points outside its box are found too.
class SiteGrid
{
public:
  // Bins `x` in buckets of about `size` (grown while there would be more
  // than about 4 per site). The storage is kept from one binning to the
  // next: a rebuild bins every site, and allocating the arrays each time
  // was a tenth of the serial work of a bunny remesh.
  void bin(const std::vector<Eigen::Vector3d>& x, double size)
  {
    const int n = static_cast<int>(x.size());
    Eigen::Vector3d low = x.front(), high = x.front();
    for (const Eigen::Vector3d& p : x)
    {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    Origin = low;
    const Eigen::Vector3d extent = high - low;
    const double budget = 4.0 * n + 64.0;
    double h = size > 0.0 && std::isfinite(size) ? size : extent.maxCoeff() / std::cbrt(budget);
    h = std::max({ h, extent.maxCoeff() / budget, std::numeric_limits<double>::min() });
    for (;;)
    {
      double buckets = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        buckets *= std::floor(extent[a] / h) + 1.0;
      }
      if (buckets <= budget)
      {
        break;
      }
      h *= 1.25;
    }
    Size = h;
    InverseSize = 1.0 / h;
    for (int a = 0; a < 3; ++a)
    {
      Dims[a] = static_cast<int>(std::floor(extent[a] / h)) + 1;
    }
    const std::size_t buckets = static_cast<std::size_t>(Dims[0]) * Dims[1] * Dims[2];
    Start.assign(buckets + 1, 0);
    Home.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
    {
      Home[i] = index(coordinate(x[i], 0), coordinate(x[i], 1), coordinate(x[i], 2));
      ++Start[Home[i] + 1];
    }
    std::partial_sum(Start.begin(), Start.end(), Start.begin());
    Members.resize(static_cast<std::size_t>(n));
    Positions.resize(static_cast<std::size_t>(n));
    Fill.assign(Start.begin(), Start.end() - 1);
    for (int i = 0; i < n; ++i)
    {
      const int e = Fill[Home[i]]++;
      Positions[e] = x[i];
      Members[e] = i;
    }
  }

  // Appends (|q - x_j|^2, j) for every site j with |q - x_j|^2 < r2, or
  // for every site when `all`. The squared distance is summed in the
  // order x, y, z, as a kd-tree's L2 metric does.
  void within(const Eigen::Vector3d& q, double r2, bool all, std::vector<std::pair<double, int>>& out) const
  {
    const double r = std::sqrt(r2);
    std::array<int, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = all ? 0 : coordinate(q[a] - r, a);
      hi[a] = all ? Dims[a] - 1 : coordinate(q[a] + r, a);
    }
    for (int c = lo[2]; c <= hi[2]; ++c)
    {
      for (int b = lo[1]; b <= hi[1]; ++b)
      {
        const std::size_t row = index(0, b, c);
        for (int e = Start[row + lo[0]]; e < Start[row + hi[0] + 1]; ++e)
        {
          const Eigen::Vector3d& p = Positions[e];
          const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
          const double d2 = dx * dx + dy * dy + dz * dz;
          if (all || d2 < r2)
          {
            out.emplace_back(d2, Members[e]);
          }
        }
      }
    }
  }

  // Whether the box of the ball (q, r) covers the whole grid.
  bool covers(const Eigen::Vector3d& q, double r) const
  {
    for (int a = 0; a < 3; ++a)
    {
      if (coordinate(q[a] - r, a) > 0 || coordinate(q[a] + r, a) < Dims[a] - 1)
      {
        return false;
      }
    }
    return true;
  }

  double bucketSize() const { return Size; }

private:
  int coordinate(const Eigen::Vector3d& p, int a) const { return coordinate(p[a], a); }
  // floor((v - origin) / size) clamped to the grid. By the inverse size:
  // a division and a libm floor per call were a fifth of the queries'
  // work. Any monotone map of v serves, if sites and query boxes use the
  // same one: a site within the box of a ball is binned inside it.
  int coordinate(double v, int a) const
  {
    const double c = (v - Origin[a]) * InverseSize;
    return c < 1.0 ? 0 : (c >= Dims[a] - 1 ? Dims[a] - 1 : static_cast<int>(c));
  }
  std::size_t index(int a, int b, int c) const
  {
    return (static_cast<std::size_t>(c) * Dims[1] + b) * Dims[0] + a;
  }

  Eigen::Vector3d Origin;
  double Size = 1.0, InverseSize = 1.0;
  std::array<int, 3> Dims{ { 1, 1, 1 } };
  std::vector<int> Start, Members; // bucket b holds Members[Start[b] .. Start[b + 1])
  std::vector<std::size_t> Home;   // per site: its bucket (binning only)
  std::vector<int> Fill;           // binning only
  // The members' positions in the same order: a query reads them in a row
  // instead of one cache line per site.
  std::vector<Eigen::Vector3d> Positions;
};

[[noreturn]] void throwCoincident(int i, int j, const Eigen::Vector3d& p, const std::vector<int>& names)
{
  if (!names.empty())
  {
    i = names[i];
    j = names[j];
  }
  std::ostringstream msg;
  msg << "sites " << std::min(i, j) << " and " << std::max(i, j) << " coincide at (" << p.transpose()
      << ")";
  throw InvalidSitesError(msg.str());
}

} // namespace

// Working storage kept from one list renewal to the next: a renewal
// (about one evaluation in one of a bunny remesh renews ~1000 of 5000
// lists) allocated and freed each list and the flat arrays, serial work
// that cost as much as a tenth of the renewal.
struct SiteNeighborhoods::Workspace
{
  SiteGrid Grid;
  // The lists query() made: list m (of sites[m]) is Chunks[m / ChunkSize]
  // [Begin[m], Begin[m] + Size[m]), its radius Radius[m]. A chunk of sites
  // is one unit of parallel work and owns its entries.
  static constexpr int ChunkSize = 64;
  std::vector<std::vector<Entry>> Chunks;
  std::vector<int> Begin, Size;
  std::vector<double> Radius;
  const Entry* list(int m) const { return Chunks[m / ChunkSize].data() + Begin[m]; }
  // rebuild(): per site its place among the renewed or -1 (all -1 between
  // calls), the hints, and the flat arrays being filled.
  std::vector<int> Slot;
  std::vector<double> Hint2;
  std::vector<int> Offsets, Sites;
  std::vector<double> Distances2;
  std::vector<char> Coincident; // update()
  std::vector<Eigen::Vector3d> Previous; // update(): the positions before
};

SiteNeighborhoods::SiteNeighborhoods()
  : Work(std::make_unique<Workspace>())
{
}
SiteNeighborhoods::~SiteNeighborhoods() = default;

bool SiteNeighborhoods::built(Eigen::Index n) const
{
  return static_cast<Eigen::Index>(Current.size()) == n && !Offsets.empty();
}

void SiteNeighborhoods::query(const std::vector<Eigen::Vector3d>& x, const std::vector<int>& sites,
  const std::vector<double>& radius2, const std::vector<double>& hint2, int minimum)
{
  const int n = static_cast<int>(x.size());
  const int k = std::min(n, minimum + 1); // + 1: the site itself
  const int count = static_cast<int>(sites.size());
  // Buckets of the median radius asked for: a query reads about 27.
  std::vector<double> radii;
  radii.reserve(sites.size());
  for (int i : sites)
  {
    if (radius2[i] > 0.0)
    {
      radii.push_back(radius2[i]);
    }
  }
  double size = 0.0;
  if (!radii.empty())
  {
    const auto median = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2);
    std::nth_element(radii.begin(), median, radii.end());
    size = std::sqrt(*median);
  }
  Workspace& w = *Work;
  w.Grid.bin(x, size);
  const SiteGrid& grid = w.Grid;
  const int chunks = (count + Workspace::ChunkSize - 1) / Workspace::ChunkSize;
  if (w.Chunks.size() < static_cast<std::size_t>(chunks))
  {
    w.Chunks.resize(static_cast<std::size_t>(chunks));
  }
  w.Begin.resize(static_cast<std::size_t>(count));
  w.Size.resize(static_cast<std::size_t>(count));
  w.Radius.resize(static_cast<std::size_t>(count));
  const auto byDistance = [](const Entry& a, const Entry& b) { return a < b; };
  tbb::parallel_for(tbb::blocked_range<int>(0, chunks), [&](const tbb::blocked_range<int>& r) {
    std::vector<Entry> found; // reused by the range's queries
    found.reserve(128);
    for (int c = r.begin(); c != r.end(); ++c)
    {
      std::vector<Entry>& out = w.Chunks[c];
      out.clear();
      const int last = std::min(count, (c + 1) * Workspace::ChunkSize);
      for (int m = c * Workspace::ChunkSize; m < last; ++m)
      {
        const int i = sites[m];
        found.clear();
        double r2 = radius2[i];
        // One scan of the larger of the radius asked for and the hint (the
        // reach of the site's last list, which the k nearest may need): the
        // sites within r2 are among those found, and so are the k nearest if
        // k were found. The list is the same as from scanning r2 first.
        // (A hint far beyond the radius, from a list grown for a larger
        // cell, would only cost a larger scan.)
        const double scan2 = r2 > 0.0 ? std::max(r2, std::min(hint2.empty() ? 0.0 : hint2[i], 4.0 * r2)) : 0.0;
        if (scan2 > 0.0)
        {
          grid.within(x[i], scan2, false, found);
        }
        const auto inside = std::partition(
          found.begin(), found.end(), [r2](const Entry& e) { return e.first < r2; });
        const std::size_t first = out.size();
        if (r2 > 0.0 && inside - found.begin() >= k)
        {
          std::sort(found.begin(), inside, byDistance);
          out.insert(out.end(), found.begin(), inside);
        }
        else
        {
          // Too few within the radius: the k nearest, whose farthest sets
          // it. They lie within any radius that holds k sites; the first
          // guess scales the radius by the density of the sites found.
          if (found.size() < static_cast<std::size_t>(k))
          {
            const double within = static_cast<double>(std::max<std::ptrdiff_t>(inside - found.begin(), 1));
            double reach = r2 > 0.0 ? std::sqrt(r2) * std::max(1.25, 1.1 * std::sqrt((k + 1.0) / within))
                                    : grid.bucketSize();
            reach = std::max(reach, std::sqrt(scan2));
            for (;;)
            {
              found.clear();
              const bool all = grid.covers(x[i], reach);
              grid.within(x[i], reach * reach, all, found);
              if (found.size() >= static_cast<std::size_t>(k))
              {
                break;
              }
              reach *= 2.0;
            }
          }
          std::nth_element(found.begin(), found.begin() + (k - 1), found.end(), byDistance);
          std::sort(found.begin(), found.begin() + k, byDistance);
          out.insert(out.end(), found.begin(), found.begin() + k);
          r2 = k > 0 ? out.back().first : 0.0;
        }
        // Drop the site itself (another site at distance 0 is a coincidence,
        // reported by the caller); the rest stays sorted.
        const auto self = std::find_if(
          out.begin() + static_cast<std::ptrdiff_t>(first), out.end(), [i](const Entry& e) { return e.second == i; });
        if (self != out.end())
        {
          out.erase(self);
        }
        w.Begin[m] = static_cast<int>(first);
        w.Size[m] = static_cast<int>(out.size() - first);
        w.Radius[m] = std::sqrt(r2);
      }
    }
  });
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
  query(x, all, radius2, {}, minimum);
  const Workspace& w = *Work;
  for (int i = 0; i < n; ++i)
  {
    if (w.Size[i] > 0 && w.list(i)->first == 0.0)
    {
      throwCoincident(i, w.list(i)->second, x[i], Names);
    }
  }
  Offsets.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i)
  {
    Offsets[i + 1] = Offsets[i] + w.Size[i];
  }
  Sites.resize(static_cast<std::size_t>(Offsets[n]));
  Distances2.resize(Sites.size());
  for (int i = 0; i < n; ++i)
  {
    const Entry* list = w.list(i);
    for (int e = Offsets[i], m = 0; m < w.Size[i]; ++e, ++m)
    {
      Distances2[e] = list[m].first;
      Sites[e] = list[m].second;
    }
  }
  Current = x;
  BuildPositions = x;
  BuildRadius = w.Radius;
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
  Workspace& w = *Work;
  // The k nearest usually lie about where they did: their last reach
  // spares a second scan (query reads the hints of `sites` only).
  w.Hint2.resize(static_cast<std::size_t>(n));
  for (int i : sites)
  {
    w.Hint2[i] = BuildRadius[i] * BuildRadius[i];
  }
  query(x, sites, radius2, w.Hint2, minimum);
  for (std::size_t m = 0; m < sites.size(); ++m)
  {
    if (w.Size[m] > 0 && w.list(static_cast<int>(m))->first == 0.0)
    {
      throwCoincident(sites[m], w.list(static_cast<int>(m))->second, x[sites[m]], Names);
    }
  }
  // Splice the new lists into the flat arrays (filled in the spare ones,
  // then swapped in).
  if (w.Slot.size() != static_cast<std::size_t>(n))
  {
    w.Slot.assign(static_cast<std::size_t>(n), -1);
  }
  std::vector<int>& slot = w.Slot;
  for (std::size_t m = 0; m < sites.size(); ++m)
  {
    const int i = sites[m];
    slot[i] = static_cast<int>(m);
    BuildPositions[i] = x[i];
    BuildRadius[i] = w.Radius[m];
    BuildDrift[i] = Drift;
  }
  std::vector<int>& offsets = w.Offsets;
  offsets.resize(static_cast<std::size_t>(n) + 1);
  offsets[0] = 0;
  for (int i = 0; i < n; ++i)
  {
    offsets[i + 1] = offsets[i] + (slot[i] >= 0 ? w.Size[slot[i]] : end(i) - begin(i));
  }
  std::vector<int>& flatSites = w.Sites;
  std::vector<double>& flatDistances = w.Distances2;
  flatSites.resize(static_cast<std::size_t>(offsets[n]));
  flatDistances.resize(flatSites.size());
  // The copy of every list (most unchanged) in parallel: serial, it was
  // 2% of a bunny remesh on one thread, all of it on the main thread.
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 512), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i)
    {
      int e = offsets[i];
      if (slot[i] >= 0)
      {
        const Entry* list = w.list(slot[i]);
        for (int m = 0; m < w.Size[slot[i]]; ++m)
        {
          flatDistances[e] = list[m].first;
          flatSites[e++] = list[m].second;
        }
      }
      else
      {
        std::copy(Sites.begin() + begin(i), Sites.begin() + end(i), flatSites.begin() + e);
        std::copy(Distances2.begin() + begin(i), Distances2.begin() + end(i), flatDistances.begin() + e);
      }
    }
  });
  Offsets.swap(offsets);
  Sites.swap(flatSites);
  Distances2.swap(flatDistances);
  for (int i : sites)
  {
    slot[i] = -1;
    refreshGuarantees(i);
  }
  ListsBuilt += static_cast<long long>(sites.size());
}

void SiteNeighborhoods::update(const std::vector<Eigen::Vector3d>& x)
{
  const int n = static_cast<int>(x.size());
  // The largest move, by the squared norms (sqrt is monotone and exactly
  // rounded: the same value as the largest norm).
  double largest2 = 0.0;
  for (int i = 0; i < n; ++i)
  {
    largest2 = std::max(largest2, (x[i] - Current[i]).squaredNorm());
  }
  const double drift = Drift;
  Drift += std::sqrt(largest2);
  Work->Previous.swap(Current);
  Current = x;
  if (resort())
  {
    return;
  }
  // Two listed sites coincide: back to the lists of the previous positions
  // (sorting them again restores the order, which depends only on the
  // positions), so that the caller may go on from there. A trial step the
  // optimizer rejects this way must not cost a fresh start of the lists.
  int i = 0;
  while (!Work->Coincident[i])
  {
    ++i;
  }
  const int j = Sites[begin(i)];
  const Eigen::Vector3d at = x[i];
  Current.swap(Work->Previous);
  Drift = drift;
  resort();
  throwCoincident(i, j, at, Names);
}

bool SiteNeighborhoods::resort()
{
  const int n = static_cast<int>(Current.size());
  const std::vector<Eigen::Vector3d>& x = Current;
  std::vector<char>& coincident = Work->Coincident;
  coincident.resize(static_cast<std::size_t>(n));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i)
    {
      refreshGuarantees(i);
      // Re-sort by the current distances: insertion sort, as the order
      // changes little between evaluations.
      const Eigen::Vector3d& xi = x[i];
      for (int e = begin(i); e < end(i); ++e)
      {
        Distances2[e] = (x[Sites[e]] - xi).squaredNorm();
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
  return std::find(coincident.begin(), coincident.end(), 1) == coincident.end();
}

} // namespace cvt
