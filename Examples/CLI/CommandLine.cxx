#include "CommandLine.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

namespace cvtcli
{
namespace
{

struct MethodName
{
  const char* Name;
  int Number; // vtkCVTFilter::MethodType
  const char* Help;
  bool Surface; // vtkCCVTRemesher takes it too
};

const std::vector<MethodName>& methods()
{
  static const std::vector<MethodName> list = {
    { "lbfgs", 1, "L-BFGS quasi-Newton (default; fast, Liu et al. 2009)", true },
    { "lloyd", 0, "Lloyd's method (sites move to their cell centroids; slow near the end)", true },
    { "plbfgs", 2, "preconditioned L-BFGS", false },
    { "newton", 3, "Newton's method with a modified-Cholesky Hessian", false },
    { "lloyd-newton", 4, "Lloyd iterations, then Newton", false },
  };
  return list;
}

long long parseInteger(const std::string& option, const std::string& text, long long lo, long long hi)
{
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
  {
    throw UsageError(option + " wants a whole number, got '" + text + "'");
  }
  if (value < lo || value > hi)
  {
    throw UsageError(option + " must be between " + std::to_string(lo) + " and " +
      std::to_string(hi) + ", got " + text);
  }
  return value;
}

double parseReal(const std::string& option, const std::string& text)
{
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
  {
    throw UsageError(option + " wants a number such as 1e-7, got '" + text + "'");
  }
  return value;
}

bool endsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A map (GeoJSON, shapefile): its regions share borders, which the strict
// reading of loops refuses.
bool isMapFile(std::string path)
{
  std::transform(path.begin(), path.end(), path.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return endsWith(path, ".geojson") || endsWith(path, ".json") || endsWith(path, ".shp");
}

} // namespace

const char* commandName(Command command)
{
  switch (command)
  {
    case Command::Polygon:
      return "polygon";
    case Command::Volume:
      return "volume";
    case Command::Surface:
      return "surface";
    case Command::Help:
      break;
  }
  return "help";
}

int methodNumber(const std::string& name)
{
  for (const MethodName& m : methods())
  {
    if (name == m.Name)
    {
      return m.Number;
    }
  }
  return -1;
}

std::string helpText(Command command)
{
  // Each command lists the options it takes; the general help lists all.
  const bool surface = command == Command::Surface || command == Command::Help;
  const bool cells = command != Command::Surface; // polygon, volume (or all)
  std::string methodLines;
  for (const MethodName& m : methods())
  {
    if (command == Command::Surface && !m.Surface)
    {
      continue;
    }
    std::string name = m.Name;
    name.resize(14, ' ');
    methodLines += std::string("                             ") + name + m.Help + "\n";
  }
  std::string options = "Options:\n"
                        "  -n, --sites N            number of sites, placed at random in the domain (default 1000)\n"
                        "  -m, --method NAME        the optimization method:\n" +
    methodLines;
  if (command == Command::Help)
  {
    options += "                           (surface: lloyd or lbfgs)\n";
  }
  options += "      --memory M           L-BFGS memory: correction pairs kept (default 7)\n";
  if (cells)
  {
    options += "      --hessian-period T   plbfgs: the exact Hessian every T iterations (default 20)\n"
               "      --switch-tolerance E lloyd-newton: Lloyd until 1/2 sum |x_i - c_i|^2 <= E (L/2)^2\n"
               "                           (sites to their centroids; default 1e-6)\n"
               "      --no-stability       skip the stability test of the result (smallest Hessian\n"
               "                           eigenvalue)\n"
               "      --stability          run it also for a volume of more than 4000 sites\n"
               "                           (skipped there by default: it takes minutes)\n";
  }
  if (command == Command::Polygon || command == Command::Help)
  {
    options += "      --repair-loops       polygon: read loops that cross or share edges as the boundary\n"
               "                           of their even-odd region (with a warning) instead of refusing\n"
               "                           them; always on for maps (.geojson .shp), whose regions\n"
               "                           share borders\n";
  }
  switch (command)
  {
    case Command::Surface:
      options += "  -t, --tolerance T        stop when |grad F| <= T (default 0)\n";
      break;
    case Command::Help:
      options += "  -t, --tolerance T        stop when |grad F| <= T (M L) / (M0 L0) (default 1e-7; surface:\n"
                 "                           |grad F| <= T, default 0)\n";
      break;
    default:
      options += "  -t, --tolerance T        stop when |grad F| <= T (M L) / (M0 L0) (default 1e-7)\n";
      break;
  }
  if (cells)
  {
    options += std::string(
                 "                           M: the integral of rho over the domain, L: its size,\n"
                 "                           area^(1/2) (volume^(1/3)), M0 L0 = 8 (16): the same for\n"
                 "                           [-1,1]^2 ([-1,1]^3) with rho = 1. Scale-free: the same\n"
                 "                           iterations in any units of length and density, and the\n"
                 "                           paper's |grad F| <= 1e-7 on [-1,1]^d\n"
                 "      --tolerance-mode MODE  scaled (default, as above) or absolute: |grad F| <= T\n"
                 "                           and the --switch-tolerance E as given, in the input's\n"
                 "                           units") +
      (command == Command::Help ? " (polygon and volume)\n" : "\n");
  }
  options += std::string("  -i, --max-iterations K   stop after K iterations at most (default ") +
    (command == Command::Surface ? "100)\n"
                                 : (command == Command::Help ? "1000; surface 100)\n" : "1000)\n"));
  options += "  -s, --seed S             seed of the random initial sites (default 0; same seed, same result)\n"
             "      --density-array NAME a point array of the input giving the density rho (default rho = 1)\n";
  switch (command)
  {
    case Command::Polygon:
      options += "  -o, --output FILE        where to write the cells (.vtp, default cells.vtp)\n";
      break;
    case Command::Volume:
      options += "  -o, --output FILE        where to write the cells (.vtu, default cells.vtu)\n";
      break;
    case Command::Surface:
      options += "  -o, --output FILE        where to write the remesh (.vtp, default remesh.vtp)\n";
      break;
    case Command::Help:
      options += "  -o, --output FILE        where to write the result: the cells (default cells.vtp, for\n"
                 "                           volume cells.vtu), for surface the remesh (default remesh.vtp)\n";
      break;
  }
  if (cells)
  {
    options += std::string("      --sites-output FILE  also write the final sites (.vtp") +
      (command == Command::Help ? "; polygon and volume)\n" : ")\n");
  }
  options += "      --history FILE       also write the convergence history (.csv: iteration, F, |grad F|,\n"
             "                           evaluations, seconds)\n"
             "  -q, --quiet              no progress bar\n"
             "  -h, --help               this help\n";
  if (surface)
  {
    options += std::string(command == Command::Help ? "Surface only:\n" : "") +
      "      --relative-tolerance R  also stop when |grad F| <= R |grad F| at the start (default 1e-3)\n"
      "      --corner-angle DEG   vertices with an angle defect of at least DEG degrees keep a fixed\n"
      "                           site: spikes and corners survive (default 45; 0: none)\n"
      "      --feature-angle DEG  edges where the normals of the two triangles differ by more than DEG\n"
      "                           degrees are creases the remesh keeps as edges, with fixed sites\n"
      "                           where creases meet or end (default 45; 0: none)\n"
      "      --voronoi-output FILE  also write the restricted Voronoi cells (.vtp)\n";
  }

  switch (command)
  {
    case Command::Polygon:
      return "cvt polygon: centroidal Voronoi tessellation of a planar domain\n\n"
             "Usage: cvt polygon [options] DOMAIN\n\n"
             "DOMAIN is a file (.vtp .vtu .vtk .stl .obj .ply .off .msh) holding polygons or\n"
             "closed polylines in one plane (a loop inside another is a hole), or a triangle\n"
             "mesh in one plane (a mesher's boundary lines on its edges are left out), or a\n"
             "one-layer image or grid (.vti .vtr .vts .vtk: its pixels; its scalars can be\n"
             "the density), or a map's polygons (.geojson .shp: longitude and latitude as\n"
             "plane coordinates; regions sharing borders make their union, by the even-odd\n"
             "rule of --repair-loops). The cells are written as polygons (.vtp) with the cell arrays\n"
             "SiteId, Mass, Centroid and Energy.\n\n" +
        options +
        "\nExample:\n  cvt polygon -n 2000 -o cells.vtp --history history.csv octagon.vtp\n";
    case Command::Volume:
      return "cvt volume: centroidal Voronoi tessellation of a 3D volume\n\n"
             "Usage: cvt volume [options] DOMAIN\n\n"
             "DOMAIN is a closed triangle surface (.stl .obj .ply .off .vtp) or a tetrahedral\n"
             "mesh (.vtu .vtk .msh; hexahedra, wedges and pyramids are cut into tetrahedra,\n"
             "boundary faces, lines and points beside them left out), or a 3D image or\n"
             "grid (.vti .vtr .vts .vtk, MetaImage .mhd .mha: its voxels, cut into\n"
             "tetrahedra; its scalars can be the density). The cells are written as\n"
             "polyhedra (.vtu).\n\n" +
        options + "\nExample:\n  cvt volume -n 500 -o cells.vtu bunny.off\n";
    case Command::Surface:
      return "cvt surface: remesh a triangle surface by a constrained CVT\n\n"
             "Usage: cvt surface [options] SURFACE\n\n"
             "SURFACE is a triangle mesh (.stl .obj .ply .off .vtp .vtu .vtk .msh). The sites move on\n"
             "the surface; the output (.vtp) is the remeshed surface: triangles on the sites,\n"
             "point data Mass. Boundary loops keep sites (holes survive).\n\n" +
        options + "\nExample:\n  cvt surface -n 2000 -o remesh.vtp bunny.off\n";
    case Command::Help:
      break;
  }
  return "cvt: centroidal Voronoi tessellations (CVT) with vtkCVT\n\n"
         "A CVT places N sites in a domain so that each site is the centroid (centre of\n"
         "mass, for a density rho) of its Voronoi cell: the cells come out even-sized and\n"
         "round, hexagons in the plane. cvt reads a domain, computes the CVT by\n"
         "minimising the CVT energy F (L-BFGS by default), shows the progress\n"
         "(iteration, F, |grad F|) and writes the cells.\n\n"
         "Usage:\n"
         "  cvt polygon [options] DOMAIN    a planar domain (polygons, polylines, planar mesh)\n"
         "  cvt volume  [options] DOMAIN    a 3D volume (closed surface or tetrahedral mesh)\n"
         "  cvt surface [options] SURFACE   remesh a triangle surface\n"
         "  cvt COMMAND --help              the options of a command\n\n"
         "Input files: .vtp .vtu .vti .vtr .vts (VTK XML), .vtk (legacy VTK), .mhd .mha\n"
         "                  (MetaImage), .stl, .obj,\n"
         "                  .ply, .off, .msh (Gmsh, ASCII 2.2 and 4.1), .geojson and .shp\n"
         "                  (maps: their polygons).\n\n" +
    options +
    "\nExit status: 0 done (also when the iteration budget ran out: see the summary),\n"
    "1 the computation or writing failed, 2 a bad command line or an unreadable input\n"
    "file.\n\n"
    "Example:\n  cvt polygon -n 2000 -o cells.vtp octagon.vtp\n";
}

Options parseCommandLine(int argc, char* argv[])
{
  Options options;
  if (argc < 2)
  {
    throw UsageError("no command given (polygon, volume or surface)");
  }
  const std::string command = argv[1];
  if (command == "-h" || command == "--help" || command == "help")
  {
    options.Kind = Command::Help;
    return options;
  }
  if (command == "polygon")
    options.Kind = Command::Polygon;
  else if (command == "volume")
    options.Kind = Command::Volume;
  else if (command == "surface")
    options.Kind = Command::Surface;
  else if (!command.empty() && command[0] == '-')
    throw UsageError("the command (polygon, volume or surface) comes first, before " + command);
  else
    throw UsageError("unknown command '" + command + "' (polygon, volume or surface)");

  for (int a = 2; a < argc; ++a)
  {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc)
      {
        throw UsageError(arg + " needs a value");
      }
      return argv[++a];
    };
    if (arg == "-h" || arg == "--help")
      options.HelpOnly = true;
    else if (arg == "-n" || arg == "--sites")
      options.Sites = parseInteger(arg, value(), 1, 100000000);
    else if (arg == "-m" || arg == "--method")
    {
      options.Method = value();
      if (methodNumber(options.Method) < 0)
      {
        throw UsageError("unknown method '" + options.Method +
          "' (lbfgs, lloyd, plbfgs, newton or lloyd-newton)");
      }
    }
    else if (arg == "--memory")
      options.Memory = static_cast<int>(parseInteger(arg, value(), 1, 1000));
    else if (arg == "--hessian-period")
      options.HessianPeriod = static_cast<int>(parseInteger(arg, value(), 0, 100000));
    else if (arg == "--switch-tolerance")
    {
      options.SwitchTolerance = parseReal(arg, value());
      if (options.SwitchTolerance <= 0.0)
      {
        throw UsageError(arg + " must be positive");
      }
    }
    else if (arg == "--no-stability")
      options.Stability = false;
    else if (arg == "--stability")
      options.Stability = options.StabilityForced = true;
    else if (arg == "--repair-loops")
      options.RepairLoops = true;
    else if (arg == "-t" || arg == "--tolerance")
    {
      options.Tolerance = parseReal(arg, value());
      options.ToleranceGiven = true;
      if (options.Tolerance < 0.0)
      {
        throw UsageError(arg + " must not be negative");
      }
    }
    else if (arg == "--tolerance-mode")
    {
      options.ToleranceMode = value();
      options.ToleranceModeGiven = true;
      if (options.ToleranceMode != "scaled" && options.ToleranceMode != "absolute")
      {
        throw UsageError("unknown " + arg + " '" + options.ToleranceMode + "' (scaled or absolute)");
      }
    }
    else if (arg == "--relative-tolerance")
    {
      options.RelativeTolerance = parseReal(arg, value());
      if (options.RelativeTolerance < 0.0)
      {
        throw UsageError(arg + " must not be negative");
      }
    }
    else if (arg == "--corner-angle")
    {
      options.CornerAngle = parseReal(arg, value());
      if (options.CornerAngle < 0.0 || options.CornerAngle > 360.0)
      {
        throw UsageError(arg + " must be between 0 and 360 degrees");
      }
    }
    else if (arg == "--feature-angle")
    {
      options.FeatureAngle = parseReal(arg, value());
      if (!(options.FeatureAngle >= 0.0 && options.FeatureAngle <= 180.0))
      {
        throw UsageError(arg + " must be between 0 and 180 degrees");
      }
    }
    else if (arg == "-i" || arg == "--max-iterations")
    {
      options.MaxIterations =
        static_cast<int>(parseInteger(arg, value(), 0, std::numeric_limits<int>::max()));
      options.MaxIterationsGiven = true;
    }
    else if (arg == "-s" || arg == "--seed")
      options.Seed = static_cast<std::uint64_t>(
        parseInteger(arg, value(), 0, std::numeric_limits<long long>::max()));
    else if (arg == "--density-array")
      options.DensityArray = value();
    else if (arg == "-o" || arg == "--output")
      options.Output = value();
    else if (arg == "--sites-output")
      options.SitesOutput = value();
    else if (arg == "--history")
      options.HistoryOutput = value();
    else if (arg == "--voronoi-output")
      options.VoronoiOutput = value();
    else if (arg == "-q" || arg == "--quiet")
      options.Quiet = true;
    else if (arg.size() > 1 && arg[0] == '-')
      throw UsageError("unknown option " + arg);
    else if (options.Input.empty())
      options.Input = arg;
    else
      throw UsageError("one input file only, got '" + options.Input + "' and '" + arg + "'");
  }
  if (options.HelpOnly)
  {
    return options;
  }
  if (options.Input.empty())
  {
    throw UsageError(std::string("no input file given (cvt ") + commandName(options.Kind) +
      " [options] FILE)");
  }
  const bool volume = options.Kind == Command::Volume;
  const bool surface = options.Kind == Command::Surface;
  if (options.Output.empty())
  {
    options.Output = volume ? "cells.vtu" : (surface ? "remesh.vtp" : "cells.vtp");
  }
  if (surface && options.Method != "lbfgs" && options.Method != "lloyd")
  {
    throw UsageError("cvt surface remeshes with --method lbfgs or lloyd, not " + options.Method);
  }
  if (options.RepairLoops && options.Kind != Command::Polygon)
  {
    throw UsageError("--repair-loops is for cvt polygon");
  }
  if (options.Kind == Command::Polygon && isMapFile(options.Input))
  {
    options.RepairLoops = true; // neighbouring regions make their union
  }
  if (surface && options.ToleranceModeGiven)
  {
    throw UsageError("--tolerance-mode is for polygon and volume: cvt surface stops at "
                     "--tolerance (absolute) or --relative-tolerance (to the first |grad F|)");
  }
  if (surface && !options.SitesOutput.empty())
  {
    throw UsageError("--sites-output is for polygon and volume: the remesh's vertices are the "
                     "sites (see --voronoi-output)");
  }
  if (!surface && !options.VoronoiOutput.empty())
  {
    throw UsageError("--voronoi-output is for surface (the cells are the output here)");
  }
  if (!options.VoronoiOutput.empty() && !endsWith(options.VoronoiOutput, ".vtp"))
  {
    throw UsageError("--voronoi-output must end in .vtp, got '" + options.VoronoiOutput + "'");
  }
  const char* extension = volume ? ".vtu" : ".vtp";
  if (!endsWith(options.Output, extension))
  {
    throw UsageError(std::string("--output must end in ") + extension + " for cvt " +
      commandName(options.Kind) + ", got '" + options.Output + "'");
  }
  if (!options.SitesOutput.empty() && !endsWith(options.SitesOutput, ".vtp"))
  {
    throw UsageError("--sites-output must end in .vtp, got '" + options.SitesOutput + "'");
  }
  if (!options.HistoryOutput.empty() && !endsWith(options.HistoryOutput, ".csv"))
  {
    throw UsageError("--history must end in .csv, got '" + options.HistoryOutput + "'");
  }
  return options;
}

} // namespace cvtcli
