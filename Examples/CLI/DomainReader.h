// Reading `cvt`'s input files by extension (.vtp .vtu .vtk .stl .obj .ply .off),
// with the readers' error messages turned into one clear exception.
#ifndef CVT_CLI_DOMAINREADER_H
#define CVT_CLI_DOMAINREADER_H

#include "vtkSmartPointer.h"

#include <stdexcept>
#include <string>

class vtkAlgorithm;
class vtkDataObject;
class vtkPointSet;
class vtkPolyData;

namespace cvtcli
{

/// A file that is missing, unreadable, of an unknown kind or malformed.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The file's data as read: vtkPolyData, or vtkUnstructuredGrid for .vtu.
/// Throws InputError naming the file and the problem; an input without
/// points is an error too.
vtkSmartPointer<vtkPointSet> readPointSet(const std::string& path);

/// The file's data as polygons, lines and triangles (a .vtu's cells become
/// their faces' polygons: a planar triangle mesh stays what it is).
vtkSmartPointer<vtkPolyData> readPolyData(const std::string& path);

/// Runs algorithm->Update(); on failure returns false and the first VTK
/// error message (see VTKMessages.h).
bool updateCapturingErrors(vtkAlgorithm* algorithm, std::string& message);

/// Writes data with the VTK XML writer of its type (.vtp, .vtu); on failure
/// returns false and the writer's message.
bool writeXML(vtkDataObject* data, const std::string& path, std::string& message);

} // namespace cvtcli

#endif
