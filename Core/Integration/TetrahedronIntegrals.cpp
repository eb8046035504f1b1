#include "Integration/TetrahedronIntegrals.h"

#include <cmath>

namespace cvt
{
namespace
{

// Calls visit(w0..w3, volumeFraction) for the 8^levels sub-tetrahedra of
// v[0..3] (midpoint subdivision; each child has 1/8 of its parent's volume).
template <typename Visit>
void forEachSubTetrahedron(const Eigen::Vector3d* v, int levels, double fraction, Visit&& visit)
{
  if (levels <= 0)
  {
    visit(v, fraction);
    return;
  }
  const Eigen::Vector3d &a = v[0], &b = v[1], &c = v[2], &d = v[3];
  const Eigen::Vector3d ab = 0.5 * (a + b), ac = 0.5 * (a + c), ad = 0.5 * (a + d),
                        bc = 0.5 * (b + c), bd = 0.5 * (b + d), cd = 0.5 * (c + d);
  // Four corner tetrahedra, then the octahedron cut along the diagonal ac-bd
  // (its other vertices ab, bc, cd, ad form a cycle around that diagonal).
  const Eigen::Vector3d children[8][4] = { { a, ab, ac, ad }, { b, ab, bc, bd },
    { c, ac, bc, cd }, { d, ad, bd, cd }, { ac, bd, ab, bc }, { ac, bd, bc, cd },
    { ac, bd, cd, ad }, { ac, bd, ad, ab } };
  for (const auto& child : children)
  {
    forEachSubTetrahedron(child, levels - 1, fraction / 8.0, visit);
  }
}

} // namespace

void addFunctionDensityTetrahedron(const Eigen::Vector3d* v, const Eigen::Vector3d& p,
  const Density& density, int subdivisions, CellMoments& moments)
{
  const double volume = std::abs(tetrahedronVolume(v[0], v[1], v[2], v[3]));
  if (volume == 0.0)
  {
    return;
  }
  forEachSubTetrahedron(v, subdivisions, 1.0,
    [&](const Eigen::Vector3d* w, double fraction)
    {
      const double scale = volume * fraction;
      for (int q = 0; q < TetrahedronQuadrature::NumberOfPoints; ++q)
      {
        const double* l = TetrahedronQuadrature::Barycentric[q];
        const Eigen::Vector3d x = l[0] * w[0] + l[1] * w[1] + l[2] * w[2] + l[3] * w[3];
        const double rhoW = density.evaluate(x) * TetrahedronQuadrature::Weights[q] * scale;
        const Eigen::Vector3d u = x - p;
        moments.Mass += rhoW;
        moments.FirstMoment += rhoW * u;
        moments.SecondMoment += rhoW * u.squaredNorm();
      }
    });
}

double integrateOverTetrahedron(
  const Eigen::Vector3d* v, const Density::Callable& f, int subdivisions)
{
  const double volume = std::abs(tetrahedronVolume(v[0], v[1], v[2], v[3]));
  double sum = 0.0;
  forEachSubTetrahedron(v, subdivisions, 1.0,
    [&](const Eigen::Vector3d* w, double fraction)
    {
      double local = 0.0;
      for (int q = 0; q < TetrahedronQuadrature::NumberOfPoints; ++q)
      {
        const double* l = TetrahedronQuadrature::Barycentric[q];
        local += TetrahedronQuadrature::Weights[q] *
          f(l[0] * w[0] + l[1] * w[1] + l[2] * w[2] + l[3] * w[3]);
      }
      sum += local * fraction;
    });
  return sum * volume;
}

void addDensityTetrahedron(const Eigen::Vector3d* v, const double* vertexValues,
  const Eigen::Vector3d& p, const Density& density, CellMoments& moments)
{
  switch (density.kind())
  {
    case Density::Kind::Constant:
    {
      const double volume = std::abs(tetrahedronVolume(v[0], v[1], v[2], v[3]));
      addConstantDensityTetrahedron(
        v[0] - p, v[1] - p, v[2] - p, v[3] - p, volume, density.constantValue(), moments);
      return;
    }
    case Density::Kind::PiecewiseLinear:
    {
      const double volume = std::abs(tetrahedronVolume(v[0], v[1], v[2], v[3]));
      const Eigen::Vector3d u[4] = { v[0] - p, v[1] - p, v[2] - p, v[3] - p };
      addLinearDensityTetrahedron(u, vertexValues, volume, moments);
      return;
    }
    case Density::Kind::Function:
      addFunctionDensityTetrahedron(v, p, density, density.subdivisions(), moments);
      return;
  }
}

} // namespace cvt
