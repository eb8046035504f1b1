// The two-loop recursion against the explicit inverse-BFGS formula of paper
// §4.2, H_{i+1} = V_i^T H_i V_i + rho_i s_i s_i^T with V_i = I - rho_i y_i s_i^T,
// built densely from the same pairs; and the ring buffer's bookkeeping.
#include "Common/Errors.h"
#include "Common/Random.h"
#include "Optimization/CorrectionMemory.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <vector>

namespace
{

using cvt::CorrectionMemory;

Eigen::VectorXd randomVector(Eigen::Index n, cvt::RandomGenerator& random)
{
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    v[i] = random.uniform(-1.0, 1.0);
  }
  return v;
}

/// H0 = c I with a fixed c.
class ConstantScale : public cvt::InitialInverseHessian
{
public:
  explicit ConstantScale(double c) : C(c) {}
  int prepare(cvt::Objective&, int, const Eigen::VectorXd&, const Eigen::VectorXd&,
    const VectorView*, const VectorView*) override
  {
    return 0;
  }
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override { d = C * r; }

private:
  double C;
};

/// Dense BFGS: H0 = c I, then the updates with the pairs oldest first.
Eigen::MatrixXd explicitInverseHessian(
  const std::vector<Eigen::VectorXd>& s, const std::vector<Eigen::VectorXd>& y, double c)
{
  const Eigen::Index n = s.front().size();
  Eigen::MatrixXd h = c * Eigen::MatrixXd::Identity(n, n);
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    const double rho = 1.0 / y[i].dot(s[i]);
    const Eigen::MatrixXd v = Eigen::MatrixXd::Identity(n, n) - rho * y[i] * s[i].transpose();
    h = v.transpose() * h * v + rho * s[i] * s[i].transpose();
  }
  return h;
}

TEST(CorrectionMemory, TwoLoopRecursionEqualsTheExplicitFormula)
{
  const int n = 9;
  const int capacity = 4;
  cvt::RandomGenerator random(7);
  // y = A s with A symmetric positive definite: every pair has curvature.
  Eigen::MatrixXd b(n, n);
  for (int i = 0; i < n; ++i)
  {
    b.col(i) = randomVector(n, random);
  }
  const Eigen::MatrixXd a = b * b.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);

  CorrectionMemory memory(capacity, n);
  std::vector<Eigen::VectorXd> s;
  std::vector<Eigen::VectorXd> y;
  const ConstantScale h0(0.37);
  for (int k = 0; k < 7; ++k) // wraps around the ring buffer
  {
    s.push_back(randomVector(n, random));
    y.push_back(a * s.back());
    memory.nextS() = s.back();
    memory.nextY() = y.back();
    ASSERT_TRUE(memory.commit());
    EXPECT_EQ(memory.size(), std::min(k + 1, capacity));

    const std::size_t first = s.size() - static_cast<std::size_t>(memory.size());
    const std::vector<Eigen::VectorXd> newestS(s.begin() + long(first), s.end());
    const std::vector<Eigen::VectorXd> newestY(y.begin() + long(first), y.end());
    const Eigen::MatrixXd h = explicitInverseHessian(newestS, newestY, 0.37);
    // Secant equation of the newest pair: H y_k = s_k.
    EXPECT_LE((h * y.back() - s.back()).norm(), 1e-10 * s.back().norm());

    const Eigen::VectorXd g = randomVector(n, random);
    Eigen::VectorXd d(n);
    memory.direction(g, h0, d);
    const Eigen::VectorXd expected = -h * g;
    EXPECT_LE((d - expected).norm(), 1e-12 * expected.norm()) << "after " << k + 1 << " pairs";
    EXPECT_EQ(memory.s(0), s.back());
    EXPECT_EQ(memory.y(memory.size() - 1), y[first]);
  }

  memory.clear();
  EXPECT_TRUE(memory.empty());
  const Eigen::VectorXd g = randomVector(n, random);
  Eigen::VectorXd d(n);
  memory.direction(g, h0, d);
  EXPECT_LE((d + 0.37 * g).norm(), 1e-15);
}

TEST(CorrectionMemory, DropsPairsWithoutCurvature)
{
  CorrectionMemory memory(3, 2);
  memory.nextS() = Eigen::Vector2d(1.0, 0.0);
  memory.nextY() = Eigen::Vector2d(-1.0, 0.5); // s^T y < 0
  EXPECT_FALSE(memory.commit());
  memory.nextS() = Eigen::Vector2d(1.0, 0.0);
  memory.nextY() = Eigen::Vector2d(0.0, 1.0); // s^T y = 0
  EXPECT_FALSE(memory.commit());
  memory.nextS() = Eigen::Vector2d::Zero(); // no step
  memory.nextY() = Eigen::Vector2d::Zero();
  EXPECT_FALSE(memory.commit());
  EXPECT_TRUE(memory.empty());
  memory.nextS() = Eigen::Vector2d(1.0, 0.0);
  memory.nextY() = Eigen::Vector2d(2.0, 1.0);
  EXPECT_TRUE(memory.commit());
  EXPECT_EQ(memory.size(), 1);
  EXPECT_THROW(CorrectionMemory(0, 2), cvt::InvalidArgumentError);
}


/// The two-loop recursion written with Eigen's own dot and axpy, pass by
/// pass, as CorrectionMemory::direction was before its passes were fused.
Eigen::VectorXd unfusedDirection(
  const CorrectionMemory& memory, const Eigen::VectorXd& g, const cvt::InitialInverseHessian& h0)
{
  const int count = memory.size();
  std::vector<double> rho(static_cast<std::size_t>(count)), gamma(static_cast<std::size_t>(count));
  Eigen::VectorXd r = -g;
  for (int age = 0; age < count; ++age)
  {
    rho[static_cast<std::size_t>(age)] = 1.0 / memory.s(age).dot(memory.y(age));
    gamma[static_cast<std::size_t>(age)] = rho[static_cast<std::size_t>(age)] * memory.s(age).dot(r);
    r.noalias() -= gamma[static_cast<std::size_t>(age)] * memory.y(age);
  }
  Eigen::VectorXd d;
  h0.apply(r, d);
  for (int age = count - 1; age >= 0; --age)
  {
    const double beta = rho[static_cast<std::size_t>(age)] * memory.y(age).dot(d);
    d.noalias() += (gamma[static_cast<std::size_t>(age)] - beta) * memory.s(age);
  }
  return d;
}

// The fused sweeps (each updates the vector and takes the next pair's dot
// in one pass) sum in the order of Eigen's vectorised dot: the direction is
// the unfused one to the last bit, so the optimizers' iterates are too.
// Sizes cover every remainder of the 4-wide blocks and the short cases.
TEST(CorrectionMemory, FusedTwoLoopEqualsTheUnfusedOneBitForBit)
{
  cvt::RandomGenerator random(11);
  const ConstantScale h0(0.61);
  for (const Eigen::Index n : { 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 4000, 4003 })
  {
    CorrectionMemory memory(5, n);
    for (int k = 0; k < 8; ++k) // 0 .. 5 pairs, then the ring wraps
    {
      const Eigen::VectorXd g = randomVector(n, random);
      Eigen::VectorXd d(n);
      memory.direction(g, h0, d);
      const Eigen::VectorXd expected = unfusedDirection(memory, g, h0);
      ASSERT_EQ(d.size(), n);
      for (Eigen::Index i = 0; i < n; ++i)
      {
        ASSERT_EQ(d[i], expected[i]) << "n = " << n << ", " << memory.size() << " pairs, entry " << i;
      }
      Eigen::VectorXd s = randomVector(n, random);
      // y = s + a perturbation: positive curvature s^T y > 0.
      Eigen::VectorXd y = s + 0.3 * randomVector(n, random).cwiseProduct(s);
      memory.nextS() = s;
      memory.nextY() = y;
      ASSERT_TRUE(memory.commit());
    }
  }
}

} // namespace
