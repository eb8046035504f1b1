// vtkCVTFilter as a pipeline object: property defaults and clamping, the
// printed state, the ports and the output types. No CVT is computed here.
#include "vtkCVTFilter.h"

#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPlane.h"
#include "vtkPolyData.h"
#include "vtkSphere.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

TEST(CVTFilterProperties, DocumentedDefaults)
{
  vtkNew<vtkCVTFilter> filter;
  EXPECT_EQ(filter->GetMethod(), vtkCVTFilter::LBFGS);
  EXPECT_STREQ(filter->GetMethodAsString(), "LBFGS");
  EXPECT_EQ(filter->GetNumberOfSites(), 100);
  EXPECT_EQ(filter->GetRandomSeed(), 0u);
  EXPECT_EQ(filter->GetMaximumNumberOfIterations(), 1000);
  EXPECT_DOUBLE_EQ(filter->GetGradientTolerance(), 1e-7);
  EXPECT_EQ(filter->GetToleranceMode(), vtkCVTFilter::SCALED_TOLERANCE);
  EXPECT_EQ(filter->GetEffectiveGradientTolerance(), 0.0);
  EXPECT_EQ(filter->GetLBFGSMemory(), 7);
  EXPECT_EQ(filter->GetHessianUpdatePeriod(), 20);
  EXPECT_DOUBLE_EQ(filter->GetLloydNewtonSwitchTolerance(), 1e-6);
  EXPECT_TRUE(filter->GetComputeStability());
  EXPECT_EQ(filter->GetDensityFunction(), nullptr);
  EXPECT_EQ(filter->GetDensitySubdivisions(), 0);
  EXPECT_EQ(filter->GetDensityArrayName(), nullptr);
}

TEST(CVTFilterProperties, MethodsByName)
{
  vtkNew<vtkCVTFilter> filter;
  filter->SetMethodToLloyd();
  EXPECT_EQ(filter->GetMethod(), vtkCVTFilter::LLOYD);
  EXPECT_STREQ(filter->GetMethodAsString(), "Lloyd");
  filter->SetMethodToPLBFGS();
  EXPECT_STREQ(filter->GetMethodAsString(), "PLBFGS");
  filter->SetMethodToNewton();
  EXPECT_STREQ(filter->GetMethodAsString(), "Newton");
  filter->SetMethodToLloydNewton();
  EXPECT_STREQ(filter->GetMethodAsString(), "LloydNewton");
  filter->SetMethodToLBFGS();
  EXPECT_EQ(filter->GetMethod(), vtkCVTFilter::LBFGS);
  // Out-of-range values are clamped to the valid methods.
  filter->SetMethod(17);
  EXPECT_EQ(filter->GetMethod(), vtkCVTFilter::LLOYD_NEWTON);
  filter->SetMethod(-3);
  EXPECT_EQ(filter->GetMethod(), vtkCVTFilter::LLOYD);
}

TEST(CVTFilterProperties, ClampedRanges)
{
  vtkNew<vtkCVTFilter> filter;
  filter->SetMaximumNumberOfIterations(-5);
  EXPECT_EQ(filter->GetMaximumNumberOfIterations(), 0);
  filter->SetGradientTolerance(-1.0);
  EXPECT_EQ(filter->GetGradientTolerance(), 0.0);
  filter->SetLBFGSMemory(0);
  EXPECT_EQ(filter->GetLBFGSMemory(), 1);
  filter->SetDensitySubdivisions(9);
  EXPECT_EQ(filter->GetDensitySubdivisions(), 6);
  filter->SetHessianUpdatePeriod(-1);
  EXPECT_EQ(filter->GetHessianUpdatePeriod(), 0);
  filter->SetLloydNewtonSwitchTolerance(-1.0);
  EXPECT_EQ(filter->GetLloydNewtonSwitchTolerance(), 0.0);
}

TEST(CVTFilterProperties, PrintSelfShowsEveryProperty)
{
  vtkNew<vtkCVTFilter> filter;
  filter->SetDensityArrayName("rho");
  std::ostringstream os;
  filter->Print(os);
  const std::string text = os.str();
  for (const char* name : { "Method: LBFGS", "NumberOfSites: 100", "RandomSeed: 0",
         "MaximumNumberOfIterations: 1000", "GradientTolerance: 1e-07", "ToleranceMode: Scaled",
         "EffectiveGradientTolerance: 0", "LBFGSMemory: 7",
         "HessianUpdatePeriod: 20", "LloydNewtonSwitchTolerance: 1e-06", "ComputeStability: On",
         "DensityFunction: (none)", "DensitySubdivisions: 0", "DensityArrayName: rho" })
  {
    EXPECT_NE(text.find(name), std::string::npos) << "missing '" << name << "' in\n" << text;
  }
}

TEST(CVTFilterProperties, DensityFunctionIsReferencedAndPartOfMTime)
{
  vtkNew<vtkCVTFilter> filter;
  vtkNew<vtkSphere> sphere;
  const int before = sphere->GetReferenceCount();
  filter->SetDensityFunction(sphere);
  EXPECT_EQ(sphere->GetReferenceCount(), before + 1);
  const vtkMTimeType mtime = filter->GetMTime();
  sphere->SetRadius(3.0);
  EXPECT_GT(filter->GetMTime(), mtime);
  filter->SetDensityFunction(nullptr);
  EXPECT_EQ(sphere->GetReferenceCount(), before);
}

TEST(CVTFilterProperties, PortsAndOutputTypes)
{
  vtkNew<vtkCVTFilter> filter;
  EXPECT_EQ(filter->GetNumberOfInputPorts(), 2);
  EXPECT_EQ(filter->GetNumberOfOutputPorts(), 3);
  EXPECT_EQ(filter->GetInputPortInformation(1)->Get(vtkAlgorithm::INPUT_IS_OPTIONAL()), 1);

  vtkNew<vtkPolyData> domain;
  filter->SetInputData(domain);
  filter->UpdateDataObject();
  EXPECT_TRUE(vtkPolyData::SafeDownCast(filter->GetOutputDataObject(0)));
  EXPECT_TRUE(vtkPolyData::SafeDownCast(filter->GetOutputDataObject(1)));
  EXPECT_TRUE(vtkTable::SafeDownCast(filter->GetOutputDataObject(2)));
  EXPECT_EQ(filter->GetSitesOutput(), filter->GetOutputDataObject(1));
  EXPECT_EQ(filter->GetHistoryOutput(), filter->GetOutputDataObject(2));
}
