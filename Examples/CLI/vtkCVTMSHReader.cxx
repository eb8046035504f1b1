#include "vtkCVTMSHReader.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkCVTMSHReader);

namespace
{

/// A malformed or unsupported file; the message names the problem.
struct MSHError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// The file's lines, numbered for error messages (a trailing '\r' dropped).
class Lines
{
public:
  explicit Lines(std::istream& in)
    : In(in)
  {
  }

  /// The next line; false at the end of the file.
  bool next(std::string& text)
  {
    if (!std::getline(In, text))
    {
      return false;
    }
    ++Number;
    if (!text.empty() && text.back() == '\r')
    {
      text.pop_back();
    }
    return true;
  }

  /// The next line as a stream; `what` says what was expected at the end.
  std::istringstream expect(const std::string& what)
  {
    std::string text;
    if (!next(text))
    {
      throw MSHError("the file ends where " + what + " was expected");
    }
    return std::istringstream(text);
  }

  long long number() const { return Number; }

private:
  std::istream& In;
  long long Number = 0;
};

/// A first-order Gmsh element type as a VTK cell: its VTK type and node
/// count, or type -1 for any other Gmsh type.
struct CellKind
{
  int Type;
  int Nodes;
};

CellKind cellKind(int gmshType)
{
  switch (gmshType)
  {
    case 15:
      return { VTK_VERTEX, 1 };
    case 1:
      return { VTK_LINE, 2 };
    case 2:
      return { VTK_TRIANGLE, 3 };
    case 3:
      return { VTK_QUAD, 4 };
    case 4:
      return { VTK_TETRA, 4 };
    case 5:
      return { VTK_HEXAHEDRON, 8 };
    case 6:
      return { VTK_WEDGE, 6 };
    case 7:
      return { VTK_PYRAMID, 5 };
    default:
      return { -1, 0 };
  }
}

/// Why a Gmsh element type cannot be read, naming the common higher-order ones.
std::string unsupportedType(int gmshType)
{
  static const std::unordered_map<int, const char*> names = { { 8, "3-node second-order line" },
    { 9, "6-node second-order triangle" }, { 10, "9-node second-order quadrangle" },
    { 11, "10-node second-order tetrahedron" }, { 12, "27-node second-order hexahedron" },
    { 13, "18-node second-order prism" }, { 14, "14-node second-order pyramid" },
    { 16, "8-node second-order quadrangle" }, { 17, "20-node second-order hexahedron" },
    { 18, "15-node second-order prism" }, { 19, "13-node second-order pyramid" } };
  const auto name = names.find(gmshType);
  return "element type " + std::to_string(gmshType) +
    (name != names.end() ? std::string(" (a ") + name->second + ")" : std::string()) +
    " is not supported: cvt reads first-order points, lines, triangles, quadrangles, "
    "tetrahedra, hexahedra, prisms and pyramids (mesh with Gmsh's -order 1)";
}

/// One element as read: its Gmsh tags and node tags (resolved at the end,
/// so the sections may come in any order).
struct Element
{
  long long Tag;
  long long Entity;
  CellKind Kind;
  std::size_t FirstNode; ///< into the node-tag list
};

struct Mesh
{
  bool HaveFormat = false, HaveNodes = false, HaveElements = false;
  int Major = 0; ///< 2 or 4
  std::vector<long long> NodeTags;
  std::vector<double> Coordinates;
  std::vector<Element> Elements;
  std::vector<long long> ElementNodes;
};

/// Reads a count that must be >= 0; `what` names it.
long long readCount(std::istringstream& line, const std::string& what)
{
  long long n = -1;
  if (!(line >> n) || n < 0)
  {
    throw MSHError("expected " + what + " (a count >= 0)");
  }
  return n;
}

void readFormat(Lines& lines, Mesh& mesh)
{
  std::istringstream line = lines.expect("the format line \"version file-type data-size\"");
  std::string version;
  int fileType = -1;
  if (!(line >> version >> fileType))
  {
    throw MSHError("expected the format line \"version file-type data-size\"");
  }
  if (fileType != 0)
  {
    throw MSHError("a binary .msh file: cvt reads ASCII ones (save with Gmsh's -bin 0, or "
                   "Mesh.Binary = 0)");
  }
  if (version.rfind("2.", 0) == 0 || version == "2")
  {
    mesh.Major = 2;
  }
  else if (version == "4.1")
  {
    mesh.Major = 4;
  }
  else
  {
    throw MSHError("MSH format version " + version +
      " is not supported: cvt reads versions 2.2 and 4.1 (Gmsh's -format msh41 or msh22)");
  }
  mesh.HaveFormat = true;
}

void readCoordinates(std::istringstream& line, Mesh& mesh, long long tag)
{
  double x[3];
  if (!(line >> x[0] >> x[1] >> x[2]))
  {
    throw MSHError("expected the three coordinates of node " + std::to_string(tag));
  }
  if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
  {
    throw MSHError("node " + std::to_string(tag) + " has a non-finite coordinate");
  }
  mesh.Coordinates.insert(mesh.Coordinates.end(), x, x + 3);
}

void readNodes(Lines& lines, Mesh& mesh)
{
  if (mesh.Major == 2)
  {
    std::istringstream header = lines.expect("the number of nodes");
    const long long n = readCount(header, "the number of nodes");
    for (long long i = 0; i < n; ++i)
    {
      std::istringstream line = lines.expect(
        "node " + std::to_string(i + 1) + " of " + std::to_string(n) + " (\"tag x y z\")");
      long long tag = 0;
      if (!(line >> tag))
      {
        throw MSHError("expected a node line \"tag x y z\"");
      }
      mesh.NodeTags.push_back(tag);
      readCoordinates(line, mesh, tag);
    }
  }
  else
  {
    std::istringstream header = lines.expect("the node header \"blocks nodes min-tag max-tag\"");
    const long long blocks = readCount(header, "the number of node blocks");
    for (long long b = 0; b < blocks; ++b)
    {
      std::istringstream blockHeader =
        lines.expect("the header \"dim entity parametric nodes\" of node block " +
          std::to_string(b + 1) + " of " + std::to_string(blocks));
      int dim = 0, entity = 0, parametric = 0;
      if (!(blockHeader >> dim >> entity >> parametric))
      {
        throw MSHError("expected a node block header \"dim entity parametric nodes\"");
      }
      const long long n = readCount(blockHeader, "the number of nodes in the block");
      const std::size_t first = mesh.NodeTags.size();
      for (long long i = 0; i < n; ++i)
      {
        std::istringstream line = lines.expect("a node tag");
        long long tag = 0;
        if (!(line >> tag))
        {
          throw MSHError("expected a node tag");
        }
        mesh.NodeTags.push_back(tag);
      }
      for (long long i = 0; i < n; ++i) // parametric coordinates after x y z are ignored
      {
        const long long tag = mesh.NodeTags[first + static_cast<std::size_t>(i)];
        std::istringstream line = lines.expect("the coordinates of node " + std::to_string(tag));
        readCoordinates(line, mesh, tag);
      }
    }
  }
  mesh.HaveNodes = true;
}

void readElementNodes(std::istringstream& line, Mesh& mesh, Element element, int gmshType)
{
  element.FirstNode = mesh.ElementNodes.size();
  for (int k = 0; k < element.Kind.Nodes; ++k)
  {
    long long node = 0;
    if (!(line >> node))
    {
      throw MSHError("element " + std::to_string(element.Tag) + " (type " +
        std::to_string(gmshType) + ") lists fewer than " + std::to_string(element.Kind.Nodes) +
        " nodes");
    }
    mesh.ElementNodes.push_back(node);
  }
  mesh.Elements.push_back(element);
}

void readElements(Lines& lines, Mesh& mesh)
{
  if (mesh.Major == 2)
  {
    std::istringstream header = lines.expect("the number of elements");
    const long long n = readCount(header, "the number of elements");
    for (long long i = 0; i < n; ++i)
    {
      std::istringstream line = lines.expect("element " + std::to_string(i + 1) + " of " +
        std::to_string(n) + " (\"tag type tags... nodes...\")");
      long long tag = 0;
      int type = 0, tags = 0;
      if (!(line >> tag >> type >> tags) || tags < 0)
      {
        throw MSHError("expected an element line \"tag type number-of-tags tags... nodes...\"");
      }
      long long entity = 0;
      for (int t = 0; t < tags; ++t)
      {
        long long value = 0;
        if (!(line >> value))
        {
          throw MSHError("element " + std::to_string(tag) + " lists fewer than " +
            std::to_string(tags) + " tags");
        }
        if (t == 1)
        {
          entity = value; // the elementary entity; the first tag is the physical group
        }
      }
      const CellKind kind = cellKind(type);
      if (kind.Type < 0)
      {
        throw MSHError(unsupportedType(type));
      }
      readElementNodes(line, mesh, { tag, entity, kind, 0 }, type);
    }
  }
  else
  {
    std::istringstream header =
      lines.expect("the element header \"blocks elements min-tag max-tag\"");
    const long long blocks = readCount(header, "the number of element blocks");
    for (long long b = 0; b < blocks; ++b)
    {
      std::istringstream blockHeader = lines.expect("the header \"dim entity type elements\" of "
                                                    "element block " +
        std::to_string(b + 1) + " of " + std::to_string(blocks));
      int dim = 0, type = 0;
      long long entity = 0;
      if (!(blockHeader >> dim >> entity >> type))
      {
        throw MSHError("expected an element block header \"dim entity type elements\"");
      }
      const long long n = readCount(blockHeader, "the number of elements in the block");
      const CellKind kind = cellKind(type);
      if (kind.Type < 0)
      {
        throw MSHError(unsupportedType(type));
      }
      for (long long i = 0; i < n; ++i)
      {
        std::istringstream line = lines.expect("an element line \"tag nodes...\"");
        long long tag = 0;
        if (!(line >> tag))
        {
          throw MSHError("expected an element line \"tag nodes...\"");
        }
        readElementNodes(line, mesh, { tag, entity, kind, 0 }, type);
      }
    }
  }
  mesh.HaveElements = true;
}

/// Reads the lines up to "$End<name>" (a section this reader does not use).
void skipSection(Lines& lines, const std::string& name)
{
  const std::string end = "$End" + name;
  std::string text;
  while (lines.next(text))
  {
    if (text.rfind(end, 0) == 0)
    {
      return;
    }
  }
  throw MSHError("the section $" + name + " has no " + end);
}

void expectEnd(Lines& lines, const std::string& name)
{
  std::string text;
  if (!lines.next(text) || text.rfind("$End" + name, 0) != 0)
  {
    throw MSHError("expected $End" + name + " (the section holds more lines than its counts "
                                            "say)");
  }
}

Mesh readMesh(Lines& lines)
{
  Mesh mesh;
  std::string text;
  while (lines.next(text))
  {
    if (text.find_first_not_of(" \t") == std::string::npos)
    {
      continue;
    }
    if (text[0] != '$')
    {
      throw MSHError(lines.number() == 1
          ? "expected $MeshFormat (not a Gmsh .msh file?)"
          : "expected a section start such as $Nodes, got '" + text.substr(0, 40) + "'");
    }
    const std::string name = text.substr(1, text.find_first_of(" \t") - 1);
    if (!mesh.HaveFormat && name != "MeshFormat")
    {
      throw MSHError("expected $MeshFormat first, got $" + name + " (not a Gmsh .msh file?)");
    }
    if (name == "MeshFormat")
    {
      readFormat(lines, mesh);
      expectEnd(lines, name);
    }
    else if (name == "Nodes")
    {
      readNodes(lines, mesh);
      expectEnd(lines, name);
    }
    else if (name == "Elements")
    {
      readElements(lines, mesh);
      expectEnd(lines, name);
    }
    else
    {
      skipSection(lines, name);
    }
  }
  if (!mesh.HaveFormat)
  {
    throw MSHError("empty file, expected $MeshFormat");
  }
  if (!mesh.HaveNodes || !mesh.HaveElements)
  {
    throw MSHError(std::string("the file has no $") + (mesh.HaveNodes ? "Elements" : "Nodes") +
      " section");
  }
  return mesh;
}

} // namespace

//------------------------------------------------------------------------------
vtkCVTMSHReader::vtkCVTMSHReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
int vtkCVTMSHReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  std::ifstream file(this->FileName);
  if (this->FileName.empty() || !file)
  {
    vtkErrorMacro("cannot open '" << this->FileName << "'");
    return 0;
  }
  Lines lines(file);
  try
  {
    const Mesh mesh = readMesh(lines);
    std::unordered_map<long long, vtkIdType> pointOfTag;
    pointOfTag.reserve(mesh.NodeTags.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.NodeTags.size()));
    vtkNew<vtkIdTypeArray> nodeTags;
    nodeTags->SetName("GmshNodeTag");
    nodeTags->SetNumberOfTuples(static_cast<vtkIdType>(mesh.NodeTags.size()));
    for (std::size_t i = 0; i < mesh.NodeTags.size(); ++i)
    {
      const vtkIdType id = static_cast<vtkIdType>(i);
      if (!pointOfTag.emplace(mesh.NodeTags[i], id).second)
      {
        throw MSHError("node tag " + std::to_string(mesh.NodeTags[i]) + " appears twice");
      }
      points->SetPoint(id, &mesh.Coordinates[3 * i]);
      nodeTags->SetValue(id, static_cast<vtkIdType>(mesh.NodeTags[i]));
    }
    output->SetPoints(points);
    output->GetPointData()->AddArray(nodeTags);

    vtkNew<vtkIdTypeArray> elementTags, entities;
    elementTags->SetName("GmshElementTag");
    entities->SetName("GmshEntity");
    output->Allocate(static_cast<vtkIdType>(mesh.Elements.size()));
    std::vector<vtkIdType> ids;
    for (const Element& element : mesh.Elements)
    {
      ids.clear();
      for (int k = 0; k < element.Kind.Nodes; ++k)
      {
        const long long tag = mesh.ElementNodes[element.FirstNode + static_cast<std::size_t>(k)];
        const auto point = pointOfTag.find(tag);
        if (point == pointOfTag.end())
        {
          throw MSHError("element " + std::to_string(element.Tag) + " uses node " +
            std::to_string(tag) + ", which $Nodes does not list");
        }
        ids.push_back(point->second);
      }
      output->InsertNextCell(element.Kind.Type, static_cast<vtkIdType>(ids.size()), ids.data());
      elementTags->InsertNextValue(static_cast<vtkIdType>(element.Tag));
      entities->InsertNextValue(static_cast<vtkIdType>(element.Entity));
    }
    output->GetCellData()->AddArray(elementTags);
    output->GetCellData()->AddArray(entities);
  }
  catch (const MSHError& e)
  {
    vtkErrorMacro(<< this->FileName << ", line " << lines.number() << ": " << e.what());
    output->Initialize();
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkCVTMSHReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
