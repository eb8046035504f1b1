// The cells' moments of the Voronoi diagram restricted to a convex
// polyhedron, without a Delaunay triangulation: each cell clipped out of
// the domain's box by the bisectors of its nearest neighbours.
//
// Cell i = box ∩ {x : (x_j - x_i) . x <= (|x_j|^2 - |x_i|^2) / 2 for all j}
// ∩ domain. The neighbours come nearest first from a grid (SiteGrid3D);
// clipping stops as soon as every site not yet used lies farther than
// twice the cell's radius max |v - x_i| (its bisector cannot reach the
// cell), which the grid certifies. Bisectors are tested four at a time
// against the cell in one pass over its vertices (one that misses it
// misses every smaller cell); those that hit clip it, in order. The
// domain's face planes within the cell's radius cut it as soon as the
// nearest sites have made it small. Each cell is independent of the
// others: computed
// in parallel (TBB), in the grid's spatial order, into per-site slots, so
// results do not depend on the number of threads. Coordinates are taken
// relative to the site, as the integrals are.
//
// This is the energy-and-gradient path of RestrictedVoronoi3D for convex
// domains: it costs the same whatever the sites did since the last call,
// where the Delaunay path must rebuild its triangulation whenever the
// combinatorics change (at every step of an optimisation from random
// sites, and often near convergence, where a CVT's near-co-spherical
// groups flip under tiny moves). The Hessian, the output polyhedra and
// non-convex domains keep the Delaunay path (exact CGAL predicates).
//
// Moments per cell (about x_i): constant rho in closed form over the cone
// from the site, by the faces' edge triangles (ConvexCell::coneMoments, a
// SIMD kernel; signed volumes: exact even for a site outside its cell),
// a density function by the degree-5 rule over the fan from the cell's
// vertex mean. The SIMD loops (ConvexCellKernels) give the same bits with
// AVX-512, AVX, SSE2 or plain C++: results do not depend on the processor. Rounding can make a cut inconsistent (ConvexCell::clip
// fails): compute() then reports failure and the caller takes the Delaunay
// path for that evaluation.
#ifndef CVT_VORONOI_CLIPPEDVORONOI3D_H
#define CVT_VORONOI_CLIPPEDVORONOI3D_H

#include "Density/Density.h"
#include "Domain/PolyhedronDomain.h"

#include <Eigen/Core>

#include <memory>

namespace cvt
{

class ClippedVoronoi3D
{
public:
  /// `domain` must be convex; rho constant or a function.
  ClippedVoronoi3D(const PolyhedronDomain& domain, const Density& density);
  ~ClippedVoronoi3D();

  /// Masses m_i, first moments \int rho (x - x_i) (stacked) and energies
  /// \int rho |x - x_i|^2 of every cell. Throws InvalidSitesError for
  /// coincident sites. Returns false (outputs unusable) when a cell's
  /// clipping failed in rounding.
  bool compute(const Eigen::VectorXd& sites, Eigen::VectorXd& masses,
    Eigen::VectorXd& firstMoments, Eigen::VectorXd& energies);

  struct Statistics
  {
    long long Evaluations = 0; ///< compute() calls
    long long Failures = 0;    ///< compute() calls that failed
    long long Clips = 0;       ///< in the last compute(): planes (bisectors, faces) that cut a cell
    long long Tests = 0;       ///< in the last compute(): bisectors tested
    /// In the last compute(): cells whose faces' neighbours (a hash of them)
    /// differ from those of the compute() before (all, if the number of
    /// sites changed): how far the Delaunay triangulation has moved.
    long long ChangedCells = 0;
  };
  const Statistics& statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> Internals;
};

} // namespace cvt

#endif
