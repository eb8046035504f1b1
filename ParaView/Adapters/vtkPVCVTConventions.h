// What the ParaView adapters of the vtkCVT filters (vtkPVCVTFilter,
// vtkPVCCVTRemesher) share: the server-manager XML's "no array" value, and
// the empty piece of a rank in a parallel run.
#ifndef vtkPVCVTConventions_h
#define vtkPVCVTConventions_h

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <cstring>

namespace vtkPVCVTConventions
{

/// The array chooser's (ArrayListDomain none_string) value for "no array".
constexpr const char* NoArray = "None";

/// nullptr for "no array" (NoArray or ""), else the name.
inline const char* arrayNameOrNull(const char* name)
{
  return (!name || !*name || std::strcmp(name, NoArray) == 0) ? nullptr : name;
}

/// In a parallel run, a rank whose piece of input 0 is empty has nothing
/// to compute: clears the outputs and returns true. False otherwise
/// (serial runs keep the filter's "empty domain" error).
inline bool skipEmptyPiece(
  vtkAlgorithm* algorithm, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int pieces = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  if (pieces <= 1 || (input && input->GetNumberOfPoints() > 0))
  {
    return false;
  }
  for (int port = 0; port < algorithm->GetNumberOfOutputPorts(); ++port)
  {
    if (vtkDataObject* output = vtkDataObject::GetData(outputVector, port))
    {
      output->Initialize();
    }
  }
  return true;
}

} // namespace vtkPVCVTConventions

#endif
