/**
 * @class   vtkCVTShapefileReader
 * @brief   reads the polygons of an ESRI shapefile (.shp) as closed loops
 *
 * VTK 9.1 as Debian ships it has no shapefile reader, and maps (Natural
 * Earth's countries, census districts) come as shapefiles; so the cvt
 * command line has this small one. It reads the geometry file (.shp) of
 * the ESRI Shapefile Technical Description (1998): records of shape type
 * Polygon (5), PolygonZ (15) or PolygonM (25), every part (ring) becoming
 * a closed polyline at (x, y, 0) (z and m values are dropped, the
 * coordinates are taken as planar: longitude and latitude for unprojected
 * maps); null shapes are skipped. vtkCVTFilter then reads nested rings as
 * holes and islands. The attribute (.dbf) and index (.shx) files are not
 * needed.
 *
 * The output is a vtkPolyData with double-precision points and one
 * polyline per ring. A file that is not a shapefile, holds other shapes
 * (points, polylines, multipatches: no area), or has a record that does
 * not fit the file or its own length (parts out of order or out of range,
 * non-finite coordinates, a ring of fewer than 3 vertices) is a
 * vtkErrorMacro naming the record, an empty output and a failed update.
 */
#ifndef vtkCVTShapefileReader_h
#define vtkCVTShapefileReader_h

#include "vtkPolyDataAlgorithm.h"

#include <string>

class vtkCVTShapefileReader : public vtkPolyDataAlgorithm
{
public:
  static vtkCVTShapefileReader* New();
  vtkTypeMacro(vtkCVTShapefileReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The file to read (the .shp).
   */
  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);
  ///@}

protected:
  vtkCVTShapefileReader();
  ~vtkCVTShapefileReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;

private:
  vtkCVTShapefileReader(const vtkCVTShapefileReader&) = delete;
  void operator=(const vtkCVTShapefileReader&) = delete;
};

#endif
