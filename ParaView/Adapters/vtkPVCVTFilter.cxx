#include "vtkPVCVTFilter.h"

#include "vtkDataObject.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkDataSet.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <cstring>

vtkStandardNewMacro(vtkPVCVTFilter);

//------------------------------------------------------------------------------
void vtkPVCVTFilter::SetDensityArrayName(const char* name)
{
  const bool none = !name || !*name || std::strcmp(name, NoArrayString()) == 0;
  this->Superclass::SetDensityArrayName(none ? nullptr : name);
}

//------------------------------------------------------------------------------
int vtkPVCVTFilter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int pieces =
    outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  vtkDataSet* domain = vtkDataSet::GetData(inputVector[0], 0);
  if (pieces > 1 && (!domain || domain->GetNumberOfPoints() == 0))
  {
    // This rank holds no part of the domain: nothing to tessellate here.
    for (int port = 0; port < this->GetNumberOfOutputPorts(); ++port)
    {
      if (vtkDataObject* output = vtkDataObject::GetData(outputVector, port))
      {
        output->Initialize();
      }
    }
    return 1;
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
void vtkPVCVTFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
