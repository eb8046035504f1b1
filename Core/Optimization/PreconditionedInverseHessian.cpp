#include "Optimization/PreconditionedInverseHessian.h"

#include "Common/Errors.h"

#include <string>

namespace cvt
{

PreconditionedInverseHessian::PreconditionedInverseHessian(
  int period, ModifiedCholesky::Variant factorization)
  : Period(period)
  , Cholesky(factorization)
{
  if (period < 0)
  {
    throw InvalidArgumentError(
      "Hessian update period must be >= 0 (0: every iteration), got " + std::to_string(period));
  }
}

bool PreconditionedInverseHessian::needsHessian(int k, Eigen::Index n) const
{
  // The refresh condition of prepare(), k = 0 included.
  return k == 0 || Period == 0 || k % Period == 0 || !Cholesky.isFactorized() || Cholesky.rows() != n;
}

void PreconditionedInverseHessian::offerHessian(Eigen::SparseMatrix<double>& h)
{
  OfferedHessian = &h;
}

int PreconditionedInverseHessian::prepare(Objective& objective, int k, const Eigen::VectorXd& x,
  const Eigen::VectorXd& /*g*/, const VectorView* /*s*/, const VectorView* /*y*/)
{
  if (k == 0)
  {
    Refreshes = 0;
    ShiftedRefreshes = 0;
  }
  // Step (2) of the paper: refresh when T = 0 or k mod T = 0 (k = 0 always,
  // so apply() never runs without a factor).
  const bool refresh = Period == 0 || k % Period == 0 || !Cholesky.isFactorized() ||
    Cholesky.rows() != x.size();
  const Eigen::SparseMatrix<double>* const offer = OfferedHessian;
  OfferedHessian = nullptr; // an offer is for this call only
  const bool offered = offer && offer->rows() == x.size() && offer->cols() == x.size();
  if (!refresh)
  {
    return 0;
  }
  if (!objective.hasHessian())
  {
    throw InvalidArgumentError(
      "P-L-BFGS needs the exact Hessian, which this objective does not provide");
  }
  if (k == 0 || Cholesky.rows() != x.size())
  {
    // A new run: the ordering works on the graph of the sites. Restarted,
    // not rebuilt: the factor's buffers of the last run are reused.
    ModifiedCholesky::Parameters parameters;
    parameters.BlockSize = objective.dimension();
    Cholesky.restart(parameters);
  }
  if (!offered)
  {
    objective.evaluate(x, Gradient, &Hessian);
  }
  Cholesky.factorize(offered ? *offer : Hessian);
  ++Refreshes;
  if (Cholesky.statistics().Shift != 0.0)
  {
    ++ShiftedRefreshes;
  }
  return offered ? 0 : 1;
}

void PreconditionedInverseHessian::apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const
{
  Cholesky.solve(r, d);
}

} // namespace cvt
