// The stability test of a CVT (smallest Hessian eigenvalue): paper Fig. 2's
// two sites in a rectangle, dense and Lanczos paths agree, bad input.
#include "Optimization/Stability.h"

#include "Common/Errors.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "PlanarDomains.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace
{
using namespace cvt;
using namespace cvt::testing;

/// The rectangle [0, 2] x [0, 1] of paper Fig. 2 (long axis along x).
PolygonDomain rectangle()
{
  return PolygonDomain({ rectangleLoop(0, 0, 2, 1) });
}
} // namespace

TEST(Stability, SymmetricSplitOfARectangleIsAnUnstableCVT)
{
  // Fig. 2(a): sites (1, 1/4) and (1, 3/4) split the rectangle along its
  // long axis into two 2 x 1/2 cells whose centroids they are: a CVT (grad F
  // = 0), F = 2 (4 + 1/4) / 12, but a saddle.
  PlanarCVTObjective objective(rectangle(), Density(), 2);
  Eigen::VectorXd x(4);
  x << 1.0, 0.25, 1.0, 0.75;
  Eigen::VectorXd g;
  EXPECT_NEAR(objective.evaluate(x, g), 2.0 * (4.0 + 0.25) / 12.0, 1e-15);
  EXPECT_LT(g.norm(), 1e-15);
  const StabilityReport unstable = analyzeStability(objective, x);
  EXPECT_EQ(unstable.Kind, CriticalPointKind::Unstable);
  EXPECT_FALSE(unstable.isStable());
  EXPECT_LT(unstable.relativeEigenvalue(), -0.1); // a clear negative curvature
  EXPECT_EQ(unstable.Method, "dense");

  // Perturbed, L-BFGS finds Fig. 2(b): two unit squares, F = 2 (1 + 1) / 12,
  // which is a stable CVT.
  x << 1.0 + 1e-3, 0.25, 1.0 - 1e-3, 0.75;
  LBFGSOptimizer lbfgs;
  lbfgs.setGradientTolerance(1e-12);
  ASSERT_TRUE(lbfgs.minimize(objective, x).converged());
  EXPECT_NEAR(objective.evaluate(x, g), 4.0 / 12.0, 1e-12);
  const double left = std::min(x[0], x[2]), right = std::max(x[0], x[2]);
  EXPECT_NEAR(left, 0.5, 1e-9);
  EXPECT_NEAR(right, 1.5, 1e-9);
  const StabilityReport stable = analyzeStability(objective, x);
  EXPECT_EQ(stable.Kind, CriticalPointKind::Stable);
  EXPECT_TRUE(stable.isStable());
  EXPECT_GT(stable.relativeEigenvalue(), 1e-3);
}

TEST(Stability, DenseAndLanczosAgree)
{
  // 400 sites (800 unknowns) near a CVT of the octagon, and at random sites
  // (indefinite): the shift-invert Lanczos value equals the dense one.
  const PolygonDomain domain = exampleThreeOctagon();
  PlanarCVTObjective objective(domain, Density(), 400);
  Eigen::VectorXd random = uniformSites(domain, 400, 5), converged = random;
  LBFGSOptimizer lbfgs;
  lbfgs.setGradientTolerance(1e-9);
  ASSERT_TRUE(lbfgs.minimize(objective, converged).converged());
  for (const Eigen::VectorXd* x : { &random, &converged })
  {
    Eigen::VectorXd g;
    Eigen::SparseMatrix<double> h;
    objective.evaluate(*x, g, &h);
    StabilityOptions dense, sparse;
    dense.DenseLimit = h.rows();
    sparse.DenseLimit = 10;
    const StabilityReport a = analyzeStability(h, dense), b = analyzeStability(h, sparse);
    EXPECT_EQ(a.Method, "dense");
    EXPECT_EQ(b.Method, "shift-invert Lanczos");
    EXPECT_TRUE(b.Converged);
    EXPECT_NEAR(a.SmallestEigenvalue, b.SmallestEigenvalue, 1e-8 * a.Scale);
    EXPECT_EQ(a.Kind, b.Kind);
  }
  EXPECT_EQ(analyzeStability(objective, random).Kind, CriticalPointKind::Unstable);
  EXPECT_EQ(analyzeStability(objective, converged).Kind, CriticalPointKind::Stable);
}

TEST(Stability, ToleranceSeparatesAZeroEigenvalue)
{
  // diag(1, 0, 2): the zero eigenvalue is "degenerate", not stable; shifted
  // by +-1e-3 the matrix is stable or unstable.
  for (double shift : { 0.0, 1e-3, -1e-3 })
  {
    Eigen::SparseMatrix<double> a(3, 3);
    a.insert(0, 0) = 1.0;
    a.insert(1, 1) = shift;
    a.insert(2, 2) = 2.0;
    const StabilityReport r = analyzeStability(a);
    EXPECT_DOUBLE_EQ(r.SmallestEigenvalue, shift);
    EXPECT_EQ(r.Scale, 2.0);
    EXPECT_EQ(r.Kind, shift == 0.0 ? CriticalPointKind::Degenerate
        : shift > 0.0              ? CriticalPointKind::Stable
                                   : CriticalPointKind::Unstable);
  }
}

TEST(Stability, RejectsBadInput)
{
  EXPECT_THROW(analyzeStability(Eigen::SparseMatrix<double>(2, 3)), InvalidArgumentError);
  Eigen::SparseMatrix<double> a(2, 2);
  a.insert(0, 0) = std::nan("");
  EXPECT_THROW(analyzeStability(a), NumericalError);
  StabilityOptions bad;
  bad.RelativeTolerance = -1.0;
  a.coeffRef(0, 0) = 1.0;
  EXPECT_THROW(analyzeStability(a, bad), InvalidArgumentError);
}
