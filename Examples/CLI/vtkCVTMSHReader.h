/**
 * @class   vtkCVTMSHReader
 * @brief   reads Gmsh meshes (.msh, ASCII, format versions 2.2 and 4.1)
 *
 * VTK 9.1 has no reader for Gmsh's own format, which Gmsh writes by default
 * and Netgen and other meshers can write too, so vtkCVT has this small one.
 * It reads the sections $MeshFormat, $Nodes and $Elements and skips every
 * other section ($PhysicalNames, $Entities, $NodeData, ...). Version 2.2:
 * "$Nodes", the count, lines "tag x y z"; "$Elements", the count, lines
 * "tag type ntags tag_1 ... tag_ntags node_1 ... node_k". Version 4.1: the
 * nodes and elements come in blocks (one per geometric entity) with a
 * header line "dim entity parametric count" (nodes: the count's tags, then
 * as many coordinate lines) and "dim entity type count" (elements: lines
 * "tag node_1 ... node_k").
 *
 * The output is a vtkUnstructuredGrid with double-precision points (one per
 * node, in file order) and one cell per first-order element: point (Gmsh
 * type 15) VTK_VERTEX, line (1) VTK_LINE, triangle (2) VTK_TRIANGLE,
 * quadrangle (3) VTK_QUAD, tetrahedron (4) VTK_TETRA, hexahedron (5)
 * VTK_HEXAHEDRON, prism (6) VTK_WEDGE, pyramid (7) VTK_PYRAMID (Gmsh orders
 * these nodes as VTK does). Point data "GmshNodeTag" and cell data
 * "GmshElementTag", "GmshEntity" (the elementary entity; in version 2.2
 * the second tag) keep the file's numbering.
 *
 * Anything it cannot read is a vtkErrorMacro naming the line and the
 * problem, an empty output and a failed update: binary files, other format
 * versions, second-order or other element types (with their Gmsh number),
 * counts that do not fit the file, unknown node tags, non-finite
 * coordinates, a missing section.
 */
#ifndef vtkCVTMSHReader_h
#define vtkCVTMSHReader_h

#include "vtkUnstructuredGridAlgorithm.h"

#include <string>

class vtkCVTMSHReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkCVTMSHReader* New();
  vtkTypeMacro(vtkCVTMSHReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The file to read.
   */
  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);
  ///@}

protected:
  vtkCVTMSHReader();
  ~vtkCVTMSHReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;

private:
  vtkCVTMSHReader(const vtkCVTMSHReader&) = delete;
  void operator=(const vtkCVTMSHReader&) = delete;
};

#endif
