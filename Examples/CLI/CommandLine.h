// The command line of `cvt`: sub-command, options and their checks, the help
// text. Parsing only; nothing is read or computed here.
#ifndef CVT_CLI_COMMANDLINE_H
#define CVT_CLI_COMMANDLINE_H

#include <cstdint>
#include <stdexcept>
#include <string>

namespace cvtcli
{

/// What kind of domain the input file holds (the sub-command).
enum class Command
{
  Help,    ///< `cvt --help` or `cvt help`
  Polygon, ///< a planar domain: polygons, closed polylines, a planar triangle mesh
  Volume,  ///< a 3D volume: a closed triangle surface or a tetrahedral mesh
  Surface  ///< a triangle surface to remesh by constrained CVT
};

/// Sites above which `cvt volume` skips the stability test unless
/// --stability asks for it: the sparse LDL^T factorisation of a 3D
/// Hessian grows like N^3 (measured: 9 s at 3000 sites, 70 s at 6000).
constexpr long long VolumeStabilityLimit = 4000;

struct Options
{
  Command Kind = Command::Help;
  bool HelpOnly = false;            ///< --help after a sub-command: that command's help
  std::string Input;                ///< the domain file
  std::string Output;               ///< the cells; empty: cells.vtp / cells.vtu
  std::string SitesOutput;          ///< optional .vtp of the sites
  std::string HistoryOutput;        ///< optional .csv of the convergence history
  std::string VoronoiOutput;        ///< surface: optional .vtp of the restricted Voronoi cells
  long long Sites = 1000;
  std::string Method = "lbfgs";     ///< lloyd, lbfgs, plbfgs, newton, lloyd-newton
  int Memory = 7;
  int HessianPeriod = 20;           ///< T of P-L-BFGS(M, T)
  double SwitchTolerance = 1e-6;    ///< epsilon of Lloyd-Newton
  bool Stability = true;            ///< test the result's Hessian
  bool StabilityForced = false;     ///< --stability: also above VolumeStabilityLimit
  bool StabilitySkipped = false;    ///< volume: not tested, too many sites (said in the summary)
  bool RepairLoops = false;         ///< polygon: even-odd reading of invalid loops
  double Tolerance = 1e-7;          ///< polygon, volume: read by ToleranceMode
  std::string ToleranceMode = "scaled"; ///< scaled (for [-1,1]^d, rho = 1) or absolute
  bool ToleranceModeGiven = false;
  int MaxIterations = 1000;
  bool ToleranceGiven = false;      ///< else the surface remesher's own defaults
  bool MaxIterationsGiven = false;
  double RelativeTolerance = 1e-3;  ///< surface: relative to the first |grad F|
  double CornerAngle = 45.0;        ///< surface: angle defect (degrees) of fixed sites
  double FeatureAngle = 45.0;       ///< surface: normal angle (degrees) of feature edges
  std::uint64_t Seed = 0;
  std::string DensityArray;         ///< point array giving rho; empty: rho = 1
  bool Quiet = false;
};

/// A bad command line; what() says what is wrong, for a newcomer.
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Parses argv; throws UsageError on anything it does not understand.
Options parseCommandLine(int argc, char* argv[]);

/// The general help (all sub-commands) or a sub-command's.
std::string helpText(Command command);

/// "polygon", "volume", "surface".
const char* commandName(Command command);

/// vtkCVTFilter's method number for a --method name (the names are checked
/// by parseCommandLine).
int methodNumber(const std::string& name);

} // namespace cvtcli

#endif
