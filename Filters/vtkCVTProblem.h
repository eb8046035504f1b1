// One CVT problem as vtkCVTFilter reads it from its inputs (private to the
// module, not wrapped, not installed): a planar or a volume domain with its
// density, the matching Core objective, and the conversions of the sites
// and of the results. vtkCVTFilter::RequestData drives every kind the same
// way (initial sites, optimizer, outputs); the kind-specific conversions
// live in vtkCVTConversion (planar) and vtkCVTVolumeConversion (volume).
#ifndef vtkCVTProblem_h
#define vtkCVTProblem_h

#include "Density/Density.h"
#include "Optimization/Objective.h"

#include "vtkType.h"

#include <Eigen/Core>

#include <memory>
#include <string>

class vtkDataObject;
class vtkImplicitFunction;
class vtkPointSet;
class vtkPolyData;

class vtkCVTProblem
{
public:
  enum class Kind
  {
    Planar, ///< polygons in a plane: cells are a vtkPolyData
    Volume  ///< a closed surface or tetrahedra: cells are a vtkUnstructuredGrid
  };

  /// The rule of vtkCVTFilter's class comment: a vtkUnstructuredGrid is a
  /// volume (tetrahedra); a vtkPolyData whose points lie in one plane is
  /// planar; one that is not planar is a volume when its polygons close a
  /// surface; a grid (vtkCVTGridConversion) is a volume when its cells are
  /// 3D. Anything else (empty data, an open non-planar surface, other
  /// types) is Planar here, and New() reports what is wrong. Never throws.
  static Kind kindOf(vtkDataObject* input);

  /// The VTK type of output 0 for a kind.
  static const char* cellsTypeName(Kind kind);

  /// Reads the domain and the density (throws the matching cvt::Error).
  /// `repairLoops`: see vtkCVTFilter::RepairLoops (planar domains).
  static std::unique_ptr<vtkCVTProblem> New(vtkDataObject* input, const char* densityArrayName,
    vtkImplicitFunction* densityFunction, int densitySubdivisions, bool repairLoops = false);

  virtual ~vtkCVTProblem() = default;

  virtual Kind kind() const = 0;

  /// What the domain's reading changed that the user should be warned of
  /// (the even-odd repair of loops); empty when nothing.
  virtual std::string domainWarning() const { return {}; }

  /// Coordinates per site: 2 (plane coordinates) or 3.
  int dimension() const { return kind() == Kind::Volume ? 3 : 2; }

  /// The points of `sites` (input 1), checked; without them `count` random
  /// sites by rho from `seed`.
  virtual Eigen::VectorXd initialSites(vtkPointSet* sites, vtkIdType count, vtkTypeUInt64 seed) = 0;

  /// The CVT energy of `numberOfSites` sites (made on the first call, owned
  /// by the problem).
  virtual cvt::Objective& objective(Eigen::Index numberOfSites) = 0;

  /// |Omega|: the area of a planar domain (in its plane) or the volume of a
  /// volume domain; the density rho on it.
  virtual double measure() const = 0;
  virtual const cvt::Density& density() const = 0;

  /// Output 0 (of cellsTypeName(kind())) and output 1 from the objective's
  /// last evaluation, which must be at `x`.
  virtual void fillCells(vtkDataObject* cells) = 0;
  virtual void fillSites(
    const Eigen::VectorXd& x, const Eigen::VectorXd& gradient, vtkPolyData* sites) = 0;
};

#endif
