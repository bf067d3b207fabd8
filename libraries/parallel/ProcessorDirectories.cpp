// SPDX-License-Identifier: GPL-3.0-or-later
// ProcessorDirectories: finding and naming processor<N> folders.
#include "parallel/ProcessorDirectories.hpp"

#include "core/AtomicFile.hpp"
#include "core/Error.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace conflux {

fs::path processorDirectory(const fs::path& caseRoot, int rank) {
    return caseRoot / ("processor" + std::to_string(rank));
}

namespace {

std::map<int, fs::path> numbered(const fs::path& caseRoot) {
    std::map<int, fs::path> found;
    if (!fs::is_directory(caseRoot)) return found;
    for (const fs::directory_entry& e : fs::directory_iterator(caseRoot)) {
        const std::string name = e.path().filename().string();
        if (!e.is_directory() || !name.starts_with("processor") || name.size() == 9) continue;
        int n = -1;
        const char* begin = name.data() + 9;
        const char* end = name.data() + name.size();
        auto [stop, ec] = std::from_chars(begin, end, n);
        if (ec != std::errc() || stop != end || n < 0 || (name.size() > 10 && name[9] == '0')) continue;
        found[n] = e.path();
    }
    return found;
}

} // namespace

std::vector<fs::path> existingProcessorDirectories(const fs::path& caseRoot) {
    std::vector<fs::path> dirs;
    for (const auto& [n, path] : numbered(caseRoot)) dirs.push_back(path);
    return dirs;
}

std::vector<fs::path> processorDirectories(const fs::path& caseRoot) {
    const std::map<int, fs::path> found = numbered(caseRoot);
    const SourceLocation where{"command line", 0};
    if (found.empty())
        throw InputError(where, "-case", "a decomposed case (processor0, processor1, ...: run decomposeCloud first)",
                         "no processor folder in '" + caseRoot.string() + "'");
    std::vector<fs::path> dirs;
    for (const auto& [n, path] : found) {
        if (n != static_cast<int>(dirs.size()))
            throw InputError(where, "-case",
                             "processor folders numbered 0 to N-1 without a gap",
                             "processor" + std::to_string(dirs.size()) + " is missing in '" + caseRoot.string() +
                                 "' (the last is processor" + std::to_string(found.rbegin()->first) + ")");
        dirs.push_back(path);
    }
    return dirs;
}

void copyTimeExtras(const fs::path& from, const fs::path& to) {
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(from)) {
        const fs::path relative = fs::relative(e.path(), from);
        if (relative == "cloud.vtp" || relative.filename().string().find(".tmp.") != std::string::npos) continue;
        if (e.is_directory()) {
            fs::create_directories(to / relative);
        } else if (e.is_regular_file()) {
            std::ifstream in(e.path(), std::ios::binary);
            if (!in) throw RuntimeError("cannot read '" + e.path().string() + "'");
            std::ostringstream bytes;
            bytes << in.rdbuf();
            writeAtomically(to / relative, [&](std::ostream& os) { os << bytes.str(); });
        }
    }
}

} // namespace conflux
