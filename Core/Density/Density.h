// The density rho(x) > 0 of a CVT problem.
//
// Three kinds, chosen so that integrals stay exact where they can be:
//  - Constant: rho = value everywhere; cell integrals in closed form.
//  - PiecewiseLinear: values at the vertices of the domain's simplicial mesh
//    (triangulation in 2D, tetrahedra in 3D, triangle surface), linear on each
//    simplex; integrated exactly (the integrands are polynomials).
//  - Function: any callable; integrated with a simplex quadrature rule of
//    degree 5 (7 points on triangles, 14 on tetrahedra, 3 Gauss points on
//    segments), each simplex optionally subdivided `subdivisions` times
//    (4^s sub-triangles, 8^s sub-tetrahedra) for accuracy.
// Planar problems pass points with z = 0 to the callable.
//
// Positivity and finiteness are checked on construction for Constant and
// PiecewiseLinear, and at every quadrature point for Function (throwing
// InvalidDensityError with the offending point).
#ifndef CVT_DENSITY_DENSITY_H
#define CVT_DENSITY_DENSITY_H

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <vector>

namespace cvt
{

class Density
{
public:
  enum class Kind
  {
    Constant,
    PiecewiseLinear,
    Function
  };

  using Callable = std::function<double(const Eigen::Vector3d&)>;

  /// rho = 1.
  Density();

  static Density constant(double value);

  /// Values at the vertices of the domain's mesh (same order).
  static Density piecewiseLinear(std::vector<double> vertexValues);

  /// Any callable. `threadSafe` = false makes integration run serially
  /// (e.g. for VTK implicit functions that cache state).
  static Density function(Callable rho, int subdivisions = 0, bool threadSafe = true);

  Kind kind() const { return TheKind; }
  bool isConstant() const { return TheKind == Kind::Constant; }

  double constantValue() const { return Value; }
  const std::vector<double>& vertexValues() const { return *VertexValues; }
  const Callable& callable() const { return *TheCallable; }
  int subdivisions() const { return Subdivisions; }
  bool threadSafe() const { return ThreadSafe; }

  /// Evaluates a Function density and checks the value: throws
  /// InvalidDensityError unless finite and > 0.
  double evaluate(const Eigen::Vector3d& x) const;

  /// Throws InvalidDensityError unless a PiecewiseLinear density has exactly
  /// `numberOfVertices` values. Other kinds always pass.
  void checkVertexCount(std::size_t numberOfVertices) const;

private:
  Kind TheKind = Kind::Constant;
  double Value = 1.0;
  std::shared_ptr<const std::vector<double>> VertexValues;
  std::shared_ptr<const Callable> TheCallable;
  int Subdivisions = 0;
  bool ThreadSafe = true;
};

} // namespace cvt

#endif
