// SPDX-License-Identifier: GPL-3.0-or-later
// VtkMessages: VTK's errors and warnings as data rather than console output (internal to the cloud
// library; VTK itself stays inside the .cpp files).
//
// Usage:
//     VtkMessageCapture capture;            // while alive, this thread's VTK messages are collected
//     reader->Update();
//     if (capture.failed()) throw InputError::syntax(where, capture.error());
//
// Notes: VTK reports problems by printing them (through vtkLogger and its output window), never by
// throwing, and not only from the object in hand: the XML parser and the arrays a reader allocates
// report too. On first use, the process's VTK messages are routed through one output window: into
// the innermost live capture of the calling thread, or else to Log::warning; vtkLogger's own stderr
// output is switched off, since every message now arrives through Log or an exception.
#pragma once

#include <string>
#include <vector>

namespace conflux {

class VtkMessageCapture {
public:
    VtkMessageCapture();
    ~VtkMessageCapture();
    VtkMessageCapture(const VtkMessageCapture&) = delete;
    VtkMessageCapture& operator=(const VtkMessageCapture&) = delete;

    bool failed() const { return !errors_.empty(); }
    /// The first error, without VTK's "ERROR: In <source>, line N" and object prefix.
    const std::string& error() const;
    const std::vector<std::string>& warnings() const { return warnings_; }

    /// Called by the output window for each message while this capture is the innermost one.
    void add(bool isError, const std::string& vtkText);

private:
    VtkMessageCapture* outer_;
    std::vector<std::string> errors_;
    std::vector<std::string> warnings_;
};

} // namespace conflux
