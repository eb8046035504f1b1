// The H0 step of the L-BFGS two-loop recursion (paper §4.2, step 3).
//
// L-BFGS applies M BFGS corrections to an initial inverse-Hessian estimate
// H0. The classic choice is the scaled identity (s^T y / y^T y) I; the
// preconditioned method P-L-BFGS (paper §4.3) instead solves with a
// positive-definite modification of the exact Hessian, refreshed every T
// iterations. Both are implementations of this interface.
#ifndef CVT_OPTIMIZATION_INITIALINVERSEHESSIAN_H
#define CVT_OPTIMIZATION_INITIALINVERSEHESSIAN_H

#include "Optimization/Objective.h"

#include <string>

namespace cvt
{

class InitialInverseHessian
{
public:
  virtual ~InitialInverseHessian() = default;

  /// A read-only view of a vector: the newest correction pair is passed as
  /// views into the optimizer's CorrectionMemory, without a copy.
  using VectorView = Eigen::Ref<const Eigen::VectorXd>;

  /// Called once per iteration k, before apply(), at the current iterate x
  /// with gradient g. s and y are the newest correction pair (null at k = 0).
  /// Returns the number of extra objective evaluations it made (e.g. to
  /// assemble a Hessian), so the optimizer can count them; any evaluation
  /// must be at x, so that the objective's state stays there.
  virtual int prepare(Objective& objective, int k, const Eigen::VectorXd& x,
    const Eigen::VectorXd& g, const VectorView* s, const VectorView* y) = 0;

  /// d = H0 r.
  virtual void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const = 0;

  /// Whether prepare() at iteration k (problem size n) will need the exact
  /// Hessian at x_k. The optimizer then evaluates x_k with the Hessian
  /// (every trial point of the line search that may become x_k) and hands
  /// it over by offerHessian(), so that prepare() does not evaluate x_k a
  /// second time. Default: never.
  virtual bool needsHessian(int /*k*/, Eigen::Index /*n*/) const { return false; }

  /// The Hessian at the x of the next prepare() call, from the objective's
  /// evaluation there; the callee may take h's storage (swap). Default:
  /// ignored.
  virtual void offerHessian(Eigen::SparseMatrix<double>& /*h*/) {}

  /// Whether apply() carries the scale of the inverse Hessian, so that the
  /// unit step is the natural first trial of the line search. A Hessian
  /// solve does; the scaled identity does not before its first pair (the
  /// optimizer then scales the first trial step itself).
  virtual bool isScaled() const { return true; }

  /// Suffix for the optimizer name, e.g. "" or ",20" for P-L-BFGS(M,T). A
  /// non-empty suffix names the method P-L-BFGS (a preconditioned H0).
  virtual std::string describe() const { return std::string(); }
};

/// H0 = (s^T y / y^T y) I with the newest pair [Liu and Nocedal 1989]; at
/// k = 0 the identity (the line search then scales the first step). Without
/// a new pair (memory just reset) it keeps the last scale.
class ScaledIdentityInverseHessian : public InitialInverseHessian
{
public:
  int prepare(Objective& objective, int k, const Eigen::VectorXd& x, const Eigen::VectorXd& g,
    const VectorView* s, const VectorView* y) override;
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override;
  bool isScaled() const override { return Scaled; }

  double scale() const { return Scale; }

private:
  double Scale = 1.0;
  bool Scaled = false;
};

} // namespace cvt

#endif
