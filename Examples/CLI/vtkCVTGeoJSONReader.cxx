#include "vtkCVTGeoJSONReader.h"

#include "PolygonRings.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtk_jsoncpp.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

vtkStandardNewMacro(vtkCVTGeoJSONReader);

namespace
{

struct GeoJSONError
{
  std::string What;
};

/// Collects the rings of the Polygons and MultiPolygons of a GeoJSON tree;
/// `where` names the current feature in messages.
class RingReader
{
public:
  cvtcli::PolygonRings Rings;

  void object(const Json::Value& value, const std::string& where)
  {
    if (!value.isObject() || !value["type"].isString())
    {
      throw GeoJSONError{ where + " is not a GeoJSON object (no \"type\")" };
    }
    const std::string type = value["type"].asString();
    if (type == "FeatureCollection")
    {
      const Json::Value& features = value["features"];
      if (!features.isArray())
      {
        throw GeoJSONError{ where + ": a FeatureCollection needs a \"features\" array" };
      }
      for (Json::ArrayIndex k = 0; k < features.size(); ++k)
      {
        object(features[k], "feature " + std::to_string(k));
      }
    }
    else if (type == "Feature")
    {
      if (!value["geometry"].isNull()) // a feature with no geometry is allowed
      {
        object(value["geometry"], where);
      }
    }
    else if (type == "GeometryCollection")
    {
      const Json::Value& geometries = value["geometries"];
      if (!geometries.isArray())
      {
        throw GeoJSONError{ where + ": a GeometryCollection needs a \"geometries\" array" };
      }
      for (Json::ArrayIndex k = 0; k < geometries.size(); ++k)
      {
        object(geometries[k], where);
      }
    }
    else if (type == "Polygon")
    {
      polygon(value["coordinates"], where);
    }
    else if (type == "MultiPolygon")
    {
      const Json::Value& polygons = value["coordinates"];
      if (!polygons.isArray())
      {
        throw GeoJSONError{ where + ": a MultiPolygon's \"coordinates\" must be an array" };
      }
      for (Json::ArrayIndex k = 0; k < polygons.size(); ++k)
      {
        polygon(polygons[k], where + ", polygon " + std::to_string(k));
      }
    }
    else if (type != "Point" && type != "MultiPoint" && type != "LineString" &&
      type != "MultiLineString")
    {
      throw GeoJSONError{ where + " has the unknown type \"" + type + "\"" };
    }
  }

private:
  void polygon(const Json::Value& rings, const std::string& where)
  {
    if (!rings.isArray() || rings.empty())
    {
      throw GeoJSONError{ where + ": a Polygon's coordinates must be an array of rings" };
    }
    for (Json::ArrayIndex r = 0; r < rings.size(); ++r)
    {
      const std::string here = where + ", ring " + std::to_string(r);
      const Json::Value& positions = rings[r];
      if (!positions.isArray() || positions.size() < 4)
      {
        throw GeoJSONError{ here + ": a ring must be an array of at least 4 positions" };
      }
      cvtcli::PolygonRings::Ring ring;
      for (Json::ArrayIndex k = 0; k < positions.size(); ++k)
      {
        const Json::Value& p = positions[k];
        if (!p.isArray() || p.size() < 2 || !p[0].isNumeric() || !p[1].isNumeric() ||
          !std::isfinite(p[0].asDouble()) || !std::isfinite(p[1].asDouble()))
        {
          throw GeoJSONError{ here + ", position " + std::to_string(k) +
            ": not a [longitude, latitude] pair of numbers" };
        }
        ring.push_back({ p[0].asDouble(), p[1].asDouble() });
      }
      if (ring.front() != ring.back())
      {
        throw GeoJSONError{ here + ": not closed (its last position is not its first)" };
      }
      const std::string problem = Rings.add(std::move(ring));
      if (!problem.empty())
      {
        throw GeoJSONError{ here + ": " + problem };
      }
    }
  }
};

} // namespace

//------------------------------------------------------------------------------
vtkCVTGeoJSONReader::vtkCVTGeoJSONReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
int vtkCVTGeoJSONReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  std::ifstream file(this->FileName);
  if (this->FileName.empty() || !file)
  {
    vtkErrorMacro("cannot open '" << this->FileName << "'");
    return 0;
  }
  Json::Value root;
  Json::CharReaderBuilder builder;
  std::string errors;
  if (!Json::parseFromStream(builder, file, &root, &errors))
  {
    vtkErrorMacro("not a JSON file: " << errors);
    return 0;
  }
  RingReader reader;
  try
  {
    reader.object(root, "the top-level object");
  }
  catch (const GeoJSONError& e)
  {
    vtkErrorMacro("not valid GeoJSON: " << e.What);
    return 0;
  }
  if (reader.Rings.size() == 0)
  {
    vtkErrorMacro("the GeoJSON holds no Polygon or MultiPolygon (points and lines bound no area)");
    return 0;
  }
  reader.Rings.write(output);
  return 1;
}

//------------------------------------------------------------------------------
void vtkCVTGeoJSONReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
