// Conversion between VTK data objects and the vtkCVT Core (private to the
// module, not wrapped, not installed).
//
// The filters stay thin: they call these functions to turn their inputs into
// Core problems (domain, density, sites) and Core results into VTK outputs.
// Every problem with the input is thrown as the matching cvt::Error with a
// message naming the VTK point or cell, which the filter forwards through
// vtkErrorMacro.
#ifndef vtkCVTConversion_h
#define vtkCVTConversion_h

#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Optimization/OptimizationResult.h"
#include "Voronoi/RestrictedVoronoi2D.h"

#include "vtkType.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

class vtkDataArray;
class vtkFieldData;
class vtkImplicitFunction;
class vtkPointSet;
class vtkPolyData;
class vtkTable;

namespace vtkCVTConversion
{

/// An orthonormal frame of the plane of a planar domain: a point p of the
/// plane has plane coordinates ((p - Origin).U, (p - Origin).V). When the
/// domain lies in a plane z = const the frame is the identity on (x, y), so
/// coordinates pass through unrounded.
struct PlaneFrame
{
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d U = Eigen::Vector3d::UnitX();
  Eigen::Vector3d V = Eigen::Vector3d::UnitY();
  Eigen::Vector3d Normal = Eigen::Vector3d::UnitZ();
  bool IsAxisAligned = true; ///< plane z = Origin.z, coordinates (x, y)
  double Tolerance = 0.0;    ///< largest accepted distance from the plane

  cvt::Point2 toPlane(const Eigen::Vector3d& p) const;
  Eigen::Vector3d toSpace(const cvt::Point2& q) const;
  Eigen::Vector3d vectorToSpace(const cvt::Point2& v) const;
  double distance(const Eigen::Vector3d& p) const;
};

/// A planar domain read from a vtkPolyData, with its plane.
struct PlanarDomain
{
  PlaneFrame Frame;
  std::unique_ptr<cvt::PolygonDomain> Domain;
  /// True when the input was a polygon mesh (polygons sharing edges); false
  /// for polygon / polyline loops.
  bool FromMesh = false;
  /// The input point id of every vertex of the loops given to the Core
  /// (LoopPointIds[loop][vertex]), or of every point given to
  /// PolygonDomain::fromTriangulation (MeshPointIds[k]): how per-point data
  /// reaches the domain's triangulation vertices.
  std::vector<std::vector<vtkIdType>> LoopPointIds;
  std::vector<vtkIdType> MeshPointIds;
};

/// Whether the points that the cells of `input` use lie in one plane, within
/// the tolerance convertPlanarDomain() accepts (1e-6 of the bounding-box
/// diagonal). Inputs it cannot read (empty, bad point ids, non-finite
/// points) count as planar, so that convertPlanarDomain() names the problem.
bool isPlanarDomain(vtkPolyData* input);

/// Reads the domain: fits its plane (throws InvalidDomainError when the
/// points are not coplanar or not finite), then either takes polygons and
/// closed polylines as boundary loops or, for a polygon mesh, its boundary.
/// With `keepTriangulation` a triangle mesh becomes the domain's own
/// triangulation (PolygonDomain::fromTriangulation), so that a point array
/// can define a piecewise-linear density on it. With `repairLoops`, loops
/// that cross or overlap are read as the boundary of their even-odd region
/// (PolygonDomain::LoopReading::EvenOdd) instead of refused.
PlanarDomain convertPlanarDomain(
  vtkPolyData* input, bool keepTriangulation, bool repairLoops = false);

/// The density: rho = 1 when neither is given; the named point array of
/// `input` as vertex values on the domain's triangulation; or the implicit
/// function evaluated in space at the plane points (single-threaded).
cvt::Density convertDensity(vtkPolyData* input, const PlanarDomain& domain,
  const char* arrayName, vtkImplicitFunction* function, int subdivisions);

/// The points of `sites` in plane coordinates, stacked (x_0, y_0, x_1, ...).
/// Throws InvalidSitesError for no points, non-finite coordinates or points
/// off the domain's plane; then cvt::checkSites (inside, distinct).
Eigen::VectorXd convertSites(vtkPointSet* sites, const PlanarDomain& domain);

/// Output 0: one polygon per cell piece with cell data SiteId, Mass,
/// Centroid, Energy.
void fillCells(const std::vector<cvt::RestrictedVoronoi2D::CellPiece>& pieces,
  const PlaneFrame& frame, vtkPolyData* cells);

/// Output 1: the sites as vertices with point data Mass and Gradient.
void fillSites(const Eigen::VectorXd& sites, const Eigen::VectorXd& masses,
  const Eigen::VectorXd& gradient, const PlaneFrame& frame, vtkPolyData* output);

/// Output 2: Iteration, Energy, GradientNorm, Evaluations, Seconds.
void fillHistory(const std::vector<cvt::IterationRecord>& history, vtkTable* table);

/// The final state as field data: Energy, GradientNorm, Iterations,
/// Evaluations, StopReason, StopMessage, Optimizer.
void addSummary(double energy, double gradientNorm, const cvt::OptimizationResult& result,
  const char* optimizerName, vtkFieldData* fieldData);

} // namespace vtkCVTConversion

#endif
