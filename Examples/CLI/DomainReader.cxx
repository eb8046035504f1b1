#include "DomainReader.h"

#include "PLYHeader.h"
#include "VTKMessages.h"
#include "vtkCVTGeoJSONReader.h"
#include "vtkCVTGridConversion.h"
#include "vtkCVTMSHReader.h"
#include "vtkCVTOFFReader.h"
#include "vtkCVTShapefileReader.h"

#include "vtkAlgorithm.h"
#include "vtkDataSetReader.h"
#include "vtkExecutive.h"
#include "vtkGeometryFilter.h"
#include "vtkMetaImageReader.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtkXMLRectilinearGridReader.h"
#include "vtkXMLStructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sys/stat.h>

namespace cvtcli
{
namespace
{

std::string lowerExtension(const std::string& path)
{
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  std::string extension = path.substr(dot);
  std::transform(extension.begin(), extension.end(), extension.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

/// A reader of class Reader on the file.
template <typename Reader>
vtkSmartPointer<Reader> fileReader(const std::string& path)
{
  auto reader = vtkSmartPointer<Reader>::New();
  reader->SetFileName(path.c_str());
  return reader;
}

/// Opens the reader of the file's kind, or nullptr for an unknown kind.
vtkSmartPointer<vtkAlgorithm> makeReader(const std::string& path, const std::string& extension)
{
  if (extension == ".vtp")
  {
    return fileReader<vtkXMLPolyDataReader>(path);
  }
  if (extension == ".vtu")
  {
    return fileReader<vtkXMLUnstructuredGridReader>(path);
  }
  if (extension == ".vti")
  {
    return fileReader<vtkXMLImageDataReader>(path);
  }
  if (extension == ".vtr")
  {
    return fileReader<vtkXMLRectilinearGridReader>(path);
  }
  if (extension == ".vts")
  {
    return fileReader<vtkXMLStructuredGridReader>(path);
  }
  if (extension == ".mhd" || extension == ".mha")
  {
    return fileReader<vtkMetaImageReader>(path);
  }
  if (extension == ".stl")
  {
    auto reader = fileReader<vtkSTLReader>(path);
    reader->MergingOn(); // STL repeats every vertex per triangle
    return reader;
  }
  if (extension == ".obj")
  {
    return fileReader<vtkOBJReader>(path);
  }
  if (extension == ".ply")
  {
    return fileReader<vtkPLYReader>(path);
  }
  if (extension == ".vtk")
  {
    // Legacy VTK: the reader picks the dataset type the file declares
    // (POLYDATA, UNSTRUCTURED_GRID, STRUCTURED_POINTS, ...).
    return fileReader<vtkDataSetReader>(path);
  }
  if (extension == ".off")
  {
    return fileReader<vtkCVTOFFReader>(path);
  }
  if (extension == ".msh")
  {
    return fileReader<vtkCVTMSHReader>(path);
  }
  if (extension == ".geojson" || extension == ".json")
  {
    return fileReader<vtkCVTGeoJSONReader>(path);
  }
  if (extension == ".shp")
  {
    return fileReader<vtkCVTShapefileReader>(path);
  }
  return nullptr;
}

} // namespace

bool updateCapturingErrors(vtkAlgorithm* algorithm, std::string& message)
{
  return runReportingErrors([algorithm] { return algorithm->GetExecutive()->Update(); }, message);
}

bool writeXML(vtkDataObject* data, const std::string& path, std::string& message)
{
  vtkSmartPointer<vtkXMLWriter> writer;
  if (vtkPolyData::SafeDownCast(data))
  {
    writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  }
  else if (vtkUnstructuredGrid::SafeDownCast(data))
  {
    writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  }
  else
  {
    message = std::string("no writer for a ") + (data ? data->GetClassName() : "null object");
    return false;
  }
  writer->SetInputData(data);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToAppended();
  if (!runReportingErrors([&writer] { return writer->Write(); }, message))
  {
    return false;
  }
  if (writer->GetErrorCode() != 0)
  {
    message = "the writer failed (is the folder there and writable?)";
    return false;
  }
  return true;
}

vtkSmartPointer<vtkPointSet> readPointSet(const std::string& path)
{
  struct stat info;
  if (::stat(path.c_str(), &info) != 0)
  {
    throw InputError("cannot open '" + path + "': " + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode))
  {
    throw InputError("'" + path + "' is a folder, not a file");
  }
  if (!std::ifstream(path))
  {
    throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  }
  const std::string extension = lowerExtension(path);
  vtkSmartPointer<vtkAlgorithm> reader = makeReader(path, extension);
  if (!reader)
  {
    throw InputError("cannot read '" + path + "': unknown file kind '" + extension +
      "' (cvt reads .vtp .vtu .vtk .vti .vtr .vts .mhd .mha .stl .obj .ply .off .msh "
      ".geojson .shp)");
  }
  if (extension == ".ply")
  {
    const std::string problem = checkPLYFile(path);
    if (!problem.empty())
    {
      throw InputError("cannot read '" + path + "': " + problem);
    }
  }
  std::string message;
  if (!updateCapturingErrors(reader, message))
  {
    throw InputError("cannot read '" + path + "': " + message);
  }
  vtkDataObject* read = reader->GetOutputDataObject(0);
  vtkSmartPointer<vtkPointSet> data = vtkPointSet::SafeDownCast(read);
  if (vtkCVTGridConversion::isGrid(read))
  {
    // An image or a grid: the mesh of its cells (vtkCVTFilter's rule).
    std::string problem;
    data = vtkCVTGridConversion::meshOf(vtkDataSet::SafeDownCast(read), problem);
    if (!data)
    {
      throw InputError("'" + path + "' is no domain: " + problem);
    }
  }
  if (!data || data->GetNumberOfPoints() == 0)
  {
    throw InputError("cannot read '" + path + "': it holds no points (not a valid " + extension +
      " file?)");
  }
  if (data->GetNumberOfCells() == 0)
  {
    throw InputError("'" + path + "' holds " + std::to_string(data->GetNumberOfPoints()) +
      " points and no cells: a point cloud, not a domain (cvt needs polygons, a surface or a "
      "tetrahedral mesh)");
  }
  return data;
}

vtkSmartPointer<vtkPolyData> readPolyData(const std::string& path)
{
  vtkSmartPointer<vtkPointSet> data = readPointSet(path);
  if (auto polyData = vtkPolyData::SafeDownCast(data))
  {
    return polyData;
  }
  vtkNew<vtkGeometryFilter> faces;
  faces->SetInputData(data);
  std::string message;
  if (!updateCapturingErrors(faces, message))
  {
    throw InputError("cannot take the faces of '" + path + "': " + message);
  }
  return faces->GetOutput();
}

} // namespace cvtcli
