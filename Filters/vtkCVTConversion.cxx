#include "vtkCVTConversion.h"
#include "vtkCVTInputArrays.h"
#include "vtkCVTOutputArrays.h"

#include "Common/Errors.h"
#include "Sampling/RandomSites.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImplicitFunction.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkTypeInt64Array.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace vtkCVTConversion
{
using vtkCVTInputArrays::describe;
using vtkCVTInputArrays::pointOf;

namespace
{

// Relative planarity tolerance: distances from the fitted plane up to this
// fraction of the bounding-box diagonal are rounding (float coordinates
// carry about 6e-8 relative error), anything more is a non-planar domain.
constexpr double PlanarityTolerance = 1e-6;

// The ids of the points the domain's cells use, ascending.
std::vector<vtkIdType> usedPoints(vtkPolyData* input)
{
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  std::vector<char> used(static_cast<std::size_t>(numberOfPoints), 0);
  for (vtkCellArray* cells : { input->GetPolys(), input->GetLines() })
  {
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* ids;
      it->GetCurrentCell(n, ids);
      for (vtkIdType k = 0; k < n; ++k)
      {
        if (ids[k] < 0 || ids[k] >= numberOfPoints)
        {
          throw cvt::InvalidDomainError("domain cell " + std::to_string(it->GetCurrentCellId()) +
            " refers to point " + std::to_string(ids[k]) + ", but there are only " +
            std::to_string(numberOfPoints) + " points");
        }
        used[static_cast<std::size_t>(ids[k])] = 1;
      }
    }
  }
  std::vector<vtkIdType> result;
  for (std::size_t i = 0; i < used.size(); ++i)
  {
    if (used[i])
    {
      result.push_back(static_cast<vtkIdType>(i));
    }
  }
  return result;
}

// Least-squares plane of the used points (principal axes of their
// covariance; the normal is the axis of least variance). Throws only for
// non-finite coordinates; checkPlanar() tests the fit.
PlaneFrame fitPlane(vtkPoints* points, const std::vector<vtkIdType>& ids)
{
  PlaneFrame frame;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL);
  Eigen::Vector3d hi = -lo;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  bool sameZ = true;
  const double z0 = pointOf(points, ids.front()).z();
  for (vtkIdType id : ids)
  {
    const Eigen::Vector3d p = pointOf(points, id);
    if (!p.allFinite())
    {
      throw cvt::InvalidDomainError(
        "domain point " + std::to_string(id) + " has a non-finite coordinate " + describe(p));
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    mean += p;
    sameZ = sameZ && p.z() == z0;
  }
  mean /= static_cast<double>(ids.size());
  frame.Tolerance = PlanarityTolerance * (hi - lo).norm();

  if (sameZ)
  {
    frame.Origin = Eigen::Vector3d(0.0, 0.0, z0);
    return frame; // identity on (x, y)
  }

  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (vtkIdType id : ids)
  {
    const Eigen::Vector3d d = pointOf(points, id) - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  frame.IsAxisAligned = false;
  frame.Origin = mean;
  frame.Normal = eigen.eigenvectors().col(0).normalized(); // eigenvalues ascend
  frame.U = eigen.eigenvectors().col(2).normalized();
  frame.V = frame.Normal.cross(frame.U).normalized();
  return frame;
}

// The used point farthest from the frame's plane (id -1 when all are within
// its tolerance) and its distance.
std::pair<vtkIdType, double> farthestOffPlane(
  vtkPoints* points, const std::vector<vtkIdType>& ids, const PlaneFrame& frame)
{
  std::pair<vtkIdType, double> worst(-1, 0.0);
  if (frame.IsAxisAligned)
  {
    return worst; // all points share z
  }
  for (vtkIdType id : ids)
  {
    const double d = frame.distance(pointOf(points, id));
    if (d > frame.Tolerance && d > worst.second)
    {
      worst = { id, d };
    }
  }
  return worst;
}

void checkPlanar(vtkPoints* points, const std::vector<vtkIdType>& ids, const PlaneFrame& frame)
{
  const std::pair<vtkIdType, double> worst = farthestOffPlane(points, ids, frame);
  if (worst.first >= 0)
  {
    std::ostringstream msg;
    msg << "the domain is not planar: point " << worst.first << " "
        << describe(pointOf(points, worst.first)) << " is " << worst.second
        << " away from the best-fit plane (tolerance " << frame.Tolerance << ")";
    throw cvt::InvalidDomainError(msg.str());
  }
}

using Edge = std::pair<vtkIdType, vtkIdType>;

Edge makeEdge(vtkIdType a, vtkIdType b)
{
  return a < b ? Edge(a, b) : Edge(b, a);
}

// Chains undirected segments into closed loops of point ids; every point must
// end exactly two segments. Deterministic: loops start at their smallest id.
std::vector<std::vector<vtkIdType>> chainLoops(const std::vector<Edge>& segments, const char* what)
{
  std::map<vtkIdType, std::vector<vtkIdType>> neighbors;
  for (const Edge& e : segments)
  {
    neighbors[e.first].push_back(e.second);
    neighbors[e.second].push_back(e.first);
  }
  for (const auto& entry : neighbors)
  {
    if (entry.second.size() != 2)
    {
      std::ostringstream msg;
      msg << "the domain's " << what << " do not form closed loops: point " << entry.first
          << " ends " << entry.second.size() << " segments (each point must end exactly 2)";
      throw cvt::InvalidDomainError(msg.str());
    }
  }
  std::vector<std::vector<vtkIdType>> loops;
  std::set<vtkIdType> visited;
  for (const auto& entry : neighbors)
  {
    if (visited.count(entry.first))
    {
      continue;
    }
    std::vector<vtkIdType> loop;
    vtkIdType previous = -1;
    vtkIdType current = entry.first;
    while (!visited.count(current))
    {
      visited.insert(current);
      loop.push_back(current);
      const std::vector<vtkIdType>& next = neighbors[current];
      const vtkIdType forward = (next[0] != previous || next[0] == next[1]) ? next[0] : next[1];
      previous = current;
      current = forward;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// Appends the loop through the points `ids` to `loops`, remembering the ids.
void addLoop(vtkPoints* points, std::vector<vtkIdType> ids, PlanarDomain& domain,
  std::vector<cvt::PolygonLoop>& loops);

cvt::PolygonLoop toPlaneLoop(vtkPoints* points, const std::vector<vtkIdType>& ids,
  const PlaneFrame& frame)
{
  cvt::PolygonLoop loop;
  loop.reserve(ids.size());
  for (vtkIdType id : ids)
  {
    loop.push_back(frame.toPlane(pointOf(points, id)));
  }
  return loop;
}

void addLoop(vtkPoints* points, std::vector<vtkIdType> ids, PlanarDomain& domain,
  std::vector<cvt::PolygonLoop>& loops)
{
  loops.push_back(toPlaneLoop(points, ids, domain.Frame));
  domain.LoopPointIds.push_back(std::move(ids));
}

} // namespace

cvt::Point2 PlaneFrame::toPlane(const Eigen::Vector3d& p) const
{
  if (IsAxisAligned)
  {
    return cvt::Point2(p.x(), p.y());
  }
  const Eigen::Vector3d d = p - Origin;
  return cvt::Point2(d.dot(U), d.dot(V));
}

Eigen::Vector3d PlaneFrame::toSpace(const cvt::Point2& q) const
{
  if (IsAxisAligned)
  {
    return Eigen::Vector3d(q.x(), q.y(), Origin.z());
  }
  return Origin + q.x() * U + q.y() * V;
}

Eigen::Vector3d PlaneFrame::vectorToSpace(const cvt::Point2& v) const
{
  if (IsAxisAligned)
  {
    return Eigen::Vector3d(v.x(), v.y(), 0.0);
  }
  return v.x() * U + v.y() * V;
}

double PlaneFrame::distance(const Eigen::Vector3d& p) const
{
  return std::abs((p - Origin).dot(Normal));
}

bool isPlanarDomain(vtkPolyData* input)
{
  if (!input || input->GetNumberOfPoints() == 0 ||
    input->GetNumberOfPolys() + input->GetNumberOfLines() == 0)
  {
    return true;
  }
  try
  {
    const std::vector<vtkIdType> ids = usedPoints(input);
    if (ids.empty())
    {
      return true;
    }
    const PlaneFrame frame = fitPlane(input->GetPoints(), ids);
    return farthestOffPlane(input->GetPoints(), ids, frame).first < 0;
  }
  catch (const cvt::Error&)
  {
    return true; // unreadable: convertPlanarDomain says why
  }
}

PlanarDomain convertPlanarDomain(vtkPolyData* input, bool keepTriangulation, bool repairLoops)
{
  const cvt::PolygonDomain::LoopReading reading = repairLoops
    ? cvt::PolygonDomain::LoopReading::EvenOdd
    : cvt::PolygonDomain::LoopReading::Strict;
  if (!input || input->GetNumberOfPoints() == 0 ||
    input->GetNumberOfPolys() + input->GetNumberOfLines() == 0)
  {
    throw cvt::InvalidDomainError(
      "the domain is empty: it needs polygons or closed polyline loops");
  }
  if (input->GetNumberOfStrips() > 0)
  {
    throw cvt::InvalidDomainError(
      "the domain has triangle strips, which are not supported (apply vtkTriangleFilter)");
  }
  vtkPoints* points = input->GetPoints();
  const std::vector<vtkIdType> ids = usedPoints(input);
  if (ids.empty())
  {
    throw cvt::InvalidDomainError("the domain's cells have no points");
  }

  PlanarDomain result;
  result.Frame = fitPlane(points, ids);
  checkPlanar(points, ids, result.Frame);

  // A polygon mesh shares edges between polygons; boundary loops never do.
  std::map<Edge, int> edgeUse;
  bool allTriangles = true;
  {
    auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* cell;
      it->GetCurrentCell(n, cell);
      allTriangles = allTriangles && n == 3;
      for (vtkIdType k = 0; k < n; ++k)
      {
        ++edgeUse[makeEdge(cell[k], cell[(k + 1) % n])];
      }
    }
  }
  result.FromMesh = std::any_of(
    edgeUse.begin(), edgeUse.end(), [](const std::pair<const Edge, int>& e) { return e.second > 1; });

  if (result.FromMesh)
  {
    // Lines along the mesh's own edges (a mesher's boundary and interface
    // curves, as Gmsh writes them beside the triangles) add nothing to the
    // region and are left out; a line off the mesh would be a loop of its own.
    auto lineIt = vtk::TakeSmartPointer(input->GetLines()->NewIterator());
    for (lineIt->GoToFirstCell(); !lineIt->IsDoneWithTraversal(); lineIt->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* cell;
      lineIt->GetCurrentCell(n, cell);
      for (vtkIdType k = 0; k + 1 < n; ++k)
      {
        if (cell[k] != cell[k + 1] && !edgeUse.count(makeEdge(cell[k], cell[k + 1])))
        {
          std::ostringstream msg;
          msg << "the domain mixes a polygon mesh with line loops (line cell "
              << lineIt->GetCurrentCellId() << "'s segment (" << cell[k] << ", " << cell[k + 1]
              << ") is not an edge of the mesh); give one or the other";
          throw cvt::InvalidDomainError(msg.str());
        }
      }
    }
    std::vector<Edge> boundary;
    for (const auto& e : edgeUse)
    {
      if (e.second > 2)
      {
        std::ostringstream msg;
        msg << "the domain mesh is not manifold: edge (" << e.first.first << ", "
            << e.first.second << ") is shared by " << e.second << " polygons";
        throw cvt::InvalidDomainError(msg.str());
      }
      if (e.second == 1)
      {
        boundary.push_back(e.first);
      }
    }
    if (keepTriangulation)
    {
      if (!allTriangles)
      {
        throw cvt::InvalidDomainError("a density array on a polygon mesh needs triangles; "
                                      "the domain has other polygons (apply vtkTriangleFilter)");
      }
      // Compact the used points; the mesh becomes the domain's triangulation.
      std::unordered_map<vtkIdType, int> index;
      std::vector<cvt::Point2> planePoints;
      for (vtkIdType id : ids)
      {
        index[id] = static_cast<int>(planePoints.size());
        planePoints.push_back(result.Frame.toPlane(pointOf(points, id)));
      }
      result.MeshPointIds = ids;
      std::vector<std::array<int, 3>> triangles;
      auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
      for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
      {
        vtkIdType n;
        const vtkIdType* cell;
        it->GetCurrentCell(n, cell);
        triangles.push_back({ index[cell[0]], index[cell[1]], index[cell[2]] });
      }
      result.Domain = std::make_unique<cvt::PolygonDomain>(
        cvt::PolygonDomain::fromTriangulation(planePoints, triangles));
      return result;
    }
    std::vector<cvt::PolygonLoop> loops;
    for (std::vector<vtkIdType>& loop : chainLoops(boundary, "mesh boundary edges"))
    {
      addLoop(points, std::move(loop), result, loops);
    }
    result.Domain = std::make_unique<cvt::PolygonDomain>(loops, reading);
    return result;
  }

  // Loops: every polygon is one; a polyline whose ends coincide is one; the
  // segments of open polylines are chained into loops.
  std::vector<cvt::PolygonLoop> loops;
  auto polyIt = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
  for (polyIt->GoToFirstCell(); !polyIt->IsDoneWithTraversal(); polyIt->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* cell;
    polyIt->GetCurrentCell(n, cell);
    addLoop(points, std::vector<vtkIdType>(cell, cell + n), result, loops);
  }
  std::vector<Edge> segments;
  auto lineIt = vtk::TakeSmartPointer(input->GetLines()->NewIterator());
  for (lineIt->GoToFirstCell(); !lineIt->IsDoneWithTraversal(); lineIt->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* cell;
    lineIt->GetCurrentCell(n, cell);
    if (n >= 2 &&
      (cell[0] == cell[n - 1] || pointOf(points, cell[0]) == pointOf(points, cell[n - 1])))
    {
      addLoop(points, std::vector<vtkIdType>(cell, cell + n - 1), result, loops);
      continue;
    }
    for (vtkIdType k = 0; k + 1 < n; ++k)
    {
      if (cell[k] != cell[k + 1])
      {
        segments.push_back(makeEdge(cell[k], cell[k + 1]));
      }
    }
  }
  if (!segments.empty())
  {
    for (std::vector<vtkIdType>& loop : chainLoops(segments, "lines"))
    {
      addLoop(points, std::move(loop), result, loops);
    }
  }
  result.Domain = std::make_unique<cvt::PolygonDomain>(loops, reading);
  return result;
}

cvt::Density convertDensity(vtkPolyData* input, const PlanarDomain& domain,
  const char* arrayName, vtkImplicitFunction* function, int subdivisions)
{
  const bool hasArray = arrayName && *arrayName;
  if (hasArray && function)
  {
    throw cvt::InvalidDensityError(
      "both DensityFunction and DensityArrayName are set; choose one density");
  }
  if (function)
  {
    const PlaneFrame frame = domain.Frame;
    // The Core passes plane points (x, y, 0); rho is evaluated in space.
    return cvt::Density::function(
      [function, frame](const Eigen::Vector3d& q) {
        Eigen::Vector3d p = frame.toSpace(cvt::Point2(q.x(), q.y()));
        return function->EvaluateFunction(p.data());
      },
      subdivisions, /*threadSafe=*/false);
  }
  if (!hasArray)
  {
    return cvt::Density();
  }

  vtkDataArray* values = vtkCVTInputArrays::densityArray(input, arrayName);
  // Every triangulation vertex is an input point (no Steiner points); the
  // Core says which loop vertex or mesh point it came from.
  const std::vector<cvt::Point2>& vertices = domain.Domain->triangulationVertices();
  const std::vector<cvt::PolygonDomain::VertexSource>& sources =
    domain.Domain->triangulationVertexSources();
  if (sources.size() != vertices.size())
  {
    throw cvt::InvalidDensityError("the domain triangulation does not say where its vertices "
                                   "come from; cannot place the density array");
  }
  auto inputPointOf = [&domain](const cvt::PolygonDomain::VertexSource& source) -> vtkIdType {
    if (source.Loop < 0)
    {
      return source.Vertex >= 0 &&
          source.Vertex < static_cast<int>(domain.MeshPointIds.size())
        ? domain.MeshPointIds[static_cast<std::size_t>(source.Vertex)]
        : -1;
    }
    if (source.Loop >= static_cast<int>(domain.LoopPointIds.size()))
    {
      return -1;
    }
    const std::vector<vtkIdType>& loop = domain.LoopPointIds[static_cast<std::size_t>(source.Loop)];
    return source.Vertex >= 0 && source.Vertex < static_cast<int>(loop.size())
      ? loop[static_cast<std::size_t>(source.Vertex)]
      : -1;
  };
  std::vector<double> vertexValues;
  vertexValues.reserve(vertices.size());
  for (std::size_t k = 0; k < vertices.size(); ++k)
  {
    const vtkIdType id = inputPointOf(sources[k]);
    if (id < 0)
    {
      throw cvt::InvalidDensityError("the density array cannot be placed: triangulation vertex " +
        std::to_string(k) + " has no input point");
    }
    vertexValues.push_back(vtkCVTInputArrays::densityValue(values, arrayName, id));
  }
  cvt::Density density = cvt::Density::piecewiseLinear(std::move(vertexValues));
  density.checkVertexCount(vertices.size());
  return density;
}

Eigen::VectorXd convertSites(vtkPointSet* sites, const PlanarDomain& domain)
{
  const vtkIdType n = vtkCVTInputArrays::initialSiteCount(sites);
  Eigen::VectorXd x(2 * n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const Eigen::Vector3d p = vtkCVTInputArrays::initialSite(sites, i);
    const double d = domain.Frame.distance(p);
    if (d > domain.Frame.Tolerance)
    {
      std::ostringstream msg;
      msg << "initial site " << i << " " << describe(p) << " is " << d
          << " away from the domain's plane (tolerance " << domain.Frame.Tolerance << ")";
      throw cvt::InvalidSitesError(msg.str());
    }
    x.segment<2>(2 * i) = domain.Frame.toPlane(p);
  }
  cvt::checkSites(*domain.Domain, x);
  return x;
}

void fillCells(const std::vector<cvt::RestrictedVoronoi2D::CellPiece>& pieces,
  const PlaneFrame& frame, vtkPolyData* cells)
{
  vtkIdType numberOfPoints = 0;
  for (const auto& piece : pieces)
  {
    numberOfPoints += static_cast<vtkIdType>(piece.Vertices.size());
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numberOfPoints);
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(static_cast<vtkIdType>(pieces.size()), numberOfPoints);

  const vtkIdType n = static_cast<vtkIdType>(pieces.size());
  vtkCVTOutputArrays::CellArrays arrays(n);

  std::vector<vtkIdType> ids;
  vtkIdType next = 0;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const auto& piece = pieces[static_cast<std::size_t>(c)];
    ids.clear();
    for (const cvt::Point2& q : piece.Vertices)
    {
      const Eigen::Vector3d p = frame.toSpace(q);
      points->SetPoint(next, p.data());
      ids.push_back(next++);
    }
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    arrays.set(c, piece.Site, piece.Mass, frame.toSpace(piece.Centroid), piece.Energy);
  }
  cells->SetPoints(points);
  cells->SetPolys(polys);
  arrays.addTo(cells);
}

void fillSites(const Eigen::VectorXd& sites, const Eigen::VectorXd& masses,
  const Eigen::VectorXd& gradient, const PlaneFrame& frame, vtkPolyData* output)
{
  vtkCVTOutputArrays::fillSitePoints(
    static_cast<vtkIdType>(sites.size() / 2),
    [&](vtkIdType i) { return frame.toSpace(sites.segment<2>(2 * i)); }, masses,
    [&](vtkIdType i) { return frame.vectorToSpace(gradient.segment<2>(2 * i)); }, output);
}

void fillHistory(const std::vector<cvt::IterationRecord>& history, vtkTable* table)
{
  const vtkIdType rows = static_cast<vtkIdType>(history.size());
  vtkNew<vtkIntArray> iteration;
  iteration->SetName("Iteration");
  iteration->SetNumberOfTuples(rows);
  vtkNew<vtkDoubleArray> energy;
  energy->SetName("Energy");
  energy->SetNumberOfTuples(rows);
  vtkNew<vtkDoubleArray> gradientNorm;
  gradientNorm->SetName("GradientNorm");
  gradientNorm->SetNumberOfTuples(rows);
  vtkNew<vtkTypeInt64Array> evaluations;
  evaluations->SetName("Evaluations");
  evaluations->SetNumberOfTuples(rows);
  vtkNew<vtkDoubleArray> seconds;
  seconds->SetName("Seconds");
  seconds->SetNumberOfTuples(rows);
  for (vtkIdType r = 0; r < rows; ++r)
  {
    const cvt::IterationRecord& row = history[static_cast<std::size_t>(r)];
    iteration->SetValue(r, row.Iteration);
    energy->SetValue(r, row.Energy);
    gradientNorm->SetValue(r, row.GradientNorm);
    evaluations->SetValue(r, row.Evaluations);
    seconds->SetValue(r, row.Seconds);
  }
  table->AddColumn(iteration);
  table->AddColumn(energy);
  table->AddColumn(gradientNorm);
  table->AddColumn(evaluations);
  table->AddColumn(seconds);
}

void addSummary(double energy, double gradientNorm, const cvt::OptimizationResult& result,
  const char* optimizerName, vtkFieldData* fieldData)
{
  auto addNumber = [fieldData](const char* name, double value) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fieldData->AddArray(a);
  };
  auto addString = [fieldData](const char* name, const std::string& value) {
    vtkNew<vtkStringArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fieldData->AddArray(a);
  };
  addNumber("Energy", energy);
  addNumber("GradientNorm", gradientNorm);
  {
    vtkNew<vtkIntArray> a;
    a->SetName("Iterations");
    a->InsertNextValue(result.History.empty() ? 0 : result.final().Iteration);
    fieldData->AddArray(a);
  }
  {
    vtkNew<vtkTypeInt64Array> a;
    a->SetName("Evaluations");
    a->InsertNextValue(result.History.empty() ? 0 : result.final().Evaluations);
    fieldData->AddArray(a);
  }
  addString("StopReason", cvt::toString(result.Reason));
  addString("StopMessage", result.Message);
  addString("Optimizer", optimizerName);
}

} // namespace vtkCVTConversion
