// The Jacobian of the Lloyd-map residual G(X) = X - T(X), T(X) = (c_i(X)),
// obtained from the exact Hessian of F (for Lloyd–Newton, paper §5.2).
//
// Derivation. With the gradient g_i = 2 m_i (x_i - c_i) (paper eq. 2), the
// d x d block (i, j) of the Hessian is, by the product rule,
//   H_ij = dg_i/dx_j = 2 (x_i - c_i) (dm_i/dx_j)^T + 2 m_i (delta_ij I - dc_i/dx_j),
// that is H = 2 M J_G + 2 R with M = diag(m_i I), J_G = I - J_T and the
// rank-one blocks R_ij = (x_i - c_i) (dm_i/dx_j)^T. Hence
//   J_G = M^-1 (H / 2 - R),
// and at a CVT (x_i = c_i) simply J_G = (2M)^-1 H.
//
// The mass derivatives come from the Hessian too. On the facet
// Omega_i ∩ Omega_j (on the bisector of x_i, x_j; d = |x_j - x_i|,
// n = (x_j - x_i) / d) every point x has (x_j - x).n = d/2 = -(x_i - x).n.
// Moving the bisector (its normal speed is (x_j - x).delta_j / d for a move
// delta_j of x_j, and (x - x_i).delta_i / d for a move of x_i) gives
//   dm_i/dx_j = \int_f rho (x_j - x) / d,  dm_i/dx_i = sum_j \int_f rho (x - x_i) / d,
// and contracting the off-diagonal Hessian block (paper §4.3)
// H_ij = \int_f 2 rho / d (x_i - x)(x_j - x)^T with n gives
//   H_ij n = \int_f rho (x_i - x),   H_ij^T n = -\int_f rho (x_j - x).
// So, in any dimension and for any density,
//   dm_i/dx_j = -H_ij^T (x_j - x_i) / d^2,   dm_i/dx_i = -sum_j H_ij (x_j - x_i) / d^2.
// (The domain boundary is fixed and contributes nothing; a cell cut into
// several pieces has all its facets with j on the same bisector.) The
// identity is exact for the computed Hessian as long as its facet quadrature
// points lie on the bisector, which they do.
//
// A site with an empty cell does not move under T (G_i = 0 near X); its
// rows are set to the identity so that J_G stays regular.
#ifndef CVT_OPTIMIZATION_LLOYDMAPJACOBIAN_H
#define CVT_OPTIMIZATION_LLOYDMAPJACOBIAN_H

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace cvt
{

/// dm_i/dX as a sparse n x (n d) matrix (row i: the gradient of m_i), from
/// the Hessian h of F at the sites x (n d entries, d = dimension).
Eigen::SparseMatrix<double> massGradient(
  const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& x, int dimension);

/// J_G = I - dT/dX (n d x n d) at the sites x with the Hessian h, masses m_i
/// and centroids c_i of the same evaluation.
Eigen::SparseMatrix<double> lloydResidualJacobian(const Eigen::SparseMatrix<double>& h,
  const Eigen::VectorXd& x, const Eigen::VectorXd& masses, const Eigen::VectorXd& centroids,
  int dimension);

} // namespace cvt

#endif
