/**
 * @class   vtkPVCVTFilter
 * @brief   vtkCVTFilter as ParaView's "CVT Tessellation"
 *
 * vtkCVTFilter with three ParaView conventions added, nothing else:
 *  - the density array chooser of the server-manager XML (an ArrayListDomain
 *    with a none entry) sends the string "None" when no array is chosen, and
 *    an empty string when the input has no point arrays; both mean "no
 *    density array" here, so that rho comes from DensityFunction or is 1;
 *  - in a parallel run (pvbatch under mpirun) a rank whose piece of the
 *    domain is empty produces empty outputs without an error: each rank
 *    tessellates only its own piece;
 *  - the random seed is also settable as a vtkIdType (SetSeed): ParaView's
 *    client-server wrapping does not carry vtkTypeUInt64 arguments.
 *
 * @sa vtkCVTFilter
 */
#ifndef vtkPVCVTFilter_h
#define vtkPVCVTFilter_h

#include "vtkCVTFilter.h"
#include "vtkCVTParaViewAdaptersModule.h" // For export macro

class VTKCVTPARAVIEWADAPTERS_EXPORT vtkPVCVTFilter : public vtkCVTFilter
{
public:
  static vtkPVCVTFilter* New();
  vtkTypeMacro(vtkPVCVTFilter, vtkCVTFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * As vtkCVTFilter::SetDensityArrayName, with nullptr for "None" and "".
   */
  void SetDensityArrayName(const char* name) override;

  /**
   * SetRandomSeed for the server-manager XML; negative values give 0.
   */
  void SetSeed(vtkIdType seed) { this->SetRandomSeed(seed < 0 ? 0u : static_cast<vtkTypeUInt64>(seed)); }

protected:
  vtkPVCVTFilter() = default;
  ~vtkPVCVTFilter() override = default;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

private:
  vtkPVCVTFilter(const vtkPVCVTFilter&) = delete;
  void operator=(const vtkPVCVTFilter&) = delete;
};

#endif
