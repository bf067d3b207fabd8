// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzCloud: the cloud.vtp reader (libraries/cloud/CloudIO.cpp: readCloudDimension, then readCloud of that dimension)
// on arbitrary bytes, written to a file first as the reader takes a path.
//
// Every InputError is an accepted outcome; any other exception, a crash, a sanitizer report, a leak or a
// hang is a finding. The seeds (tests/fuzz/corpus/cloud) are small 2D and 3D clouds as writeCloud writes
// them, with UInt32 block counts, in big-endian order and base64-inline as VTK can write them.
#include "FuzzSupport.hpp"

#include "cloud/CloudIO.hpp"
#include "core/Error.hpp"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace conflux;
    const std::filesystem::path file = fuzz::scratch() / "cloud.vtp";
    fuzz::write(file, data, size);
    try {
        // readCloudTime takes the path of readCloudDimension (the header and field data, without the point
        // arrays): fuzzing one of the two covers both, and each read of the file costs.
        const int dimension = readCloudDimension(file);
        if (dimension == 2)
            (void)readCloud<2>(file);
        else
            (void)readCloud<3>(file);
    } catch (const InputError&) {
    }
    return 0;
}
