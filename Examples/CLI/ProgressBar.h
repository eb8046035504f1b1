// The terminal progress bar of `cvt`: iteration, F and |grad F| while the
// optimizer runs, redrawn in place on a terminal, a line now and then when
// the output is a file or a pipe.
#ifndef CVT_CLI_PROGRESSBAR_H
#define CVT_CLI_PROGRESSBAR_H

#include <chrono>
#include <cstdio>

namespace cvtcli
{

class ProgressBar
{
public:
  /// Draws on `out` (stderr by default) unless `enabled` is false. The
  /// optimizer stops at |grad F| <= max(gradientTolerance,
  /// relativeTolerance |grad F_0|).
  ProgressBar(int maximumIterations, double gradientTolerance, bool enabled,
    double relativeTolerance = 0.0, std::FILE* out = stderr);

  /// The absolute bound gradientTolerance, for a filter that sets it only
  /// when its run starts (vtkCVTFilter scales its GradientTolerance to the
  /// domain); no effect after the first update.
  void setGradientTolerance(double gradientTolerance);

  /// One iteration done (iteration 0 is the initial sites).
  void update(int iteration, double energy, double gradientNorm);

  /// Ends the bar's line (after the last update).
  void finish();

private:
  /// Done fraction: the larger of the iteration budget spent and the way
  /// from the first |grad F| down to the tolerance, on a log scale (the
  /// gradient falls geometrically under L-BFGS).
  double fraction(int iteration, double gradientNorm) const;
  void draw(int iteration, double energy, double gradientNorm);

  int Maximum;
  double Tolerance;
  double RelativeTolerance;
  bool Enabled;
  bool Terminal;
  std::FILE* Out;
  double FirstGradientNorm = -1.0;
  int LastDecile = -1;
  bool Drawn = false;
  int DrawnIteration = -1;
  int Iteration = 0;
  double Energy = 0.0, GradientNorm = 0.0;
  std::chrono::steady_clock::time_point LastDraw;
};

} // namespace cvtcli

#endif
