// vtkCVTFilter::RepairLoops: loops that cross or share edges are refused
// by default and, with the property on, read as the boundary of their
// even-odd region, with a warning; valid loops give the same result either
// way.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"

#include <gtest/gtest.h>

using namespace cvttest;

namespace
{

// A self-crossing coast (a bow tie of two unit-area triangles) and two
// islands sharing an edge: even-odd area 2 + 2.
vtkSmartPointer<vtkPolyData> invalidMap()
{
  return polygons({ { { 0, 0 }, { 2, 2 }, { 2, 0 }, { 0, 2 } },
    { { 3, 0 }, { 4, 0 }, { 4, 1 }, { 3, 1 } }, { { 4, 0 }, { 5, 0 }, { 5, 1 }, { 4, 1 } } });
}

vtkSmartPointer<vtkCVTFilter> filterFor(vtkPolyData* domain, bool repair)
{
  auto f = vtkSmartPointer<vtkCVTFilter>::New();
  f->SetInputData(domain);
  f->SetNumberOfSites(40);
  f->SetRandomSeed(3);
  f->SetComputeStability(false);
  f->SetRepairLoops(repair);
  return f;
}

} // namespace

TEST(CVTFilterRepairLoops, RefusedByDefault)
{
  const auto f = filterFor(invalidMap(), false);
  EXPECT_FALSE(f->GetRepairLoops());
  vtkNew<ErrorObserver> messages;
  messages->observe(f);
  messages->observe(f->GetExecutive());
  EXPECT_EQ(f->GetExecutive()->Update(), 0);
  ASSERT_FALSE(messages->Errors.empty());
  EXPECT_NE(messages->errorText().find("intersect"), std::string::npos)
    << messages->errorText();
  EXPECT_NE(messages->errorText().find("RepairLoops"), std::string::npos)
    << "the error should say how to read such loops anyway:\n" << messages->errorText();
  auto* cells = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(cells, nullptr);
  EXPECT_EQ(cells->GetNumberOfCells(), 0);
}

TEST(CVTFilterRepairLoops, EvenOddRegionWithAWarning)
{
  const auto f = filterFor(invalidMap(), true);
  vtkNew<ErrorObserver> messages;
  messages->observe(f);
  messages->observe(f->GetExecutive());
  ASSERT_EQ(f->GetExecutive()->Update(), 1) << messages->errorText();
  EXPECT_TRUE(messages->Errors.empty()) << messages->errorText();
  ASSERT_EQ(messages->Warnings.size(), 1u);
  EXPECT_NE(messages->Warnings[0].find("even-odd"), std::string::npos) << messages->Warnings[0];

  auto* cells = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(cells, nullptr);
  EXPECT_NEAR(sum(cells->GetCellData()->GetArray("Mass")), 4.0, 1e-12);
  double area = 0.0;
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    area += polygonArea(cells, c);
  }
  EXPECT_NEAR(area, 4.0, 1e-12);
}

TEST(CVTFilterRepairLoops, ValidLoopsGiveTheSameResult)
{
  const auto domain = polygons({ { { 0, 0 }, { 3, 0 }, { 3, 2 }, { 0, 2 } },
    { { 1, 0.5 }, { 2, 0.5 }, { 2, 1.5 }, { 1, 1.5 } } });
  const auto strict = filterFor(domain, false);
  const auto repaired = filterFor(domain, true);
  vtkNew<ErrorObserver> messages;
  messages->observe(repaired);
  strict->Update();
  repaired->Update();
  EXPECT_TRUE(messages->Warnings.empty());
  const double* e0 = vtkDoubleArray::SafeDownCast(
    strict->GetOutputDataObject(0)->GetFieldData()->GetArray("Energy"))->GetPointer(0);
  const double* e1 = vtkDoubleArray::SafeDownCast(
    repaired->GetOutputDataObject(0)->GetFieldData()->GetArray("Energy"))->GetPointer(0);
  EXPECT_EQ(*e0, *e1);
}
