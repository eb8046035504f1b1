/**
 * @class   vtkCVTOFFReader
 * @brief   reads Object File Format (.off) polygon meshes
 *
 * VTK 9.1 has no reader for OFF, the format of the CGAL and Princeton
 * shape data sets, so vtkCVT has this small one. The format: a header line
 * "OFF" (also "COFF", "NOFF", "CNOFF": per-vertex extras after x y z are
 * ignored), then "V F E" (vertex, face and edge counts; E is ignored), V
 * lines "x y z", F lines "k i_1 ... i_k" (0-based vertex indices, extra
 * values such as a colour ignored). '#' starts a comment. The header may
 * also hold the counts on the same line ("OFF 8 6 0").
 *
 * The output is a vtkPolyData with double-precision points and one polygon
 * per face. Anything malformed (a missing header, counts that are negative
 * or do not fit the file, non-finite coordinates, an index out of range, a
 * face with fewer than 3 vertices) is a vtkErrorMacro naming the line, an
 * empty output and a failed update.
 */
#ifndef vtkCVTOFFReader_h
#define vtkCVTOFFReader_h

#include "vtkPolyDataAlgorithm.h"

#include <string>

class vtkCVTOFFReader : public vtkPolyDataAlgorithm
{
public:
  static vtkCVTOFFReader* New();
  vtkTypeMacro(vtkCVTOFFReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The file to read.
   */
  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);
  ///@}

protected:
  vtkCVTOFFReader();
  ~vtkCVTOFFReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;

private:
  vtkCVTOFFReader(const vtkCVTOFFReader&) = delete;
  void operator=(const vtkCVTOFFReader&) = delete;
};

#endif
