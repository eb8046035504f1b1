#include "Optimization/LloydMapJacobian.h"

#include "Common/Errors.h"

#include <string>
#include <vector>

namespace cvt
{
namespace
{
void checkSizes(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& x, int dimension)
{
  if (dimension < 1 || x.size() % dimension != 0 || h.rows() != x.size() || h.cols() != x.size())
  {
    throw InvalidArgumentError("Lloyd map Jacobian: a Hessian of " + std::to_string(h.rows()) +
      " x " + std::to_string(h.cols()) + " does not fit " + std::to_string(x.size()) +
      " coordinates in dimension " + std::to_string(dimension));
  }
}
} // namespace

Eigen::SparseMatrix<double> massGradient(
  const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& x, int dimension)
{
  checkSizes(h, x, dimension);
  const Eigen::Index n = x.size() / dimension;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(2 * h.nonZeros()));
  for (Eigen::Index c = 0; c < h.outerSize(); ++c)
  {
    const Eigen::Index j = c / dimension, l = c % dimension;
    for (Eigen::SparseMatrix<double>::InnerIterator it(h, c); it; ++it)
    {
      const Eigen::Index i = it.row() / dimension, k = it.row() % dimension;
      if (i == j)
      {
        continue;
      }
      // H_ij(k, l) with e = x_j - x_i:
      //   dm_i/dx_j[l] -= H_ij(k, l) e_k / |e|^2,  dm_i/dx_i[k] -= H_ij(k, l) e_l / |e|^2.
      const auto e = x.segment(j * dimension, dimension) - x.segment(i * dimension, dimension);
      const double e2 = e.squaredNorm();
      if (!(e2 > 0.0))
      {
        throw InvalidSitesError("Lloyd map Jacobian: sites " + std::to_string(i) + " and " +
          std::to_string(j) + " coincide");
      }
      triplets.emplace_back(i, c, -it.value() * e[k] / e2);
      triplets.emplace_back(i, i * dimension + k, -it.value() * e[l] / e2);
    }
  }
  Eigen::SparseMatrix<double> gradient(n, x.size());
  gradient.setFromTriplets(triplets.begin(), triplets.end());
  return gradient;
}

Eigen::SparseMatrix<double> lloydResidualJacobian(const Eigen::SparseMatrix<double>& h,
  const Eigen::VectorXd& x, const Eigen::VectorXd& masses, const Eigen::VectorXd& centroids,
  int dimension)
{
  checkSizes(h, x, dimension);
  const Eigen::Index n = x.size() / dimension;
  if (masses.size() != n || centroids.size() != x.size())
  {
    throw InvalidArgumentError("Lloyd map Jacobian: " + std::to_string(masses.size()) +
      " masses and " + std::to_string(centroids.size()) + " centroid coordinates for " +
      std::to_string(n) + " sites");
  }
  const Eigen::SparseMatrix<double> dm = massGradient(h, x, dimension);
  const auto empty = [&](Eigen::Index site) { return !(masses[site] > 0.0); };

  // J_G = M^-1 (H / 2 - R), R_ij = (x_i - c_i) (dm_i/dx_j)^T.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(h.nonZeros() + dimension * dm.nonZeros() + n));
  for (Eigen::Index c = 0; c < h.outerSize(); ++c)
  {
    for (Eigen::SparseMatrix<double>::InnerIterator it(h, c); it; ++it)
    {
      const Eigen::Index i = it.row() / dimension;
      if (!empty(i))
      {
        triplets.emplace_back(it.row(), c, 0.5 * it.value() / masses[i]);
      }
    }
  }
  for (Eigen::Index c = 0; c < dm.outerSize(); ++c)
  {
    for (Eigen::SparseMatrix<double>::InnerIterator it(dm, c); it; ++it)
    {
      const Eigen::Index i = it.row();
      if (empty(i))
      {
        continue;
      }
      for (int k = 0; k < dimension; ++k)
      {
        const Eigen::Index r = i * dimension + k;
        triplets.emplace_back(r, c, -(x[r] - centroids[r]) * it.value() / masses[i]);
      }
    }
  }
  for (Eigen::Index i = 0; i < n; ++i)
  {
    if (empty(i))
    {
      for (int k = 0; k < dimension; ++k)
      {
        triplets.emplace_back(i * dimension + k, i * dimension + k, 1.0);
      }
    }
  }
  Eigen::SparseMatrix<double> jacobian(x.size(), x.size());
  jacobian.setFromTriplets(triplets.begin(), triplets.end());
  return jacobian;
}

} // namespace cvt
