// Reading the filters' point inputs (private to the module, not wrapped):
// coordinates as Eigen vectors, initial sites (present, finite), and the
// density point array with the checks
// every filter applies (present, numeric, one component, finite and > 0),
// so that vtkCVTFilter's planar and volume paths and vtkCCVTRemesher report
// a bad array in the same words.
#ifndef vtkCVTInputArrays_h
#define vtkCVTInputArrays_h

#include "Common/Errors.h"

#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"

#include <Eigen/Core>

#include <cmath>
#include <sstream>
#include <string>

namespace vtkCVTInputArrays
{

inline Eigen::Vector3d pointOf(vtkPoints* points, vtkIdType id)
{
  double p[3];
  points->GetPoint(id, p);
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

/// "(x, y, z)", for messages.
inline std::string describe(const Eigen::Vector3d& p)
{
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

/// The number of initial sites (input 1); throws cvt::InvalidSitesError
/// when there are none.
inline vtkIdType initialSiteCount(vtkPointSet* sites)
{
  const vtkIdType n = sites ? sites->GetNumberOfPoints() : 0;
  if (n == 0)
  {
    throw cvt::InvalidSitesError("the initial sites (input 1) have no points");
  }
  return n;
}

/// Initial site i; throws cvt::InvalidSitesError for a non-finite coordinate.
inline Eigen::Vector3d initialSite(vtkPointSet* sites, vtkIdType i)
{
  const Eigen::Vector3d p = pointOf(sites->GetPoints(), i);
  if (!p.allFinite())
  {
    throw cvt::InvalidSitesError(
      "initial site " + std::to_string(i) + " has a non-finite coordinate " + describe(p));
  }
  return p;
}

/// The density point array `name` of the input; throws
/// cvt::InvalidDensityError when it is missing, not numeric or has more
/// than one component.
inline vtkDataArray* densityArray(vtkDataSet* input, const char* name)
{
  vtkDataArray* values = input ? input->GetPointData()->GetArray(name) : nullptr;
  if (!values)
  {
    throw cvt::InvalidDensityError(std::string("the domain has no point array named '") + name +
      "' (DensityArrayName; numeric, one component)");
  }
  if (values->GetNumberOfComponents() != 1)
  {
    throw cvt::InvalidDensityError(std::string("the density array '") + name + "' has " +
      std::to_string(values->GetNumberOfComponents()) + " components; it needs 1");
  }
  return values;
}

/// The density at input point `id`; throws cvt::InvalidDensityError unless
/// it is finite and > 0.
inline double densityValue(vtkDataArray* values, const char* name, vtkIdType id)
{
  const double rho = values->GetTuple1(id);
  if (!std::isfinite(rho) || rho <= 0.0)
  {
    std::ostringstream msg;
    msg << "density array '" << name << "' must be finite and > 0, got " << rho << " at point "
        << id;
    throw cvt::InvalidDensityError(msg.str());
  }
  return rho;
}

} // namespace vtkCVTInputArrays

#endif
