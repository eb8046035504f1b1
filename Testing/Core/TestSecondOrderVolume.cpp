// The second-order methods on the 3D CVT energy (they see only the
// Objective): Newton converges quadratically and P-L-BFGS reaches the
// tolerance in a cube and in the non-convex L-shaped prism, the results are
// stable CVTs, Lloyd-Newton's Jacobian from the 3D Hessian matches finite
// differences.
#include "Objective/VolumeCVTObjective.h"
#include "Optimization/LloydMapJacobian.h"
#include "Optimization/OptimizerFactory.h"
#include "Optimization/Stability.h"
#include "Sampling/RandomSitesInVolume.h"

#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

using cvt::Density;
using cvt::Point3;
using cvt::PolyhedronDomain;
using namespace cvt::testing;

namespace
{
PolyhedronDomain unitCube()
{
  const Surface s = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  return PolyhedronDomain::fromSurface(s.Points, s.Triangles);
}
} // namespace

TEST(SecondOrderVolume, NewtonAndPLBFGSConvergeToStableCVTs)
{
  const Surface l = lShapedPrism();
  const PolyhedronDomain cube = unitCube();
  const PolyhedronDomain prism = PolyhedronDomain::fromSurface(l.Points, l.Triangles);
  for (const PolyhedronDomain* domain : { &cube, &prism })
  {
    for (cvt::Method method : { cvt::Method::Newton, cvt::Method::PLBFGS })
    {
      cvt::MethodParameters p;
      p.LBFGSMemory = 7;
      p.HessianUpdatePeriod = 10;
      p.GradientTolerance = 1e-12;
      p.MaximumIterations = 300;
      const auto optimizer = cvt::makeOptimizer(method, p);
      cvt::VolumeCVTObjective objective(*domain, Density(), 40);
      Eigen::VectorXd x = cvt::randomSitesInVolume(*domain, Density(), 40, 5);
      const cvt::OptimizationResult result = optimizer->minimize(objective, x);
      ASSERT_TRUE(result.converged()) << optimizer->name() << ": " << result.Message;
      for (Eigen::Index i = 0; i < 40; ++i)
      {
        EXPECT_TRUE(domain->contains(x.segment<3>(3 * i))) << optimizer->name() << " site " << i;
      }
      if (method == cvt::Method::Newton)
      {
        // The last steps above rounding contract super-linearly.
        const auto& h = result.History;
        ASSERT_GE(h.size(), 3u);
        const double r1 = h[h.size() - 2].GradientNorm / h[h.size() - 3].GradientNorm;
        const double r2 = h[h.size() - 1].GradientNorm / h[h.size() - 2].GradientNorm;
        EXPECT_LT(r2, 0.1 * r1) << optimizer->name();
      }
      EXPECT_EQ(cvt::analyzeStability(objective, x).Kind, cvt::CriticalPointKind::Stable)
        << optimizer->name();
    }
  }
}

TEST(SecondOrderVolume, LloydMapJacobianMatchesFiniteDifferences)
{
  const PolyhedronDomain cube = unitCube();
  cvt::VolumeCVTObjective objective(cube, Density(), 12);
  Eigen::VectorXd x = cvt::randomSitesInVolume(cube, Density(), 12, 9), g;
  Eigen::SparseMatrix<double> h;
  objective.evaluate(x, g, &h);
  const Eigen::MatrixXd jg = Eigen::MatrixXd(
    cvt::lloydResidualJacobian(h, x, objective.masses(), objective.centroids(), 3));
  const double step = 1e-6;
  Eigen::MatrixXd fd(x.size(), x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    const double xk = x[k];
    x[k] = xk + step;
    objective.evaluate(x, g);
    const Eigen::VectorXd plus = x - objective.centroids();
    x[k] = xk - step;
    objective.evaluate(x, g);
    const Eigen::VectorXd minus = x - objective.centroids();
    x[k] = xk;
    fd.col(k) = (plus - minus) / (2.0 * step);
  }
  EXPECT_LT((jg - fd).norm() / fd.norm(), 1e-5);
}

TEST(SecondOrderVolume, ObjectiveHandsOverTheDiagramsHessian)
{
  // compute(x, H) and evaluate(x, g, &H) move the diagram's Hessian into H
  // (no copy); H must be the very matrix of compute(x, true), also when H
  // held another matrix and on the second evaluation.
  const PolyhedronDomain cube = unitCube();
  const Eigen::VectorXd x = cvt::randomSitesInVolume(cube, Density(), 30, 3);
  cvt::RestrictedVoronoi3D rvd(cube, Density());
  rvd.compute(x, true);
  const Eigen::MatrixXd reference(rvd.hessian());
  ASSERT_GT(reference.norm(), 0.0);
  Eigen::SparseMatrix<double> taken(2, 2);
  taken.insert(0, 1) = 5.0;
  rvd.compute(x, taken);
  EXPECT_EQ(rvd.hessian().nonZeros(), 0);
  EXPECT_EQ((Eigen::MatrixXd(taken) - reference).cwiseAbs().maxCoeff(), 0.0);

  cvt::VolumeCVTObjective objective(cube, Density(), 30);
  Eigen::VectorXd g;
  for (int round = 0; round < 2; ++round)
  {
    Eigen::SparseMatrix<double> h(3, 3);
    h.insert(2, 2) = 1.0;
    objective.evaluate(x, g, &h);
    ASSERT_EQ(h.rows(), reference.rows());
    EXPECT_EQ((Eigen::MatrixXd(h) - reference).cwiseAbs().maxCoeff(), 0.0) << "round " << round;
  }
}
