#include "ProgressBar.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unistd.h>

namespace cvtcli
{

ProgressBar::ProgressBar(int maximumIterations, double gradientTolerance, bool enabled,
  double relativeTolerance, std::FILE* out)
  : Maximum(maximumIterations)
  , Tolerance(gradientTolerance)
  , RelativeTolerance(relativeTolerance)
  , Enabled(enabled)
  , Terminal(::isatty(::fileno(out)) == 1)
  , Out(out)
{
}

void ProgressBar::setGradientTolerance(double gradientTolerance)
{
  if (FirstGradientNorm < 0.0)
  {
    Tolerance = gradientTolerance;
  }
}

double ProgressBar::fraction(int iteration, double gradientNorm) const
{
  double done = Maximum > 0 ? static_cast<double>(iteration) / Maximum : 1.0;
  if (Tolerance > 0.0 && FirstGradientNorm > Tolerance && gradientNorm > 0.0)
  {
    const double way = std::log(FirstGradientNorm / gradientNorm) /
      std::log(FirstGradientNorm / Tolerance);
    done = std::max(done, way);
  }
  return std::clamp(done, 0.0, 1.0);
}

void ProgressBar::draw(int iteration, double energy, double gradientNorm)
{
  const double done = fraction(iteration, gradientNorm);
  const int width = 30;
  const int filled = static_cast<int>(std::lround(done * width));
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
  std::fprintf(Out, "%s[%s] %3d%%  iteration %5d  F = %.8e  |grad F| = %.3e%s",
    Terminal ? "\r" : "", bar.c_str(), static_cast<int>(done * 100.0), iteration, energy,
    gradientNorm, Terminal ? "" : "\n");
  std::fflush(Out);
  Drawn = true;
  DrawnIteration = iteration;
}

void ProgressBar::update(int iteration, double energy, double gradientNorm)
{
  if (!Enabled)
  {
    return;
  }
  if (FirstGradientNorm < 0.0)
  {
    FirstGradientNorm = gradientNorm;
    Tolerance = std::max(Tolerance, RelativeTolerance * gradientNorm);
  }
  Iteration = iteration;
  Energy = energy;
  GradientNorm = gradientNorm;
  if (Terminal)
  {
    // Redraw at most 20 times a second: printing must not slow the solve.
    const auto now = std::chrono::steady_clock::now();
    if (!Drawn || now - LastDraw > std::chrono::milliseconds(50))
    {
      LastDraw = now;
      draw(iteration, energy, gradientNorm);
    }
    return;
  }
  // A log file gets a line at each tenth of the way.
  const int decile = static_cast<int>(fraction(iteration, gradientNorm) * 10.0);
  if (decile > LastDecile)
  {
    LastDecile = decile;
    draw(iteration, energy, gradientNorm);
  }
}

void ProgressBar::finish()
{
  if (!Enabled || !Drawn)
  {
    return;
  }
  if (DrawnIteration != Iteration)
  {
    draw(Iteration, Energy, GradientNorm); // the final state, whatever the throttle
  }
  if (Terminal)
  {
    std::fputc('\n', Out);
  }
  std::fflush(Out);
}

} // namespace cvtcli
