// SPDX-License-Identifier: GPL-3.0-or-later
// CloudIO: bit-exact round trips, the file contract as VTK sees it, atomic writes, bad input, cloud.pvd.
#include "cloud/CloudIO.hpp"

#include "TemporaryDirectory.hpp"
#include "core/AtomicFile.hpp"
#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <streambuf>

namespace conflux {
namespace {

namespace fs = std::filesystem;
using test::TemporaryDirectory;

// Values that break any text or float32 detour: signed zeros, subnormals, the extremes, infinities,
// NaNs, and arbitrary bit patterns (every exponent).
class AwkwardDoubles {
public:
    explicit AwkwardDoubles(std::uint64_t seed) : rng_(seed) {}

    double operator()() {
        static const double special[] = {0.0,
                                         -0.0,
                                         std::numeric_limits<double>::denorm_min(),
                                         -std::numeric_limits<double>::denorm_min(),
                                         std::numeric_limits<double>::min(),
                                         std::numeric_limits<double>::max(),
                                         -std::numeric_limits<double>::max(),
                                         std::numeric_limits<double>::epsilon(),
                                         1e-300,
                                         -1e300,
                                         0.1,
                                         1.0 / 3.0,
                                         std::numeric_limits<double>::infinity(),
                                         -std::numeric_limits<double>::infinity(),
                                         std::numeric_limits<double>::quiet_NaN()};
        switch (rng_() % 3) {
        case 0:
            return special[rng_() % std::size(special)];
        case 1:
            return std::bit_cast<double>(rng_());
        default:
            return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_);
        }
    }
    std::uint64_t next() { return rng_(); }
    /// An awkward value that is finite (coordinates), or finite and > 0 (h): the reader rejects the others.
    double finite() {
        for (;;)
            if (const double v = (*this)(); std::isfinite(v)) return v;
    }
    double positive() {
        for (;;)
            if (const double v = finite(); v > 0) return v;
    }

private:
    std::mt19937_64 rng_;
};

// Awkward bits everywhere but where the reader checks the domain: coordinates finite, h > 0 and finite, normals
// finite (of unit length at wall points), volumes >= 0 and finite.
template <int D> Cloud<D> randomCloud(std::size_t n, std::uint64_t seed) {
    AwkwardDoubles value(seed);
    auto vector = [&] {
        Vec<D> v;
        for (int d = 0; d < D; ++d)
            v[d] = value();
        return v;
    };
    auto finiteVector = [&] {
        Vec<D> v;
        for (int d = 0; d < D; ++d)
            v[d] = value.finite();
        return v;
    };
    Cloud<D> c;
    c.wallPatches() = {"tank", "left wall", "screw-1"};
    std::set<std::int64_t> used;
    for (std::size_t i = 0; i < n; ++i) {
        std::int64_t id;
        do {
            id = static_cast<std::int64_t>(value.next() >> 1) - (std::int64_t(1) << 62);
        } while (!used.insert(id).second);
        const auto kind = static_cast<PointKind>(value.next() % 5);
        const std::int32_t patch = kind == PointKind::wall ? static_cast<std::int32_t>(value.next() % 3) : -1;
        Vec<D> normal = finiteVector();
        while (kind == PointKind::wall && !(std::abs(normal.norm() - 1) <= 1e-15))
            normal = finiteVector().stableNormalized(); // awkward directions, unit length
        c.add(finiteVector(), kind, normal, value.positive(), id, patch);
    }
    for (double& p : c.scalarField("pressure"))
        p = value();
    for (double& v : c.scalarField("volume"))
        v = std::abs(value.finite());
    for (Vec<D>& u : c.vectorField("velocity"))
        u = vector();
    return c;
}

// Finite values only: VTK's writer stores array ranges in the file, and its reader cannot parse the
// ranges of arrays that hold infinities or NaNs.
template <int D> Cloud<D> finiteCloud(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vector = [&] {
        Vec<D> v;
        for (int d = 0; d < D; ++d)
            v[d] = u(rng);
        return v;
    };
    Cloud<D> c;
    c.wallPatches() = {"tank"};
    for (std::size_t i = 0; i < n; ++i) {
        const auto kind = static_cast<PointKind>(rng() % 5);
        c.add(vector(), kind, vector(), u(rng) + 2.0);
        if (kind == PointKind::wall) {
            c.patch().back() = 0;
            c.normals().back().normalize();
        }
    }
    for (double& p : c.scalarField("pressure"))
        p = u(rng);
    for (Vec<D>& v : c.vectorField("velocity"))
        v = vector();
    return c;
}

template <class T> bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <int D> void expectBitExact(const Cloud<D>& a, const Cloud<D>& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(sameBits(a.positions(), b.positions()));
    EXPECT_TRUE(sameBits(a.kinds(), b.kinds()));
    EXPECT_TRUE(sameBits(a.normals(), b.normals()));
    EXPECT_TRUE(sameBits(a.h(), b.h()));
    EXPECT_EQ(a.ids(), b.ids());
    EXPECT_EQ(a.patch(), b.patch());
    EXPECT_EQ(a.wallPatches(), b.wallPatches());
    EXPECT_EQ(a.nextId(), b.nextId());
    ASSERT_EQ(a.scalarFields().size(), b.scalarFields().size());
    for (const auto& [name, field] : a.scalarFields()) {
        ASSERT_TRUE(b.hasScalarField(name)) << name;
        EXPECT_TRUE(sameBits(field, b.scalarField(name))) << name;
    }
    ASSERT_EQ(a.vectorFields().size(), b.vectorFields().size());
    for (const auto& [name, field] : a.vectorFields()) {
        ASSERT_TRUE(b.hasVectorField(name)) << name;
        EXPECT_TRUE(sameBits(field, b.vectorField(name))) << name;
    }
}

std::string slurp(const fs::path& file) {
    std::ifstream is(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(is), {});
}

void spit(const fs::path& file, const std::string& text) {
    std::ofstream os(file, std::ios::binary | std::ios::trunc);
    os << text;
}

// Asserts that `read` throws an InputError whose message names `file` and contains `words`.
template <class Read> void expectInputError(Read read, const fs::path& file, const std::string& words) {
    try {
        read();
        FAIL() << "expected an InputError for " << file;
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(file.string()), std::string::npos) << what;
        EXPECT_NE(what.find(words), std::string::npos) << what;
        EXPECT_EQ(e.where().file, file.string());
    }
}

vtkSmartPointer<vtkPolyData> readWithVtk(const fs::path& file) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
    return poly;
}

void writeWithVtk(vtkPolyData* poly, const fs::path& file, bool compressedInlineBinary = false) {
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->SetInputData(poly);
    writer->SetFileName(file.c_str());
    if (compressedInlineBinary) {
        writer->SetDataModeToBinary();
        writer->SetCompressorTypeToZLib();
    }
    ASSERT_EQ(writer->Write(), 1);
}

std::vector<std::string> directoryListing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A stream buffer that takes `capacity` bytes and then refuses, like a full disk.
class FullDiskBuffer : public std::streambuf {
public:
    explicit FullDiskBuffer(std::size_t capacity) : capacity_(capacity) {}
    std::size_t written() const { return written_; }

protected:
    int_type overflow(int_type c) override {
        if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
        if (written_ >= capacity_) return traits_type::eof();
        ++written_;
        return c;
    }
    std::streamsize xsputn(const char*, std::streamsize n) override {
        const auto accepted = std::min<std::streamsize>(n, static_cast<std::streamsize>(capacity_ - written_));
        written_ += static_cast<std::size_t>(accepted);
        return accepted;
    }

private:
    std::size_t capacity_;
    std::size_t written_ = 0;
};

TEST(CloudIO, RoundTripIsBitExactIn2D) {
    TemporaryDirectory dir;
    const Cloud<2> written = randomCloud<2>(2000, 1);
    const fs::path file = dir.path() / "0.5" / "cloud.vtp";
    writeCloud(written, file, 0.5);
    const Cloud<2> read = readCloud<2>(file);
    expectBitExact(written, read);
}

TEST(CloudIO, RoundTripIsBitExactIn3D) {
    TemporaryDirectory dir;
    const Cloud<3> written = randomCloud<3>(2000, 2);
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(written, file, 1e-7);
    const Cloud<3> read = readCloud<3>(file);
    expectBitExact(written, read);
}

TEST(CloudIO, EmptyCloudRoundTrips) {
    TemporaryDirectory dir;
    Cloud<3> written;
    written.scalarField("pressure");
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(written, file, 0.0);
    const Cloud<3> read = readCloud<3>(file);
    EXPECT_TRUE(read.empty());
    EXPECT_TRUE(read.wallPatches().empty());
    EXPECT_TRUE(read.hasScalarField("pressure"));
    EXPECT_EQ(readCloudDimension(file), 3);
}

TEST(CloudIO, ReadingGivesTheNextIdPastTheLargestId) {
    TemporaryDirectory dir;
    Cloud<2> written;
    written.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 0.1, 17, -1);
    written.add(Vec<2>(1, 0), PointKind::interior, Vec<2>::Zero(), 0.1, 3, -1);
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(written, file, 0.0);
    EXPECT_EQ(readCloud<2>(file).nextId(), 18);
}

TEST(CloudIO, StreamAndFileWritesAreTheSameBytes) {
    TemporaryDirectory dir;
    const Cloud<2> c = randomCloud<2>(100, 3);
    std::ostringstream os;
    writeCloud(c, os, 0.25);
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(c, file, 0.25);
    EXPECT_EQ(os.str(), slurp(file));
}

TEST(CloudIO, FileFollowsTheContractAsVtkReadsIt) {
    TemporaryDirectory dir;
    Cloud<2> c;
    c.wallPatches() = {"tank"};
    c.add(Vec<2>(0.1, 0.2), PointKind::wall, Vec<2>(0, -1), 0.01, 5, 0);
    c.add(Vec<2>(0.3, 0.4), PointKind::interior, Vec<2>::Zero(), 0.02);
    c.add(Vec<2>(0.5, 0.6), PointKind::outflow, Vec<2>(1, 0), 0.03);
    c.scalarField("pressure") = {1, 2, 3};
    c.vectorField("velocity")[2] = Vec<2>(7, 8);
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(c, file, 0.125);

    const std::string text = slurp(file);
    EXPECT_NE(text.find("type=\"PolyData\""), std::string::npos);
    EXPECT_NE(text.find("format=\"appended\""), std::string::npos) << "binary, not ascii";
    EXPECT_EQ(text.find("format=\"ascii\""), std::string::npos);

    vtkSmartPointer<vtkPolyData> poly = readWithVtk(file);
    ASSERT_EQ(poly->GetNumberOfPoints(), 3);
    EXPECT_EQ(poly->GetPoints()->GetDataType(), VTK_DOUBLE);
    EXPECT_EQ(poly->GetPoint(1)[2], 0.0);
    EXPECT_EQ(poly->GetNumberOfVerts(), 3);
    EXPECT_EQ(poly->GetVerts()->GetNumberOfConnectivityIds(), 3);

    vtkPointData* pd = poly->GetPointData();
    auto expectArray = [&](const char* name, int type, int components) {
        vtkDataArray* a = pd->GetArray(name);
        ASSERT_NE(a, nullptr) << name;
        EXPECT_EQ(a->GetDataTypeSize(), type == VTK_INT ? 4 : 8) << name;
        if (type != VTK_TYPE_INT64) {
            EXPECT_EQ(a->GetDataType(), type) << name;
        }
        EXPECT_EQ(a->GetNumberOfComponents(), components) << name;
        EXPECT_EQ(a->GetNumberOfTuples(), 3) << name;
    };
    expectArray("kind", VTK_INT, 1);
    expectArray("normal", VTK_DOUBLE, 3);
    expectArray("h", VTK_DOUBLE, 1);
    expectArray("id", VTK_TYPE_INT64, 1);
    expectArray("patch", VTK_INT, 1);
    expectArray("pressure", VTK_DOUBLE, 1);
    expectArray("velocity", VTK_DOUBLE, 3);
    EXPECT_EQ(pd->GetNumberOfArrays(), 7);
    EXPECT_EQ(pd->GetArray("kind")->GetTuple1(0), 2);
    EXPECT_EQ(pd->GetArray("kind")->GetTuple1(2), 4);
    EXPECT_EQ(pd->GetArray("id")->GetTuple1(0), 5);
    EXPECT_EQ(pd->GetArray("id")->GetTuple1(2), 7);
    EXPECT_EQ(pd->GetArray("patch")->GetTuple1(1), -1);
    EXPECT_EQ(pd->GetArray("normal")->GetComponent(0, 1), -1.0);
    EXPECT_EQ(pd->GetArray("normal")->GetComponent(0, 2), 0.0);
    EXPECT_EQ(pd->GetArray("velocity")->GetComponent(2, 1), 8.0);
    EXPECT_EQ(pd->GetArray("velocity")->GetComponent(2, 2), 0.0);

    vtkFieldData* fd = poly->GetFieldData();
    ASSERT_NE(fd->GetArray("dimension"), nullptr);
    EXPECT_EQ(fd->GetArray("dimension")->GetDataType(), VTK_INT);
    EXPECT_EQ(fd->GetArray("dimension")->GetTuple1(0), 2);
    ASSERT_NE(fd->GetArray("time"), nullptr);
    EXPECT_EQ(fd->GetArray("time")->GetDataType(), VTK_DOUBLE);
    EXPECT_EQ(fd->GetArray("time")->GetTuple1(0), 0.125);
    auto* patches = vtkStringArray::SafeDownCast(fd->GetAbstractArray("wallPatches"));
    ASSERT_NE(patches, nullptr);
    ASSERT_EQ(patches->GetNumberOfValues(), 1);
    EXPECT_EQ(patches->GetValue(0), "tank");
}

TEST(CloudIO, ReadsFilesThatParaViewWroteCompressedInline) {
    TemporaryDirectory dir;
    const Cloud<3> written = finiteCloud<3>(500, 4);
    const fs::path ours = dir.path() / "ours.vtp";
    writeCloud(written, ours, 2.0);
    const fs::path theirs = dir.path() / "theirs.vtp";
    writeWithVtk(readWithVtk(ours), theirs, true);
    EXPECT_NE(slurp(theirs).find("format=\"binary\""), std::string::npos);
    expectBitExact(written, readCloud<3>(theirs));
    EXPECT_EQ(readCloudTime(theirs), 2.0);
}

// Appended raw files with 32-bit block counts or in big-endian byte order, as VTK writes them, read as ours.
TEST(CloudIO, ReadsAppendedFilesWithUInt32CountsOrBigEndianBytes) {
    TemporaryDirectory dir;
    const Cloud<3> written = finiteCloud<3>(300, 5);
    const fs::path ours = dir.path() / "ours.vtp";
    writeCloud(written, ours, 1.5);
    for (const bool bigEndian : {false, true}) {
        const fs::path theirs = dir.path() / (bigEndian ? "big.vtp" : "uint32.vtp");
        auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
        writer->SetInputData(readWithVtk(ours));
        writer->SetFileName(theirs.c_str());
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();
        writer->SetCompressorTypeToNone();
        writer->SetHeaderTypeToUInt32();
        if (bigEndian) writer->SetByteOrderToBigEndian();
        ASSERT_EQ(writer->Write(), 1);
        EXPECT_NE(slurp(theirs).find(bigEndian ? "byte_order=\"BigEndian\"" : "header_type=\"UInt32\""), std::string::npos);
        expectBitExact(written, readCloud<3>(theirs));
    }
}

// A header_type or byte_order edited without the data (issue 28's probe: VTK's reader crashed), a count that
// lies, a NumberOfPoints that does not fit the arrays: errors naming the file and the array, not a crash.
TEST(CloudIO, AppendedBlocksThatDoNotFitTheHeaderAreAnInputErrorRatherThanACrash) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<2>(50, 6), file, 0.0);
    const std::string text = slurp(file);
    const auto edited = [&](const std::string& from, const std::string& to) {
        std::string damaged = text;
        const auto at = damaged.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) damaged.replace(at, from.size(), to);
        spit(file, damaged);
    };
    edited("header_type=\"UInt64\"", "header_type=\"UInt32\"");
    expectInputError([&] { readCloud<2>(file); }, file, "array 'dimension': its block says 4 bytes: it ends at offset 8");
    expectInputError([&] { readCloudDimension(file); }, file, "header_type or byte_order that does not match");
    edited("byte_order=\"LittleEndian\"", "byte_order=\"BigEndian\"");
    expectInputError([&] { readCloud<2>(file); }, file, "array 'dimension': its block says 288230376151711744 bytes");
    edited("NumberOfPoints=\"50\"", "NumberOfPoints=\"49\"");
    expectInputError([&] { readCloud<2>(file); }, file, "the header's sizes give");
    // The count of the first block (the dimension, 4 bytes) made to say 5.
    std::string lying = text;
    const auto data = lying.find('_', lying.find("<AppendedData"));
    ASSERT_NE(data, std::string::npos);
    lying[data + 1] = 5;
    spit(file, lying);
    expectInputError([&] { readCloud<2>(file); }, file, "array 'dimension': its block says 5 bytes");
}

TEST(CloudIO, DimensionAndTimeAreReadFromFieldData) {
    TemporaryDirectory dir;
    const fs::path file2 = dir.path() / "two.vtp";
    const fs::path file3 = dir.path() / "three.vtp";
    writeCloud(randomCloud<2>(10, 5), file2, 0.1);
    writeCloud(randomCloud<3>(10, 6), file3, 1.0 / 3.0);
    EXPECT_EQ(readCloudDimension(file2), 2);
    EXPECT_EQ(readCloudDimension(file3), 3);
    EXPECT_EQ(readCloudTime(file2), 0.1);
    EXPECT_EQ(readCloudTime(file3), 1.0 / 3.0);
}

TEST(CloudIO, MissingFileIsAnInputErrorNamingTheFile) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "0" / "cloud.vtp";
    expectInputError([&] { readCloud<2>(file); }, file, "no such file");
    expectInputError([&] { readCloudDimension(file); }, file, "no such file");
    expectInputError([&] { readCloudTime(file); }, file, "no such file");
}

TEST(CloudIO, FileThatIsNotXmlIsAnInputErrorNamingTheFile) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    spit(file, "FoamFile { version 2.0; }\n");
    expectInputError([&] { readCloud<3>(file); }, file, "VTK XML PolyData");
    expectInputError([&] { readCloudDimension(file); }, file, "VTK XML PolyData");
}

TEST(CloudIO, XmlThatIsNotPolyDataIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    spit(file, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\"><Collection/></VTKFile>\n");
    expectInputError([&] { readCloud<3>(file); }, file, "");
}

TEST(CloudIO, UnknownArrayTypeIsAnInputErrorRatherThanACrash) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<3>(10, 20), file, 0.0);
    const std::string text = slurp(file);
    for (const char* name : {"time", "h", "Points"}) {
        std::string damaged = text;
        const auto at = damaged.rfind("type=\"Float64\"", damaged.find(std::string("Name=\"") + name + "\""));
        ASSERT_NE(at, std::string::npos) << name;
        damaged.replace(at, std::strlen("type=\"Float64\""), "type=\"Float46\"");
        spit(file, damaged);
        expectInputError([&] { readCloud<3>(file); }, file, std::string("array '") + name + "' has the unknown type");
    }
}

TEST(CloudIO, FileOfAnotherVtkTypeIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<3>(10, 21), file, 0.0);
    std::string text = slurp(file);
    text.replace(text.find("type=\"PolyData\""), std::strlen("type=\"PolyData\""), "type=\"ImageData\"");
    spit(file, text);
    expectInputError([&] { readCloud<3>(file); }, file, "not <VTKFile type=\"PolyData\">");
}

TEST(CloudIO, TruncatedFileIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(randomCloud<3>(1000, 7), file, 0.0);
    const std::string text = slurp(file);
    // The last ~80 bytes are the empty line and polygon cell arrays and the closing tags; every cut
    // before them loses data the cloud needs.
    for (std::size_t keep : {std::size_t(200), text.size() / 2, text.size() - 100}) {
        spit(file, text.substr(0, keep));
        expectInputError([&] { readCloud<3>(file); }, file, "");
    }
}

TEST(CloudIO, FileWithoutTheKindArrayIsAnInputErrorNamingIt) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(randomCloud<2>(10, 8), file, 0.0);
    std::string text = slurp(file);
    const auto at = text.find("Name=\"kind\"");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 11, "Name=\"sort\""); // same length: the appended-data offsets stay valid
    spit(file, text);
    expectInputError([&] { readCloud<2>(file); }, file, "keyword 'kind'");
}

TEST(CloudIO, ArrayOfTheWrongTypeOrSizeIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<3>(10, 9), file, 0.0);
    vtkSmartPointer<vtkPolyData> original = readWithVtk(file);

    // h as Int32 values: the file contract says Float64.
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->DeepCopy(original);
    auto intH = vtkSmartPointer<vtkIntArray>::New();
    intH->SetName("h");
    intH->SetNumberOfTuples(10);
    intH->FillValue(1);
    poly->GetPointData()->RemoveArray("h");
    poly->GetPointData()->AddArray(intH);
    writeWithVtk(poly, file);
    expectInputError([&] { readCloud<3>(file); }, file, "keyword 'h': expected a point-data array 'h' of Float64");

    // normal with 2 components.
    poly->DeepCopy(original);
    auto flatNormal = vtkSmartPointer<vtkDoubleArray>::New();
    flatNormal->SetName("normal");
    flatNormal->SetNumberOfComponents(2);
    flatNormal->SetNumberOfTuples(10);
    flatNormal->FillValue(0.0);
    poly->GetPointData()->RemoveArray("normal");
    poly->GetPointData()->AddArray(flatNormal);
    writeWithVtk(poly, file);
    expectInputError([&] { readCloud<3>(file); }, file, "keyword 'normal'");

    // A named field that is not Float64.
    poly->DeepCopy(original);
    auto flags = vtkSmartPointer<vtkIntArray>::New();
    flags->SetName("flags");
    flags->SetNumberOfTuples(10);
    flags->FillValue(0);
    poly->GetPointData()->AddArray(flags);
    writeWithVtk(poly, file);
    expectInputError([&] { readCloud<3>(file); }, file, "keyword 'flags'");
}

TEST(CloudIO, MissingFieldDataIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<2>(10, 18), file, 0.0);
    vtkSmartPointer<vtkPolyData> poly = readWithVtk(file);
    poly->GetFieldData()->RemoveArray("dimension");
    writeWithVtk(poly, file);
    expectInputError([&] { readCloudDimension(file); }, file, "keyword 'dimension'");
    expectInputError([&] { readCloud<2>(file); }, file, "keyword 'dimension'");
}

TEST(CloudIO, DimensionMismatchIsAnInputErrorNamingTheFile) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(randomCloud<3>(10, 10), file, 0.0);
    expectInputError([&] { readCloud<2>(file); }, file, "expected a 2D cloud, got 3D");
    writeCloud(randomCloud<2>(10, 11), file, 0.0);
    expectInputError([&] { readCloud<3>(file); }, file, "expected a 3D cloud, got 2D");
}

TEST(CloudIO, NonzeroZInA2DFileIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    Cloud<3> c;
    c.add(Vec<3>(0, 0, 0), PointKind::interior, Vec<3>::Zero(), 0.1);
    c.add(Vec<3>(1, 0, 0.5), PointKind::interior, Vec<3>::Zero(), 0.1);
    writeCloud(c, file, 0.0);
    vtkSmartPointer<vtkPolyData> poly = readWithVtk(file);
    poly->GetFieldData()->GetArray("dimension")->SetTuple1(0, 2);
    writeWithVtk(poly, file);
    expectInputError([&] { readCloud<2>(file); }, file, "z = 0.5 at point 1");
}

TEST(CloudIO, InvalidKindIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<2>(10, 12), file, 0.0);
    vtkSmartPointer<vtkPolyData> poly = readWithVtk(file);
    poly->GetPointData()->GetArray("kind")->SetTuple1(3, 9);
    writeWithVtk(poly, file);
    expectInputError([&] { readCloud<2>(file); }, file, "9 at point 3");
}

// Issue 28's probe: values out of their domain were read silently (and NaN coordinates went on into
// volumeCheck's and massReport's sums). Each is an InputError naming the file, the array and the first bad point.
TEST(CloudIO, ValuesOutOfTheirDomainAreAnInputErrorNamingTheArrayAndThePoint) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const auto damaged = [&](auto edit) {
        Cloud<2> c = finiteCloud<2>(10, 30);
        c.scalarField("mass").assign(c.size(), 0.0); // massless points are allowed
        edit(c);
        writeCloud(c, file, 0.0);
    };
    damaged([&](Cloud<2>& c) { c.positions()[3].x() = nan; });
    expectInputError([&] { readCloud<2>(file); }, file, "keyword 'Points': expected finite coordinates, got (nan ");
    expectInputError([&] { readCloud<2>(file); }, file, ") at point 3");
    damaged([&](Cloud<2>& c) { c.positions()[7].y() = -inf; });
    expectInputError([&] { readCloud<2>(file); }, file, "-inf) at point 7");
    for (const double h : {0.0, -0.01, nan, inf}) {
        damaged([&](Cloud<2>& c) { c.h()[5] = h; });
        std::ostringstream got;
        got << "keyword 'h': expected a spacing h > 0 and finite, got " << h << " at point 5";
        expectInputError([&] { readCloud<2>(file); }, file, got.str());
    }
    for (const double m : {-1e-3, nan, inf}) {
        damaged([&](Cloud<2>& c) { c.scalarField("mass")[4] = m; });
        std::ostringstream got;
        got << "keyword 'mass': expected representative masses >= 0 and finite, got " << m << " at point 4";
        expectInputError([&] { readCloud<2>(file); }, file, got.str());
    }
    Cloud<3> c3 = finiteCloud<3>(10, 31);
    c3.positions()[9].z() = inf;
    writeCloud(c3, file, 0.0);
    expectInputError([&] { readCloud<3>(file); }, file, "inf) at point 9");
    damaged([](Cloud<2>&) {});
    EXPECT_EQ(readCloud<2>(file).size(), 10u);
}

// Issue 28's probe: a file whose closing tags were missing read as whole (VTK's reader stops at the appended
// data), and bytes past the last block's count were ignored.
TEST(CloudIO, MissingClosingTagsOrBytesPastTheLastBlockAreAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(finiteCloud<2>(20, 32), file, 0.0);
    const std::string text = slurp(file);
    const auto closing = text.rfind("</AppendedData>");
    ASSERT_NE(closing, std::string::npos);
    spit(file, text.substr(0, text.rfind("</VTKFile>")));
    expectInputError([&] { readCloud<2>(file); }, file, "does not end with </VTKFile>");
    expectInputError([&] { readCloudDimension(file); }, file, "does not end with </VTKFile>");
    spit(file, text.substr(0, closing) + "</VTKFile>\n");
    expectInputError([&] { readCloud<2>(file); }, file, "bytes that are not </AppendedData></VTKFile>");
    std::string longer = text;
    longer.insert(closing, "12345678"); // data the last block's count does not cover
    spit(file, longer);
    expectInputError([&] { readCloud<2>(file); }, file, "a block count that lies");
    // Inline (base64) data, as ParaView writes: the closing tags are checked too.
    spit(file, text);
    writeWithVtk(readWithVtk(file), file, true);
    const std::string inlined = slurp(file);
    spit(file, inlined.substr(0, inlined.rfind("</PolyData>")));
    expectInputError([&] { readCloud<2>(file); }, file, "");
}

// Issue 28's probe: a NumberOfPoints smaller than the data. Appended blocks are checked against the header
// (above); inline data, base64 (compressed or not) or ASCII as ParaView writes it, must not be cut silently either.
TEST(CloudIO, NumberOfPointsSmallerThanInlineDataIsAnInputError) {
    TemporaryDirectory dir;
    const fs::path ours = dir.path() / "ours.vtp";
    writeCloud(finiteCloud<2>(50, 33), ours, 0.0);
    const fs::path file = dir.path() / "cloud.vtp";
    for (const int mode : {0, 1, 2}) {
        SCOPED_TRACE(mode);
        auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
        writer->SetInputData(readWithVtk(ours));
        writer->SetFileName(file.c_str());
        if (mode == 0) writer->SetDataModeToAscii();
        if (mode >= 1) writer->SetDataModeToBinary();
        writer->SetCompressorTypeToNone();
        if (mode == 2) writer->SetCompressorTypeToZLib();
        ASSERT_EQ(writer->Write(), 1);
        EXPECT_EQ(readCloud<2>(file).size(), 50u) << mode;
        std::string text = slurp(file);
        const auto at = text.find("NumberOfPoints=\"50\"");
        ASSERT_NE(at, std::string::npos);
        text.replace(at, std::strlen("NumberOfPoints=\"50\""), "NumberOfPoints=\"49\"");
        spit(file, text);
        expectInputError([&] { readCloud<2>(file); }, file, "");
    }
}

// Inputs fuzzCloud found (tests/fuzz; the files are its artifacts): a <Points> array without three components made
// VTK's reader leak the points it allocated, and a misspelt <DataArrayy> among big-endian field data crashed it in
// vtkXMLReader::ReadXMLInformation. Both are InputErrors before VTK reads the file.
TEST(CloudIO, FuzzedFilesThatCrashedOrLeakedInVtkAreAnInputError) {
    const fs::path data = fs::path(CONFLUX_TEST_DATA) / "fuzz";
    const fs::path leak = data / "pointsWithoutThreeComponents.vtp";
    expectInputError([&] { readCloud<3>(leak); }, leak,
                     "keyword 'Points': expected <Points> to hold one <DataArray NumberOfComponents=\"3\">");
    expectInputError([&] { readCloudDimension(leak); }, leak, "NumberOfComponents=\"\">");
    const fs::path crash = data / "misspeltArrayInBigEndianFieldData.vtp";
    expectInputError([&] { readCloudDimension(crash); }, crash,
                     "<FieldData> holds a <DataArrayy>, where only <DataArray> and <Array> elements belong");
    expectInputError([&] { readCloud<3>(crash); }, crash, "<DataArrayy>");
    // Compressed inline blocks whose headers ask for an absurd block table or compressed sizes past the text:
    // VTK allocated gigabytes (two out-of-memory reports and a 10 s timeout in fuzzCloud).
    // (Two of them have a damaged format attribute too, which is now caught first.)
    const std::pair<const char*, const char*> inputs[] = {
        {"compressionHeaderOfHugeBlockCount.vtp", "its inline data holds"},
        {"compressionHeaderOfHugeBlockCount2.vtp", "array 'connectivity' has the format \"bina8y\""},
        {"compressedSizesPastTheText.vtp", "array 'h' has the format \"\""},
        {"compressedStringArrayPastTheText.vtp", "array 'wallPatches': its inline data holds a compression header"}};
    for (const auto& [name, words] : inputs) {
        const fs::path huge = data / name;
        expectInputError([&] { readCloudDimension(huge); }, huge, words);
        expectInputError([&] { readCloud<3>(huge); }, huge, words);
    }
}

// An array without a format (a misspelt `foRmat`, in a big-endian file of version 5.1): VTK guessed and made an
// allocation of 2^56 bytes (fuzzCloud).
TEST(CloudIO, FuzzedArrayWithoutAFormatIsAnInputError) {
    const fs::path file = fs::path(CONFLUX_TEST_DATA) / "fuzz" / "arrayWithoutFormat.vtp";
    expectInputError([&] { readCloudDimension(file); }, file,
                     "array 'dimension' has the format \"\", not ascii, binary or appended");
}

// Cell offsets damaged inside their block (not a count) asked VTK for 2^47 bytes, or (a last offset smaller than
// the connectivity) made it read the connectivity block past the buffer it had allocated for it: a heap overflow
// in vtkXMLUnstructuredDataReader::ReadCellArray (fuzzCloud). Both are InputErrors before VTK reads the cells.
TEST(CloudIO, FuzzedCellOffsetsThatDoNotFitTheConnectivityAreAnInputError) {
    const fs::path data = fs::path(CONFLUX_TEST_DATA) / "fuzz";
    for (const char* name : {"cellOffsetsOfAbsurdSize.vtp", "cellOffsetsPastTheConnectivity.vtp"}) {
        const fs::path file = data / name;
        expectInputError([&] { readCloud<3>(file); }, file, "<Verts>: ");
        expectInputError([&] { readCloudDimension(file); }, file, "(damaged cell offsets)");
    }
}

// NumberOfComponents 2^63 - 1: the byte count the header declares overflowed (signed, UBSan in fuzzCloud's smoke run).
TEST(CloudIO, FuzzedArrayOfAbsurdComponentCountIsAnInputError) {
    const fs::path file = fs::path(CONFLUX_TEST_DATA) / "fuzz" / "componentsOfAbsurdCount.vtp";
    expectInputError([&] { readCloudDimension(file); }, file, "(not a size an array can have)");
    expectInputError([&] { readCloud<3>(file); }, file, "components of");
}

// ASCII strings ended by more 0s than the array's NumberOfTuples: VTK's reader wrote past the array (a heap overflow
// in vtkXMLReader::ReadArrayValues on a wallPatches field array of one tuple holding two strings, fuzzCloud).
TEST(CloudIO, FuzzedAsciiStringsPastTheirArrayAreAnInputError) {
    const fs::path file = fs::path(CONFLUX_TEST_DATA) / "fuzz" / "stringsPastTheirArray.vtp";
    expectInputError([&] { readCloudDimension(file); }, file, "array 'wallPatches': its inline data holds 2 strings, the header's sizes give 1");
    expectInputError([&] { readCloud<3>(file); }, file, "2 strings");
    // A string not ended by a 0 is refused too; the writer's own clouds (strings as ParaView writes them) still read.
    TemporaryDirectory dir;
    std::string text;
    {
        std::ifstream in(file);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::string damaged = "116 97 110 107 0\n   0  </Array>";
    ASSERT_NE(text.find(damaged), std::string::npos);
    const fs::path unended = dir.path() / "unended.vtp";
    std::ofstream(unended) << std::string(text).replace(text.find(damaged), damaged.size(), "116 97 110 107</Array>");
    expectInputError([&] { readCloudDimension(unended); }, unended, "0 strings and 4 characters of one not ended by 0");
}

// The same for compressed appended blocks (raw, as VTK writes with a compressor): the block table must fit.
TEST(CloudIO, CompressedAppendedBlocksWhoseHeaderDoesNotFitAreAnInputError) {
    TemporaryDirectory dir;
    const fs::path ours = dir.path() / "ours.vtp";
    writeCloud(finiteCloud<3>(40, 34), ours, 0.0);
    const fs::path file = dir.path() / "cloud.vtp";
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->SetInputData(readWithVtk(ours));
    writer->SetFileName(file.c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    ASSERT_EQ(writer->Write(), 1);
    EXPECT_EQ(readCloud<3>(file).size(), 40u);
    std::string text = slurp(file);
    const auto data = text.find('_', text.find("<AppendedData"));
    ASSERT_NE(data, std::string::npos);
    text[data + 4] = '\x7f'; // the first block's count of blocks, little-endian: now about 2e9
    spit(file, text);
    expectInputError([&] { readCloud<3>(file); }, file, "its compression header");
}

TEST(CloudIO, DuplicateIdsAreAnInputError) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    Cloud<2> c;
    c.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 0.1, 4, -1);
    c.add(Vec<2>(1, 0), PointKind::interior, Vec<2>::Zero(), 0.1, 4, -1);
    writeCloud(c, file, 0.0);
    expectInputError([&] { readCloud<2>(file); }, file, "id 4 more than once");
}

// Issue 28's probe: a kind that contradicts the point's role was read silently. A wall point must name its wall
// patch (the solver picks its condition and motion by it) and carry a unit normal (its slip and Neumann rows);
// no other point lies on a wall patch; normals are finite. Each is an InputError naming the file, the array, the
// point and what was expected.
TEST(CloudIO, KindThatContradictsThePointsRoleIsAnInputErrorNamingThePointAndTheExpectation) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "cloud.vtp";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Points 0-3 interior, freeSurface, wall (patch 0), wall (patch 1); 4 and 5 inflow and outflow.
    const auto write = [&](auto edit) {
        Cloud<2> c;
        c.wallPatches() = {"tank", "baffle"};
        c.add(Vec<2>(0.1, 0.1), PointKind::interior, Vec<2>::Zero(), 0.05, 0, -1);
        c.add(Vec<2>(0.1, 0.3), PointKind::freeSurface, Vec<2>(0, 1), 0.05, 1, -1);
        c.add(Vec<2>(0.1, 0.0), PointKind::wall, Vec<2>(0, -1), 0.05, 2, 0);
        c.add(Vec<2>(0.2, 0.0), PointKind::wall, Vec<2>(0.6, -0.8), 0.05, 3, 1);
        c.add(Vec<2>(0.0, 0.1), PointKind::inflow, Vec<2>(-1, 0), 0.05, 4, -1);
        c.add(Vec<2>(0.4, 0.1), PointKind::outflow, Vec<2>(1, 0), 0.05, 5, -1);
        c.scalarField("volume").assign(c.size(), 0.0025);
        edit(c);
        writeCloud(c, file, 0.0);
    };
    const auto rejected = [&](auto edit, const std::string& words) {
        write(edit);
        expectInputError([&] { readCloud<2>(file); }, file, words);
    };

    // A wall point without its wall patch, also in a file that lists none.
    rejected([](Cloud<2>& c) { c.patch()[3] = -1; },
             "keyword 'patch': expected an index into the 2 wallPatches (0 to 1: tank, baffle) at a wall point, got "
             "-1 at point 3");
    rejected(
        [](Cloud<2>& c) {
            c.wallPatches().clear();
            c.patch()[2] = c.patch()[3] = -1;
        },
        "keyword 'patch': expected an index into wallPatches at a wall point, but the file's wallPatches list is "
        "empty, got -1 at point 2");
    // Fluid, inflow and outflow points on a wall patch.
    rejected([](Cloud<2>& c) { c.patch()[0] = 1; },
             "keyword 'patch': expected -1 at an interior point (only wall points lie on a wall patch), got 1 "
             "('baffle') at point 0");
    rejected([](Cloud<2>& c) { c.patch()[1] = 0; }, "expected -1 at a freeSurface point");
    rejected([](Cloud<2>& c) { c.patch()[1] = 0; }, "got 0 ('tank') at point 1");
    rejected([](Cloud<2>& c) { c.patch()[5] = 0; }, "expected -1 at an outflow point");
    // Wall normals of zero, non-unit or NaN length.
    rejected([](Cloud<2>& c) { c.normals()[2].setZero(); },
             "keyword 'normal': expected a unit normal at a wall point (|n| = 1 within 1e-6), got (0 0) at point 2 "
             "(a wall point, |n| = 0)");
    rejected([](Cloud<2>& c) { c.normals()[3] *= 0.5; }, "got (0.29999999999999999 -0.40000000000000002) at point 3 "
                                                         "(a wall point, |n| = 0.5)");
    rejected([](Cloud<2>& c) { c.normals()[3] *= 1 + 1e-5; }, "(a wall point, |n| = 1.00001");
    rejected([&](Cloud<2>& c) { c.normals()[2].x() = nan; }, "got (nan -1) at point 2 (a wall point, |n| = nan)");
    // Other points' normals: finite.
    rejected([&](Cloud<2>& c) { c.normals()[1].y() = nan; },
             "keyword 'normal': expected finite normals, got (0 nan) at point 1 (a freeSurface point)");
    rejected([&](Cloud<2>& c) { c.normals()[0].x() = std::numeric_limits<double>::infinity(); },
             "got (inf 0) at point 0 (an interior point)");
    // Point volumes out of their domain.
    for (const double v : {-0.25, nan}) { // exact in binary: printed alike at any precision
        std::ostringstream got;
        got << "keyword 'volume': expected point volumes >= 0 and finite, got " << v << " at point 4";
        rejected([&](Cloud<2>& c) { c.scalarField("volume")[4] = v; }, got.str());
    }

    // What the generator and the solver write reads: unit normals to round-off (moving walls turn them step by
    // step), a free-surface point without a normal (an isolated one keeps its zero), an interior point's stale
    // normal, massless and volumeless points.
    write([](Cloud<2>& c) {
        c.normals()[2] *= 1 + 1e-9;
        c.normals()[1].setZero();
        c.normals()[0] = Vec<2>(0.3, 0.4);
        c.scalarField("volume")[0] = 0.0;
    });
    const Cloud<2> read = readCloud<2>(file);
    EXPECT_EQ(read.size(), 6u);
    EXPECT_EQ(read.patch(), (std::vector<std::int32_t>{-1, -1, 0, 1, -1, -1}));
}

TEST(CloudIO, VtkMessagesReachNeitherConsoleStream) {
    TemporaryDirectory dir;
    const fs::path good = dir.path() / "good.vtp";
    writeCloud(finiteCloud<3>(1000, 19), good, 0.0);
    const std::string text = slurp(good);
    const fs::path bad = dir.path() / "cloud.vtp";

    // Errors from the XML parser, the reader, its pipeline and the arrays it allocates.
    std::string emptyBlock = text;
    const auto data = emptyBlock.find('_', emptyBlock.find("<AppendedData")) + 1;
    emptyBlock.replace(data, 8, std::string(8, '\0')); // the first array's block claims 0 bytes
    const std::vector<std::string> contents = {"not xml at all", text.substr(0, 300), text.substr(0, text.size() / 2),
                                               emptyBlock};
    for (const std::string& content : contents) {
        spit(bad, content);
        testing::internal::CaptureStdout();
        testing::internal::CaptureStderr();
        EXPECT_THROW(readCloud<3>(bad), InputError);
        EXPECT_THROW(readCloudDimension(bad), InputError);
        EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
        EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    }
}

TEST(CloudIO, WritingToAFailingStreamThrows) {
    const Cloud<3> c = randomCloud<3>(1000, 13);
    FullDiskBuffer buffer(4096);
    std::ostream os(&buffer);
    EXPECT_THROW(writeCloud(c, os, 0.0), RuntimeError);
    EXPECT_TRUE(os.fail());
    EXPECT_EQ(buffer.written(), 4096u);
}

TEST(CloudIO, InterruptedWriteLeavesThePreviousFileIntact) {
    TemporaryDirectory dir;
    const fs::path file = dir.path() / "0.1" / "cloud.vtp";
    const Cloud<3> previous = randomCloud<3>(500, 14);
    writeCloud(previous, file, 0.1);

    const Cloud<3> next = randomCloud<3>(500, 15);
    std::ostringstream serialised;
    writeCloud(next, serialised, 0.2);
    const std::string bytes = serialised.str();
    const auto half = static_cast<std::streamsize>(bytes.size() / 2);

    // The disk fills up half way through.
    EXPECT_THROW(writeAtomically(file,
                                 [&](std::ostream& os) {
                                     os.write(bytes.data(), half);
                                     os.setstate(std::ios::badbit);
                                 }),
                 RuntimeError);
    // The writer is interrupted half way through.
    EXPECT_THROW(writeAtomically(file,
                                 [&](std::ostream& os) {
                                     os.write(bytes.data(), half);
                                     throw std::runtime_error("interrupted");
                                 }),
                 RuntimeError);
    // The cloud cannot be serialised at all (a field named like a core array).
    Cloud<3> broken = next;
    broken.scalarField("kind");
    EXPECT_THROW(writeCloud(broken, file, 0.2), RuntimeError);

    expectBitExact(previous, readCloud<3>(file));
    EXPECT_EQ(readCloudTime(file), 0.1);
    EXPECT_EQ(directoryListing(file.parent_path()), (std::vector<std::string>{"cloud.vtp"})) << "no temporary left";
}

TEST(CloudIO, CloudThatWouldNotReadBackIsNotWritten) {
    std::ostringstream os;
    Cloud<2> reserved;
    reserved.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 0.1);
    reserved.vectorField("normal");
    EXPECT_THROW(writeCloud(reserved, os, 0.0), std::invalid_argument);

    Cloud<2> twice;
    twice.scalarField("U");
    twice.vectorField("U");
    EXPECT_THROW(writeCloud(twice, os, 0.0), std::invalid_argument);

    Cloud<2> ragged = finiteCloud<2>(5, 22);
    ragged.h().pop_back();
    EXPECT_THROW(writeCloud(ragged, os, 0.0), std::invalid_argument);
    ragged.h().push_back(0.1);
    ragged.scalarField("pressure").push_back(0.0);
    EXPECT_THROW(writeCloud(ragged, os, 0.0), std::invalid_argument);
    EXPECT_TRUE(os.str().empty());
}

TEST(CloudIO, PvdListsEveryTimeWithACloudInIncreasingTime) {
    TemporaryDirectory dir;
    const Cloud<2> c = randomCloud<2>(5, 16);
    writeCloud(c, dir.path() / "0.1" / "cloud.vtp", 0.1);
    writeCloud(c, dir.path() / "0" / "cloud.vtp", 0.0);
    writeCloud(c, dir.path() / "0.05" / "cloud.vtp", 0.05);
    writeCloud(c, dir.path() / "constant" / "cloud.vtp", 0.0); // not a time directory
    fs::create_directories(dir.path() / "0.2");                // a time without a cloud
    fs::create_directories(dir.path() / "system");
    writePvd(dir.path());
    const std::string expected = "<?xml version=\"1.0\"?>\n"
                                 "<VTKFile type=\"Collection\" version=\"0.1\">\n"
                                 "  <Collection>\n"
                                 "    <DataSet timestep=\"0\" part=\"0\" file=\"0/cloud.vtp\"/>\n"
                                 "    <DataSet timestep=\"0.05\" part=\"0\" file=\"0.05/cloud.vtp\"/>\n"
                                 "    <DataSet timestep=\"0.1\" part=\"0\" file=\"0.1/cloud.vtp\"/>\n"
                                 "  </Collection>\n"
                                 "</VTKFile>\n";
    EXPECT_EQ(slurp(dir.path() / "cloud.pvd"), expected);

    // Rewritten, not appended to, when a new time appears.
    writeCloud(c, dir.path() / "0.2" / "cloud.vtp", 0.2);
    writePvd(dir.path());
    const std::string rewritten = slurp(dir.path() / "cloud.pvd");
    EXPECT_NE(rewritten.find("timestep=\"0.2\" part=\"0\" file=\"0.2/cloud.vtp\""), std::string::npos);
    EXPECT_EQ(rewritten.find("timestep=\"0\""), rewritten.rfind("timestep=\"0\""));
    EXPECT_EQ(directoryListing(dir.path()),
              (std::vector<std::string>{"0", "0.05", "0.1", "0.2", "cloud.pvd", "constant", "system"}));
}

TEST(CloudIO, PvdOfACaseWithoutCloudsIsAnEmptyCollection) {
    TemporaryDirectory dir;
    fs::create_directories(dir.path() / "system");
    writePvd(dir.path());
    const std::string text = slurp(dir.path() / "cloud.pvd");
    EXPECT_NE(text.find("<Collection>"), std::string::npos);
    EXPECT_EQ(text.find("<DataSet"), std::string::npos);
}

TEST(CloudIO, AMillionPointsRoundTripExactly) {
    TemporaryDirectory dir;
    constexpr std::size_t n = 1'000'000;
    Cloud<3> c;
    c.reserve(n);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i)
        c.add(Vec<3>(u(rng), u(rng), u(rng)), PointKind::interior, Vec<3>::Zero(), 0.01);
    for (double& v : c.scalarField("volume"))
        v = u(rng);
    for (Vec<3>& v : c.vectorField("velocity"))
        v = Vec<3>(u(rng), u(rng), u(rng));

    // A million points round-trip exactly; how fast is measured by benchmarkCloudIO, never here.
    const fs::path file = dir.path() / "cloud.vtp";
    writeCloud(c, file, 0.0);
    const Cloud<3> read = readCloud<3>(file);
    ASSERT_EQ(read.size(), n);
    EXPECT_TRUE(sameBits(c.vectorField("velocity"), read.vectorField("velocity")));
    EXPECT_TRUE(sameBits(c.scalarField("volume"), read.scalarField("volume")));
}

} // namespace
} // namespace conflux
