// Lloyd's method [Lloyd 1982]: move every site to the centroid of its cell.
//
// A gradient descent with the diagonal step 1/(2 m_i) that decreases F
// monotonically with no line search [Du et al. 1999]; linear convergence.
// Stops on |grad F| <= tolerance, the iteration budget, a stagnated iterate
// (no coordinate would move by more than 4 ulps of the largest coordinate:
// a fixed point to working precision), or abort. One evaluation per
// iteration; the objective's state is at the returned x.
#ifndef CVT_OPTIMIZATION_LLOYDOPTIMIZER_H
#define CVT_OPTIMIZATION_LLOYDOPTIMIZER_H

#include "Optimization/Optimizer.h"

namespace cvt
{

class LloydOptimizer : public Optimizer
{
public:
  std::string name() const override { return "Lloyd"; }
  OptimizationResult minimize(Objective& objective, Eigen::VectorXd& x) override;
};

} // namespace cvt

#endif
