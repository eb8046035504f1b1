// A floating-point filter in front of the exact orientation and insphere
// predicates of one tetrahedron, for the Delaunay check of Delaunay3D.
//
// The check asks of every cell its orientation and, for each of its facets,
// whether the neighbour's opposite vertex lies inside its circumsphere.
// With p0 the cell's first vertex and b, c, d = p1 - p0, p2 - p0, p3 - p0,
// the insphere determinant of a point o (w = o - p0) is the 4x4 determinant
// of the rows (b, |b|^2), (c, |c|^2), (d, |d|^2), (w, |w|^2); expanded along
// the last row it is  C . (w, |w|^2)  with cofactors C that depend on the
// cell only, and C_4 = det(b, c, d) is the orientation determinant. So the
// cofactors are computed once per cell and each facet costs a dot product,
// where CGAL's filtered predicate (its static filter, then interval
// arithmetic, then exact) recomputes the whole determinant per call.
//
// Error bound (the same kind of bound as Shewchuk's, 1997, derived for this
// evaluation order): each difference is rounded once (relative error eps =
// 2^-53), each lift |.|^2 at most 5 times, so every term of the expansion, a
// product of one entry per row, is off by at most 8 eps relatively from its
// inputs, and the evaluation (3 products and 6 sums on any term's path) adds
// at most 9 eps times the sum of the terms' magnitudes (the permanent,
// computed alongside with absolute values). The determinant is thus within
// 17 eps (1 + O(eps)) * permanent of the exact one (orientation: 8 eps);
// the filter takes 4e-14 * permanent (about 20 times 17 eps) as the margin
// and answers only where |det| exceeds it: there the sign is certain and
// not zero, the exact predicate's answer, so no symbolic perturbation is
// involved. Inside the margin, or if the permanent underflows (< 1e-200;
// below it the absolute errors of subnormal products would matter) or
// overflows, it answers 0 and the caller asks the exact predicate.
// Hand-written because CGAL offers filtered predicates per call only, not
// one cell's cofactors reused across its facets.
#ifndef CVT_DELAUNAY_CIRCUMSPHEREFILTER_H
#define CVT_DELAUNAY_CIRCUMSPHEREFILTER_H

#include <cmath>

namespace cvt
{

class CircumsphereFilter
{
public:
  /// Relative margin on the permanent (see above).
  static constexpr double Margin = 4e-14;
  /// Permanents below this are not trusted (underflow).
  static constexpr double Smallest = 1e-200;

  /// The tetrahedron (p0, p1, p2, p3), each a pointer to x, y, z.
  void set(const double* p0, const double* p1, const double* p2, const double* p3)
  {
    Origin[0] = p0[0];
    Origin[1] = p0[1];
    Origin[2] = p0[2];
    // Rows b, c, d = p1 - p0, p2 - p0, p3 - p0 with their lifts (column 3).
    const double b[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
    const double c[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
    const double d[3] = { p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2] };
    const double bl = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    const double cl = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    const double dl = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    // The 2x2 minors of rows c, d for the column pairs (j, k), and the sums
    // of their terms' magnitudes; every 3x3 minor of the three rows is
    // b_i m_jk - b_j m_ik + b_k m_ij over them.
    const auto pair = [](double cj, double ck, double dj, double dk, double& m, double& a)
    {
      const double u = cj * dk, v = ck * dj;
      m = u - v;
      a = std::abs(u) + std::abs(v);
    };
    double m01, m02, m03, m12, m13, m23, a01, a02, a03, a12, a13, a23;
    pair(c[0], c[1], d[0], d[1], m01, a01);
    pair(c[0], c[2], d[0], d[2], m02, a02);
    pair(c[0], cl, d[0], dl, m03, a03);
    pair(c[1], c[2], d[1], d[2], m12, a12);
    pair(c[1], cl, d[1], dl, m13, a13);
    pair(c[2], cl, d[2], dl, m23, a23);
    const double b0 = b[0], b1 = b[1], b2 = b[2], b3 = bl;
    const double e0 = std::abs(b0), e1 = std::abs(b1), e2 = std::abs(b2), e3 = bl;
    // Cofactor of column j in the last row: (-1)^(4 + j) times the minor
    // of the other three columns (columns 0..3 = x, y, z, lift).
    Cofactors[0] = -(b1 * m23 - b2 * m13 + b3 * m12);
    Permanents[0] = e1 * a23 + e2 * a13 + e3 * a12;
    Cofactors[1] = b0 * m23 - b2 * m03 + b3 * m02;
    Permanents[1] = e0 * a23 + e2 * a03 + e3 * a02;
    Cofactors[2] = -(b0 * m13 - b1 * m03 + b3 * m01);
    Permanents[2] = e0 * a13 + e1 * a03 + e3 * a01;
    Cofactors[3] = b0 * m12 - b1 * m02 + b2 * m01;
    Permanents[3] = e0 * a12 + e1 * a02 + e2 * a01;
  }

  /// The sign of det(p1 - p0, p2 - p0, p3 - p0) (CGAL::orientation(p0, p1,
  /// p2, p3)) where certain: +1 or -1; 0 where the exact test must decide.
  int orientation() const { return certainSign(Cofactors[3], Permanents[3]); }

  /// For a positively oriented tetrahedron: +1 where o is certainly strictly
  /// inside its circumsphere (CGAL::side_of_oriented_sphere(p0, p1, p2, p3,
  /// o) == ON_POSITIVE_SIDE), -1 where certainly strictly outside, 0 where
  /// the exact test must decide (o on or near the sphere).
  int sideOfSphere(const double* o) const
  {
    const double w0 = o[0] - Origin[0], w1 = o[1] - Origin[1], w2 = o[2] - Origin[2];
    const double lift = w0 * w0 + w1 * w1 + w2 * w2;
    const double det =
      w0 * Cofactors[0] + w1 * Cofactors[1] + w2 * Cofactors[2] + lift * Cofactors[3];
    const double permanent = std::abs(w0) * Permanents[0] + std::abs(w1) * Permanents[1] +
      std::abs(w2) * Permanents[2] + lift * Permanents[3];
    // The determinant is positive outside the sphere (far away it is
    // |w|^2 det(b, c, d) > 0), so inside means negative.
    return -certainSign(det, permanent);
  }

private:
  static int certainSign(double det, double permanent)
  {
    const double bound = Margin * permanent;
    if (!(permanent > Smallest) || !(std::abs(det) > bound))
    {
      return 0; // also for NaN or infinite values
    }
    return det > 0.0 ? 1 : -1;
  }

  double Origin[3];
  double Cofactors[4];  // of x, y, z, lift in the last row
  double Permanents[4]; // their permanents (absolute values of the terms)
};

} // namespace cvt

#endif
