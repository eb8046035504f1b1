/**
 * @class   vtkPVCCVTRemesher
 * @brief   vtkCCVTRemesher as ParaView's "CVT Remesh"
 *
 * vtkCCVTRemesher with the ParaView conventions of vtkPVCVTFilter, nothing
 * else: the density array chooser's "None" (or "") means no density array;
 * a rank whose piece of the surface is empty (pvbatch under mpirun)
 * produces empty outputs without an error; the random seed is also
 * settable as a vtkIdType (SetSeed), which ParaView's client-server wrapping
 * carries.
 *
 * @sa vtkCCVTRemesher vtkPVCVTFilter
 */
#ifndef vtkPVCCVTRemesher_h
#define vtkPVCCVTRemesher_h

#include "vtkCCVTRemesher.h"
#include "vtkCVTParaViewAdaptersModule.h" // For export macro

class VTKCVTPARAVIEWADAPTERS_EXPORT vtkPVCCVTRemesher : public vtkCCVTRemesher
{
public:
  static vtkPVCCVTRemesher* New();
  vtkTypeMacro(vtkPVCCVTRemesher, vtkCCVTRemesher);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * As vtkCCVTRemesher::SetDensityArrayName, with nullptr for "None" and "".
   */
  void SetDensityArrayName(const char* name) override;

  /**
   * SetRandomSeed for the server-manager XML; negative values give 0.
   */
  void SetSeed(vtkIdType seed) { this->SetRandomSeed(seed < 0 ? 0u : static_cast<vtkTypeUInt64>(seed)); }

protected:
  vtkPVCCVTRemesher() = default;
  ~vtkPVCCVTRemesher() override = default;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

private:
  vtkPVCCVTRemesher(const vtkPVCCVTRemesher&) = delete;
  void operator=(const vtkPVCCVTRemesher&) = delete;
};

#endif
