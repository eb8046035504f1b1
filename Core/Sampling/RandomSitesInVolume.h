// Initial sites in a polyhedral domain: random samples distributed by the
// density, and checks of user-given sites.
#ifndef CVT_SAMPLING_RANDOMSITESINVOLUME_H
#define CVT_SAMPLING_RANDOMSITESINVOLUME_H

#include "Density/Density.h"
#include "Domain/PolyhedronDomain.h"

#include <cstdint>

namespace cvt
{

/// `count` distinct random sites in the domain with probability density
/// proportional to rho, from `seed` (the same seed gives the same sites).
/// A tetrahedron of the domain is drawn by its mass, then a uniform point
/// in it is accepted with probability rho(x) / rho_max(tet): exact for
/// constant and piecewise-linear rho (rho_max = largest vertex value); for a
/// Function density rho_max is the largest value at the tetrahedron's
/// vertices and quadrature points, which is exact unless rho peaks strictly
/// inside a tetrahedron. Returned stacked as (x_0, y_0, z_0, x_1, ...).
/// Throws InvalidSitesError when count < 1 or count > MaximumNumberOfSites.
Eigen::VectorXd randomSitesInVolume(
  const PolyhedronDomain& domain, const Density& density, long long count, std::uint64_t seed);

/// Throws InvalidSitesError naming the first problem: a length that is not
/// a multiple of 3, no sites, a non-finite coordinate, a site outside the
/// domain, or two sites at the same point.
void checkSitesInVolume(const PolyhedronDomain& domain, const Eigen::VectorXd& sites);

} // namespace cvt

#endif
