// Checks a .ply file against its own header before VTK reads it.
//
// VTK's PLY parser (vtkPLY, 9.1) trusts the header: an ASCII line with fewer
// values than the header declares, or a list property where it expects a
// scalar, makes it read through an uninitialised pointer and crash (assimp's
// test model issue623.ply does this: a vertex list property and no face
// element). A command-line tool must report such a file, not crash on it,
// so this reads the header (and, for ASCII files, every data line) and
// names the first mismatch. Written here because no reader we link checks
// this; it parses only what the check needs, VTK still reads the data.
#ifndef CVT_CLI_PLYHEADER_H
#define CVT_CLI_PLYHEADER_H

#include <string>

namespace cvtcli
{

/// "" when the file's header is well formed, has a vertex element with x, y
/// and z, and (ASCII) every data line holds the values the header declares,
/// or (binary) the file is long enough for them; else the first problem,
/// with its line number.
std::string checkPLYFile(const std::string& path);

} // namespace cvtcli

#endif
