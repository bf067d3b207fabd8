// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzStl: the STL reader (libraries/geometry/StlFile.cpp), ASCII and binary, on arbitrary bytes written to a
// file first, and a write-then-read round trip of what it read.
//
// Every InputError is an accepted outcome; any other exception, a crash, a sanitizer report, a leak or a
// hang is a finding. A file that reads must write back and read again with the same triangle count.
#include "FuzzSupport.hpp"

#include "core/Error.hpp"
#include "geometry/StlFile.hpp"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace conflux;
    const std::filesystem::path file = fuzz::scratch() / "surface.stl";
    fuzz::write(file, data, size);
    StlFile stl;
    try {
        stl = readStl(file);
    } catch (const InputError&) {
        return 0;
    }
    // ASCII keeps every double; the round trip must read (binary narrows to float, which may overflow to inf,
    // an InputError, so only ASCII is checked).
    const std::filesystem::path copy = fuzz::scratch() / "copy.stl";
    writeStl(stl, copy, false);
    if (readStl(copy).triangles.size() != stl.triangles.size()) std::abort();
    return 0;
}
