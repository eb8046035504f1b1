#include "vtkPVCVTFilter.h"

#include "vtkPVCVTConventions.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkPVCVTFilter);

//------------------------------------------------------------------------------
void vtkPVCVTFilter::SetDensityArrayName(const char* name)
{
  this->Superclass::SetDensityArrayName(vtkPVCVTConventions::arrayNameOrNull(name));
}

//------------------------------------------------------------------------------
int vtkPVCVTFilter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (vtkPVCVTConventions::skipEmptyPiece(this, inputVector, outputVector))
  {
    return 1; // this rank holds no part of the domain
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
void vtkPVCVTFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
