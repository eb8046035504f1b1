#include "Remesh/SurfaceRemesher.h"

#include "Common/Errors.h"
#include "Objective/SurfaceCVTObjective.h"

#include <algorithm>
#include <cmath>

namespace cvt
{
namespace
{
// Rounds of moving free sites that reach the boundary onto it, and the
// iterations each round may take.
constexpr int BoundaryRounds = 3;
constexpr int BoundaryRoundIterations = 30;
} // namespace

SurfaceRemeshResult remeshSurface(const SurfaceDomain& domain, const Density& density,
  const SurfaceRemeshParameters& parameters, const Optimizer::IterationCallback& callback)
{
  if (parameters.TheMethod != Method::Lloyd && parameters.TheMethod != Method::LBFGS)
  {
    throw InvalidArgumentError(std::string("surface remeshing supports the methods Lloyd and "
                                           "LBFGS, not ") +
      toString(parameters.TheMethod));
  }
  if (!(parameters.RelativeGradientTolerance >= 0.0) || !std::isfinite(parameters.RelativeGradientTolerance))
  {
    throw InvalidArgumentError("the relative gradient tolerance must be finite and >= 0");
  }
  density.checkVertexCount(domain.vertices().size());

  SurfaceRemeshResult result;
  switch (parameters.Initial)
  {
    case SurfaceRemeshParameters::InitialSites::Random:
      result.Sites = randomSurfaceSites(
        domain, density, parameters.NumberOfSites, parameters.RandomSeed, parameters.CornerDefect);
      break;
    case SurfaceRemeshParameters::InitialSites::MeshVertices:
      result.Sites = vertexSurfaceSites(domain, parameters.CornerDefect);
      break;
    case SurfaceRemeshParameters::InitialSites::Given:
      result.Sites = projectedSurfaceSites(domain, parameters.GivenSites);
      break;
  }
  checkSurfaceSites(domain, result.Sites);

  Eigen::VectorXd& x = result.Sites.Positions;
  auto objective = std::make_unique<SurfaceCVTObjective>(domain, density, result.Sites.Constraints);
  Eigen::VectorXd gradient;
  objective->evaluate(x, gradient);

  MethodParameters method;
  method.LBFGSMemory = parameters.LBFGSMemory;
  method.MaximumIterations = parameters.MaximumIterations;
  method.GradientTolerance =
    std::max(parameters.GradientTolerance, parameters.RelativeGradientTolerance * gradient.norm());
  std::unique_ptr<Optimizer> optimizer = makeOptimizer(parameters.TheMethod, method);
  optimizer->setIterationCallback(callback);
  result.OptimizerName = optimizer->name();
  result.Optimization = optimizer->minimize(*objective, x);

  // A free site whose cell reaches the boundary would put a vertex off the
  // boundary into the remesh's boundary: the boundary sites are too sparse
  // there. Such sites join the boundary loop they reach and the
  // optimization goes on (a few rounds; each adds only what is missing).
  for (int round = 0; round < BoundaryRounds && result.Optimization.Reason != StopReason::Aborted; ++round)
  {
    objective->evaluate(x, gradient); // the cells at the returned sites
    const std::vector<int>& contacts = objective->diagram().boundaryContacts();
    int joined = 0;
    for (Eigen::Index i = 0; i < result.Sites.size(); ++i)
    {
      if (result.Sites.Constraints[i] == FreeSite && contacts[i] >= 0)
      {
        result.Sites.Constraints[i] = contacts[i];
        x.segment<3>(3 * i) = domain.closestBoundaryPoint(x.segment<3>(3 * i), contacts[i]).Position;
        ++joined;
      }
    }
    if (joined == 0)
    {
      break;
    }
    result.BoundarySitesAdded += joined;
    objective = std::make_unique<SurfaceCVTObjective>(domain, density, result.Sites.Constraints);
    optimizer->setMaximumIterations(std::min(parameters.MaximumIterations, BoundaryRoundIterations));
    const IterationRecord last = result.Optimization.History.back();
    OptimizationResult more = optimizer->minimize(*objective, x);
    for (std::size_t k = 1; k < more.History.size(); ++k)
    {
      IterationRecord row = more.History[k];
      row.Iteration += last.Iteration;
      row.Evaluations += last.Evaluations;
      row.Seconds += last.Seconds;
      result.Optimization.History.push_back(row);
    }
    result.Optimization.Reason = more.Reason;
    result.Optimization.Message = more.Message;
  }

  // One evaluation at the returned sites, keeping what the outputs need.
  RestrictedVoronoiSurface::Request request;
  request.DualTriangles = true;
  request.Pieces = parameters.KeepCells;
  objective->setRequest(request);
  result.Energy = objective->evaluate(x, result.Gradient);
  result.Masses = objective->masses();
  if (parameters.KeepCells)
  {
    result.Cells = objective->diagram().cellPieces();
  }
  const RestrictedDelaunaySurface mesh(objective->numberOfSites(), objective->diagram().dualTriangles());
  result.Triangles = mesh.triangles();
  result.Mesh = mesh.report();
  return result;
}

} // namespace cvt
