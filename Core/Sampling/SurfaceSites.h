// Initial sites on a triangle surface (paper §6): random by area x rho,
// the mesh vertices themselves (paper §6.3), or user points projected.
//
// Some sites are constrained to curves (Domain/ConstraintCurves.h; a site
// on a curve moves along it): to the boundary loops of an open surface, so
// that the dual triangle mesh keeps the boundary and holes stay holes, and
// to the feature lines, so that it keeps the creases. Their number per curve follows
// the spacing a CVT has in the interior: with h(x) the distance between
// neighbouring sites of a hexagonal CVT, n sites cover an area A with
// cells of (sqrt 3 / 2) h^2, and h scales as rho^(-1/4) (cell size in a
// 2D CVT goes as rho^(-1/(d+2))); a loop of length L gets about
// \int_L ds / h sites (at least 3, so that a hole stays a hole), spaced
// evenly in that measure. A boundary loop shorter than one spacing (that
// of all the non-fixed sites in the interior) gets none: a pinhole, or a
// speck of a component (marching-cubes output has many), that no remesh at
// that spacing can keep, and whose 3 sites, a third of a spacing apart or
// closer, the cells around pushed onto one corner (coincident sites: every
// optimizer step then failed).
//
// Corners of the surface — vertices where the mesh concentrates curvature:
// an angle defect |2 pi - (sum of the angles at the vertex)| (pi - sum on
// the boundary) of at least `cornerDefect` — can get a fixed site each, so
// that the remesh keeps spikes, cone points and boundary corners that a
// CVT would otherwise cut off (its sites sit at centroids, inside). The
// junctions and ends of feature lines get fixed sites too.
#ifndef CVT_SAMPLING_SURFACESITES_H
#define CVT_SAMPLING_SURFACESITES_H

#include "Density/Density.h"
#include "Domain/ConstraintCurves.h"
#include "Domain/SurfaceDomain.h"

#include <cstdint>
#include <vector>

namespace cvt
{

/// The constraint of a site: free on the surface, fixed (at a corner), or,
/// when >= 0, the constraint curve it moves along (ConstraintCurves: the
/// boundary loops first, then the feature lines).
constexpr int FreeSite = -1;
constexpr int FixedSite = -2;

/// Sites on a surface and their constraints.
struct SurfaceSites
{
  Eigen::VectorXd Positions; ///< stacked (x_0, y_0, z_0, x_1, ...)
  std::vector<int> Constraints; ///< per site: FreeSite, FixedSite or a curve index

  Eigen::Index size() const { return Positions.size() / 3; }
};

/// The corners of the surface: vertices whose angle defect is at least
/// `cornerDefect` radians (none when it is not finite and > 0).
std::vector<int> surfaceCorners(const SurfaceDomain& domain, double cornerDefect);

/// `count` distinct sites: first a fixed site at each fixed vertex of
/// `curves` (corners, feature line junctions and ends), then the curve sites
/// (evenly spaced as described above; on a closed curve from a random
/// offset and none within half a spacing of a fixed vertex), then the
/// others drawn with probability proportional to area x rho: a triangle by
/// its mass, a uniform point in it accepted with probability rho(x) /
/// rho_max(triangle) (exact for constant and piecewise-linear rho). The same
/// seed gives the same sites. Throws InvalidSitesError when count < 1,
/// count exceeds MaximumNumberOfSurfaceSites, or count leaves no site for the
/// interior after the fixed and curve sites.
SurfaceSites randomSurfaceSites(const SurfaceDomain& domain, const ConstraintCurves& curves,
  const Density& density, long long count, std::uint64_t seed);
/// The same with the boundary loops as the only curves and the corners of
/// `cornerDefect` (see surfaceCorners) as the fixed vertices.
SurfaceSites randomSurfaceSites(const SurfaceDomain& domain, const Density& density,
  long long count, std::uint64_t seed, double cornerDefect = 0.0);

/// The mesh vertices as sites; the fixed vertices of `curves` are fixed,
/// the others on a curve constrained to it.
SurfaceSites vertexSurfaceSites(const SurfaceDomain& domain, const ConstraintCurves& curves);
/// The same with the boundary loops and the corners of `cornerDefect`.
SurfaceSites vertexSurfaceSites(const SurfaceDomain& domain, double cornerDefect = 0.0);

/// User points (stacked x, y, z), each moved to its nearest surface point;
/// a point whose nearest surface point is on a curve is constrained to that
/// curve. Throws InvalidSitesError for non-finite or mis-sized input
/// and for points that coincide after projection.
SurfaceSites projectedSurfaceSites(
  const SurfaceDomain& domain, const ConstraintCurves& curves, const Eigen::VectorXd& points);
/// The same with the boundary loops as the only curves.
SurfaceSites projectedSurfaceSites(const SurfaceDomain& domain, const Eigen::VectorXd& points);

/// Largest number of sites the samplers accept (memory and sanity bound).
constexpr long long MaximumNumberOfSurfaceSites = 50000000;

/// Throws InvalidSitesError naming the first problem: sizes that do not
/// match, no sites, a non-finite coordinate, a constraint out of range (a
/// curve index must be below curves.size()), or two sites at the same point.
void checkSurfaceSites(const ConstraintCurves& curves, const SurfaceSites& sites);
/// The same with the boundary loops as the only curves.
void checkSurfaceSites(const SurfaceDomain& domain, const SurfaceSites& sites);

} // namespace cvt

#endif
