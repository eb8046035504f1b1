// Oracles shared by the 3D tests: the total volume of a domain's
// tetrahedra, and the gradient of a restricted Voronoi diagram's energy
// against central differences.
#ifndef CVT_TESTING_VOLUMETESTCHECKS_H
#define CVT_TESTING_VOLUMETESTCHECKS_H

#include "Domain/PolyhedronDomain.h"
#include "Integration/TetrahedronIntegrals.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace cvt::testing
{

/// Sum of the domain's tetrahedron volumes; each must be positive.
inline double tetrahedraVolume(const PolyhedronDomain& d)
{
  double sum = 0.0;
  for (const auto& t : d.tetrahedra())
  {
    const auto& v = d.vertices();
    const double volume = tetrahedronVolume(v[t[0]], v[t[1]], v[t[2]], v[t[3]]);
    EXPECT_GT(volume, 0.0);
    sum += volume;
  }
  return sum;
}

inline double energyAt(RestrictedVoronoi3D& rvd, const Eigen::VectorXd& x)
{
  rvd.compute(x);
  return rvd.energy();
}

/// Relative error of the gradient at x against central differences of F
/// with step h.
inline double gradientError(RestrictedVoronoi3D& rvd, const Eigen::VectorXd& x, double h)
{
  rvd.compute(x);
  Eigen::VectorXd g;
  rvd.gradient(g);
  Eigen::VectorXd fd(x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    Eigen::VectorXd a = x, b = x;
    a[k] += h;
    b[k] -= h;
    fd[k] = (energyAt(rvd, a) - energyAt(rvd, b)) / (2.0 * h);
  }
  return (g - fd).norm() / g.norm();
}

} // namespace cvt::testing

#endif
