#include "vtkCVTProblem.h"

#include "vtkCVTConversion.h"
#include "vtkCVTGridConversion.h"
#include "vtkCVTPointSpread.h"
#include "vtkCVTVolumeConversion.h"

#include "Common/Errors.h"
#include "Objective/PlanarCVTObjective.h"
#include "Objective/VolumeCVTObjective.h"
#include "Sampling/RandomSites.h"
#include "Sampling/RandomSitesInVolume.h"

#include "vtkPolyData.h"
#include "vtkUnstructuredGrid.h"

#include <string>

namespace
{

bool wantsDensityArray(const char* name)
{
  return name && *name;
}

class PlanarProblem : public vtkCVTProblem
{
public:
  PlanarProblem(vtkPolyData* input, const char* arrayName, vtkImplicitFunction* function,
    int subdivisions, bool repairLoops)
    : Domain(vtkCVTConversion::convertPlanarDomain(input, wantsDensityArray(arrayName), repairLoops))
    , Rho(vtkCVTConversion::convertDensity(input, Domain, arrayName, function, subdivisions))
  {
  }

  Kind kind() const override { return Kind::Planar; }

  std::string domainWarning() const override { return Domain.Domain->repairReport(); }

  Eigen::VectorXd initialSites(vtkPointSet* sites, vtkIdType count, vtkTypeUInt64 seed) override
  {
    return sites ? vtkCVTConversion::convertSites(sites, Domain)
                 : cvt::randomSites(*Domain.Domain, Rho, count, seed);
  }

  cvt::Objective& objective(Eigen::Index numberOfSites) override
  {
    if (!Objective)
    {
      Objective = std::make_unique<cvt::PlanarCVTObjective>(*Domain.Domain, Rho, numberOfSites);
    }
    return *Objective;
  }

  double measure() const override { return Domain.Domain->area(); }
  const cvt::Density& density() const override { return Rho; }

  void fillCells(vtkDataObject* cells) override
  {
    vtkCVTConversion::fillCells(
      Objective->diagram().cellPieces(), Domain.Frame, vtkPolyData::SafeDownCast(cells));
  }

  void fillSites(
    const Eigen::VectorXd& x, const Eigen::VectorXd& gradient, vtkPolyData* sites) override
  {
    vtkCVTConversion::fillSites(x, Objective->masses(), gradient, Domain.Frame, sites);
  }

private:
  vtkCVTConversion::PlanarDomain Domain;
  cvt::Density Rho;
  std::unique_ptr<cvt::PlanarCVTObjective> Objective;
};

class VolumeProblem : public vtkCVTProblem
{
public:
  VolumeProblem(vtkDataObject* input, const char* arrayName, vtkImplicitFunction* function,
    int subdivisions)
    : Domain(vtkCVTVolumeConversion::convertVolumeDomain(input))
    , Rho(vtkCVTVolumeConversion::convertVolumeDensity(
        input, Domain, arrayName, function, subdivisions))
  {
  }

  Kind kind() const override { return Kind::Volume; }

  Eigen::VectorXd initialSites(vtkPointSet* sites, vtkIdType count, vtkTypeUInt64 seed) override
  {
    return sites ? vtkCVTVolumeConversion::convertVolumeSites(sites, Domain)
                 : cvt::randomSitesInVolume(*Domain.Domain, Rho, count, seed);
  }

  cvt::Objective& objective(Eigen::Index numberOfSites) override
  {
    if (!Objective)
    {
      Objective = std::make_unique<cvt::VolumeCVTObjective>(*Domain.Domain, Rho, numberOfSites);
    }
    return *Objective;
  }

  double measure() const override { return Domain.Domain->volume(); }
  const cvt::Density& density() const override { return Rho; }

  void fillCells(vtkDataObject* cells) override
  {
    vtkCVTVolumeConversion::fillPolyhedra(
      Objective->diagram().cellPieces(), vtkUnstructuredGrid::SafeDownCast(cells));
  }

  void fillSites(
    const Eigen::VectorXd& x, const Eigen::VectorXd& gradient, vtkPolyData* sites) override
  {
    vtkCVTVolumeConversion::fillVolumeSites(x, Objective->masses(), gradient, sites);
  }

private:
  vtkCVTVolumeConversion::VolumeDomain Domain;
  cvt::Density Rho;
  std::unique_ptr<cvt::VolumeCVTObjective> Objective;
};

} // namespace

vtkCVTProblem::Kind vtkCVTProblem::kindOf(vtkDataObject* input)
{
  if (vtkCVTGridConversion::isGrid(input))
  {
    return vtkCVTGridConversion::cellDimension(vtkDataSet::SafeDownCast(input)) == 3 ? Kind::Volume
                                                                                    : Kind::Planar;
  }
  if (vtkUnstructuredGrid::SafeDownCast(input))
  {
    return Kind::Volume;
  }
  auto* polyData = vtkPolyData::SafeDownCast(input);
  if (!polyData || vtkCVTConversion::isPlanarDomain(polyData))
  {
    return Kind::Planar;
  }
  return vtkCVTVolumeConversion::whyNotClosed(polyData).empty() ? Kind::Volume : Kind::Planar;
}

const char* vtkCVTProblem::cellsTypeName(Kind kind)
{
  return kind == Kind::Volume ? "vtkUnstructuredGrid" : "vtkPolyData";
}

std::unique_ptr<vtkCVTProblem> vtkCVTProblem::New(vtkDataObject* input,
  const char* densityArrayName, vtkImplicitFunction* densityFunction, int densitySubdivisions,
  bool repairLoops)
{
  if (vtkCVTGridConversion::isGrid(input))
  {
    std::string problem;
    const vtkSmartPointer<vtkPointSet> mesh =
      vtkCVTGridConversion::meshOf(vtkDataSet::SafeDownCast(input), problem);
    if (!mesh)
    {
      throw cvt::InvalidDomainError(problem);
    }
    // The problem converts the mesh at once and keeps nothing of it.
    return New(mesh, densityArrayName, densityFunction, densitySubdivisions, repairLoops);
  }
  if (kindOf(input) == Kind::Volume)
  {
    return std::make_unique<VolumeProblem>(
      input, densityArrayName, densityFunction, densitySubdivisions);
  }
  auto* polyData = vtkPolyData::SafeDownCast(input);
  if (!polyData)
  {
    throw cvt::InvalidDomainError(std::string("the domain must be a vtkPolyData, a "
                                              "vtkUnstructuredGrid or a grid, got ") +
      (input ? input->GetClassName() : "nothing"));
  }
  if (!vtkCVTConversion::isPlanarDomain(polyData))
  {
    // Neither planar nor closed: say both, first what a surface that is
    // clearly not flat was probably meant to be, a closed one.
    try
    {
      vtkCVTConversion::convertPlanarDomain(polyData, false, repairLoops);
    }
    catch (const cvt::InvalidDomainError& planar)
    {
      const std::string notClosed = vtkCVTVolumeConversion::whyNotClosed(polyData);
      if (vtkCVTPointSpread::relativeThickness(polyData) > 1e-3)
      {
        throw cvt::InvalidDomainError(
          "the domain is not a closed surface (a volume domain): " + notClosed +
          "; nor is it planar: " + planar.what());
      }
      throw cvt::InvalidDomainError(std::string(planar.what()) +
        "; nor is it a closed surface (a volume domain): " + notClosed);
    }
  }
  try
  {
    return std::make_unique<PlanarProblem>(
      polyData, densityArrayName, densityFunction, densitySubdivisions, repairLoops);
  }
  catch (const cvt::IntersectingLoopsError& e)
  {
    throw cvt::IntersectingLoopsError(std::string(e.what()) +
      " (RepairLoops reads such loops as the boundary of their even-odd region)");
  }
}
