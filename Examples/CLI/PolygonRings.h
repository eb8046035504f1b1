// The rings of map polygons (GeoJSON, shapefiles) as the closed polylines
// vtkCVTFilter reads as a planar domain: shared by the map readers.
#ifndef cvtcli_PolygonRings_h
#define cvtcli_PolygonRings_h

#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <array>
#include <string>
#include <vector>

namespace cvtcli
{

class PolygonRings
{
public:
  using Ring = std::vector<std::array<double, 2>>;

  /// Adds a ring given as its vertices in order, the first possibly
  /// repeated at the end; empty, or what is wrong with it (fewer than 3
  /// vertices: it bounds no area).
  std::string add(Ring ring)
  {
    if (ring.size() > 1 && ring.front() == ring.back())
    {
      ring.pop_back();
    }
    if (ring.size() < 3)
    {
      return "it has " + std::to_string(ring.size()) +
        " vertices (the closing one not counted), a ring needs 3";
    }
    Rings.push_back(std::move(ring));
    return {};
  }

  std::size_t size() const { return Rings.size(); }

  /// One closed polyline per ring (its first point repeated at the end),
  /// points at z = 0, in double precision.
  void write(vtkPolyData* output) const
  {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkCellArray> lines;
    for (const Ring& ring : Rings)
    {
      lines->InsertNextCell(static_cast<vtkIdType>(ring.size() + 1));
      const vtkIdType first = points->GetNumberOfPoints();
      for (const auto& p : ring)
      {
        lines->InsertCellPoint(points->InsertNextPoint(p[0], p[1], 0.0));
      }
      lines->InsertCellPoint(first);
    }
    output->SetPoints(points);
    output->SetLines(lines);
  }

private:
  std::vector<Ring> Rings;
};

} // namespace cvtcli

#endif
