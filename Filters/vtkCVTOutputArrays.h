// The arrays every vtkCVT output carries (private to the module, not
// wrapped), so that the planar, volume and surface outputs name, fill and
// activate them the same way: per cell of a tessellation SiteId, Mass,
// Centroid and Energy (Mass active); per site Mass and Gradient (Mass and
// Gradient active).
#ifndef vtkCVTOutputArrays_h
#define vtkCVTOutputArrays_h

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <Eigen/Core>

namespace vtkCVTOutputArrays
{

/// SiteId, Mass, Centroid and Energy of `cells` cells.
class CellArrays
{
public:
  explicit CellArrays(vtkIdType cells)
  {
    SiteIds->SetName("SiteId");
    SiteIds->SetNumberOfTuples(cells);
    Masses->SetName("Mass");
    Masses->SetNumberOfTuples(cells);
    Centroids->SetName("Centroid");
    Centroids->SetNumberOfComponents(3);
    Centroids->SetNumberOfTuples(cells);
    Energies->SetName("Energy");
    Energies->SetNumberOfTuples(cells);
  }

  void set(vtkIdType cell, vtkIdType site, double mass, const Eigen::Vector3d& centroid,
    double energy)
  {
    SiteIds->SetValue(cell, site);
    Masses->SetValue(cell, mass);
    Centroids->SetTuple(cell, centroid.data());
    Energies->SetValue(cell, energy);
  }

  void addTo(vtkDataSet* output) const
  {
    vtkCellData* data = output->GetCellData();
    data->AddArray(SiteIds);
    data->AddArray(Masses);
    data->AddArray(Centroids);
    data->AddArray(Energies);
    data->SetActiveScalars("Mass");
  }

private:
  vtkNew<vtkIdTypeArray> SiteIds;
  vtkNew<vtkDoubleArray> Masses;
  vtkNew<vtkDoubleArray> Centroids;
  vtkNew<vtkDoubleArray> Energies;
};

/// `output` = n vertices at position(i) with point arrays Mass (masses[i])
/// and Gradient (gradient(i)); position and gradient give Eigen::Vector3d.
template <typename Position, typename Gradient>
void fillSitePoints(vtkIdType n, Position&& position, const Eigen::VectorXd& masses,
  Gradient&& gradient, vtkPolyData* output)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  verts->AllocateExact(n, n);
  vtkNew<vtkDoubleArray> mass;
  mass->SetName("Mass");
  mass->SetNumberOfTuples(n);
  vtkNew<vtkDoubleArray> grad;
  grad->SetName("Gradient");
  grad->SetNumberOfComponents(3);
  grad->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const Eigen::Vector3d p = position(i);
    points->SetPoint(i, p.data());
    verts->InsertNextCell(1, &i);
    mass->SetValue(i, masses[i]);
    const Eigen::Vector3d g = gradient(i);
    grad->SetTuple(i, g.data());
  }
  output->SetPoints(points);
  output->SetVerts(verts);
  output->GetPointData()->AddArray(mass);
  output->GetPointData()->AddArray(grad);
  output->GetPointData()->SetActiveScalars("Mass");
  output->GetPointData()->SetActiveVectors("Gradient");
}

} // namespace vtkCVTOutputArrays

#endif
