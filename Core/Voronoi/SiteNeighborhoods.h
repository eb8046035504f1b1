// The sites near each site, kept across evaluations, with a guarantee.
//
// Clipping a restricted Voronoi cell needs the bisectors of the sites that
// can cut it: by the security-radius theorem (Lévy and Bonneel 2012; Ray et
// al. 2018), a polygon around x_i all of whose points are within R of x_i
// is cut by no site farther than 2R from x_i. So a list of every site
// within a guaranteed radius g_i >= 2R, in order of distance, clips the
// cell exactly, and no 3D Delaunay triangulation is needed. That matters
// for sites on a surface: their Delaunay tetrahedra are mostly slivers
// that flip at the smallest move, so a kept-and-repaired triangulation is
// rebuilt almost every evaluation, at a cost several times that of the
// whole restricted diagram (see BENCHMARKS.md).
//
// Lists are Verlet lists: built from radii r_i (radius queries on a
// uniform grid of buckets over the sites), they stay valid while the sites
// move. With M the sum over updates of the largest move of any site, a
// site j not listed by i when i's list was built (when M was M_i) is now
// at least r_i - |x_i - x_i(built)| - (M - M_i) away: that is the guaranteed radius g_i. update() re-sorts the lists
// by the current distances and recomputes g_i; rebuild() makes new lists
// for the sites the caller names (the others keep theirs), with the radii
// it asks for (the restricted diagram asks for 2R of its cells plus a
// skin). Ties in distance are ordered by site index: the lists, hence the
// clipping order, depend only on the current sites. Only the sites and
// their squared distances are stored per entry (x_j - x_i is recomputed
// where needed: storing it made update() twice as costly).
#ifndef CVT_VORONOI_SITENEIGHBORHOODS_H
#define CVT_VORONOI_SITENEIGHBORHOODS_H

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace cvt
{

class SiteNeighborhoods
{
public:
  SiteNeighborhoods();
  ~SiteNeighborhoods();
  SiteNeighborhoods(const SiteNeighborhoods&) = delete;
  SiteNeighborhoods& operator=(const SiteNeighborhoods&) = delete;

  /// Whether lists exist for `n` sites.
  bool built(Eigen::Index n) const;

  /// New lists for every site of `x`: site i lists every other site
  /// within sqrt(radius2[i]) of it, and at least its `minimum` nearest.
  /// Throws InvalidSitesError for coincident sites.
  void build(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& radius2, int minimum);

  /// New lists for `sites` only (radius2 per site of the whole set, read
  /// for those), at the positions of the last build() or update().
  void rebuild(const std::vector<Eigen::Vector3d>& x, const std::vector<int>& sites,
    const std::vector<double>& radius2, int minimum);

  /// The sites moved to `x` (same number): re-sorts each list by distance
  /// and updates the guaranteed radii. Throws InvalidSitesError when two
  /// listed sites coincide, and then leaves the lists as they were (at the
  /// positions of the last build() or update()).
  void update(const std::vector<Eigen::Vector3d>& x);

  /// The positions of the last build() or update().
  const std::vector<Eigen::Vector3d>& positions() const { return Current; }

  /// List of site i: entries [begin(i), end(i)).
  int begin(Eigen::Index i) const { return Offsets[i]; }
  int end(Eigen::Index i) const { return Offsets[i + 1]; }
  int site(int e) const { return Sites[e]; }
  /// Squared current distance of entry e from its list's site.
  double distance2(int e) const { return Distances2[e]; }
  /// All entries' sites and squared distances, indexed by entry.
  const int* sites() const { return Sites.data(); }
  const double* distances2() const { return Distances2.data(); }
  /// g_i^2: every site within g_i of x_i is listed (infinite when the list
  /// holds every other site).
  double guaranteed2(Eigen::Index i) const { return Guaranteed2[i]; }

  /// The index an error message gives site i: names[i] (none: i).
  void setSiteNames(std::vector<int> names) { Names = std::move(names); }

  /// Lists built so far (by build() and rebuild(), all sites counted).
  long long listsBuilt() const { return ListsBuilt; }

private:
  using Entry = std::pair<double, int>; // (squared distance, site)
  struct Workspace;
  // New lists for `sites` into the workspace.
  void query(const std::vector<Eigen::Vector3d>& x, const std::vector<int>& sites,
    const std::vector<double>& radius2, const std::vector<double>& hint2, int minimum);
  void refreshGuarantees(int site);
  // Re-sorts every list by the distances at Current and refreshes the
  // guarantees; false when two listed sites coincide.
  bool resort();

  std::unique_ptr<Workspace> Work;

  std::vector<int> Offsets, Sites;
  std::vector<double> Distances2, Guaranteed2;
  // Per site: the radius, position and M of its list's build.
  std::vector<double> BuildRadius, BuildDrift;
  std::vector<Eigen::Vector3d> BuildPositions, Current;
  double Drift = 0.0; // M: sum over updates of the largest move
  std::vector<int> Names;
  long long ListsBuilt = 0;
};

} // namespace cvt

#endif
