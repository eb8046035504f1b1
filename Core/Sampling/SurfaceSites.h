// Initial sites on a triangle surface (paper §6): random by area x rho,
// the mesh vertices themselves (paper §6.3), or user points projected.
//
// On a surface with boundary, some sites are constrained to the boundary
// loops (a site on a loop moves along it), so that the dual triangle mesh
// keeps the boundary and holes stay holes. Their number per loop follows
// the spacing a CVT has in the interior: with h(x) the distance between
// neighbouring sites of a hexagonal CVT, n sites cover an area A with
// cells of (sqrt 3 / 2) h^2, and h scales as rho^(-1/4) (cell size in a
// 2D CVT goes as rho^(-1/(d+2))); a loop of length L gets about
// \int_L ds / h sites (at least 3, so that a hole stays a hole), spaced
// evenly in that measure.
#ifndef CVT_SAMPLING_SURFACESITES_H
#define CVT_SAMPLING_SURFACESITES_H

#include "Density/Density.h"
#include "Domain/SurfaceDomain.h"

#include <cstdint>
#include <vector>

namespace cvt
{

/// Sites on a surface and their constraints.
struct SurfaceSites
{
  Eigen::VectorXd Positions; ///< stacked (x_0, y_0, z_0, x_1, ...)
  /// Per site: the boundary loop it is constrained to, or -1 (free on the surface).
  std::vector<int> Loops;

  Eigen::Index size() const { return Positions.size() / 3; }
};

/// `count` distinct sites: on an open surface first the boundary sites
/// (evenly spaced as described above, from a random offset), then the
/// others drawn with probability proportional to area x rho: a triangle by
/// its mass, a uniform point in it accepted with probability rho(x) /
/// rho_max(triangle) (exact for constant and piecewise-linear rho). The same
/// seed gives the same sites. Throws InvalidSitesError when count < 1,
/// count exceeds MaximumNumberOfSurfaceSites, or count leaves no site for the
/// interior after 3 per boundary loop.
SurfaceSites randomSurfaceSites(
  const SurfaceDomain& domain, const Density& density, long long count, std::uint64_t seed);

/// The mesh vertices as sites; vertices on a boundary loop are constrained to it.
SurfaceSites vertexSurfaceSites(const SurfaceDomain& domain);

/// User points (stacked x, y, z), each moved to its nearest surface point;
/// a point whose nearest surface point is on a boundary loop is constrained
/// to that loop. Throws InvalidSitesError for non-finite or mis-sized input
/// and for points that coincide after projection.
SurfaceSites projectedSurfaceSites(const SurfaceDomain& domain, const Eigen::VectorXd& points);

/// Largest number of sites the samplers accept (memory and sanity bound).
constexpr long long MaximumNumberOfSurfaceSites = 50000000;

/// Throws InvalidSitesError naming the first problem: sizes that do not
/// match, no sites, a non-finite coordinate, a loop index out of range, or
/// two sites at the same point.
void checkSurfaceSites(const SurfaceDomain& domain, const SurfaceSites& sites);

} // namespace cvt

#endif
