#include "Objective/SurfaceCVTObjective.h"

#include "Common/Errors.h"
#include "Sampling/SurfaceSites.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cvt
{

SurfaceCVTObjective::SurfaceCVTObjective(const SurfaceDomain& domain,
  const ConstraintCurves& curves, const Density& density, std::vector<int> constraints)
  : Domain(domain)
  , Curves(curves)
  , Constraints(std::move(constraints))
  // Lists reach half a cell size beyond the triangle a site is on.
  , Nearby(Domain, static_cast<Eigen::Index>(Constraints.size()),
      0.5 * std::sqrt(domain.area() / static_cast<double>(std::max<std::size_t>(Constraints.size(), 1))))
  , Diagram(domain, density)
  , CurveSegments(Constraints.size(), -1)
{
  if (Constraints.empty())
  {
    throw InvalidSitesError("a surface CVT needs at least one site");
  }
  if (curves.domain().numberOfTriangles() != domain.numberOfTriangles() ||
    curves.domain().numberOfVertices() != domain.numberOfVertices())
  {
    throw InvalidArgumentError("the constraint curves belong to another surface");
  }
  const int count = curves.size();
  for (std::size_t i = 0; i < Constraints.size(); ++i)
  {
    if (Constraints[i] < FixedSite || Constraints[i] >= count)
    {
      throw InvalidSitesError("site " + std::to_string(i) + " has constraint " +
        std::to_string(Constraints[i]) + ": neither free (-1), fixed (-2) nor one of the " +
        std::to_string(count) + " constraint curves");
    }
  }
}

SurfaceCVTObjective::SurfaceCVTObjective(
  const SurfaceDomain& domain, const Density& density, std::vector<int> constraints)
  : SurfaceCVTObjective(domain, ConstraintCurves(domain), density, std::move(constraints))
{
}

void SurfaceCVTObjective::setStepLimit(double cellSizes)
{
  if (!(cellSizes > 0.0) || !std::isfinite(cellSizes))
  {
    throw InvalidArgumentError(
      "the step limit must be finite and > 0 cell sizes, got " + std::to_string(cellSizes));
  }
  StepLimit = cellSizes;
}

double SurfaceCVTObjective::evaluate(
  const Eigen::VectorXd& x, Eigen::VectorXd& gradient, Eigen::SparseMatrix<double>* hessian)
{
  if (hessian)
  {
    throw InvalidArgumentError("the surface CVT energy has no Hessian implementation");
  }
  if (x.size() != size())
  {
    throw InvalidSitesError("expected " + std::to_string(size()) + " site coordinates, got " +
      std::to_string(x.size()));
  }
  // The same sites again (the remesher's first evaluation, then the
  // optimizer's at its start point; the cells at the returned sites, where
  // the line search's last trial already was): the diagram's results stand,
  // if it computed at least what is asked and nobody computed it since.
  const RestrictedVoronoiSurface::Request& last = LastRequest;
  if (LastValid && Diagram.statistics().Evaluations == LastEvaluations &&
    (!TheRequest.Pieces || last.Pieces) && (!TheRequest.DualTriangles || last.DualTriangles) &&
    x.size() == LastX.size() && (x.array() == LastX.array()).all())
  {
    gradient = LastGradient;
    return Diagram.energy();
  }
  LastValid = false;
  Diagram.compute(x, TheRequest);
  const Eigen::Index n = numberOfSites();
  SpatialGradient.resize(3 * n);
  gradient.resize(3 * n);
  const Eigen::VectorXd& masses = Diagram.masses();
  const Eigen::VectorXd& centroids = Diagram.centroids();
  const std::vector<int>& faces = Diagram.siteFaces();
  const std::vector<Eigen::Vector3d>& normals = Domain.normals();
  // Per site, in parallel (one site's result depends on nothing else).
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 512),
    [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
      {
        // dF/dx_i = 2 m_i (x_i - c_i), as RestrictedVoronoiSurface::gradient.
        SpatialGradient.segment<3>(3 * i) =
          2.0 * masses[i] * (x.segment<3>(3 * i) - centroids.segment<3>(3 * i));
        Eigen::Ref<Eigen::Vector3d> g = gradient.segment<3>(3 * i);
        g = SpatialGradient.segment<3>(3 * i);
        if (Constraints[i] == FixedSite)
        {
          g.setZero();
        }
        else if (Constraints[i] >= 0)
        {
          // Along the curve: the tangent of the segment the site is on.
          const CurvePoint b = Curves.closestPoint(x.segment<3>(3 * i), Constraints[i], CurveSegments[i]);
          CurveSegments[i] = b.Segment;
          const Eigen::Vector3d u = Curves.tangent(b.Curve, b.Segment);
          g = g.dot(u) * u;
        }
        else if (faces[i] >= 0)
        {
          const Eigen::Vector3d& normal = normals[faces[i]];
          g -= g.dot(normal) * normal; // paper eq. 7
        }
      }
    });
  LastX = x;
  LastGradient = gradient;
  LastRequest = TheRequest;
  LastEvaluations = Diagram.statistics().Evaluations;
  LastValid = true;
  return Diagram.energy();
}

Point3 SurfaceCVTObjective::project(Eigen::Index i, const Point3& p) const
{
  if (Constraints[i] >= 0)
  {
    // On an open line, short of the fixed sites at its ends.
    return Curves.closestInnerPoint(p, Constraints[i], CurveSegments[i]).Position;
  }
  const std::vector<int>& faces = Diagram.siteFaces();
  const int hint = static_cast<std::size_t>(i) < faces.size() ? faces[i] : -1;
  return Nearby.closestPoint(i, p, hint).Position;
}

void SurfaceCVTObjective::retract(Eigen::VectorXd& x) const
{
  const Eigen::Index n = numberOfSites();
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 256),
    [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
      {
        if (Constraints[i] != FixedSite) // a fixed site's direction is zero
        {
          x.segment<3>(3 * i) = project(i, x.segment<3>(3 * i));
        }
      }
    });
}

void SurfaceCVTObjective::lloydMap(const Eigen::VectorXd& x, Eigen::VectorXd& next) const
{
  const Eigen::Index n = numberOfSites();
  next.resize(x.size());
  const Eigen::VectorXd& m = Diagram.masses();
  const Eigen::VectorXd& c = Diagram.centroids();
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 256),
    [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
      {
        // The constrained centroid: the 3D centroid projected (Du et al.
        // 2003); an empty cell's site stays.
        next.segment<3>(3 * i) = m[i] > 0.0 && Constraints[i] != FixedSite
          ? project(i, c.segment<3>(3 * i))
          : Point3(x.segment<3>(3 * i));
      }
    });
}

double SurfaceCVTObjective::lineEndStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, Eigen::Index i) const
{
  const int curve = Constraints[i];
  if (curve < 0 || Curves.isClosed(curve))
  {
    return std::numeric_limits<double>::infinity(); // (before the norm: most sites are free)
  }
  const double move = d.segment<3>(3 * i).norm();
  if (move == 0.0)
  {
    return std::numeric_limits<double>::infinity();
  }
  // Half the way to the end it heads for, along the line.
  const CurvePoint b = Curves.closestPoint(x.segment<3>(3 * i), curve, CurveSegments[i]);
  const double along = d.segment<3>(3 * i).dot(Curves.tangent(curve, b.Segment));
  const double left = along > 0.0 ? Curves.length(curve) - b.ArcLength : b.ArcLength;
  return 0.5 * left / move;
}

int SurfaceCVTObjective::freezeBlockedSites(
  const Eigen::VectorXd& x, Eigen::VectorXd& d, double t) const
{
  int frozen = 0;
  for (Eigen::Index i = 0; i < numberOfSites(); ++i)
  {
    if (lineEndStep(x, d, i) < BlockedStepFraction * t)
    {
      d.segment<3>(3 * i).setZero();
      ++frozen;
    }
  }
  return frozen;
}

double SurfaceCVTObjective::admissibleStep(
  const Eigen::VectorXd& x, const Eigen::VectorXd& d, double tMax) const
{
  const Eigen::VectorXd& areas = Diagram.areas();
  const Eigen::Index n = numberOfSites();
  if (areas.size() != n)
  {
    return tMax; // not evaluated yet
  }
  // Sites with (nearly) empty cells may still move a fraction of a typical cell.
  const double floorArea = 0.25 * Domain.area() / static_cast<double>(n);
  // The smallest over the sites, in parallel: a minimum does not depend on
  // the order it is taken in.
  return tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, n, 1024), tMax,
    [&](const tbb::blocked_range<Eigen::Index>& r, double t) {
      for (Eigen::Index i = r.begin(); i != r.end(); ++i)
      {
        const double move = d.segment<3>(3 * i).norm();
        if (move > 0.0)
        {
          const double reach = StepLimit * std::sqrt(std::max(areas[i], floorArea));
          t = std::min(t, reach / move);
          t = std::min(t, lineEndStep(x, d, i));
        }
      }
      return t;
    },
    [](double a, double b) { return std::min(a, b); });
}

} // namespace cvt
