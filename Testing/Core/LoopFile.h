// Reads the polygon loop files of Testing/Data (see its README.md): '#'
// comments, then per loop "loop N" followed by N lines "x y".
#ifndef CVT_TESTING_LOOPFILE_H
#define CVT_TESTING_LOOPFILE_H

#include "Domain/PolygonDomain.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

inline std::vector<cvt::PolygonLoop> readLoopFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
  {
    throw std::runtime_error("cannot open " + path);
  }
  std::vector<cvt::PolygonLoop> loops;
  std::vector<std::size_t> declared;
  std::string line;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream fields(line);
    std::string first;
    fields >> first;
    if (first == "loop")
    {
      std::size_t n = 0;
      fields >> n;
      declared.push_back(n);
      loops.emplace_back();
      continue;
    }
    double y = 0;
    fields >> y;
    if (loops.empty() || fields.fail())
    {
      throw std::runtime_error("bad line in " + path + ": " + line);
    }
    loops.back().emplace_back(std::stod(first), y);
  }
  for (std::size_t l = 0; l < loops.size(); ++l)
  {
    if (loops[l].size() != declared[l])
    {
      throw std::runtime_error("loop " + std::to_string(l) + " of " + path + " is truncated");
    }
  }
  return loops;
}

#endif
