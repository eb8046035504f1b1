// Conversion between VTK data objects and the vtkCVT Core for volume
// (3D) domains (private to the module, not wrapped, not installed): the
// counterpart of vtkCVTConversion.h, which holds the planar conversions and
// the history and summary outputs both paths share.
//
// A volume domain is a closed triangle surface (vtkPolyData; polygons are
// triangulated) or a tetrahedral mesh (vtkUnstructuredGrid of VTK_TETRA).
// Problems are thrown as the matching cvt::Error naming the VTK point or
// cell; the Core validates the rest (closed, manifold, no self-intersection,
// non-zero volume; tetrahedra re-oriented, degenerate ones refused).
#ifndef vtkCVTVolumeConversion_h
#define vtkCVTVolumeConversion_h

#include "Density/Density.h"
#include "Domain/PolyhedronDomain.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include "vtkType.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

class vtkDataObject;
class vtkImplicitFunction;
class vtkPointSet;
class vtkPolyData;
class vtkUnstructuredGrid;

namespace vtkCVTVolumeConversion
{

/// Why the polygons of `input` do not close a surface ("" when they do):
/// no polygons, lines or strips present, or an edge that bounds only one
/// polygon. Edges shared by more than two polygons count as closed here
/// (the Core reports them as non-manifold).
std::string whyNotClosed(vtkPolyData* input);

/// A volume domain read from VTK.
struct VolumeDomain
{
  std::unique_ptr<cvt::PolyhedronDomain> Domain;
  bool FromTetrahedra = false;
  /// The input point id of every vertex given to the Core (the Core's
  /// surface or mesh vertices come first, in this order). The identity
  /// unless the input has points no cell uses.
  std::vector<vtkIdType> PointIds;
};

/// Reads a closed surface (vtkPolyData) or a tetrahedral mesh
/// (vtkUnstructuredGrid of linear 3D cells, other than tetrahedra cut into
/// conforming tetrahedra by vtkDataSetTriangleFilter; its cells of lower
/// dimension, boundary faces, edges and points as mesh generators write
/// them, are left out; a grid without 3D cells is read as the closed
/// surface of its 2D cells).
VolumeDomain convertVolumeDomain(vtkDataObject* input);

/// The density: rho = 1 when neither is given; the named point array of a
/// tetrahedral mesh as vertex values (linear on each tetrahedron); or the
/// implicit function evaluated at points in space (single-threaded). A
/// point array on a surface domain is refused: vertex values on the
/// boundary do not define rho inside.
cvt::Density convertVolumeDensity(vtkDataObject* input, const VolumeDomain& domain,
  const char* arrayName, vtkImplicitFunction* function, int subdivisions);

/// The points of `sites`, stacked (x_0, y_0, z_0, x_1, ...), checked by
/// cvt::checkSitesInVolume (finite, inside, distinct).
Eigen::VectorXd convertVolumeSites(vtkPointSet* sites, const VolumeDomain& domain);

/// Output 0: one VTK_POLYHEDRON per cell piece (its own points, faces
/// oriented outward), cell data SiteId, Mass, Centroid, Energy.
void fillPolyhedra(
  const std::vector<cvt::RestrictedVoronoi3D::CellPiece>& pieces, vtkUnstructuredGrid* cells);

/// Output 1: the sites as vertices with point data Mass and Gradient.
void fillVolumeSites(const Eigen::VectorXd& sites, const Eigen::VectorXd& masses,
  const Eigen::VectorXd& gradient, vtkPolyData* output);

} // namespace vtkCVTVolumeConversion

#endif
