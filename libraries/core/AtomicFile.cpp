// SPDX-License-Identifier: GPL-3.0-or-later
// AtomicFile: write to `<target>.tmp.<pid>`, then rename over the target.
#include "core/AtomicFile.hpp"

#include "core/Error.hpp"

#include <fstream>
#include <system_error>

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

    auto discard = [&](const std::string& why) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        return RuntimeError("cannot write '" + name + "': " + why);
    };

    {
        std::ofstream os(temp, std::ios::binary | std::ios::trunc);
        if (!os) throw discard("cannot open the temporary file '" + temp.string() + "'");
        try {
            writer(os);
        } catch (const std::exception& e) {
            os.close();
            throw discard(e.what());
        } catch (...) {
            os.close();
            throw discard("the writer failed");
        }
        if (!os.good()) {
            os.close();
            throw discard("the output stream failed while writing");
        }
        os.close();
        if (os.fail()) throw discard("closing the file failed");
    }

    fs::rename(temp, target, ec);
    if (ec) throw discard("rename failed: " + ec.message());
}

} // namespace conflux
