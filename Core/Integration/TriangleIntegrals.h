// Integrals of the CVT cell quantities over a triangle.
//
// For a site s and a triangle T = (a, b, c) these accumulate
//   mass    m = \int_T rho,
//   moment  M = \int_T rho x,
//   energy  E = \int_T rho |x - s|^2,
// the three quantities F, grad F and the centroids are made of.
// Constant and linear rho are integrated in closed form with the barycentric
// monomial formula \int_T l^k = 2|T| k! / (|k| + 2)!, so the result is exact
// to rounding; a density function uses the degree-5 rule of
// QuadratureRules.h on T (or on its 4^s sub-triangles). Areas are signed:
// clockwise triangles subtract, which the exact fan decomposition of a
// polygon relies on.
#ifndef CVT_INTEGRATION_TRIANGLEINTEGRALS_H
#define CVT_INTEGRATION_TRIANGLEINTEGRALS_H

#include "Density/Density.h"
#include "Integration/QuadratureRules.h"

#include <Eigen/Core>

namespace cvt
{

struct CellMoments2D
{
  double Mass = 0.0;
  Eigen::Vector2d Moment = Eigen::Vector2d::Zero();
  double Energy = 0.0;

  CellMoments2D& operator+=(const CellMoments2D& o)
  {
    Mass += o.Mass;
    Moment += o.Moment;
    Energy += o.Energy;
    return *this;
  }
};

inline double signedTriangleArea(
  const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c)
{
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

/// rho constant: m = rho A, M = rho A (a+b+c)/3,
/// E = rho A/6 (|p|^2 + |q|^2 + |r|^2 + p.q + q.r + r.p) with p = a - s, ...
inline void integrateTriangleConstant(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
  const Eigen::Vector2d& c, const Eigen::Vector2d& s, double rho, CellMoments2D& out)
{
  const double area = signedTriangleArea(a, b, c);
  const Eigen::Vector2d p = a - s, q = b - s, r = c - s;
  const double m = rho * area;
  out.Mass += m;
  out.Moment += (m / 3.0) * (a + b + c);
  out.Energy += (m / 6.0) * (p.squaredNorm() + q.squaredNorm() + r.squaredNorm() + p.dot(q) +
                              q.dot(r) + r.dot(p));
}

/// rho linear with vertex values (ra, rb, rc):
/// m = A/3 Σρ_k,  M = A/12 (Σ ρ_k v_k + Σρ Σv),
/// E = A/60 (Σρ (|P|^2 + Σ|p_k|^2) + 2 (Σ ρ_k p_k).P + 2 Σ ρ_k |p_k|^2), P = Σ p_k,
/// from \int l_k l_l l_m = A/60 (1 + δkl + δlm + δkm + 2 δklm).
inline void integrateTriangleLinear(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
  const Eigen::Vector2d& c, double ra, double rb, double rc, const Eigen::Vector2d& s,
  CellMoments2D& out)
{
  const double area = signedTriangleArea(a, b, c);
  const double sumRho = ra + rb + rc;
  out.Mass += area * sumRho / 3.0;
  out.Moment += (area / 12.0) * (ra * a + rb * b + rc * c + sumRho * (a + b + c));
  const Eigen::Vector2d p = a - s, q = b - s, r = c - s;
  const Eigen::Vector2d sum = p + q + r;
  const Eigen::Vector2d weighted = ra * p + rb * q + rc * r;
  const double pp = p.squaredNorm(), qq = q.squaredNorm(), rr = r.squaredNorm();
  out.Energy += (area / 60.0) *
    (sumRho * (sum.squaredNorm() + pp + qq + rr) + 2.0 * weighted.dot(sum) +
      2.0 * (ra * pp + rb * qq + rc * rr));
}

namespace detail
{
// Degree-5 rule on one triangle; density maps a planar point to rho(x, y, 0).
inline void integrateTriangleRule(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
  const Eigen::Vector2d& c, const Eigen::Vector2d& s, const Density& density,
  CellMoments2D& out)
{
  const double area = signedTriangleArea(a, b, c);
  for (const TriangleQuadraturePoint& qp : triangleQuadrature7())
  {
    const Eigen::Vector2d x = qp.L0 * a + qp.L1 * b + qp.L2 * c;
    const double w = area * qp.Weight * density.evaluate(Eigen::Vector3d(x.x(), x.y(), 0.0));
    out.Mass += w;
    out.Moment += w * x;
    out.Energy += w * (x - s).squaredNorm();
  }
}

inline void integrateTriangleSubdivided(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
  const Eigen::Vector2d& c, const Eigen::Vector2d& s, const Density& density, int levels,
  CellMoments2D& out)
{
  if (levels == 0)
  {
    integrateTriangleRule(a, b, c, s, density, out);
    return;
  }
  const Eigen::Vector2d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  integrateTriangleSubdivided(a, ab, ca, s, density, levels - 1, out);
  integrateTriangleSubdivided(ab, b, bc, s, density, levels - 1, out);
  integrateTriangleSubdivided(ca, bc, c, s, density, levels - 1, out);
  integrateTriangleSubdivided(ab, bc, ca, s, density, levels - 1, out);
}
} // namespace detail

/// rho a Density::Function: degree-5 quadrature on the 4^subdivisions()
/// sub-triangles of T.
inline void integrateTriangleQuadrature(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
  const Eigen::Vector2d& c, const Eigen::Vector2d& s, const Density& density,
  CellMoments2D& out)
{
  detail::integrateTriangleSubdivided(a, b, c, s, density, density.subdivisions(), out);
}

} // namespace cvt

#endif
