// Reads triangle meshes in the OFF format (also COFF: per-vertex colours
// after the coordinates are skipped) for the examples and benchmarks; the
// libcgal-demo meshes of BUILD-NOTES come in this format. Polygons with
// more than three vertices are fanned.
#ifndef CVT_EXAMPLES_OFFFILE_H
#define CVT_EXAMPLES_OFFFILE_H

#include "Domain/SurfaceDomain.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cvt::examples
{

struct OffMesh
{
  std::vector<Point3> Points;
  std::vector<Triangle> Triangles;
};

inline OffMesh readOffFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
  {
    throw std::runtime_error("cannot open " + path);
  }
  // Tokens without comments (# to the end of a line).
  std::stringstream tokens;
  for (std::string line; std::getline(in, line);)
  {
    tokens << line.substr(0, line.find('#')) << '\n';
  }
  std::string header;
  tokens >> header;
  if (header != "OFF" && header != "COFF")
  {
    throw std::runtime_error(path + " is not an OFF file (header '" + header + "')");
  }
  std::size_t nv = 0, nf = 0, ne = 0;
  tokens >> nv >> nf >> ne;
  OffMesh mesh;
  mesh.Points.resize(nv);
  std::string rest;
  for (Point3& p : mesh.Points)
  {
    tokens >> p.x() >> p.y() >> p.z();
    if (header == "COFF")
    {
      double colour;
      for (int k = 0; k < 4; ++k)
      {
        tokens >> colour;
      }
    }
  }
  for (std::size_t f = 0; f < nf; ++f)
  {
    int count = 0;
    tokens >> count;
    std::vector<int> ids(static_cast<std::size_t>(std::max(count, 0)));
    for (int& id : ids)
    {
      tokens >> id;
    }
    for (int k = 1; k + 1 < count; ++k)
    {
      mesh.Triangles.push_back({ ids[0], ids[k], ids[k + 1] });
    }
  }
  if (!tokens)
  {
    throw std::runtime_error("truncated OFF file " + path);
  }
  return mesh;
}

} // namespace cvt::examples

#endif
