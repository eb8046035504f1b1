#include "VTKMessages.h"

#include "vtkLogger.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkSmartPointer.h"

#include <cctype>
#include <cstdio>

namespace cvtcli
{
namespace
{

std::string& errorSlot()
{
  static std::string first;
  return first;
}

std::string& warningSlot()
{
  static std::string last;
  return last;
}

/// The executive's "Algorithm vtkX(0x...) returned failure for request:
/// vtkInformation (0x...)" and a dump of the request -> "vtkX failed", with
/// the algorithm's last warning (often its only word on what went wrong).
std::string plainPipelineFailure(const std::string& text)
{
  const std::string prefix = "Algorithm ";
  if (text.compare(0, prefix.size(), prefix) != 0 ||
    text.find(" returned failure for request") == std::string::npos)
  {
    return text;
  }
  const std::size_t end = text.find('(', prefix.size());
  std::string plain = text.substr(prefix.size(), end - prefix.size()) + " failed";
  if (!warningSlot().empty())
  {
    plain += " (" + warningSlot() + ")";
  }
  return plain;
}

/// "ERROR: In file, line N\nvtkClass (0x...): text\n\n" -> "text".
std::string plainMessage(const char* formatted)
{
  std::string text = formatted ? formatted : "";
  const std::size_t object = text.find("): ");
  if (object != std::string::npos)
  {
    text.erase(0, object + 3);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
  {
    text.pop_back();
  }
  return text;
}

class CapturingOutputWindow : public vtkOutputWindow
{
public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow);

  void DisplayErrorText(const char* text) override
  {
    if (errorSlot().empty())
    {
      errorSlot() = plainPipelineFailure(plainMessage(text));
    }
  }
  void DisplayWarningText(const char* text) override
  {
    warningSlot() = plainMessage(text);
    std::fprintf(stderr, "cvt: warning: %s\n", warningSlot().c_str());
  }
  void DisplayGenericWarningText(const char* text) override { this->DisplayWarningText(text); }
  void DisplayText(const char* text) override { std::fprintf(stderr, "%s", text); }
  void DisplayDebugText(const char*) override {}
};
vtkStandardNewMacro(CapturingOutputWindow);

} // namespace

void captureVTKMessages()
{
  // VTK also logs every error to stderr through its logger: silence that.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  // SetInstance keeps a reference; ours is released here.
  vtkOutputWindow::SetInstance(vtkSmartPointer<CapturingOutputWindow>::New());
}

std::string firstError()
{
  return errorSlot();
}

void clearErrors()
{
  errorSlot().clear();
  warningSlot().clear();
}

} // namespace cvtcli
