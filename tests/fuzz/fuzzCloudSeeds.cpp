// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzCloudSeeds DIR: writes the seed corpus of fuzzCloud into DIR: small 2D and 3D clouds as writeCloud
// writes them (appended raw, UInt64 counts), and the same clouds as VTK's writer writes them with UInt32
// counts, big-endian, base64 inline, zlib-compressed inline and ASCII, so that each branch of the reader has
// a valid file to start from (each is read back: the program fails if one does not read). Generated rather
// than checked in: they follow the writer as it changes.
#include "cloud/CloudIO.hpp"

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <filesystem>
#include <iostream>
#include <string>

namespace {

using namespace conflux;
namespace fs = std::filesystem;

template <int D> Cloud<D> smallCloud() {
    Cloud<D> c;
    c.wallPatches() = {"tank"};
    for (int i = 0; i < 6; ++i) {
        Vec<D> x = Vec<D>::Zero();
        x[0] = 0.1 * i;
        x[1] = 0.05 * (i % 3);
        const auto kind = static_cast<PointKind>(i % 5);
        Vec<D> n = Vec<D>::Zero();
        n[1] = i % 2 || kind == PointKind::wall ? -1.0 : 0.0; // a wall point's normal is a unit vector (CloudIO checks it)
        c.add(x, kind, n, 0.05);
        if (kind == PointKind::wall) c.patch().back() = 0;
    }
    for (std::size_t i = 0; i < c.size(); ++i) {
        c.scalarField("pressure")[i] = 10.0 * static_cast<double>(i);
        c.scalarField("mass")[i] = 0.0025;
        c.vectorField("velocity")[i] = Vec<D>::Constant(0.5);
    }
    return c;
}

void variant(const fs::path& from, const fs::path& to, int mode) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(from.c_str());
    reader->Update();
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->SetInputData(reader->GetOutput());
    writer->SetFileName(to.c_str());
    writer->SetCompressorTypeToNone();
    switch (mode) {
    case 0: // appended raw, 32-bit counts
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();
        writer->SetHeaderTypeToUInt32();
        break;
    case 1: // appended raw, big-endian
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();
        writer->SetByteOrderToBigEndian();
        break;
    case 2: // base64 inline
        writer->SetDataModeToBinary();
        break;
    case 3: // zlib inline
        writer->SetDataModeToBinary();
        writer->SetCompressorTypeToZLib();
        break;
    default: // ascii
        writer->SetDataModeToAscii();
        break;
    }
    if (!writer->Write()) std::cerr << "fuzzCloudSeeds: cannot write " << to << '\n';
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: fuzzCloudSeeds DIR\n";
        return 1;
    }
    const fs::path dir = argv[1];
    fs::create_directories(dir);
    writeCloud(smallCloud<2>(), dir / "cloud2D.vtp", 0.5);
    writeCloud(smallCloud<3>(), dir / "cloud3D.vtp", 1.0);
    writeCloud(Cloud<2>(), dir / "empty2D.vtp", 0.0);
    const char* names[] = {"uint32", "bigEndian", "base64", "zlib", "ascii"};
    for (const char* d : {"2D", "3D"})
        for (int mode = 0; mode < 5; ++mode)
            variant(dir / ("cloud" + std::string(d) + ".vtp"), dir / (std::string(names[mode]) + d + ".vtp"), mode);
    // Every seed must read: a seed the reader rejects starts the fuzzer from an error path.
    int failures = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        try {
            if (readCloudDimension(entry.path()) == 2)
                (void)readCloud<2>(entry.path());
            else
                (void)readCloud<3>(entry.path());
        } catch (const std::exception& e) {
            std::cerr << "fuzzCloudSeeds: a seed does not read: " << e.what() << '\n';
            ++failures;
        }
    }
    return failures == 0 ? 0 : 1;
}
