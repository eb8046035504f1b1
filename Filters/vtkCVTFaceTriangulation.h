// Triangulating the polygons of an input surface (private to the module,
// not wrapped), the same way for vtkCCVTRemesher and the volume path of
// vtkCVTFilter: VTK's ear cutting in the polygon's plane where it works,
// and where it gives up (faces that are not planar, sliver corners: common
// in OFF and OBJ models) the hole filling of Core's triangulatePolygon.
#ifndef vtkCVTFaceTriangulation_h
#define vtkCVTFaceTriangulation_h

#include "Common/Errors.h"
#include "Domain/PolygonTriangulation.h"

#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolygon.h"

#include <array>
#include <string>
#include <vector>

class vtkCVTFaceTriangulation
{
public:
  /// The n - 2 triangles of the face with point ids `ids[0..n)` (n > 3),
  /// as positions in `ids`, oriented like the face. Throws
  /// cvt::InvalidDomainError naming face `faceId` when there is none.
  const std::vector<std::array<int, 3>>& triangulate(
    vtkPoints* points, const vtkIdType* ids, vtkIdType n, vtkIdType faceId)
  {
    this->Triangles.clear();
    this->Polygon->GetPointIds()->SetNumberOfIds(n);
    this->Polygon->GetPoints()->SetNumberOfPoints(n);
    for (vtkIdType k = 0; k < n; ++k)
    {
      this->Polygon->GetPointIds()->SetId(k, k);
      this->Polygon->GetPoints()->SetPoint(k, points->GetPoint(ids[k]));
    }
    if (this->Polygon->Triangulate(this->Local) && this->Local->GetNumberOfIds() == 3 * (n - 2))
    {
      for (vtkIdType t = 0; t < this->Local->GetNumberOfIds(); t += 3)
      {
        this->Triangles.push_back({ static_cast<int>(this->Local->GetId(t)),
          static_cast<int>(this->Local->GetId(t + 1)), static_cast<int>(this->Local->GetId(t + 2)) });
      }
      return this->Triangles;
    }
    std::vector<cvt::Point3> corners(static_cast<std::size_t>(n));
    for (vtkIdType k = 0; k < n; ++k)
    {
      points->GetPoint(ids[k], corners[k].data());
    }
    try
    {
      for (const cvt::Triangle& t : cvt::triangulatePolygon(corners))
      {
        this->Triangles.push_back({ t[0], t[1], t[2] });
      }
    }
    catch (const cvt::InvalidDomainError& e)
    {
      throw cvt::InvalidDomainError("polygon " + std::to_string(faceId) + " cannot be triangulated: " + e.what());
    }
    return this->Triangles;
  }

private:
  vtkNew<vtkPolygon> Polygon;
  vtkNew<vtkIdList> Local;
  std::vector<std::array<int, 3>> Triangles;
};

#endif
