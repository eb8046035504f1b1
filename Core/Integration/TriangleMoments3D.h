// Moments of rho over a triangle in space, up to the second tensor moment:
// the facet integrals of the 3D Hessian (paper §4.3; for a Voronoi face
// between x_i and x_j, \int rho (x_i - x)(x_j - x)^T).
//
// With u = x - p and the triangle's vertices u_k relative to p, s = sum u_k,
// area A, and \int lambda^alpha = 2A alpha! / (2 + |alpha|)!:
//  constant rho:  \int u = A s / 3,  \int u u^T = A (sum u_k u_k^T + s s^T) / 12
//  linear rho = sum r_k lambda_k:
//    \int rho = A sum r_k / 3,   \int rho u = A sum r_k (u_k + s) / 12
//    \int rho u u^T = A sum_k r_k (s s^T + Q + s u_k^T + u_k s^T + 2 u_k u_k^T) / 60,
//                     Q = sum_l u_l u_l^T
// A Function density uses the 7-point degree-5 rule (Radon,
// QuadratureRules.h), on 4^s
// sub-triangles (midpoint subdivision).
#ifndef CVT_INTEGRATION_TRIANGLEMOMENTS3D_H
#define CVT_INTEGRATION_TRIANGLEMOMENTS3D_H

#include "Density/Density.h"
#include "Integration/QuadratureRules.h"

#include <Eigen/Core>
#include <Eigen/Geometry>


namespace cvt
{

/// \int rho, \int rho u, \int rho u u^T over triangles, u = x - p.
struct TriangleMoments3D
{
  double Mass = 0.0;
  Eigen::Vector3d FirstMoment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d SecondMoment = Eigen::Matrix3d::Zero();

  void clear()
  {
    Mass = 0.0;
    FirstMoment.setZero();
    SecondMoment.setZero();
  }
};

inline void addConstantDensityTriangle(const Eigen::Vector3d& u0, const Eigen::Vector3d& u1,
  const Eigen::Vector3d& u2, double rho, TriangleMoments3D& m)
{
  const double area = 0.5 * (u1 - u0).cross(u2 - u0).norm();
  const Eigen::Vector3d s = u0 + u1 + u2;
  const double w = rho * area;
  m.Mass += w;
  m.FirstMoment += (w / 3.0) * s;
  m.SecondMoment +=
    (w / 12.0) * (u0 * u0.transpose() + u1 * u1.transpose() + u2 * u2.transpose() + s * s.transpose());
}

inline void addLinearDensityTriangle(const Eigen::Vector3d* u, const double* r, TriangleMoments3D& m)
{
  const double area = 0.5 * (u[1] - u[0]).cross(u[2] - u[0]).norm();
  const Eigen::Vector3d s = u[0] + u[1] + u[2];
  const Eigen::Matrix3d q =
    u[0] * u[0].transpose() + u[1] * u[1].transpose() + u[2] * u[2].transpose();
  const Eigen::Matrix3d base = s * s.transpose() + q;
  double mass = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k)
  {
    mass += r[k];
    first += r[k] * (u[k] + s);
    second += r[k] *
      (base + s * u[k].transpose() + u[k] * s.transpose() + 2.0 * u[k] * u[k].transpose());
  }
  m.Mass += area * mass / 3.0;
  m.FirstMoment += (area / 12.0) * first;
  m.SecondMoment += (area / 60.0) * second;
}

/// A Function density over the triangle with absolute vertices v[0..2],
/// moments about p.
inline void addFunctionDensityTriangle(const Eigen::Vector3d* v, const Eigen::Vector3d& p,
  const Density& density, int subdivisions, TriangleMoments3D& m)
{
  if (subdivisions > 0)
  {
    const Eigen::Vector3d ab = 0.5 * (v[0] + v[1]), bc = 0.5 * (v[1] + v[2]),
                          ca = 0.5 * (v[2] + v[0]);
    const Eigen::Vector3d children[4][3] = { { v[0], ab, ca }, { ab, v[1], bc }, { ca, bc, v[2] },
      { ab, bc, ca } };
    for (const auto& child : children)
    {
      addFunctionDensityTriangle(child, p, density, subdivisions - 1, m);
    }
    return;
  }
  const double area = 0.5 * (v[1] - v[0]).cross(v[2] - v[0]).norm();
  if (area == 0.0)
  {
    return;
  }
  for (const TriangleQuadraturePoint& q : triangleQuadrature7())
  {
    const Eigen::Vector3d x = q.L0 * v[0] + q.L1 * v[1] + q.L2 * v[2];
    const double w = q.Weight * area * density.evaluate(x);
    const Eigen::Vector3d u = x - p;
    m.Mass += w;
    m.FirstMoment += w * u;
    m.SecondMoment += w * (u * u.transpose());
  }
}

} // namespace cvt

#endif
