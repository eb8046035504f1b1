// BlockLDLT: the block up-looking LDL^T solves A x = b to rounding for
// random sparse positive-definite block matrices (d = 1, 2, 3), reports
// the exact block where a matrix stops being positive definite, and a
// shift makes the factorisation succeed where the eigenvalues say it must.
#include "Optimization/BlockLDLT.h"

#include "Common/Errors.h"
#include "Common/Random.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <vector>

namespace
{
using namespace cvt;

struct BlockMatrix
{
  int Size = 1;
  int Blocks = 0;
  std::vector<int> Start, Rows; // upper block triangle, by block columns
  std::vector<double> Values;   // d*d column-major per block
  Eigen::MatrixXd Dense;        // the same matrix, dense and symmetric
};

/// A random sparse symmetric block matrix: each block column couples to a
/// few random earlier blocks (fill appears in L), plus `diagonal` * I.
BlockMatrix randomBlockMatrix(int size, int blocks, double diagonal, std::uint64_t seed)
{
  RandomGenerator random(seed);
  BlockMatrix m;
  m.Size = size;
  m.Blocks = blocks;
  const int n = size * blocks;
  m.Dense = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < blocks; ++c)
  {
    for (int coupling = 0; coupling < 3 && c > 0; ++coupling)
    {
      const int r = static_cast<int>(random.uniform(0.0, static_cast<double>(c)));
      for (int a = 0; a < size; ++a)
      {
        for (int b = 0; b < size; ++b)
        {
          const double v = random.uniform(-1.0, 1.0);
          m.Dense(r * size + a, c * size + b) = v;
          m.Dense(c * size + b, r * size + a) = v;
        }
      }
    }
  }
  m.Dense += diagonal * Eigen::MatrixXd::Identity(n, n);
  m.Start.push_back(0);
  for (int c = 0; c < blocks; ++c)
  {
    for (int r = 0; r <= c; ++r)
    {
      const Eigen::MatrixXd block = m.Dense.block(r * size, c * size, size, size);
      if (r == c || block.cwiseAbs().maxCoeff() > 0.0)
      {
        m.Rows.push_back(r);
        for (int b = 0; b < size; ++b)
        {
          for (int a = 0; a < size; ++a)
          {
            m.Values.push_back(block(a, b));
          }
        }
      }
    }
    m.Start.push_back(static_cast<int>(m.Rows.size()));
  }
  return m;
}

/// First block k whose leading principal submatrix (blocks 0..k) is not
/// positive definite, or -1.
int firstIndefiniteBlock(const Eigen::MatrixXd& a, int size)
{
  for (int k = 0; k * size < a.rows(); ++k)
  {
    const int m = (k + 1) * size;
    const double smallest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a.topLeftCorner(m, m)).eigenvalues().minCoeff();
    if (!(smallest > 1e-9))
    {
      return k;
    }
  }
  return -1;
}
} // namespace

TEST(BlockLDLT, SolvesPositiveDefiniteBlockSystems)
{
  for (int size = 1; size <= 3; ++size)
  {
    const BlockMatrix m = randomBlockMatrix(size, 40, 8.0, 10 + size);
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m.Dense).eigenvalues().minCoeff(), 0.0);
    BlockLDLT ldlt;
    ldlt.analyze(size, m.Start, m.Rows);
    ASSERT_EQ(ldlt.factorize(m.Values.data(), 0.0, 1e-12), -1) << "d = " << size;
    EXPECT_GT(ldlt.factorBlocks(), static_cast<long long>(m.Rows.size()) - 40) << "fill expected";
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.Dense.rows(), -1.0, 2.0);
    Eigen::VectorXd x = b;
    ldlt.solve(x.data());
    EXPECT_LT((m.Dense * x - b).norm(), 1e-12 * b.norm() * m.Dense.norm()) << "d = " << size;
    // The shift is added to the diagonal: (A + 3 I) x = b.
    ASSERT_EQ(ldlt.factorize(m.Values.data(), 3.0, 1e-12), -1);
    x = b;
    ldlt.solve(x.data());
    const Eigen::MatrixXd shifted = m.Dense + 3.0 * Eigen::MatrixXd::Identity(m.Dense.rows(), m.Dense.rows());
    EXPECT_LT((shifted * x - b).norm(), 1e-12 * b.norm() * shifted.norm()) << "d = " << size;
  }
}

TEST(BlockLDLT, StopsAtTheFirstBlockThatIsNotPositiveDefinite)
{
  for (int size = 1; size <= 3; ++size)
  {
    // A weak diagonal: indefinite, leading blocks positive definite for a while.
    const BlockMatrix m = randomBlockMatrix(size, 30, 2.0, 20 + size);
    const int expected = firstIndefiniteBlock(m.Dense, size);
    ASSERT_GT(expected, 0) << "test matrix meant to be indefinite after a positive-definite start, d = " << size;
    BlockLDLT ldlt;
    ldlt.analyze(size, m.Start, m.Rows);
    EXPECT_EQ(ldlt.factorize(m.Values.data(), 0.0, 1e-12), expected) << "d = " << size;
    // A shift beyond -lambda_min makes it positive definite; a repeated
    // factorisation after the failure is exact.
    const double lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m.Dense).eigenvalues().minCoeff();
    ASSERT_EQ(ldlt.factorize(m.Values.data(), -lambda + 0.5, 1e-12), -1);
    const Eigen::MatrixXd shifted =
      m.Dense + (-lambda + 0.5) * Eigen::MatrixXd::Identity(m.Dense.rows(), m.Dense.rows());
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(m.Dense.rows());
    Eigen::VectorXd x = b;
    ldlt.solve(x.data());
    EXPECT_LT((shifted * x - b).norm(), 1e-10 * b.norm()) << "d = " << size;
    // A shift just short of it fails somewhere.
    EXPECT_GE(ldlt.factorize(m.Values.data(), -lambda - 1e-6, 1e-12), 0);
  }
}

TEST(BlockLDLT, RejectsBadPatterns)
{
  BlockLDLT ldlt;
  EXPECT_THROW(ldlt.analyze(4, { 0, 1 }, { 0 }), InvalidArgumentError);
  EXPECT_THROW(ldlt.analyze(2, { 0, 1, 2 }, { 0, 0 }), InvalidArgumentError); // diagonal 1 missing
  EXPECT_THROW(ldlt.analyze(2, { 0, 1, 3 }, { 1, 0, 1 }), InvalidArgumentError); // lower entry
  EXPECT_THROW(ldlt.analyze(1, { 0, 2 }, { 0 }), InvalidArgumentError); // inconsistent sizes
}
