// Quadrature rules on simplices of known polynomial degree.
//
// Triangle: the 7-point degree-5 rule of Radon (1948), symmetric, positive
// weights, barycentric coordinates. Segment: 3-point Gauss–Legendre (degree
// 5). Weights sum to 1: multiply by the simplex measure.
#ifndef CVT_INTEGRATION_QUADRATURERULES_H
#define CVT_INTEGRATION_QUADRATURERULES_H

#include <array>

namespace cvt
{

struct TriangleQuadraturePoint
{
  double L0, L1, L2; ///< barycentric coordinates
  double Weight;
};

/// Exact for polynomials of degree <= 5 on a triangle.
constexpr int TriangleQuadratureDegree = 5;

inline const std::array<TriangleQuadraturePoint, 7>& triangleQuadrature7()
{
  // a = (6 -+ sqrt 15) / 21, w = (155 -+ sqrt 15) / 1200, centre 9/40.
  static constexpr double a1 = 0.101286507323456338800987361915123;
  static constexpr double b1 = 1.0 - 2.0 * a1;
  static constexpr double w1 = 0.125939180544827152595683945500181;
  static constexpr double a2 = 0.470142064105115089770441209513447;
  static constexpr double b2 = 1.0 - 2.0 * a2;
  static constexpr double w2 = 0.132394152788506180737649387833152;
  static const std::array<TriangleQuadraturePoint, 7> rule = { {
    { 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 9.0 / 40.0 },
    { a1, a1, b1, w1 },
    { a1, b1, a1, w1 },
    { b1, a1, a1, w1 },
    { a2, a2, b2, w2 },
    { a2, b2, a2, w2 },
    { b2, a2, a2, w2 },
  } };
  return rule;
}

struct SegmentQuadraturePoint
{
  double T; ///< parameter in [0, 1]
  double Weight;
};

/// 3-point Gauss–Legendre on [0, 1]: exact for degree <= 5.
inline const std::array<SegmentQuadraturePoint, 3>& segmentQuadrature3()
{
  static constexpr double h = 0.387298334620741688517926539978239; // sqrt(3/5) / 2
  static const std::array<SegmentQuadraturePoint, 3> rule = { {
    { 0.5 - h, 5.0 / 18.0 },
    { 0.5, 8.0 / 18.0 },
    { 0.5 + h, 5.0 / 18.0 },
  } };
  return rule;
}

} // namespace cvt

#endif
