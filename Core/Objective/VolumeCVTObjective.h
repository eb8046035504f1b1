// The CVT energy of n sites in a polyhedral domain (paper eq. 1, in 3D).
//
// Wraps RestrictedVoronoi3D as an Objective: F, its gradient
// 2 m_i (x_i - c_i) and, for the second-order methods, the exact Hessian.
// Step control keeps sites inside the domain: admissibleStep() returns the
// largest step for which every site stays in the closed domain along its
// segment. The Lloyd map sends a site to its centroid; in a non-convex
// domain the centroid can fall outside, then the site moves to the nearest
// domain point instead.
#ifndef CVT_OBJECTIVE_VOLUMECVTOBJECTIVE_H
#define CVT_OBJECTIVE_VOLUMECVTOBJECTIVE_H

#include "Optimization/Objective.h"
#include "Voronoi/RestrictedVoronoi3D.h"

namespace cvt
{

class VolumeCVTObjective : public Objective
{
public:
  VolumeCVTObjective(const PolyhedronDomain& domain, const Density& density, Eigen::Index sites);

  int dimension() const override { return 3; }
  Eigen::Index numberOfSites() const override { return Sites; }

  using Objective::evaluate;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
    Eigen::SparseMatrix<double>* hessian) override;

  const Eigen::VectorXd& masses() const override { return Diagram.masses(); }
  const Eigen::VectorXd& centroids() const override { return Diagram.centroids(); }
  void lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const override;
  double admissibleStep(
    const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const override;
  int freezeBlockedSites(const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const override;
  bool isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const override;
  bool hasHessian() const override { return true; }

  const PolyhedronDomain& domain() const { return Domain; }
  const RestrictedVoronoi3D& diagram() const { return Diagram; }

private:
  const PolyhedronDomain& Domain;
  Eigen::Index Sites;
  RestrictedVoronoi3D Diagram;
};

} // namespace cvt

#endif
