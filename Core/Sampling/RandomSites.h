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

/// `count` distinct random sites in the closed domain with probability
/// density proportional to rho, from `seed`: the same seed gives the same
/// sites bit for bit (cvt::RandomGenerator, one sequential stream).
///
/// A triangle is drawn by its mass (cumulative table, binary search), then a
/// point in it:
///  - Constant rho: uniformly (u, v uniform, s = sqrt(u),
///    x = (1-s) a + s (1-v) b + s v c). Exact.
///  - PiecewiseLinear rho (values at triangulationVertices()): rho on a
///    triangle is sum_i rho_i lambda_i, a mixture of the densities
///    proportional to the barycentric coordinates lambda_i with weights rho_i.
///    A corner i is drawn by rho_i, then a point with density ~ lambda_i,
///    for which 1 - lambda_i ~ Beta(2, 2) (the median of three uniforms).
///    Exact, no rejection.
///  - Function rho: the domain triangles are split 4-way (largest first)
///    until there are about 4 * count of them (at most 2^19), weighted by a
///    degree-5 quadrature of rho; a point is drawn uniformly in one and
///    accepted with probability rho(x) / M, M the largest rho seen at its
///    corners and quadrature points. Approximate: exact as the sub-triangles
///    shrink, biased where rho varies faster than they resolve.
/// A site that coincides with an earlier one is drawn again.
///
/// Returned stacked as (x_0, y_0, x_1, y_1, ...). Throws InvalidSitesError
/// when count < 1, count > MaximumNumberOfSites, or `count` distinct sites
/// cannot be drawn (a domain with too few representable points);
/// InvalidDensityError when rho is not positive and finite where evaluated,
/// or a piecewise-linear rho does not match the triangulation.
Eigen::VectorXd randomSites(
  const PolygonDomain& domain, const Density& density, long long count, std::uint64_t seed);

/// Throws InvalidSitesError naming the first problem, with the site index
/// and coordinates: an odd number of coordinates, no sites, a non-finite
/// coordinate, a site outside the closed domain, or two sites at the same
/// point. O(n log n).
void checkSites(const PolygonDomain& domain, const Eigen::VectorXd& sites);

} // namespace cvt

#endif
