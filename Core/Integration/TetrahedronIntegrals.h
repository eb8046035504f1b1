// Integrals of rho, rho (x - p) and rho |x - p|^2 over a tetrahedron.
//
// These are the three quantities a 3D Voronoi cell needs: mass m, first
// moment (centroid c = p + M1 / m) and the energy about the site p (paper
// eq. 1). They are accumulated tetrahedron by tetrahedron into CellMoments,
// with all coordinates relative to p so that nothing cancels when a small
// cell lies far from the origin.
//
// Closed forms (u_k = v_k - p, s = sum_k u_k, V the volume, lambda_k the
// barycentric coordinates; \int lambda^alpha = V 3! alpha! / (3 + |alpha|)!):
//  constant rho:  \int u = V s / 4,   \int |u|^2 = V (sum |u_k|^2 + |s|^2) / 20
//  linear rho = sum_k r_k lambda_k:
//    \int rho     = V sum_k r_k / 4
//    \int rho u   = V sum_k r_k (u_k + s) / 20
//    \int rho |u|^2 = V sum_k r_k (|s|^2 + Q + 2 s.u_k + 2 |u_k|^2) / 120,
//                    Q = sum_l |u_l|^2
// A Function density uses the 14-point degree-5 rule (Walkington; exact for
// polynomials of degree <= 5), optionally on 8^s sub-tetrahedra (each
// tetrahedron split at its edge midpoints into 4 corner tetrahedra and an
// octahedron cut along one diagonal into 4).
#ifndef CVT_INTEGRATION_TETRAHEDRONINTEGRALS_H
#define CVT_INTEGRATION_TETRAHEDRONINTEGRALS_H

#include "Density/Density.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cvt
{

/// Running sums over the tetrahedra of a cell, relative to a reference
/// point p (the site): Mass = \int rho, FirstMoment = \int rho (x - p),
/// SecondMoment = \int rho |x - p|^2.
struct CellMoments
{
  double Mass = 0.0;
  Eigen::Vector3d FirstMoment = Eigen::Vector3d::Zero();
  double SecondMoment = 0.0;

  void clear()
  {
    Mass = 0.0;
    FirstMoment.setZero();
    SecondMoment = 0.0;
  }

  CellMoments& operator+=(const CellMoments& other)
  {
    Mass += other.Mass;
    FirstMoment += other.FirstMoment;
    SecondMoment += other.SecondMoment;
    return *this;
  }
};

/// Signed volume of (a, b, c, d): positive when d is on the side of the
/// plane (a, b, c) where (b - a) x (c - a) points.
inline double tetrahedronVolume(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, const Eigen::Vector3d& d)
{
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

/// Adds the integrals of a constant rho over the tetrahedron whose vertices
/// relative to p are u0..u3 and whose (non-negative) volume is `volume`.
inline void addConstantDensityTetrahedron(const Eigen::Vector3d& u0, const Eigen::Vector3d& u1,
  const Eigen::Vector3d& u2, const Eigen::Vector3d& u3, double volume, double rho,
  CellMoments& moments)
{
  const Eigen::Vector3d s = u0 + u1 + u2 + u3;
  const double q = u0.squaredNorm() + u1.squaredNorm() + u2.squaredNorm() + u3.squaredNorm();
  const double m = rho * volume;
  moments.Mass += m;
  moments.FirstMoment += (0.25 * m) * s;
  moments.SecondMoment += (m / 20.0) * (q + s.squaredNorm());
}

/// Adds the integrals of the linear rho with values r[k] at the vertices
/// (relative to p) u[k] of a tetrahedron of non-negative volume `volume`.
inline void addLinearDensityTetrahedron(const Eigen::Vector3d* u, const double* r, double volume,
  CellMoments& moments)
{
  const Eigen::Vector3d s = u[0] + u[1] + u[2] + u[3];
  const double ss = s.squaredNorm();
  double q = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    q += u[k].squaredNorm();
  }
  double mass = 0.0, second = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k)
  {
    mass += r[k];
    first += r[k] * (u[k] + s);
    second += r[k] * (ss + q + 2.0 * s.dot(u[k]) + 2.0 * u[k].squaredNorm());
  }
  moments.Mass += volume * mass / 4.0;
  moments.FirstMoment += (volume / 20.0) * first;
  moments.SecondMoment += (volume / 120.0) * second;
}

/// The 14-point degree-5 tetrahedron rule: barycentric coordinates and
/// weights (fractions of the volume, summing to 1).
struct TetrahedronQuadrature
{
  static constexpr int NumberOfPoints = 14;
  static constexpr double A1 = 0.0927352503108912, C1 = 1.0 - 3.0 * A1;
  static constexpr double A2 = 0.3108859192633006, C2 = 1.0 - 3.0 * A2;
  static constexpr double B = 0.0455037041256496, H = 0.5 - B;
  static constexpr double W1 = 0.07349304311636196, W2 = 0.11268792571801585,
                          W3 = 0.04254602077708147;
  static constexpr double Barycentric[NumberOfPoints][4] = { { C1, A1, A1, A1 },
    { A1, C1, A1, A1 }, { A1, A1, C1, A1 }, { A1, A1, A1, C1 }, { C2, A2, A2, A2 },
    { A2, C2, A2, A2 }, { A2, A2, C2, A2 }, { A2, A2, A2, C2 }, { B, B, H, H }, { B, H, B, H },
    { B, H, H, B }, { H, B, B, H }, { H, B, H, B }, { H, H, B, B } };
  static constexpr double Weights[NumberOfPoints] = { W1, W1, W1, W1, W2, W2, W2, W2, W3, W3,
    W3, W3, W3, W3 };
};

/// Adds the integrals of a Function density over the tetrahedron with
/// absolute vertices v[0..3] (any orientation), about the point p, with the
/// degree-5 rule on 8^subdivisions sub-tetrahedra.
void addFunctionDensityTetrahedron(const Eigen::Vector3d* v, const Eigen::Vector3d& p,
  const Density& density, int subdivisions, CellMoments& moments);

/// \int_T f for a callable f over the tetrahedron v[0..3] by the same rule
/// (used by tests and samplers).
double integrateOverTetrahedron(const Eigen::Vector3d* v, const Density::Callable& f,
  int subdivisions = 0);

/// Integrals of any Density (constant, linear with `vertexValues` at v, or
/// Function) over the tetrahedron v[0..3] about p. `vertexValues` is only
/// read for PiecewiseLinear densities.
void addDensityTetrahedron(const Eigen::Vector3d* v, const double* vertexValues,
  const Eigen::Vector3d& p, const Density& density, CellMoments& moments);

} // namespace cvt

#endif
