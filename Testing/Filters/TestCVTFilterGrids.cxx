// vtkCVTFilter on images and structured grids (vtkCVTGridConversion): a
// one-layer image is a planar domain, a voxel image or a 3D grid a volume,
// and their point scalars can be the density. Oracles: areas, volumes and
// integrals of linear densities over boxes, which the triangle and
// tetrahedron meshes of the grids integrate exactly.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <functional>

using namespace cvttest;

namespace
{

vtkSmartPointer<vtkCVTFilter> runOn(vtkDataObject* domain, vtkIdType sites, ErrorObserver* errors,
  const char* densityArray = nullptr)
{
  auto f = vtkSmartPointer<vtkCVTFilter>::New();
  f->SetInputData(domain);
  f->SetNumberOfSites(sites);
  f->SetMaximumNumberOfIterations(30);
  f->SetDensityArrayName(densityArray);
  errors->observe(f);
  errors->observe(f->GetExecutive());
  f->Update();
  return f;
}

vtkSmartPointer<vtkImageData> image(int nx, int ny, int nz, double spacing, const double origin[3])
{
  auto im = vtkSmartPointer<vtkImageData>::New();
  im->SetDimensions(nx, ny, nz);
  im->SetSpacing(spacing, spacing, spacing);
  im->SetOrigin(origin[0], origin[1], origin[2]);
  return im;
}

// A point array `name` of rho at the points.
template <typename Array = vtkDoubleArray>
void addDensity(vtkDataSet* grid, const char* name, const std::function<double(const double*)>& rho)
{
  vtkNew<Array> values;
  values->SetName(name);
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    values->InsertNextTuple1(rho(grid->GetPoint(p)));
  }
  grid->GetPointData()->AddArray(values);
}

double totalMass(vtkDataObject* cells)
{
  auto* mass = vtkDataSet::SafeDownCast(cells)->GetCellData()->GetArray("Mass");
  EXPECT_NE(mass, nullptr);
  return mass ? sum(mass) : 0.0;
}

} // namespace

// 21 x 11 pixels corners: the rectangle [0, 2] x [0, 1] at z = 0.5, with
// rho = 1 + x, whose integral is 4: a planar domain, more sites where rho
// is larger.
TEST(CVTFilterGrids, OneLayerImageIsAPlanarDomainWithItsDensity)
{
  const double origin[3] = { 0.0, 0.0, 0.5 };
  vtkSmartPointer<vtkImageData> im = image(21, 11, 1, 0.1, origin);
  addDensity(im, "rho", [](const double* x) { return 1.0 + x[0]; });
  vtkNew<ErrorObserver> errors;
  vtkSmartPointer<vtkCVTFilter> f = runOn(im, 60, errors, "rho");
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
  auto* cells = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(cells, nullptr) << "a one-layer image gives polygons";
  EXPECT_NEAR(totalMass(cells), 4.0, 1e-10);
  double area = 0.0;
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    area += std::abs(polygonArea(cells, c));
  }
  EXPECT_NEAR(area, 2.0, 1e-10);
  vtkPolyData* sites = f->GetSitesOutput();
  ASSERT_EQ(sites->GetNumberOfPoints(), 60);
  int right = 0;
  for (vtkIdType i = 0; i < 60; ++i)
  {
    const double* x = sites->GetPoint(i);
    EXPECT_NEAR(x[2], 0.5, 1e-12);
    EXPECT_TRUE(x[0] >= 0.0 && x[0] <= 2.0 && x[1] >= 0.0 && x[1] <= 1.0) << "site " << i;
    right += x[0] > 1.0;
  }
  EXPECT_GT(right, 30); // 5/8 of the mass is in x > 1
}

// An image one sample thick along x lies in a yz plane (VTK's own triangle
// filter gives no cells for it).
TEST(CVTFilterGrids, ImageInAnotherPlane)
{
  const double origin[3] = { 3.0, -1.0, 0.0 };
  vtkSmartPointer<vtkImageData> im = image(1, 11, 6, 0.1, origin);
  vtkNew<ErrorObserver> errors;
  vtkSmartPointer<vtkCVTFilter> f = runOn(im, 20, errors);
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
  vtkDataObject* cells = f->GetOutputDataObject(0);
  ASSERT_TRUE(cells->IsA("vtkPolyData"));
  EXPECT_NEAR(totalMass(cells), 0.5, 1e-10); // 1 x 0.5
  for (vtkIdType i = 0; i < 20; ++i)
  {
    EXPECT_NEAR(f->GetSitesOutput()->GetPoint(i)[0], 3.0, 1e-12);
  }
}

// 5 x 4 x 3 voxel corners at spacing 0.5: the box [0, 2] x [0, 1.5] x
// [0, 1], volume 3; unsigned char scalars i + 1 (i the x index), that is
// rho = 1 + 2x, whose integral is 3 + 2 * 2 * 1.5 = 9.
TEST(CVTFilterGrids, VoxelImageIsAVolumeWithItsDensity)
{
  const double origin[3] = { 0.0, 0.0, 0.0 };
  vtkSmartPointer<vtkImageData> im = image(5, 4, 3, 0.5, origin);
  addDensity<vtkUnsignedCharArray>(im, "I", [](const double* x) { return 1.0 + x[0] / 0.5; });
  vtkNew<ErrorObserver> errors;
  vtkSmartPointer<vtkCVTFilter> f = runOn(im, 40, errors, "I");
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
  auto* cells = vtkUnstructuredGrid::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(cells, nullptr) << "a voxel image gives polyhedra";
  EXPECT_NEAR(totalMass(cells), 9.0, 1e-10);
  vtkPolyData* sites = f->GetSitesOutput();
  ASSERT_EQ(sites->GetNumberOfPoints(), 40);
  int right = 0;
  for (vtkIdType i = 0; i < 40; ++i)
  {
    right += sites->GetPoint(i)[0] > 1.0;
  }
  EXPECT_GT(right, 20); // 2/3 of the mass is in x > 1
}

// Uneven spacing (rectilinear) and a sheared box (structured): the volumes.
TEST(CVTFilterGrids, RectilinearAndStructuredGridsAreVolumes)
{
  auto rectilinear = vtkSmartPointer<vtkRectilinearGrid>::New();
  rectilinear->SetDimensions(4, 2, 3);
  vtkNew<vtkDoubleArray> x, y, z;
  for (double v : { 0.0, 0.1, 0.5, 1.5 })
  {
    x->InsertNextValue(v);
  }
  for (double v : { 0.0, 1.0 })
  {
    y->InsertNextValue(v);
  }
  for (double v : { 0.0, 0.3, 1.0 })
  {
    z->InsertNextValue(v);
  }
  rectilinear->SetXCoordinates(x);
  rectilinear->SetYCoordinates(y);
  rectilinear->SetZCoordinates(z);
  vtkNew<ErrorObserver> errors;
  vtkSmartPointer<vtkCVTFilter> f = runOn(rectilinear, 15, errors);
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
  EXPECT_TRUE(f->GetOutputDataObject(0)->IsA("vtkUnstructuredGrid"));
  EXPECT_NEAR(totalMass(f->GetOutputDataObject(0)), 1.5, 1e-10);

  // The unit cube sheared by x += 0.5 z: volume 1.
  auto structured = vtkSmartPointer<vtkStructuredGrid>::New();
  structured->SetDimensions(3, 3, 3);
  vtkNew<vtkPoints> points;
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        points->InsertNextPoint(0.5 * i + 0.25 * k, 0.5 * j, 0.5 * k);
      }
    }
  }
  structured->SetPoints(points);
  errors->clear();
  vtkSmartPointer<vtkCVTFilter> g = runOn(structured, 15, errors);
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
  EXPECT_TRUE(g->GetOutputDataObject(0)->IsA("vtkUnstructuredGrid"));
  EXPECT_NEAR(totalMass(g->GetOutputDataObject(0)), 1.0, 1e-10);
}

TEST(CVTFilterGrids, LineOfSamplesIsNamedAndGivesEmptyOutputs)
{
  const double origin[3] = { 0.0, 0.0, 0.0 };
  vtkSmartPointer<vtkImageData> im = image(7, 1, 1, 1.0, origin);
  vtkNew<ErrorObserver> errors;
  vtkSmartPointer<vtkCVTFilter> f = runOn(im, 5, errors);
  ASSERT_FALSE(errors->Errors.empty());
  EXPECT_NE(errors->errorText().find("only 1D cells"), std::string::npos) << errors->errorText();
  EXPECT_EQ(f->GetSitesOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(vtkDataSet::SafeDownCast(f->GetOutputDataObject(0))->GetNumberOfCells(), 0);
}
