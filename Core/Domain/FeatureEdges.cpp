#include "Domain/FeatureEdges.h"

#include "Common/Errors.h"

#include <cmath>
#include <string>

namespace cvt
{

double normalAngle(const SurfaceDomain& domain, int t, int k)
{
  const int u = domain.adjacency()[t][k];
  if (u < 0)
  {
    return 0.0;
  }
  const Eigen::Vector3d& a = domain.normals()[t];
  const Eigen::Vector3d& b = domain.normals()[u];
  // atan2 of |a x b| and a . b: accurate also for nearly flat edges, where
  // acos(a . b) loses half the digits.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::vector<std::array<int, 2>> featureEdges(const SurfaceDomain& domain, double featureAngle)
{
  if (!(featureAngle >= 0.0 && featureAngle <= M_PI))
  {
    throw InvalidArgumentError("the feature angle must be between 0 and 180 degrees (0: no "
                               "feature lines), got " +
      std::to_string(featureAngle * 180.0 / M_PI) + " degrees");
  }
  std::vector<std::array<int, 2>> edges;
  if (featureAngle == 0.0)
  {
    return edges;
  }
  const std::vector<std::array<int, 3>>& adjacency = domain.adjacency();
  for (int t = 0; t < static_cast<int>(adjacency.size()); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (adjacency[t][k] > t && normalAngle(domain, t, k) > featureAngle)
      {
        edges.push_back({ t, k });
      }
    }
  }
  return edges;
}

} // namespace cvt
