// The H0 of P-L-BFGS(M, T) (paper §4.3): a solve with the positive-definite
// modification Ĥ of the exact Hessian, refreshed every T iterations.
//
// The paper's pseudo code, with flag = true (P-L-BFGS):
//   (2) at iterations k with T = 0 or k mod T = 0, construct the Hessian and
//       apply the modified Cholesky algorithm to obtain Ĥ;
//   (5) if flag = true, solve Ĥ d_k = r; else d_k = (s^T y / y^T y) r.
// `flag` is set once in step (1) and selects the method, not the iteration:
// step (5) tests flag alone, so between two refreshes d_k is the solve with
// the Ĥ of the last refresh (the factor is kept), and the scaled identity is
// the H0 of plain L-BFGS (flag = false) only. This is also what §4.3 says in
// words: "T means that the initial Hessian estimate H0 is updated using the
// exact Hessian once every T iterations" — H0 is *updated* every T
// iterations, i.e. kept in between, and the BFGS pairs correct the stale Ĥ.
//
// prepare() assembles the Hessian at the current iterate by one extra
// objective evaluation (returned as 1 so that the optimizer counts it); it
// is at x, so the objective's state stays there. An optimizer that asks
// needsHessian() evaluates x_k with the Hessian itself and hands it over
// (offerHessian()); the refresh then costs no evaluation of its own.
#ifndef CVT_OPTIMIZATION_PRECONDITIONEDINVERSEHESSIAN_H
#define CVT_OPTIMIZATION_PRECONDITIONEDINVERSEHESSIAN_H

#include "Optimization/InitialInverseHessian.h"
#include "Optimization/ModifiedCholesky.h"

namespace cvt
{

class PreconditionedInverseHessian : public InitialInverseHessian
{
public:
  /// period = T >= 0 (0: refresh every iteration). Throws InvalidArgumentError
  /// for a negative period.
  explicit PreconditionedInverseHessian(int period = 20,
    ModifiedCholesky::Variant factorization = ModifiedCholesky::Variant::ShiftedLDLT);

  int period() const { return Period; }

  /// Throws InvalidArgumentError when the objective has no Hessian,
  /// NumericalError when Ĥ cannot be factored.
  int prepare(Objective& objective, int k, const Eigen::VectorXd& x, const Eigen::VectorXd& g,
    const VectorView* s, const VectorView* y) override;

  /// True at the iterations that refresh (k mod T = 0, or no factor of
  /// size n yet).
  bool needsHessian(int k, Eigen::Index n) const override;
  /// Read by the next prepare(), which then factors it instead of
  /// evaluating the objective again (and counts no extra evaluation). h is
  /// not copied or taken: it must stay unchanged until that prepare() (as
  /// in LBFGSOptimizer, which calls prepare() right after), and it keeps its
  /// storage, so the optimizer's one Hessian buffer serves every refresh
  /// (a second buffer would be first touched at the second refresh: page
  /// faults of ~20 us per 4 KB on virtual machines).
  void offerHessian(Eigen::SparseMatrix<double>& h) override;

  /// d = Ĥ^-1 r with the Ĥ of the last refresh.
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override;

  bool isScaled() const override { return true; }

  /// ",T": names the optimizer P-L-BFGS(M,T).
  std::string describe() const override { return "," + std::to_string(Period); }

  /// Hessians assembled and factored so far, and of those how many needed a
  /// shift (the Hessian was not positive definite).
  int refreshes() const { return Refreshes; }
  int shiftedRefreshes() const { return ShiftedRefreshes; }

  const ModifiedCholesky& factorization() const { return Cholesky; }

private:
  int Period;
  ModifiedCholesky Cholesky;
  Eigen::VectorXd Gradient;
  Eigen::SparseMatrix<double> Hessian;
  int Refreshes = 0;
  int ShiftedRefreshes = 0;
  // The Hessian at the next prepare()'s x, from offerHessian(); Hessian is
  // used only by a refresh without an offer.
  const Eigen::SparseMatrix<double>* OfferedHessian = nullptr;
};

} // namespace cvt

#endif
