// The modified Cholesky factorisation: Ĥ = H for a positive-definite H, a
// positive-definite Ĥ for indefinite ones (synthetic and CVT Hessians), for
// both variants; symbolic analysis reused; bad input reported.
#include "Optimization/ModifiedCholesky.h"

#include "Common/Errors.h"
#include "Common/Random.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/Stability.h"
#include "PlanarDomains.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cstring>

namespace
{
using namespace cvt;
using namespace cvt::testing;
using Variant = ModifiedCholesky::Variant;

/// The dense matrix of the linear map r -> Ĥ^-1 r.
Eigen::MatrixXd inverseOf(const ModifiedCholesky& c)
{
  const Eigen::Index n = c.rows();
  Eigen::MatrixXd inverse(n, n);
  Eigen::VectorXd column;
  for (Eigen::Index k = 0; k < n; ++k)
  {
    c.solve(Eigen::VectorXd::Unit(n, k), column);
    inverse.col(k) = column;
  }
  return inverse;
}

/// Smallest eigenvalue of the symmetric part of a dense matrix.
double smallestEigenvalue(const Eigen::MatrixXd& a)
{
  const Eigen::MatrixXd symmetric = 0.5 * (a + a.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().minCoeff();
}

/// The CVT Hessian of n uniform random sites in the octagon (indefinite:
/// random sites are far from any CVT).
Eigen::SparseMatrix<double> randomCVTHessian(int n, std::uint64_t seed)
{
  const PolygonDomain domain = exampleThreeOctagon();
  PlanarCVTObjective objective(domain, Density(), n);
  Eigen::VectorXd g;
  Eigen::SparseMatrix<double> h;
  objective.evaluate(uniformSites(domain, n, seed), g, &h);
  return h;
}

/// A sparse symmetric matrix: the 1D Laplacian tridiag(-1, 2, -1) minus
/// `shift` I (indefinite for shift > 2 - 2 cos(pi / (n + 1))).
Eigen::SparseMatrix<double> laplacian(int n, double shift)
{
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i)
  {
    t.emplace_back(i, i, 2.0 - shift);
    if (i + 1 < n)
    {
      t.emplace_back(i, i + 1, -1.0);
      t.emplace_back(i + 1, i, -1.0);
    }
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}
} // namespace

TEST(ModifiedCholesky, PositiveDefiniteMatrixIsFactoredUnchanged)
{
  const Eigen::SparseMatrix<double> a = laplacian(50, 0.0);
  ModifiedCholesky c;
  c.factorize(a);
  EXPECT_EQ(c.statistics().Shift, 0.0);
  EXPECT_EQ(c.statistics().Attempts, 1);
  const Eigen::MatrixXd exact = Eigen::MatrixXd(a).inverse();
  EXPECT_LT((inverseOf(c) - exact).norm(), 1e-10 * exact.norm());
}

TEST(ModifiedCholesky, IndefiniteMatricesGetAPositiveDefiniteModification)
{
  for (Variant variant : { Variant::ShiftedLDLT, Variant::IncompleteCholesky })
  {
    for (double shift : { 0.5, 2.0, 5.0 }) // mildly, half and fully negative definite (2 - 5 < 0)
    {
      const Eigen::SparseMatrix<double> a = laplacian(60, shift);
      ASSERT_LT(smallestEigenvalue(Eigen::MatrixXd(a)), 0.0);
      ModifiedCholesky c(variant);
      c.factorize(a);
      const Eigen::MatrixXd inverse = inverseOf(c);
      EXPECT_LT((inverse - inverse.transpose()).norm(), 1e-10 * inverse.norm());
      EXPECT_GT(smallestEigenvalue(inverse), 0.0) << "shift " << shift;
      if (variant == Variant::ShiftedLDLT)
      {
        EXPECT_GT(c.statistics().Shift, 0.0);
        EXPECT_GT(c.statistics().Attempts, 1);
      }
    }
  }
}

TEST(ModifiedCholesky, CVTHessianAtRandomSitesIsIndefiniteYetTheSolveIsPositiveDefinite)
{
  const Eigen::SparseMatrix<double> h = randomCVTHessian(100, 7);
  ASSERT_EQ(analyzeStability(h).Kind, CriticalPointKind::Unstable); // indefinite
  for (Variant variant : { Variant::ShiftedLDLT, Variant::IncompleteCholesky })
  {
    for (int blockSize : { 1, 2 })
    {
    ModifiedCholesky::Parameters parameters;
    parameters.BlockSize = blockSize;
    ModifiedCholesky c(variant, parameters);
    c.factorize(h);
    const Eigen::MatrixXd inverse = inverseOf(c);
    EXPECT_LT((inverse - inverse.transpose()).norm(), 1e-9 * inverse.norm());
    EXPECT_GT(smallestEigenvalue(inverse), 0.0);
    if (variant == Variant::ShiftedLDLT)
    {
      // Ĥ = H + tau diag(|H e_i|) exactly: Ĥ^-1 inverts it.
      const Eigen::MatrixXd dense = Eigen::MatrixXd(h);
      const Eigen::VectorXd columnNorms = dense.colwise().norm().transpose();
      const Eigen::MatrixXd modified =
        dense + c.statistics().Shift * Eigen::MatrixXd(columnNorms.asDiagonal());
      EXPECT_LT((modified * inverse - Eigen::MatrixXd::Identity(h.rows(), h.cols())).norm(),
        1e-8 * std::sqrt(double(h.rows())));
    }
    }
  }
}

TEST(ModifiedCholesky, ReusesTheSymbolicAnalysisForTheSamePattern)
{
  const Eigen::SparseMatrix<double> h = randomCVTHessian(60, 3);
  ModifiedCholesky c;
  c.factorize(h);
  EXPECT_FALSE(c.statistics().ReusedAnalysis);
  const Eigen::SparseMatrix<double> scaled = 2.0 * h;
  c.factorize(scaled);
  EXPECT_TRUE(c.statistics().ReusedAnalysis);
  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(h.rows(), -1.0, 1.0), d;
  c.solve(r, d);
  EXPECT_TRUE(d.allFinite());
  c.factorize(randomCVTHessian(60, 4)); // another Delaunay graph
  EXPECT_FALSE(c.statistics().ReusedAnalysis);
}

TEST(ModifiedCholesky, EmptyRowsAreDecoupledWithoutAShift)
{
  // A site with an empty cell has an all-zero Hessian row and column; the
  // rest is positive definite, so no shift is needed and d_i = r_i / s.
  std::vector<Eigen::Triplet<double>> t = { { 0, 0, 4.0 }, { 0, 1, 1.0 }, { 1, 0, 1.0 },
    { 1, 1, 3.0 }, { 2, 2, 0.0 } };
  Eigen::SparseMatrix<double> a(3, 3);
  a.setFromTriplets(t.begin(), t.end());
  ModifiedCholesky c;
  c.factorize(a);
  EXPECT_EQ(c.statistics().Shift, 0.0);
  Eigen::VectorXd d;
  c.solve(Eigen::Vector3d(1.0, 2.0, 0.0), d);
  EXPECT_NEAR(d[0], (3.0 * 1.0 - 1.0 * 2.0) / 11.0, 1e-15);
  EXPECT_NEAR(d[1], (4.0 * 2.0 - 1.0 * 1.0) / 11.0, 1e-15);
  EXPECT_EQ(d[2], 0.0);
}

TEST(ModifiedCholesky, RejectsBadInput)
{
  ModifiedCholesky c;
  EXPECT_THROW(c.factorize(Eigen::SparseMatrix<double>(3, 2)), InvalidArgumentError);
  EXPECT_THROW(c.factorize(Eigen::SparseMatrix<double>()), InvalidArgumentError);
  Eigen::SparseMatrix<double> a = laplacian(4, 0.0);
  a.coeffRef(1, 1) = std::nan("");
  EXPECT_THROW(c.factorize(a), NumericalError);
  Eigen::VectorXd d;
  EXPECT_THROW(c.solve(Eigen::VectorXd::Ones(4), d), InvalidArgumentError); // not factored
  c.factorize(laplacian(4, 0.0));
  EXPECT_THROW(c.solve(Eigen::VectorXd::Ones(5), d), InvalidArgumentError);
  ModifiedCholesky::Parameters p;
  p.InitialShift = 0.0;
  EXPECT_THROW(ModifiedCholesky(Variant::ShiftedLDLT, p), InvalidArgumentError);
}

TEST(ModifiedCholesky, ChangedPatternsAreFactoredExactlyWithTheKeptOrdering)
{
  // The sites move a little between factorisations: the Delaunay graph
  // changes by a few flips, the ordering of the first call is kept or
  // recomputed, and every factor is still exactly that of H + tau diag(w).
  const PolygonDomain domain = exampleThreeOctagon();
  const int n = 80;
  PlanarCVTObjective objective(domain, Density(), n);
  Eigen::VectorXd x = uniformSites(domain, n, 11), g;
  const Eigen::VectorXd direction = uniformSites(domain, n, 12) - x;
  ModifiedCholesky::Parameters parameters;
  parameters.BlockSize = 2;
  ModifiedCholesky c(Variant::ShiftedLDLT, parameters);
  Eigen::SparseMatrix<double> h;
  int changedPatterns = 0;
  for (int step = 0; step < 6; ++step)
  {
    objective.evaluate(x + 0.02 * step * direction, g, &h);
    c.factorize(h);
    if (step > 0 && !c.statistics().ReusedAnalysis)
    {
      ++changedPatterns;
    }
    const Eigen::MatrixXd dense = Eigen::MatrixXd(h);
    const Eigen::VectorXd columnNorms = dense.colwise().norm().transpose();
    const Eigen::MatrixXd modified =
      dense + c.statistics().Shift * Eigen::MatrixXd(columnNorms.asDiagonal());
    EXPECT_LT((modified * inverseOf(c) - Eigen::MatrixXd::Identity(2 * n, 2 * n)).norm(),
      1e-8 * std::sqrt(2.0 * n))
      << "step " << step;
  }
  EXPECT_GE(changedPatterns, 3); // the path crosses Delaunay flips
}

TEST(ModifiedCholesky, RestartFactorsLikeANewObject)
{
  // restart() keeps the buffers only: the factor (ordering, shifts, solve)
  // is bit for bit that of a newly constructed object.
  const Eigen::SparseMatrix<double> first = randomCVTHessian(70, 5);
  const Eigen::SparseMatrix<double> second = randomCVTHessian(90, 6);
  ModifiedCholesky::Parameters parameters;
  parameters.BlockSize = 2;
  ModifiedCholesky reused(Variant::ShiftedLDLT, parameters);
  reused.factorize(first);
  ASSERT_GT(reused.statistics().Shift, 0.0); // leaves a last shift behind
  reused.restart(parameters);
  EXPECT_FALSE(reused.isFactorized());
  reused.factorize(second);
  ModifiedCholesky fresh(Variant::ShiftedLDLT, parameters);
  fresh.factorize(second);
  EXPECT_EQ(reused.statistics().Shift, fresh.statistics().Shift);
  EXPECT_EQ(reused.statistics().Attempts, fresh.statistics().Attempts);
  EXPECT_FALSE(reused.statistics().ReusedAnalysis);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(second.rows(), -1.0, 1.0);
  Eigen::VectorXd a, b;
  reused.solve(r, a);
  fresh.solve(r, b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())));
  ModifiedCholesky::Parameters bad;
  bad.PivotTolerance = 1.0;
  EXPECT_THROW(reused.restart(bad), InvalidArgumentError);
}
