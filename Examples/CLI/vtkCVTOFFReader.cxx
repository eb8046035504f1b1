#include "vtkCVTOFFReader.h"

#include "vtkCellArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkCVTOFFReader);

namespace
{

/// Reads the file's significant lines: comments ('#' to the end of the
/// line) and blank lines skipped, each line numbered for error messages.
class LineSource
{
public:
  explicit LineSource(std::istream& in)
    : In(in)
  {
  }

  /// The next non-empty line; false at the end of the file.
  bool next(std::istringstream& line)
  {
    std::string text;
    while (std::getline(In, text))
    {
      ++Number;
      const std::size_t hash = text.find('#');
      if (hash != std::string::npos)
      {
        text.erase(hash);
      }
      if (text.find_first_not_of(" \t\r") != std::string::npos)
      {
        line.clear();
        line.str(text);
        return true;
      }
    }
    return false;
  }

  long long number() const { return Number; }

private:
  std::istream& In;
  long long Number = 0;
};

} // namespace

//------------------------------------------------------------------------------
vtkCVTOFFReader::vtkCVTOFFReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
int vtkCVTOFFReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  std::ifstream file(this->FileName);
  if (this->FileName.empty() || !file)
  {
    vtkErrorMacro("cannot open '" << this->FileName << "'");
    return 0;
  }
  LineSource lines(file);
  std::istringstream line;
  auto fail = [&](const std::string& what) {
    vtkErrorMacro(<< this->FileName << ", line " << lines.number() << ": " << what);
    output->Initialize();
    return 0;
  };

  if (!lines.next(line))
  {
    return fail("empty file, expected the header OFF");
  }
  std::string header;
  line >> header;
  if (header != "OFF" && header != "COFF" && header != "NOFF" && header != "CNOFF")
  {
    return fail("expected the header OFF, got '" + header + "' (not an OFF file?)");
  }
  long long nv = -1, nf = -1;
  if (!(line >> nv >> nf)) // the counts are usually on the next line
  {
    if (!lines.next(line) || !(line >> nv >> nf))
    {
      return fail("expected the vertex and face counts");
    }
  }
  if (nv < 0 || nf < 0)
  {
    return fail("negative vertex or face count");
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  // Counts come from the file: reserve only what a plausible file holds.
  points->Allocate(static_cast<vtkIdType>(std::min<long long>(nv, 1 << 24)));
  for (long long i = 0; i < nv; ++i)
  {
    double x[3];
    if (!lines.next(line))
    {
      return fail("the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
        " vertices");
    }
    if (!(line >> x[0] >> x[1] >> x[2]))
    {
      return fail("expected the three coordinates of vertex " + std::to_string(i));
    }
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      return fail("vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    points->InsertNextPoint(x);
  }

  vtkNew<vtkCellArray> polys;
  std::vector<vtkIdType> ids;
  for (long long f = 0; f < nf; ++f)
  {
    if (!lines.next(line))
    {
      return fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
        " faces");
    }
    long long k = 0;
    if (!(line >> k) || k < 3)
    {
      return fail("face " + std::to_string(f) + " needs a vertex count of at least 3");
    }
    ids.resize(static_cast<std::size_t>(std::min<long long>(k, 1 << 20)));
    if (k > static_cast<long long>(ids.size()))
    {
      return fail("face " + std::to_string(f) + " has an implausible vertex count");
    }
    for (long long j = 0; j < k; ++j)
    {
      long long id = -1;
      if (!(line >> id))
      {
        return fail("face " + std::to_string(f) + " lists fewer than " + std::to_string(k) +
          " vertex indices");
      }
      if (id < 0 || id >= nv)
      {
        return fail("face " + std::to_string(f) + " uses vertex " + std::to_string(id) +
          ", out of range [0, " + std::to_string(nv) + ")");
      }
      ids[static_cast<std::size_t>(j)] = static_cast<vtkIdType>(id);
    }
    polys->InsertNextCell(static_cast<vtkIdType>(k), ids.data());
  }

  output->SetPoints(points);
  output->SetPolys(polys);
  return 1;
}

//------------------------------------------------------------------------------
void vtkCVTOFFReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
