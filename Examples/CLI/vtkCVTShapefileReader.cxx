#include "vtkCVTShapefileReader.h"

#include "PolygonRings.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

vtkStandardNewMacro(vtkCVTShapefileReader);

namespace
{

struct ShapefileError
{
  std::string What;
};

// The file's bytes with the format's mixed byte orders: file and record
// headers are big-endian, everything else little-endian.
class Bytes
{
public:
  explicit Bytes(std::vector<unsigned char> data)
    : Data(std::move(data))
  {
  }

  std::size_t size() const { return Data.size(); }

  std::int32_t bigInt(std::size_t at) const
  {
    need(at, 4);
    return static_cast<std::int32_t>(std::uint32_t(Data[at]) << 24 |
      std::uint32_t(Data[at + 1]) << 16 | std::uint32_t(Data[at + 2]) << 8 | Data[at + 3]);
  }

  std::int32_t littleInt(std::size_t at) const
  {
    need(at, 4);
    return static_cast<std::int32_t>(std::uint32_t(Data[at + 3]) << 24 |
      std::uint32_t(Data[at + 2]) << 16 | std::uint32_t(Data[at + 1]) << 8 | Data[at]);
  }

  double littleDouble(std::size_t at) const
  {
    need(at, 8);
    std::uint64_t bits = 0;
    for (int k = 7; k >= 0; --k)
    {
      bits = bits << 8 | Data[at + k];
    }
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }

private:
  void need(std::size_t at, std::size_t count) const
  {
    if (at + count > Data.size())
    {
      throw ShapefileError{ "the file ends inside a record (truncated?)" };
    }
  }

  std::vector<unsigned char> Data;
};

const char* shapeName(int type)
{
  switch (type)
  {
    case 1: return "Point";
    case 3: return "PolyLine";
    case 5: return "Polygon";
    case 8: return "MultiPoint";
    case 11: return "PointZ";
    case 13: return "PolyLineZ";
    case 15: return "PolygonZ";
    case 18: return "MultiPointZ";
    case 21: return "PointM";
    case 23: return "PolyLineM";
    case 25: return "PolygonM";
    case 28: return "MultiPointM";
    case 31: return "MultiPatch";
  }
  return "unknown";
}

bool isPolygon(int type)
{
  return type == 5 || type == 15 || type == 25;
}

// The rings of one Polygon record whose content (after the shape type)
// starts at `at` and ends before `end`.
void readPolygon(const Bytes& bytes, std::size_t at, std::size_t end, cvtcli::PolygonRings& rings)
{
  // Box (4 doubles), NumParts, NumPoints, Parts[NumParts], Points[NumPoints].
  const std::int32_t parts = bytes.littleInt(at + 32);
  const std::int32_t count = bytes.littleInt(at + 36);
  const std::size_t first = at + 40;
  const std::size_t points = first + 4 * static_cast<std::size_t>(std::max(parts, 0));
  if (parts < 1 || count < 0 ||
    points + 16 * static_cast<std::size_t>(count) > end)
  {
    throw ShapefileError{ std::to_string(parts) + " parts and " + std::to_string(count) +
      " points do not fit the record" };
  }
  for (std::int32_t p = 0; p < parts; ++p)
  {
    const std::int32_t begin = bytes.littleInt(first + 4 * p);
    const std::int32_t stop = p + 1 < parts ? bytes.littleInt(first + 4 * (p + 1)) : count;
    if (begin < 0 || stop > count || begin >= stop)
    {
      throw ShapefileError{ "part " + std::to_string(p) + " starts at point " +
        std::to_string(begin) + ", out of order or range (" + std::to_string(count) +
        " points)" };
    }
    cvtcli::PolygonRings::Ring ring;
    for (std::int32_t k = begin; k < stop; ++k)
    {
      const double x = bytes.littleDouble(points + 16 * k);
      const double y = bytes.littleDouble(points + 16 * k + 8);
      if (!std::isfinite(x) || !std::isfinite(y))
      {
        throw ShapefileError{ "point " + std::to_string(k) + " is not finite" };
      }
      ring.push_back({ x, y });
    }
    const std::string problem = rings.add(std::move(ring));
    if (!problem.empty())
    {
      throw ShapefileError{ "part " + std::to_string(p) + ": " + problem };
    }
  }
}

} // namespace

//------------------------------------------------------------------------------
vtkCVTShapefileReader::vtkCVTShapefileReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
int vtkCVTShapefileReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  std::ifstream file(this->FileName, std::ios::binary);
  if (this->FileName.empty() || !file)
  {
    vtkErrorMacro("cannot open '" << this->FileName << "'");
    return 0;
  }
  const Bytes bytes{ std::vector<unsigned char>{
    std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>() } };
  cvtcli::PolygonRings rings;
  long long record = 0;
  try
  {
    if (bytes.size() < 100 || bytes.bigInt(0) != 9994 || bytes.littleInt(28) != 1000)
    {
      throw ShapefileError{ "not a shapefile (no 100-byte header with file code 9994 and "
                            "version 1000)" };
    }
    const int fileType = bytes.littleInt(32);
    if (!isPolygon(fileType) && fileType != 0)
    {
      throw ShapefileError{ std::string("its shapes are ") + shapeName(fileType) + " (type " +
        std::to_string(fileType) + "), which bound no area: cvt needs polygons" };
    }
    // The header's length (in 16-bit words) may be short of the file's
    // size (padding); records are read up to the smaller.
    const std::size_t length =
      std::min(bytes.size(), 2 * static_cast<std::size_t>(std::max(bytes.bigInt(24), 0)));
    std::size_t at = 100;
    while (at + 8 <= length)
    {
      ++record;
      const std::size_t content = 2 * static_cast<std::size_t>(std::max(bytes.bigInt(at + 4), 0));
      const std::size_t begin = at + 8, end = begin + content;
      if (content < 4 || end > bytes.size())
      {
        throw ShapefileError{ "its length does not fit the file" };
      }
      const int type = bytes.littleInt(begin);
      if (isPolygon(type))
      {
        readPolygon(bytes, begin + 4, end, rings);
      }
      else if (type != 0)
      {
        throw ShapefileError{ std::string("it is a ") + shapeName(type) + " (type " +
          std::to_string(type) + "), which bounds no area: cvt needs polygons" };
      }
      at = end;
    }
  }
  catch (const ShapefileError& e)
  {
    if (record > 0)
    {
      vtkErrorMacro("record " << record << ": " << e.What);
    }
    else
    {
      vtkErrorMacro(<< e.What);
    }
    return 0;
  }
  if (rings.size() == 0)
  {
    vtkErrorMacro("the shapefile holds no polygon (only null shapes)");
    return 0;
  }
  rings.write(output);
  return 1;
}

//------------------------------------------------------------------------------
void vtkCVTShapefileReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
