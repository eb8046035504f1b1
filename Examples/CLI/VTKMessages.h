// VTK's error and warning messages in a command-line tool: instead of VTK's
// "ERROR: In file, line N / vtkClass (0x...): text" on the terminal, errors
// are kept for the tool to report in its own words (a failed read, a failed
// CVT) and warnings are printed as one plain line.
#ifndef CVT_CLI_VTKMESSAGES_H
#define CVT_CLI_VTKMESSAGES_H

#include <string>

class vtkAlgorithm;

namespace cvtcli
{

/// Routes VTK's messages of this process through the capture. Call once,
/// first thing in main().
void captureVTKMessages();

/// Runs `run()` (an update, a write) of `algorithm`; false when it returns
/// 0 or any VTK error was reported meanwhile, with the first error's text
/// (without VTK's decoration) in `message`.
template <typename Run>
bool runReportingErrors(Run run, std::string& message);

/// The first error reported since the last clearErrors(), or "".
std::string firstError();
void clearErrors();

template <typename Run>
bool runReportingErrors(Run run, std::string& message)
{
  clearErrors();
  const int ok = run();
  const std::string error = firstError();
  if (ok && error.empty())
  {
    return true;
  }
  message = error.empty() ? "failed without a message" : error;
  return false;
}

} // namespace cvtcli

#endif
