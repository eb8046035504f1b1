#include "Objective/VolumeCVTObjective.h"

#include "Common/Errors.h"

#include <algorithm>
#include <string>

namespace cvt
{

VolumeCVTObjective::VolumeCVTObjective(
  const PolyhedronDomain& domain, const Density& density, Eigen::Index sites)
  : Domain(domain), Sites(sites), Diagram(domain, density)
{
  if (sites < 1)
  {
    throw InvalidArgumentError("a volume CVT needs at least one site, got " + std::to_string(sites));
  }
}

double VolumeCVTObjective::evaluate(
  const Eigen::VectorXd& x, Eigen::VectorXd& gradient, Eigen::SparseMatrix<double>* hessian)
{
  if (x.size() != size())
  {
    throw InvalidArgumentError("expected " + std::to_string(size()) + " coordinates, got " +
      std::to_string(x.size()));
  }
  Diagram.compute(x, hessian != nullptr);
  Diagram.gradient(gradient);
  if (hessian)
  {
    *hessian = Diagram.hessian();
  }
  return Diagram.energy();
}

void VolumeCVTObjective::lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const
{
  const Eigen::VectorXd& c = Diagram.centroids();
  const Eigen::VectorXd& m = Diagram.masses();
  next.resize(x.size());
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    if (!(m[i] > 0.0) || c.size() != x.size())
    {
      next.segment<3>(3 * i) = x.segment<3>(3 * i);
      continue;
    }
    const Point3 ci = c.segment<3>(3 * i);
    next.segment<3>(3 * i) = Domain.isConvex() ? ci : Domain.closestPoint(ci);
  }
}

double VolumeCVTObjective::admissibleStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const
{
  double t = tMax;
  for (Eigen::Index i = 0; i < Sites && t > 0.0; ++i)
  {
    const Point3 direction = d.segment<3>(3 * i);
    if (direction.squaredNorm() == 0.0)
    {
      continue;
    }
    t = std::min(t, Domain.admissibleStep(x.segment<3>(3 * i), direction, t));
  }
  return std::max(0.0, t);
}

int VolumeCVTObjective::freezeBlockedSites(
  const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const
{
  int frozen = 0;
  for (Eigen::Index i = 0; i < Sites; ++i)
  {
    const Point3 direction = d.segment<3>(3 * i);
    if (direction.squaredNorm() > 0.0 &&
      Domain.admissibleStep(x.segment<3>(3 * i), direction, t) < BlockedStepFraction * t)
    {
      d.segment<3>(3 * i).setZero();
      ++frozen;
    }
  }
  return frozen;
}

bool VolumeCVTObjective::isAdmissible(const Eigen::VectorXd& x, Eigen::Index site) const
{
  return Domain.contains(Point3(x[3 * site], x[3 * site + 1], x[3 * site + 2]));
}

} // namespace cvt
