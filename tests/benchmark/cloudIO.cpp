// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: writing and reading cloud.vtp (VTK XML PolyData, appended raw binary) per point, in 3D
// with two fields (volume, velocity), against a baseline measured in the same run: copying the same
// bytes to a file and back with plain streams (what the disk and page cache allow).
//
//     benchmarkCloudIO            # 1e5 and 1e6 points
#include "cloud/CloudIO.hpp"
#include "BenchmarkSupport.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <unistd.h>

using namespace conflux;
using conflux::benchmark::loadAverage;
using conflux::benchmark::now;
namespace fs = std::filesystem;

namespace {} // namespace

int main() {
    const fs::path dir = fs::temp_directory_path() / ("confluxCloudIO." + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::FILE* dat = std::fopen("cloudIO.dat", "w");
    if (!dat) {
        std::perror("cloudIO.dat");
        return 1;
    }
    std::fprintf(
        dat, "# points writeNsPerPoint readNsPerPoint baselineWriteNsPerPoint baselineReadNsPerPoint bytesPerPoint\n");
    std::printf("cloud.vtp I/O, 3D, fields volume + velocity; load %s\n%10s %12s %12s %14s %14s %10s\n",
                loadAverage().c_str(), "points", "write ns/pt", "read ns/pt", "base wr ns/pt", "base rd ns/pt",
                "bytes/pt");
    for (std::size_t n : {std::size_t(100000), std::size_t(1000000)}) {
        Cloud<3> c;
        c.reserve(n);
        std::mt19937_64 rng(1);
        std::uniform_real_distribution<double> u(0, 1);
        for (std::size_t i = 0; i < n; ++i)
            c.add(Vec<3>(u(rng), u(rng), u(rng)), PointKind::interior, Vec<3>::Zero(), 0.01);
        for (double& v : c.scalarField("volume"))
            v = u(rng);
        for (auto& v : c.vectorField("velocity"))
            v = Vec<3>(u(rng), u(rng), u(rng));
        const fs::path file = dir / "cloud.vtp";
        double t0 = now();
        writeCloud(c, file, 0.0);
        const double write = now() - t0;
        t0 = now();
        const Cloud<3> back = readCloud<3>(file);
        const double read = now() - t0;
        const auto bytes = fs::file_size(file);
        // Baseline: the same number of bytes through plain streams.
        std::vector<char> buffer(bytes, 1);
        t0 = now();
        {
            std::ofstream os(dir / "raw", std::ios::binary);
            os.write(buffer.data(), static_cast<std::streamsize>(bytes));
        }
        const double rawWrite = now() - t0;
        t0 = now();
        {
            std::ifstream is(dir / "raw", std::ios::binary);
            is.read(buffer.data(), static_cast<std::streamsize>(bytes));
        }
        const double rawRead = now() - t0;
        const double k = 1e9 / static_cast<double>(n);
        std::printf("%10zu %12.1f %12.1f %14.1f %14.1f %10.1f\n", back.size(), write * k, read * k, rawWrite * k,
                    rawRead * k, static_cast<double>(bytes) / n);
        std::fprintf(dat, "%zu %.6g %.6g %.6g %.6g %.6g\n", n, write * k, read * k, rawWrite * k, rawRead * k,
                     static_cast<double>(bytes) / n);
    }
    std::fclose(dat);
    fs::remove_all(dir);
    return 0;
}
