/**
 * @class   vtkCVTGeoJSONReader
 * @brief   reads the polygons of a GeoJSON file (.geojson) as closed loops
 *
 * VTK 9.1 as Debian ships it has no GeoJSON reader, and maps (countries,
 * districts, lakes) come as GeoJSON; so the cvt command line has this
 * small one. It reads RFC 7946 GeoJSON: a FeatureCollection, a Feature or
 * a bare geometry; of the geometries (also inside GeometryCollections) the
 * Polygons and MultiPolygons count, every ring becoming a closed polyline
 * (first point repeated at the end) at (longitude, latitude, 0): altitudes
 * are dropped, the coordinates are taken as planar (no projection).
 * vtkCVTFilter then reads nested rings as holes and islands and separate
 * ones as separate pieces. Points and LineStrings bound no area and are
 * skipped; features without a geometry (null) too.
 *
 * The output is a vtkPolyData with double-precision points and one
 * polyline per ring. A file that is not JSON, is not GeoJSON, holds no
 * polygon, or has a malformed ring (not an array of at least 4 positions
 * of 2 or 3 finite numbers, or not closed) is a vtkErrorMacro naming it
 * (the feature's index and the ring's), an empty output and a failed
 * update.
 */
#ifndef vtkCVTGeoJSONReader_h
#define vtkCVTGeoJSONReader_h

#include "vtkPolyDataAlgorithm.h"

#include <string>

class vtkCVTGeoJSONReader : public vtkPolyDataAlgorithm
{
public:
  static vtkCVTGeoJSONReader* New();
  vtkTypeMacro(vtkCVTGeoJSONReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The file to read.
   */
  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);
  ///@}

protected:
  vtkCVTGeoJSONReader();
  ~vtkCVTGeoJSONReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;

private:
  vtkCVTGeoJSONReader(const vtkCVTGeoJSONReader&) = delete;
  void operator=(const vtkCVTGeoJSONReader&) = delete;
};

#endif
