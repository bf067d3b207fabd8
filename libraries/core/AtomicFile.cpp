// SPDX-License-Identifier: GPL-3.0-or-later
// AtomicFile: write to `<target>.tmp.<pid>`, then rename over the target.
#include "core/AtomicFile.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include <signal.h>
#include <unistd.h>

namespace conflux {

namespace fs = std::filesystem;

void writeAtomically(const fs::path& target, const std::function<void(std::ostream&)>& writer) {
    const std::string name = target.string();
    std::error_code ec;
    if (target.has_parent_path()) {
        fs::create_directories(target.parent_path(), ec);
        if (ec) throw RuntimeError("cannot create the directory of '" + name + "': " + ec.message());
    }

    // Same directory as the target, so the final rename never crosses a filesystem.
    fs::path temp = target;
    temp += ".tmp." + std::to_string(::getpid());

    // The system's reason for a failed stream (the stream itself only says that it failed): a file-size limit
    // (EFBIG, with SIGXFSZ ignored: see runMain), a full disk (ENOSPC), a folder made read-only (EACCES).
    // Taken only when the stream did fail: errno is not cleared by the calls that succeed.
    errno = 0;
    auto discard = [&](const std::string& why, bool streamFailed = false) {
        const int cause = streamFailed ? errno : 0;
        std::error_code ignored;
        fs::remove(temp, ignored);
        return RuntimeError("cannot write '" + name + "': " + why +
                            (cause != 0 ? std::string(" (") + std::strerror(cause) + ")" : std::string()));
    };

    {
        std::ofstream os(temp, std::ios::binary | std::ios::trunc);
        if (!os) throw discard("cannot open the temporary file '" + temp.string() + "'");
        try {
            writer(os);
        } catch (const std::exception& e) {
            const bool failed = os.fail();
            os.close();
            throw discard(e.what(), failed);
        } catch (...) {
            os.close();
            throw discard("the writer failed");
        }
        if (!os.good()) {
            os.close();
            throw discard("the output stream failed while writing", true);
        }
        os.close(); // flushes the last buffer: where a full disk or a size limit often shows
        if (os.fail()) throw discard("closing the file failed", true);
    }

    fs::rename(temp, target, ec);
    if (ec) throw discard("rename failed: " + ec.message());
}

void writeDirectoryAtomically(const fs::path& dir, const std::function<void(const fs::path&)>& filler) {
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        filler(dir);
        return;
    }
    fs::path temp = dir;
    temp += ".tmp." + std::to_string(::getpid());
    fs::remove_all(temp, ec);
    fs::create_directories(temp, ec);
    if (ec) throw RuntimeError("cannot create the directory '" + temp.string() + "': " + ec.message());
    try {
        filler(temp);
    } catch (const std::exception& e) {
        std::error_code ignored;
        fs::remove_all(temp, ignored);
        throw RuntimeError("the time folder '" + dir.string() + "' was not written (nothing of it is left): " + e.what());
    } catch (...) {
        std::error_code ignored;
        fs::remove_all(temp, ignored);
        throw;
    }
    fs::rename(temp, dir, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove_all(temp, ignored);
        throw RuntimeError("cannot write '" + dir.string() + "': rename of '" + temp.string() + "' failed: " + ec.message());
    }
}

namespace {

// The pid of a `<name>.tmp.<pid>` entry, or 0.
long temporaryPid(const fs::path& p) {
    const std::string name = p.filename().string();
    const auto at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 >= name.size()) return 0;
    long pid = 0;
    for (std::size_t i = at + 5; i < name.size(); ++i) {
        if (name[i] < '0' || name[i] > '9') return 0;
        pid = pid * 10 + (name[i] - '0');
        if (pid > 1L << 30) return 0;
    }
    return pid;
}

bool processAlive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

} // namespace

std::vector<fs::path> removeStaleTemporaries(const fs::path& root) {
    std::vector<fs::path> removed, candidates;
    std::error_code ec;
    for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
        candidates.push_back(it->path());
        std::error_code inner;
        if (it->is_directory(inner) && temporaryPid(it->path()) == 0)
            for (fs::directory_iterator sub(it->path(), inner), subEnd; !inner && sub != subEnd; sub.increment(inner))
                candidates.push_back(sub->path());
    }
    for (const fs::path& p : candidates) {
        const long pid = temporaryPid(p);
        if (pid <= 0 || pid == ::getpid() || processAlive(pid)) continue;
        std::error_code gone;
        fs::remove_all(p, gone);
        if (!gone) removed.push_back(p);
    }
    std::sort(removed.begin(), removed.end());
    return removed;
}

} // namespace conflux
