// Initial sites: random samples distributed by the density, and checks of
// user-given sites.
#ifndef CVT_SAMPLING_RANDOMSITES_H
#define CVT_SAMPLING_RANDOMSITES_H

#include "Density/Density.h"
#include "Domain/PolygonDomain.h"

#include <cstdint>

namespace cvt
{

/// Largest number of sites the samplers accept (memory and sanity bound).
constexpr long long MaximumNumberOfSites = 50000000;

/// `count` distinct random sites in the domain with probability density
/// proportional to rho, from `seed` (the same seed gives the same sites).
/// Per-triangle sampling: a triangle of a refined domain triangulation is
/// drawn by its mass, then a point in it by rejection against the linear
/// interpolant of rho (exact for constant and piecewise-linear rho).
/// Returned stacked as (x_0, y_0, x_1, y_1, ...). Throws InvalidSitesError
/// when count < 1 or count > MaximumNumberOfSites.
Eigen::VectorXd randomSites(
  const PolygonDomain& domain, const Density& density, long long count, std::uint64_t seed);

/// Throws InvalidSitesError naming the first problem: a non-finite
/// coordinate, a site outside the domain, or two sites at the same point.
void checkSites(const PolygonDomain& domain, const Eigen::VectorXd& sites);

} // namespace cvt

#endif
