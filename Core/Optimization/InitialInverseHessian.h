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

  /// Called once per iteration k, before apply(), at the current iterate x
  /// with gradient g. s and y are the newest correction pair (null at k = 0).
  /// Returns the number of extra objective evaluations it made (e.g. to
  /// assemble a Hessian), so the optimizer can count them.
  virtual int prepare(Objective& objective, int k, const Eigen::VectorXd& x,
    const Eigen::VectorXd& g, const Eigen::VectorXd* s, const Eigen::VectorXd* y) = 0;

  /// d = H0 r.
  virtual void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const = 0;

  /// Suffix for the optimizer name, e.g. "" or ",20" for P-L-BFGS(M,T).
  virtual std::string describe() const { return std::string(); }
};

/// H0 = (s^T y / y^T y) I with the newest pair [Liu and Nocedal 1989]; at
/// k = 0 the identity (the line search then scales the first step).
class ScaledIdentityInverseHessian : public InitialInverseHessian
{
public:
  int prepare(Objective& objective, int k, const Eigen::VectorXd& x, const Eigen::VectorXd& g,
    const Eigen::VectorXd* s, const Eigen::VectorXd* y) override;
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override;

private:
  double Scale = 1.0;
};

} // namespace cvt

#endif
