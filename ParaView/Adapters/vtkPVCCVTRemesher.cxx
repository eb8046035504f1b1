#include "vtkPVCCVTRemesher.h"

#include "vtkPVCVTConventions.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkPVCCVTRemesher);

//------------------------------------------------------------------------------
void vtkPVCCVTRemesher::SetDensityArrayName(const char* name)
{
  this->Superclass::SetDensityArrayName(vtkPVCVTConventions::arrayNameOrNull(name));
}

//------------------------------------------------------------------------------
int vtkPVCCVTRemesher::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (vtkPVCVTConventions::skipEmptyPiece(this, inputVector, outputVector))
  {
    return 1; // this rank holds no part of the domain
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
void vtkPVCCVTRemesher::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
