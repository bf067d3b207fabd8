// SPDX-License-Identifier: GPL-3.0-or-later
// VtkMessages: one vtkOutputWindow for the process, feeding the calling thread's capture.
#include "cloud/VtkMessages.hpp"

#include "core/Log.hpp"

#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <algorithm>

namespace conflux {

namespace {

thread_local VtkMessageCapture* innermost = nullptr;

// VTK's text is "ERROR: In <source file>, line N\n<class> (0x...): <message>\n\n"; keep the message.
std::string cleaned(const char* text) {
    std::string s = text ? text : "";
    if (s.rfind("ERROR: In ", 0) == 0 || s.rfind("Warning: In ", 0) == 0 || s.rfind("Generic Warning: In ", 0) == 0) {
        if (auto eol = s.find('\n'); eol != std::string::npos) s.erase(0, eol + 1);
    }
    if (auto at = s.find("): "); at != std::string::npos && at < s.find('\n')) s.erase(0, at + 3);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
        s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s.empty() ? "unknown VTK error" : s;
}

class RoutingOutputWindow : public vtkOutputWindow {
public:
    static RoutingOutputWindow* New();

    void DisplayText(const char* text) override { route(false, text); }
    void DisplayErrorText(const char* text) override { route(true, text); }
    void DisplayWarningText(const char* text) override { route(false, text); }
    void DisplayGenericWarningText(const char* text) override { route(false, text); }
    void DisplayDebugText(const char* text) override { Log::info("VTK: " + cleaned(text)); }

private:
    static void route(bool isError, const char* text) {
        if (innermost)
            innermost->add(isError, text ? text : "");
        else
            Log::warning("VTK: " + cleaned(text));
    }
};

vtkStandardNewMacro(RoutingOutputWindow);

void routeVtkMessagesOnce() {
    static const bool routed = [] {
        vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
        vtkOutputWindow::SetInstance(vtkSmartPointer<RoutingOutputWindow>::New());
        return true;
    }();
    (void)routed;
}

} // namespace

VtkMessageCapture::VtkMessageCapture() : outer_(innermost) {
    routeVtkMessagesOnce();
    innermost = this;
}

VtkMessageCapture::~VtkMessageCapture() {
    innermost = outer_;
}

const std::string& VtkMessageCapture::error() const {
    static const std::string none;
    return errors_.empty() ? none : errors_.front();
}

void VtkMessageCapture::add(bool isError, const std::string& vtkText) {
    (isError ? errors_ : warnings_).push_back(cleaned(vtkText.c_str()));
}

} // namespace conflux
