#include "Remesh/SurfaceRemesher.h"

#include "Common/Errors.h"
#include "Objective/SurfaceCVTObjective.h"
#include "Remesh/TipInsertion.h"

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
// Feature lines shorter than this many site spacings are left out.
constexpr double MinimumFeatureLineSpacings = 4.0;

// Per site, a feature line its cell reaches, or -1: the lowest-numbered
// line on which one of its pieces has an edge (both ends of a piece edge
// within rounding of a feature edge of the piece's triangle).
std::vector<int> featureLineContacts(const ConstraintCurves& curves,
  const std::vector<RestrictedVoronoiSurface::CellPiece>& pieces, int sites)
{
  std::vector<int> contacts(static_cast<std::size_t>(sites), -1);
  const SurfaceDomain& domain = curves.domain();
  const double tolerance = 1e-9 * domain.diagonal();
  for (const RestrictedVoronoiSurface::CellPiece& piece : pieces)
  {
    const Triangle& t = domain.triangles()[piece.Face];
    for (int k = 0; k < 3; ++k)
    {
      const int c = curves.curveOfEdge(piece.Face, k);
      if (c < curves.numberOfBoundaryLoops() || (contacts[piece.Site] >= 0 && contacts[piece.Site] <= c))
      {
        continue; // not a feature edge, or a lower line already found
      }
      const Point3& a = domain.vertices()[t[k]];
      const Eigen::Vector3d u = (domain.vertices()[t[(k + 1) % 3]] - a).normalized();
      const auto onEdge = [&](const Point3& p) { return (p - a).cross(u).norm() <= tolerance; };
      const std::size_t n = piece.Vertices.size();
      for (std::size_t m = 0; m < n; ++m)
      {
        const Point3& p = piece.Vertices[m];
        const Point3& q = piece.Vertices[(m + 1) % n];
        if (onEdge(p) && onEdge(q) && (q - p).norm() > tolerance)
        {
          contacts[piece.Site] = c;
          break;
        }
      }
    }
  }
  return contacts;
}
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
  // Feature lines shorter than a few spacings h of the sites (hexagonal
  // cells of (sqrt 3 / 2) h^2 covering the area) are not kept: at most one
  // site would sit on them, and the fixed sites at their ends would crowd
  // the cells around (the coarse bunny's 45-degree edges make lines of 1 to
  // 3 mesh edges: at 5000 sites, kept from 2 spacings on they lower the
  // smallest angle from 38.8 to 26 degrees, and from 3 spacings on they make
  // the remesh at 1500 sites non-manifold; fandisk's creases are longer).
  const double sites = parameters.Initial == SurfaceRemeshParameters::InitialSites::Random
    ? static_cast<double>(std::max<long long>(parameters.NumberOfSites, 1))
    : parameters.Initial == SurfaceRemeshParameters::InitialSites::MeshVertices
    ? static_cast<double>(domain.numberOfVertices())
    : static_cast<double>(std::max<Eigen::Index>(parameters.GivenSites.size() / 3, 1));
  const double spacing = std::sqrt(2.0 * domain.area() / (std::sqrt(3.0) * sites));
  ConstraintCurves curves(domain, parameters.FeatureAngle,
    surfaceCorners(domain, parameters.CornerDefect), MinimumFeatureLineSpacings * spacing);

  SurfaceRemeshResult result;
  if (!(parameters.MaximumFixedSiteFraction >= 0.0))
  {
    throw InvalidArgumentError("the maximum fraction of fixed sites must be >= 0");
  }
  const long long fixed = static_cast<long long>(curves.fixedVertices().size());
  if (parameters.MaximumFixedSiteFraction < 1.0 && fixed > SurfaceRemeshParameters::MinimumNoisyFixedSites &&
    static_cast<double>(fixed) > parameters.MaximumFixedSiteFraction * sites)
  {
    // Noise, not creases (see MaximumFixedSiteFraction): boundary loops only.
    result.NoisyFixedSites = fixed;
    result.NoisyFeatureLines = curves.numberOfFeatureLines();
    curves = ConstraintCurves(domain);
  }
  result.FeatureEdges = curves.numberOfFeatureEdges();
  result.FeatureLines = curves.numberOfFeatureLines();
  switch (parameters.Initial)
  {
    case SurfaceRemeshParameters::InitialSites::Random:
      result.Sites =
        randomSurfaceSites(domain, curves, density, parameters.NumberOfSites, parameters.RandomSeed);
      break;
    case SurfaceRemeshParameters::InitialSites::MeshVertices:
      result.Sites = vertexSurfaceSites(domain, curves);
      break;
    case SurfaceRemeshParameters::InitialSites::Given:
      result.Sites = projectedSurfaceSites(domain, curves, parameters.GivenSites);
      break;
  }
  checkSurfaceSites(curves, result.Sites);
  result.FixedSites = std::count(result.Sites.Constraints.begin(), result.Sites.Constraints.end(), FixedSite);

  Eigen::VectorXd& x = result.Sites.Positions;
  auto objective =
    std::make_unique<SurfaceCVTObjective>(domain, curves, density, result.Sites.Constraints);
  Eigen::VectorXd gradient;
  objective->evaluate(x, gradient);

  MethodParameters method;
  method.LBFGSMemory = parameters.LBFGSMemory;
  method.MaximumIterations = parameters.MaximumIterations;
  method.GradientTolerance =
    std::max(parameters.GradientTolerance, parameters.RelativeGradientTolerance * gradient.norm());
  std::unique_ptr<Optimizer> optimizer = makeOptimizer(parameters.TheMethod, method);
  // The callback sees the rows of the merged history: a later round's rows
  // continue the numbering, and its start (the previous round's end, with
  // new constraints) is not reported again.
  IterationRecord offset; // zero in the first round
  bool laterRound = false;
  if (callback)
  {
    optimizer->setIterationCallback([&](const IterationRecord& row) {
      if (laterRound && row.Iteration == 0)
      {
        return true;
      }
      IterationRecord shifted = row;
      shifted.Iteration += offset.Iteration;
      shifted.Evaluations += offset.Evaluations;
      shifted.Seconds += offset.Seconds;
      return callback(shifted);
    });
  }
  result.OptimizerName = optimizer->name();
  result.Optimization = optimizer->minimize(*objective, x);

  // A free site whose cell reaches the boundary would put a vertex off the
  // boundary into the remesh's boundary, and one whose cell reaches a
  // feature line gives triangles across the crease: the curve sites are too
  // sparse there. Such sites join the curve they reach and the
  // optimization goes on (a few rounds; each adds only what is missing).
  const bool features = curves.numberOfFeatureLines() > 0;
  for (int round = 0; round < BoundaryRounds && result.Optimization.Reason != StopReason::Aborted; ++round)
  {
    RestrictedVoronoiSurface::Request pieces;
    pieces.Pieces = features;
    objective->setRequest(pieces);
    objective->evaluate(x, gradient); // the cells at the returned sites
    std::vector<int> contacts = objective->diagram().boundaryContacts();
    if (features)
    {
      const std::vector<int> lines = featureLineContacts(curves, objective->diagram().cellPieces(),
        static_cast<int>(result.Sites.size()));
      for (std::size_t i = 0; i < contacts.size(); ++i)
      {
        contacts[i] = contacts[i] >= 0 ? contacts[i] : lines[i];
      }
    }
    int joined = 0;
    for (Eigen::Index i = 0; i < result.Sites.size(); ++i)
    {
      // (Not onto a boundary loop shorter than a spacing: the sampling
      // leaves those out, Sampling/SurfaceSites.h.)
      if (result.Sites.Constraints[i] == FreeSite && contacts[i] >= 0 &&
        !(curves.isBoundaryLoop(contacts[i]) && curves.length(contacts[i]) < spacing))
      {
        result.Sites.Constraints[i] = contacts[i]; // curve l is boundary loop l
        x.segment<3>(3 * i) = curves.closestInnerPoint(x.segment<3>(3 * i), contacts[i]).Position;
        result.BoundarySitesAdded += curves.isBoundaryLoop(contacts[i]);
        result.FeatureSitesAdded += !curves.isBoundaryLoop(contacts[i]);
        ++joined;
      }
    }
    if (joined == 0)
    {
      break;
    }
    objective =
      std::make_unique<SurfaceCVTObjective>(domain, curves, density, result.Sites.Constraints);
    optimizer->setMaximumIterations(std::min(parameters.MaximumIterations, BoundaryRoundIterations));
    const IterationRecord last = result.Optimization.History.back();
    offset = last;
    laterRound = true;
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
  result.SitesWithSeveralComponents = objective->diagram().statistics().SitesWithSeveralComponents;
  result.StrayCellComponents = objective->diagram().statistics().StrayComponents;
  std::vector<std::array<int, 3>> duals = objective->diagram().dualTriangles();
  result.TipsInserted = insertIsolatedTips(result.Sites, curves, duals);
  const RestrictedDelaunaySurface mesh(objective->numberOfSites(), duals);
  result.Triangles = mesh.triangles();
  result.Mesh = mesh.report();
  return result;
}

} // namespace cvt
