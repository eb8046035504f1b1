// The checks every 3D diagram makes of its sites before using them: stacked
// (x, y, z) triples, all finite. Shared so that the Delaunay path and the
// clipping path (and whichever RestrictedVoronoi3D takes) name bad sites the
// same way.
#ifndef CVT_COMMON_SITECHECKS_H
#define CVT_COMMON_SITECHECKS_H

#include "Common/Errors.h"

#include <Eigen/Core>

#include <string>

namespace cvt
{

/// Throws InvalidSitesError unless `sites` is a non-empty list of finite
/// (x, y, z) triples.
inline void checkSpaceSites(const Eigen::VectorXd& sites)
{
  if (sites.size() % 3 != 0 || sites.size() == 0)
  {
    throw InvalidSitesError("site coordinates must come in (x, y, z) triples, got " +
      std::to_string(sites.size()) + " values");
  }
  for (Eigen::Index i = 0; i < sites.size() / 3; ++i)
  {
    if (!sites.segment<3>(3 * i).allFinite())
    {
      throw InvalidSitesError("site " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

} // namespace cvt

#endif
