// Integrals of the CVT cell quantities over a triangle in 3D space.
//
// The surface counterpart of TriangleIntegrals.h (which works in plane
// coordinates): for a site s and a triangle T = (a, b, c) of area |T| lying
// on a mesh face, accumulate
//   mass    m = \int_T rho,
//   moment  M = \int_T rho x,
//   energy  E = \int_T rho |x - s|^2.
// The closed forms are the same barycentric monomial integrals
// \int_T l^k = 2|T| k! / (|k| + 2)!, which hold in any dimension; the area
// is passed in (signed by the face normal, so that a fan over a convex
// polygon sums exactly).
#ifndef CVT_INTEGRATION_SPACETRIANGLEINTEGRALS_H
#define CVT_INTEGRATION_SPACETRIANGLEINTEGRALS_H

#include "Density/Density.h"
#include "Integration/QuadratureRules.h"

#include <Eigen/Core>

namespace cvt
{

struct SpaceMoments
{
  double Mass = 0.0;
  Eigen::Vector3d Moment = Eigen::Vector3d::Zero();
  double Energy = 0.0;

  SpaceMoments& operator+=(const SpaceMoments& o)
  {
    Mass += o.Mass;
    Moment += o.Moment;
    Energy += o.Energy;
    return *this;
  }
};

/// rho constant: m = rho A, M = m (a+b+c)/3,
/// E = m/6 (|p|^2 + |q|^2 + |r|^2 + p.q + q.r + r.p), p = a - s, q = b - s, r = c - s.
inline void integrateSpaceTriangleConstant(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, double area, const Eigen::Vector3d& s, double rho, SpaceMoments& out)
{
  const Eigen::Vector3d p = a - s, q = b - s, r = c - s;
  const double m = rho * area;
  out.Mass += m;
  out.Moment += (m / 3.0) * (a + b + c);
  out.Energy += (m / 6.0) *
    (p.squaredNorm() + q.squaredNorm() + r.squaredNorm() + p.dot(q) + q.dot(r) + r.dot(p));
}

/// rho linear with vertex values (ra, rb, rc):
/// m = A/3 Σρ_k,  M = A/12 (Σ ρ_k v_k + Σρ Σv),
/// E = A/60 (Σρ (|P|^2 + Σ|p_k|^2) + 2 (Σ ρ_k p_k).P + 2 Σ ρ_k |p_k|^2), P = Σ p_k,
/// from \int l_k l_l l_m = A/60 (1 + δkl + δlm + δkm + 2 δklm).
inline void integrateSpaceTriangleLinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, double area, double ra, double rb, double rc,
  const Eigen::Vector3d& s, SpaceMoments& out)
{
  const double sumRho = ra + rb + rc;
  out.Mass += area * sumRho / 3.0;
  out.Moment += (area / 12.0) * (ra * a + rb * b + rc * c + sumRho * (a + b + c));
  const Eigen::Vector3d p = a - s, q = b - s, r = c - s;
  const Eigen::Vector3d sum = p + q + r;
  const Eigen::Vector3d weighted = ra * p + rb * q + rc * r;
  const double pp = p.squaredNorm(), qq = q.squaredNorm(), rr = r.squaredNorm();
  out.Energy += (area / 60.0) *
    (sumRho * (sum.squaredNorm() + pp + qq + rr) + 2.0 * weighted.dot(sum) +
      2.0 * (ra * pp + rb * qq + rc * rr));
}

/// rho a Density::Function: the degree-5 rule of QuadratureRules.h on the
/// 4^subdivisions() sub-triangles of T.
inline void integrateSpaceTriangleQuadrature(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, double area, const Eigen::Vector3d& s, const Density& density,
  int levels, SpaceMoments& out)
{
  if (levels == 0)
  {
    for (const TriangleQuadraturePoint& qp : triangleQuadrature7())
    {
      const Eigen::Vector3d x = qp.L0 * a + qp.L1 * b + qp.L2 * c;
      const double w = area * qp.Weight * density.evaluate(x);
      out.Mass += w;
      out.Moment += w * x;
      out.Energy += w * (x - s).squaredNorm();
    }
    return;
  }
  const Eigen::Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  const double quarter = 0.25 * area;
  integrateSpaceTriangleQuadrature(a, ab, ca, quarter, s, density, levels - 1, out);
  integrateSpaceTriangleQuadrature(ab, b, bc, quarter, s, density, levels - 1, out);
  integrateSpaceTriangleQuadrature(ca, bc, c, quarter, s, density, levels - 1, out);
  integrateSpaceTriangleQuadrature(ab, bc, ca, quarter, s, density, levels - 1, out);
}

} // namespace cvt

#endif
