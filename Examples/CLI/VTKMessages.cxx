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
      errorSlot() = plainMessage(text);
    }
  }
  void DisplayWarningText(const char* text) override
  {
    std::fprintf(stderr, "cvt: warning: %s\n", plainMessage(text).c_str());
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
}

} // namespace cvtcli
