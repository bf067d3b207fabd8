// SPDX-License-Identifier: GPL-3.0-or-later
// CloudIO: cloud.vtp through VTK's XML PolyData writer and reader, and cloud.pvd.
//
// Columns reach VTK without copies where their layout is VTK's (SetArray over the column's memory)
// and come back through raw pointers: per-value virtual calls (SetValue, GetTuple), and on this
// scale every extra copy of the data, cost more than VTK's own work for a million points.
#include "cloud/CloudIO.hpp"

#include "cloud/VtkMessages.hpp"

#include "core/AtomicFile.hpp"
#include "core/Case.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkCellArray.h>
#include <vtkDataArraySelection.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numeric>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace conflux {

namespace fs = std::filesystem;

namespace {

// The point-data arrays every cloud file has; any other point array is a named field.
constexpr std::array<const char*, 5> coreArrays = {"kind", "normal", "h", "id", "patch"};

bool isCoreArray(const std::string& name) {
    return std::any_of(coreArrays.begin(), coreArrays.end(), [&](const char* core) { return name == core; });
}

// ---------------------------------------------------------------------------------------------------
// Writing

// A VTK array over a column's own memory: nothing is copied. The writer only reads its input, and
// the cloud outlives the writer; save = 1 tells VTK the memory is not its to free.
template <class T>
vtkSmartPointer<vtkAOSDataArrayTemplate<T>> borrowedArray(const char* name, const T* values, std::size_t tuples,
                                                          int components) {
    auto array = vtkSmartPointer<vtkAOSDataArrayTemplate<T>>::New();
    array->SetName(name);
    array->SetNumberOfComponents(components);
    array->SetArray(const_cast<T*>(values), static_cast<vtkIdType>(tuples) * components, 1);
    return array;
}

template <class T>
vtkSmartPointer<vtkAOSDataArrayTemplate<T>> scalarArray(const char* name, const std::vector<T>& values) {
    return borrowedArray(name, values.data(), values.size(), 1);
}

// Vectors are stored with three components whatever D is, so ParaView treats them as vectors: a 3D
// column already is that array (Eigen's 3-vectors are three packed doubles), a 2D column gets z = 0.
template <int D> vtkSmartPointer<vtkDoubleArray> vectorArray(const char* name, const std::vector<Vec<D>>& values) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName(name);
    array->SetNumberOfComponents(3);
    if constexpr (D == 3) {
        static_assert(sizeof(Vec<3>) == 3 * sizeof(double));
        const double* raw = values.empty() ? nullptr : values.front().data();
        array->SetArray(const_cast<double*>(raw), static_cast<vtkIdType>(values.size()) * 3, 1);
    } else {
        array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
        double* out = array->GetPointer(0);
        for (const Vec<D>& v : values) {
            for (int d = 0; d < 3; ++d)
                *out++ = d < D ? v[d] : 0.0;
        }
    }
    return array;
}

// Always checked, not asserted: a column of the wrong length would be written as a file that
// cannot be read back, and a reserved or doubled name as a file that reads back differently.
template <int D> void checkColumns(const Cloud<D>& cloud) {
    const std::size_t n = cloud.size();
    auto checkSize = [&](const std::string& name, std::size_t size) {
        if (size != n)
            throw std::invalid_argument("writeCloud: the column '" + name + "' has " + std::to_string(size) +
                                        " entries for " + std::to_string(n) + " points");
    };
    checkSize("kind", cloud.kinds().size());
    checkSize("normal", cloud.normals().size());
    checkSize("h", cloud.h().size());
    checkSize("id", cloud.ids().size());
    checkSize("patch", cloud.patch().size());
    for (const auto& [name, field] : cloud.scalarFields())
        checkSize(name, field.size());
    for (const auto& [name, field] : cloud.vectorFields())
        checkSize(name, field.size());

    auto check = [&](const std::string& name) {
        if (name.empty()) throw std::invalid_argument("writeCloud: a named field has an empty name");
        if (isCoreArray(name))
            throw std::invalid_argument("writeCloud: the field name '" + name + "' is reserved for a core array");
        if (cloud.hasScalarField(name) && cloud.hasVectorField(name))
            throw std::invalid_argument("writeCloud: '" + name + "' is both a scalar and a vector field");
    };
    for (const auto& [name, field] : cloud.scalarFields())
        check(name);
    for (const auto& [name, field] : cloud.vectorFields())
        check(name);
}

template <int D> vtkSmartPointer<vtkPolyData> toPolyData(const Cloud<D>& cloud, double time) {
    checkColumns(cloud);
    const vtkIdType n = static_cast<vtkIdType>(cloud.size());

    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(vectorArray<D>("Points", cloud.positions()));

    // One vertex cell per point, so every ParaView representation shows the points.
    auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
    connectivity->SetNumberOfTuples(n);
    std::iota(connectivity->GetPointer(0), connectivity->GetPointer(0) + n, vtkIdType(0));
    auto vertices = vtkSmartPointer<vtkCellArray>::New();
    vertices->SetData(1, connectivity);

    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetVerts(vertices);

    vtkPointData* pointData = poly->GetPointData();
    // PointKind is an enum, not an int32, so it is the one column copied rather than borrowed.
    auto kind = vtkSmartPointer<vtkTypeInt32Array>::New();
    kind->SetName("kind");
    kind->SetNumberOfTuples(n);
    std::transform(cloud.kinds().begin(), cloud.kinds().end(), kind->GetPointer(0),
                   [](PointKind k) { return static_cast<std::int32_t>(k); });
    pointData->AddArray(kind);
    pointData->AddArray(vectorArray<D>("normal", cloud.normals()));
    pointData->AddArray(scalarArray("h", cloud.h()));
    pointData->AddArray(scalarArray("id", cloud.ids()));
    pointData->AddArray(scalarArray("patch", cloud.patch()));
    for (const auto& [name, field] : cloud.scalarFields())
        pointData->AddArray(scalarArray(name.c_str(), field));
    for (const auto& [name, field] : cloud.vectorFields())
        pointData->AddArray(vectorArray<D>(name.c_str(), field));

    vtkFieldData* fieldData = poly->GetFieldData();
    auto dimension = vtkSmartPointer<vtkTypeInt32Array>::New();
    dimension->SetName("dimension");
    dimension->InsertNextValue(D);
    fieldData->AddArray(dimension);
    auto timeArray = vtkSmartPointer<vtkDoubleArray>::New();
    timeArray->SetName("time");
    timeArray->InsertNextValue(time);
    fieldData->AddArray(timeArray);
    auto patches = vtkSmartPointer<vtkStringArray>::New();
    patches->SetName("wallPatches");
    patches->SetNumberOfValues(static_cast<vtkIdType>(cloud.wallPatches().size()));
    for (std::size_t i = 0; i < cloud.wallPatches().size(); ++i)
        patches->SetValue(static_cast<vtkIdType>(i), cloud.wallPatches()[i]);
    fieldData->AddArray(patches);
    return poly;
}

// ---------------------------------------------------------------------------------------------------
// Reading

// VTK 9.1's reader dereferences the array it failed to create when a `type` attribute is not a type
// name, and misreads string arrays under an unknown header_type: a damaged or hand-edited header
// would crash the program rather than fail. So the XML structure is parsed and checked first; the
// parser stops where the appended binary data begins, so this costs little even for large files; then the
// appended blocks' byte counts are checked against the file and the header (checkAppendedBlocks). (Bytes
// damaged inside a block, not its count, still reach VTK: with atomic writes such files come only from a
// failing disk or a hex editor.)
// The appended raw blocks, each a byte count (UInt32 or UInt64, in the file's byte order) and the bytes: VTK's
// reader trusts the counts, so a count that lies (a header_type or byte_order changed without the data, a
// truncated file) made it read past its buffers and crash. Each count must fit the file, end where the next
// block begins (VTK writes them one after the other; a UInt32 header_type over UInt64 counts passes every size
// test but this one), and where the header says how many values an array holds (points, point data, field
// data), equal their bytes.
// The uncompressed size VTK's compression header (block count, block size, size of the last block or 0 when it
// is full) describes, or none when it is implausible: VTK allocates the table of block sizes it asks for.
std::optional<std::uint64_t> compressedBytes(std::uint64_t blocks, std::uint64_t blockSize, std::uint64_t last) {
    if (blocks > (std::uint64_t(1) << 24) || blockSize > (std::uint64_t(1) << 28) || last > blockSize) return {};
    if (blocks == 0) return 0;
    return (blocks - 1) * blockSize + (last ? last : blockSize);
}

// After the last raw block only the closing tags may follow: bytes past the block's end are data its count
// does not cover (a count that lies) or, when a tag is missing, a cut file.
void checkTail(std::ifstream& is, const SourceLocation& where, std::int64_t end, std::int64_t fileSize,
               const std::string& says) {
    const std::string failure = "cannot read the cloud as VTK XML PolyData: ";
    constexpr std::int64_t longest = 4096; // the tags and any whitespace around them
    std::string tail(static_cast<std::size_t>(std::min(fileSize - end, longest)), '\0');
    if (!is.seekg(end) || !is.read(tail.data(), static_cast<std::streamsize>(tail.size())))
        throw InputError::syntax(where, failure + says + ", which ends past the end of the file (a truncated file)");
    std::string tags;
    for (const char c : tail)
        if (!std::isspace(static_cast<unsigned char>(c))) tags += c;
    if (fileSize - end > longest || tags != "</AppendedData></VTKFile>")
        throw InputError::syntax(where, failure + says + ", but after it come " + std::to_string(fileSize - end) +
                                            " bytes that are not </AppendedData></VTKFile> (a block count that lies, "
                                            "or a truncated file)");
}

// A cell section's (Verts, Lines, Strips, Polys) raw blocks, whose sizes checkAppendedBlocks has checked against
// the file: VTK allocates the connectivity for as many values as the last offset says and then reads the whole
// block into it, so a damaged offset overran its buffer (found by fuzzing). The offsets must be one per cell,
// never decreasing and from 0 on, and the connectivity hold exactly as many values as the last one says.
template <class Block>
void checkCellBlocks(std::ifstream& is, const SourceLocation& where, std::int64_t start, int headerBytes,
                     bool bigEndian, const std::vector<Block>& blocks) {
    const std::string failure = "cannot read the cloud as VTK XML PolyData: ";
    for (const Block& offsets : blocks) {
        if (offsets.cells.empty() || offsets.name != "offsets") continue;
        const auto connectivity = std::find_if(blocks.begin(), blocks.end(), [&](const Block& b) {
            return b.cells == offsets.cells && b.name == "connectivity";
        });
        const std::string what = "<" + offsets.cells + ">: ";
        if (connectivity == blocks.end())
            throw InputError::syntax(where, failure + what + "offsets without a connectivity array");
        if (offsets.size != 4 && offsets.size != 8)
            throw InputError::syntax(where, failure + what + "offsets that are not Int32 or Int64");
        std::array<unsigned char, 8> raw{};
        const auto readCount = [&](const Block& b) {
            std::uint64_t c = 0;
            is.clear();
            is.seekg(start + b.offset);
            is.read(reinterpret_cast<char*>(raw.data()), headerBytes);
            for (int k = 0; k < headerBytes; ++k)
                c = (c << 8) | raw[static_cast<std::size_t>(bigEndian ? k : headerBytes - 1 - k)];
            return c;
        };
        const std::uint64_t offsetBytes = readCount(offsets);
        if (offsets.count < 0 || offsetBytes % static_cast<std::uint64_t>(offsets.size) != 0 ||
            offsetBytes / static_cast<std::uint64_t>(offsets.size) != static_cast<std::uint64_t>(offsets.count))
            throw InputError::syntax(where, failure + what + "its offsets' block holds " + std::to_string(offsetBytes) +
                                                " bytes, not one value for each of its " +
                                                std::to_string(offsets.count) + " cells");
        std::vector<unsigned char> bytes(static_cast<std::size_t>(offsetBytes));
        is.seekg(start + offsets.offset + headerBytes);
        if (!is.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
            throw InputError::syntax(where, failure + what + "its offsets lie beyond the end of the file");
        std::uint64_t last = 0;
        for (std::size_t i = 0; i < bytes.size(); i += static_cast<std::size_t>(offsets.size)) {
            std::uint64_t v = 0;
            for (int k = 0; k < offsets.size; ++k)
                v = (v << 8) | bytes[i + static_cast<std::size_t>(bigEndian ? k : offsets.size - 1 - k)];
            if (offsets.size == 4 && (v >> 31)) v |= ~std::uint64_t(0xffffffffu); // sign-extend Int32
            if (static_cast<std::int64_t>(v) < static_cast<std::int64_t>(last))
                throw InputError::syntax(where, failure + what + "offset " + std::to_string(i / static_cast<std::size_t>(offsets.size)) +
                                                    " is smaller than the one before it (damaged cell offsets)");
            last = v;
        }
        const std::uint64_t connectivityBytes = readCount(*connectivity);
        // Divided, not multiplied: a last offset of 2^61 + 6 times 8 bytes wraps round to the 48 bytes of six values.
        if (connectivity->size <= 0 || connectivityBytes % static_cast<std::uint64_t>(connectivity->size) != 0 ||
            last != connectivityBytes / static_cast<std::uint64_t>(connectivity->size))
            throw InputError::syntax(where, failure + what + "its connectivity holds " + std::to_string(connectivityBytes) +
                                                " bytes, but the last offset says " + std::to_string(last) +
                                                " values (damaged cell offsets)");
    }
}

template <class Block>
void checkAppendedBlocks(const fs::path& file, const SourceLocation& where, vtkXMLDataElement* root,
                         vtkXMLDataElement* appended, std::int64_t start, std::vector<Block> blocks) {
    if (blocks.empty()) return;
    std::sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) { return a.offset < b.offset; });
    const std::string failure = "cannot read the cloud as VTK XML PolyData: ";
    if (!appended || start <= 0)
        throw InputError::syntax(where, failure + "arrays refer to appended data, but the file has no <AppendedData> "
                                                  "(a truncated file?)");
    const char* encoding = appended->GetAttribute("encoding");
    // Base64 blocks have other headers: VTK checks those itself.
    if (encoding && std::string(encoding) != "raw") return;
    const char* headerType = root->GetAttribute("header_type");
    const int headerBytes = headerType && std::string(headerType) == "UInt64" ? 8 : 4;
    const char* byteOrder = root->GetAttribute("byte_order");
    const bool bigEndian = byteOrder && std::string(byteOrder) == "BigEndian";
    std::error_code ec;
    const auto fileSize = static_cast<std::int64_t>(fs::file_size(file, ec));
    std::ifstream is(file, std::ios::binary);
    if (root->GetAttribute("compressor")) {
        // Compressed blocks: VTK allocates the block table its header asks for, and a damaged block count made it
        // allocate gigabytes (found by fuzzing). The table must fit the file and the sizes match the header's.
        for (const Block& b : blocks) {
            std::array<unsigned char, 24> raw{};
            const std::int64_t at = start + b.offset;
            if (b.offset < 0 || at + 3 * headerBytes > fileSize || !is.seekg(at) ||
                !is.read(reinterpret_cast<char*>(raw.data()), 3 * headerBytes))
                throw InputError::syntax(where, failure + "array '" + b.name + "': its compressed block at offset " +
                                                    std::to_string(b.offset) + " lies beyond the end of the file");
            const auto word = [&](int k) {
                std::uint64_t w = 0;
                for (int i = 0; i < headerBytes; ++i)
                    w = (w << 8) | raw[static_cast<std::size_t>(k * headerBytes + (bigEndian ? i : headerBytes - 1 - i))];
                return w;
            };
            const auto bytes = compressedBytes(word(0), word(1), word(2));
            const auto left = static_cast<std::uint64_t>(fileSize - at) / static_cast<std::uint64_t>(headerBytes);
            std::uint64_t packed = 0; // the compressed sizes, which VTK allocates each: together within the file
            if (bytes && 3 + word(0) <= left) {
                std::vector<unsigned char> table(static_cast<std::size_t>(word(0)) * static_cast<std::size_t>(headerBytes));
                if (!is.read(reinterpret_cast<char*>(table.data()), static_cast<std::streamsize>(table.size())))
                    packed = static_cast<std::uint64_t>(fileSize);
                for (std::size_t k = 0; k < word(0) && packed < static_cast<std::uint64_t>(fileSize); ++k) {
                    std::uint64_t w = 0;
                    for (int i = 0; i < headerBytes; ++i)
                        w = (w << 8) | table[k * static_cast<std::size_t>(headerBytes) +
                                             static_cast<std::size_t>(bigEndian ? i : headerBytes - 1 - i)];
                    packed += std::min<std::uint64_t>(w, static_cast<std::uint64_t>(fileSize));
                }
            }
            if (!bytes || 3 + word(0) > left || packed > static_cast<std::uint64_t>(fileSize - at) ||
                (b.bytes >= 0 && *bytes != static_cast<std::uint64_t>(b.bytes)))
                throw InputError::syntax(where, failure + "array '" + b.name + "': its compression header (" +
                                                    std::to_string(word(0)) + " blocks of " + std::to_string(word(1)) +
                                                    " bytes) does not fit the file or the header's sizes (" +
                                                    std::to_string(b.bytes) + " bytes)");
        }
        return;
    }
    for (std::size_t n = 0; n < blocks.size(); ++n) {
        const Block& b = blocks[n];
        const std::int64_t at = start + b.offset;
        std::array<unsigned char, 8> raw{};
        if (b.offset < 0 || at + headerBytes > fileSize || !is.seekg(at) ||
            !is.read(reinterpret_cast<char*>(raw.data()), headerBytes))
            throw InputError::syntax(where, failure + "array '" + b.name + "': its data at offset " +
                                                std::to_string(b.offset) + " lies beyond the end of the file (" +
                                                std::to_string(fileSize) + " bytes): a truncated file");
        std::uint64_t count = 0;
        for (int k = 0; k < headerBytes; ++k) {
            const int byte = bigEndian ? k : headerBytes - 1 - k; // the most significant first
            count = (count << 8) | raw[static_cast<std::size_t>(byte)];
        }
        const std::string says = "array '" + b.name + "': its block says " + std::to_string(count) + " bytes";
        if (count > static_cast<std::uint64_t>(fileSize - at - headerBytes))
            throw InputError::syntax(where, failure + says + ", but the file has " +
                                                std::to_string(fileSize - at - headerBytes) +
                                                " after it (a truncated file, or a header_type or byte_order that "
                                                "does not match the data)");
        if (b.bytes >= 0 && count != static_cast<std::uint64_t>(b.bytes))
            throw InputError::syntax(where, failure + says + ", the header's sizes give " + std::to_string(b.bytes) +
                                                " (a NumberOfPoints, header_type or byte_order that does not match "
                                                "the data)");
        const std::int64_t end = b.offset + headerBytes + static_cast<std::int64_t>(count);
        if (n + 1 == blocks.size()) checkTail(is, where, start + end, fileSize, says);
        if (n + 1 < blocks.size() && end != blocks[n + 1].offset)
            throw InputError::syntax(where, failure + says + ": it ends at offset " + std::to_string(end) +
                                                ", but array '" + blocks[n + 1].name + "' starts at " +
                                                std::to_string(blocks[n + 1].offset) +
                                                " (a header_type or byte_order that does not match the data)");
    }
    checkCellBlocks(is, where, start, headerBytes, bigEndian, blocks);
}

// The first `bytes` bytes that base64 `text` encodes (whitespace skipped, '=' read as zero bits), or none when
// it is shorter or not base64.
std::vector<unsigned char> base64Prefix(const char* text, std::size_t bytes) {
    std::vector<unsigned char> out;
    unsigned bits = 0;
    int held = 0;
    for (const char* p = text; p && *p && out.size() < bytes; ++p) {
        const char c = *p;
        unsigned v = 0;
        if (c >= 'A' && c <= 'Z') v = static_cast<unsigned>(c - 'A');
        else if (c >= 'a' && c <= 'z') v = static_cast<unsigned>(c - 'a' + 26);
        else if (c >= '0' && c <= '9') v = static_cast<unsigned>(c - '0' + 52);
        else if (c == '+') v = 62;
        else if (c == '/') v = 63;
        else if (std::isspace(static_cast<unsigned char>(c))) continue;
        else if (c != '=') return {};
        bits = ((bits << 6) | v) & 0xffffffu;
        held += 6;
        if (held >= 8) {
            held -= 8;
            out.push_back(static_cast<unsigned char>((bits >> held) & 0xffu));
        }
    }
    if (out.size() < bytes) out.clear();
    return out;
}

// Inline data (ASCII or base64, as ParaView writes it), whose counts VTK's reader trusts as it does the appended
// blocks': a NumberOfPoints smaller than the data cut the cloud silently. ASCII must hold `values` numbers; a
// base64 block's header (one byte count, or with a compressor the block count, block size and last block's
// size) must fit the text and give values x size bytes (values < 0: not known, as for strings and cells).
// Data VTK itself cannot decode stays its error.
void checkInline(std::ifstream& is, const SourceLocation& where, vtkXMLDataElement* array, bool ascii,
                 std::int64_t values, int size, vtkXMLDataElement* root) {
    // VTK's parser keeps no character data of arrays: the text between the element's start tag and the next tag.
    is.clear();
    if (!is.seekg(array->GetXMLByteIndex())) return;
    std::string inlineText;
    char c = 0;
    while (is.get(c) && c != '>') {
    }
    while (is.get(c) && c != '<')
        inlineText += c;
    const char* text = inlineText.c_str();
    const char* name = array->GetAttribute("Name");
    const std::string says = std::string("cannot read the cloud as VTK XML PolyData: array '") + (name ? name : "") +
                             "': its inline data holds ";
    const std::string expected = " (a NumberOfPoints or NumberOfTuples that does not match the data)";
    if (ascii) {
        if (values < 0) return;
        std::int64_t count = 0;
        bool inWord = false;
        for (const char* p = text; p && *p; ++p) {
            const bool space = std::isspace(static_cast<unsigned char>(*p));
            count += !space && !inWord;
            inWord = !space;
        }
        if (count != values)
            throw InputError::syntax(where, says + std::to_string(count) + " values, the header's sizes give " +
                                                std::to_string(values) + expected);
        return;
    }
    const char* headerType = root->GetAttribute("header_type");
    const std::size_t word = headerType && std::string(headerType) == "UInt64" ? 8 : 4;
    const char* byteOrder = root->GetAttribute("byte_order");
    const bool bigEndian = byteOrder && std::string(byteOrder) == "BigEndian";
    const bool compressed = root->GetAttribute("compressor") != nullptr;
    const std::vector<unsigned char> header = base64Prefix(text, (compressed ? 3 : 1) * word);
    if (header.empty()) return;
    auto wordAt = [&](std::size_t k) {
        std::uint64_t w = 0;
        for (std::size_t b = 0; b < word; ++b)
            w = (w << 8) | header[k * word + (bigEndian ? b : word - 1 - b)];
        return w;
    };
    std::uint64_t bytes = wordAt(0);
    if (compressed) {
        const auto total = compressedBytes(wordAt(0), wordAt(1), wordAt(2));
        // The table of compressed sizes follows; VTK allocates each: together they fit in the text.
        const std::uint64_t available = inlineText.size() / 4 * 3;
        std::vector<unsigned char> table;
        if (total && (3 + wordAt(0)) * word <= available) table = base64Prefix(text, (3 + wordAt(0)) * word);
        std::uint64_t packed = 0;
        for (std::size_t k = 3; !table.empty() && k < 3 + wordAt(0); ++k) {
            std::uint64_t w = 0;
            for (std::size_t b = 0; b < word; ++b)
                w = (w << 8) | table[k * word + (bigEndian ? b : word - 1 - b)];
            packed += std::min<std::uint64_t>(w, available + 1);
        }
        if (!total || table.empty() || packed > available)
            throw InputError::syntax(where, says + "a compression header of " + std::to_string(wordAt(0)) +
                                                " blocks of " + std::to_string(wordAt(1)) +
                                                " bytes that does not fit its text" + expected);
        bytes = *total;
    }
    if (!compressed && bytes > inlineText.size() / 4 * 3)
        throw InputError::syntax(where, says + "a count of " + std::to_string(bytes) + " bytes, more than its text holds" +
                                            expected);
    if (values >= 0 && bytes != static_cast<std::uint64_t>(values) * static_cast<std::uint64_t>(size))
        throw InputError::syntax(where, says + std::to_string(bytes) + " bytes, the header's sizes give " +
                                            std::to_string(values * size) + expected);
}

void checkHeader(const fs::path& file, const SourceLocation& where, VtkMessageCapture& messages) {
    const std::string failure = "cannot read the cloud as VTK XML PolyData: ";
    std::ifstream is(file, std::ios::binary);
    if (!is) throw InputError::syntax(where, "cannot read the cloud: cannot open the file");
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    parser->SetStream(&is);
    const int parsed = parser->Parse();
    vtkXMLDataElement* root = parser->GetRootElement();
    if (!parsed || messages.failed() || !root)
        throw InputError::syntax(where, failure + (messages.failed() ? messages.error() : "not an XML file"));

    auto attribute = [](vtkXMLDataElement* e, const char* name) {
        const char* value = e->GetAttribute(name);
        return std::string(value ? value : "");
    };
    if (std::string(root->GetName()) != "VTKFile" || attribute(root, "type") != "PolyData")
        throw InputError::syntax(where, failure + "the root element is <" + root->GetName() + " type=\"" +
                                            attribute(root, "type") + "\">, not <VTKFile type=\"PolyData\">");
    // VTK's reader stops at the appended data and never sees what follows: a file cut after it, or whose
    // closing tags are missing, read as whole.
    {
        std::ifstream tail(file, std::ios::binary | std::ios::ate);
        const std::streamoff size = tail.tellg();
        std::string last(static_cast<std::size_t>(std::min<std::streamoff>(size, 256)), '\0');
        tail.seekg(size - static_cast<std::streamoff>(last.size()));
        tail.read(last.data(), static_cast<std::streamsize>(last.size()));
        while (!last.empty() && std::isspace(static_cast<unsigned char>(last.back())))
            last.pop_back();
        if (!tail || !last.ends_with("</VTKFile>"))
            throw InputError::syntax(where, failure + "the file does not end with </VTKFile> (a truncated file, or "
                                                      "one whose closing tags are missing)");
    }
    const std::string headerType = attribute(root, "header_type");
    if (!headerType.empty() && headerType != "UInt32" && headerType != "UInt64")
        throw InputError::syntax(where, failure + "unknown header_type \"" + headerType + "\"");

    static const std::array<const char*, 11> types = {"Int8",  "UInt8",  "Int16",   "UInt16",  "Int32", "UInt32",
                                                      "Int64", "UInt64", "Float32", "Float64", "String"};
    static const std::array<int, 11> typeSizes = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8, 0};
    // Each appended array with its declared size in bytes (-1: not known from the header, as for strings
    // and cell arrays): the number of tuples is the piece's NumberOfPoints for point data and points, the
    // array's NumberOfTuples in field data.
    struct Block {
        std::string name;
        std::int64_t offset = 0;
        std::int64_t bytes = -1;
        std::string cells;     ///< Verts, Lines, Strips or Polys for their connectivity and offsets, else empty
        int size = 0;          ///< bytes of one value
        std::int64_t count = -1; ///< the piece's NumberOfVerts ... for a cell section's arrays
    };
    std::vector<Block> blocks;
    vtkXMLDataElement* appended = nullptr;
    std::vector<std::pair<vtkXMLDataElement*, std::int64_t>> pending = {{root, -1}}; // element, tuples of its arrays
    static const std::array<const char*, 4> cellSections = {"Verts", "Lines", "Strips", "Polys"};
    while (!pending.empty()) {
        auto [e, tuples] = pending.back();
        pending.pop_back();
        const std::string name = e->GetName() ? e->GetName() : "";
        if (name == "AppendedData") appended = e;
        if (name == "DataArray" || name == "Array") {
            const std::string type = attribute(e, "type");
            const auto known = std::find_if(types.begin(), types.end(), [&](const char* t) { return type == t; });
            if (known == types.end())
                throw InputError::syntax(where, failure + "array '" + attribute(e, "Name") +
                                                    "' has the unknown type \"" + type + "\"");
            long long offset = 0, count = 0, components = 1;
            const int size = typeSizes[static_cast<std::size_t>(known - types.begin())];
            e->GetScalarAttribute("NumberOfComponents", components);
            if (e->GetScalarAttribute("NumberOfTuples", count)) tuples = count;
            const std::string format = attribute(e, "format");
            // Without a format VTK guesses, and read a damaged header's sizes into absurd allocations (fuzzing).
            if (format != "appended" && format != "binary" && format != "ascii")
                throw InputError::syntax(where, failure + "array '" + attribute(e, "Name") + "' has the format \"" +
                                                    format + "\", not ascii, binary or appended");
            // The sizes the header declares must be representable: NumberOfComponents 2^63 - 1 overflowed the
            // byte count computed from it (fuzzCloud, UBSan). A cloud's arrays have 1 or 3 components; 64 leaves room.
            std::int64_t declared = 0;
            if (components < 1 || components > 64 ||
                (tuples >= 0 && __builtin_mul_overflow(static_cast<std::int64_t>(tuples), static_cast<std::int64_t>(components), &declared)) ||
                (tuples >= 0 && __builtin_mul_overflow(declared, static_cast<std::int64_t>(std::max(size, 1)), &declared)))
                throw InputError::syntax(where, failure + "array '" + attribute(e, "Name") + "' declares " +
                                                    std::to_string(components) + " components of " +
                                                    std::to_string(tuples) + " tuples (not a size an array can have)");
            if (format == "appended" && !e->GetScalarAttribute("offset", offset))
                throw InputError::syntax(where, failure + "array '" + attribute(e, "Name") +
                                                    "' is appended but has no offset");
            if (format == "appended") {
                Block b{attribute(e, "Name"), offset, -1, "", size, -1};
                if (size > 0 && tuples >= 0) b.bytes = tuples * components * size;
                vtkXMLDataElement* section = e->GetParent();
                vtkXMLDataElement* piece = section ? section->GetParent() : nullptr;
                const std::string sectionName = section && section->GetName() ? section->GetName() : "";
                long long cells = 0;
                if (piece && std::find(cellSections.begin(), cellSections.end(), sectionName) != cellSections.end() &&
                    piece->GetScalarAttribute(("NumberOf" + sectionName).c_str(), cells)) {
                    b.cells = sectionName;
                    b.count = cells;
                }
                blocks.push_back(b);
            } else if (format == "ascii" || format == "binary") {
                checkInline(is, where, e, format == "ascii", size > 0 && tuples >= 0 ? tuples * components : -1, size,
                            root);
            }
        }
        // VTK's reader leaks the points it allocated when the array in <Points> has not three components
        // (found by fuzzing: a misspelt NumberOfComponents). Its type is checked above and in toCloud.
        if (name == "Points") {
            vtkXMLDataElement* array = e->GetNumberOfNestedElements() == 1 ? e->GetNestedElement(0) : nullptr;
            if (!array || std::string(array->GetName() ? array->GetName() : "") != "DataArray" ||
                attribute(array, "NumberOfComponents") != "3")
                throw InputError(where, "Points", "<Points> to hold one <DataArray NumberOfComponents=\"3\">",
                                 array ? "<" + std::string(array->GetName() ? array->GetName() : "") +
                                             " NumberOfComponents=\"" + attribute(array, "NumberOfComponents") + "\">"
                                       : std::to_string(e->GetNumberOfNestedElements()) + " elements");
        }
        std::int64_t nested = -1;
        long long points = 0;
        if (name == "Piece" && e->GetScalarAttribute("NumberOfPoints", points)) nested = points;
        // VTK's reader dereferences the array it failed to create for any other element among the arrays
        // (found by fuzzing: a misspelt <DataArrayy> in big-endian field data), as for an unknown type.
        static const std::array<const char*, 8> holders = {"FieldData", "PointData", "CellData", "Points",
                                                           "Verts",     "Lines",     "Strips",   "Polys"};
        const bool holdsArrays = std::any_of(holders.begin(), holders.end(), [&](const char* h) { return name == h; });
        for (int i = 0; i < e->GetNumberOfNestedElements(); ++i) {
            vtkXMLDataElement* child = e->GetNestedElement(i);
            const std::string childName = child->GetName() ? child->GetName() : "";
            if (holdsArrays && childName != "DataArray" && childName != "Array")
                throw InputError::syntax(where, failure + "<" + name + "> holds a <" + childName +
                                                    ">, where only <DataArray> and <Array> elements belong");
            // Point data and points have one tuple per point; cells (Verts ...) and field data say their own.
            std::int64_t t = -1;
            if (name == "Piece" && (childName == "PointData" || childName == "Points")) t = nested;
            if ((name == "PointData" || name == "Points") && tuples >= 0) t = tuples;
            pending.push_back({child, t});
        }
    }
    checkAppendedBlocks(file, where, root, appended, parser->GetAppendedDataPosition(), blocks);
}

vtkSmartPointer<vtkPolyData> readPolyData(const fs::path& file, bool withPointData) {
    const SourceLocation where{file.string()};
    std::error_code ec;
    if (!fs::exists(file, ec)) throw InputError::syntax(where, "cannot read the cloud: no such file");
    if (!fs::is_regular_file(file, ec)) throw InputError::syntax(where, "cannot read the cloud: not a regular file");

    const std::string failure = "cannot read the cloud as VTK XML PolyData: ";
    VtkMessageCapture messages;
    checkHeader(file, where, messages);
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(file.c_str());
    try {
        if (!withPointData) {
            // The array list is only known once the header is read; then skip reading the arrays.
            reader->UpdateInformation();
            if (!messages.failed()) reader->GetPointDataArraySelection()->DisableAllArrays();
        }
        if (!messages.failed()) reader->Update();
    } catch (const std::exception& e) {
        // A corrupt size in a header makes VTK attempt an absurd allocation, which throws.
        throw InputError::syntax(where, failure + (messages.failed() ? messages.error() : std::string(e.what())));
    }
    if (messages.failed()) throw InputError::syntax(where, failure + messages.error());
    for (const std::string& warning : messages.warnings())
        Log::warning(file.string() + ": " + warning);

    vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
    if (!poly) throw InputError::syntax(where, "cannot read the cloud as VTK XML PolyData");
    return poly;
}

// Assumes the XML names; the writer maps VTK types to them by size and signedness.
enum class Word { int32, int64, float64 };

const char* wordName(Word word) {
    switch (word) {
    case Word::int32:
        return "Int32";
    case Word::int64:
        return "Int64";
    case Word::float64:
        return "Float64";
    }
    return "?";
}

bool hasWord(vtkDataArray* array, Word word) {
    const int type = array->GetDataType();
    const int size = array->GetDataTypeSize();
    switch (word) {
    case Word::int32:
        return size == 4 && (type == VTK_INT || type == VTK_LONG);
    case Word::int64:
        return size == 8 && (type == VTK_LONG || type == VTK_LONG_LONG || type == VTK_ID_TYPE);
    case Word::float64:
        return type == VTK_DOUBLE;
    }
    return false;
}

std::string describe(vtkAbstractArray* array) {
    std::ostringstream s;
    s << array->GetDataTypeAsString() << " with " << array->GetNumberOfComponents() << " component(s) and "
      << array->GetNumberOfTuples() << " tuple(s)";
    return s.str();
}

// The array `name` of `data`, checked for type, components and tuples.
vtkDataArray* requireArray(vtkFieldData* data, const char* name, const char* where, Word word, int components,
                           vtkIdType tuples, const SourceLocation& file) {
    std::ostringstream expected;
    expected << "a " << where << " array '" << name << "' of " << wordName(word) << " with " << components
             << " component(s) and " << tuples << " tuple(s)";
    vtkAbstractArray* abstract = data ? data->GetAbstractArray(name) : nullptr;
    if (!abstract) throw InputError(file, name, expected.str(), "none");
    vtkDataArray* array = vtkDataArray::SafeDownCast(abstract);
    if (!array || !hasWord(array, word) || array->GetNumberOfComponents() != components ||
        array->GetNumberOfTuples() != tuples || !array->HasStandardMemoryLayout())
        throw InputError(file, name, expected.str(), describe(abstract));
    return array;
}

// A read-only view of one VTK array's values. VTK's Int64 may be long long where std::int64_t is
// long: the same bytes but distinct types, so values are read with memcpy (a plain load once compiled).
template <class T> class RawValues {
public:
    explicit RawValues(vtkDataArray* array) : bytes_(static_cast<const unsigned char*>(array->GetVoidPointer(0))) {
        CONFLUX_ASSERT(array->GetDataTypeSize() == sizeof(T));
    }
    T operator[](std::size_t i) const {
        T value;
        std::memcpy(&value, bytes_ + i * sizeof(T), sizeof(T));
        return value;
    }

private:
    const unsigned char* bytes_;
};

// Three-component vectors as Vec<D>; in 2D the z component must be zero, or data would be lost.
template <int D> class RawVectors {
public:
    RawVectors(vtkDataArray* array, std::string name, const SourceLocation& file)
        : xyz_(static_cast<const double*>(array->GetVoidPointer(0))), name_(std::move(name)), file_(file) {}
    Vec<D> operator[](std::size_t i) const {
        const double* p = xyz_ + 3 * i;
        if (D == 2 && p[2] != 0.0) {
            std::ostringstream got;
            got.precision(17);
            got << "z = " << p[2] << " at point " << i;
            throw InputError(file_, name_, "z = 0 in a 2D cloud", got.str());
        }
        Vec<D> v;
        for (int d = 0; d < D; ++d)
            v[d] = p[d];
        return v;
    }

private:
    const double* xyz_;
    std::string name_;
    const SourceLocation& file_;
};

// "nan at point 7", "(0.5 inf) at point 2": a value out of its domain, for messages.
std::string outOf(double value, std::size_t point) {
    std::ostringstream s;
    s.precision(17);
    s << value << " at point " << point;
    return s.str();
}

template <int D> std::string outOf(const Vec<D>& x, std::size_t point) {
    std::ostringstream s;
    s.precision(17);
    s << '(';
    for (int d = 0; d < D; ++d)
        s << (d ? " " : "") << x[d];
    s << ") at point " << point;
    return s.str();
}

// The representative masses (libraries/masses; flow's FlowFieldNames spells the same name), checked on reading:
// a negative or NaN mass would go on silently into every mass sum.
constexpr const char* massField = "mass";

int fieldDimension(vtkPolyData* poly, const SourceLocation& file) {
    vtkDataArray* array = requireArray(poly->GetFieldData(), "dimension", "field-data", Word::int32, 1, 1, file);
    const int dimension = RawValues<std::int32_t>(array)[0];
    if (dimension != 2 && dimension != 3) throw InputError(file, "dimension", "2 or 3", std::to_string(dimension));
    return dimension;
}

double fieldTime(vtkPolyData* poly, const SourceLocation& file) {
    vtkDataArray* array = requireArray(poly->GetFieldData(), "time", "field-data", Word::float64, 1, 1, file);
    return RawValues<double>(array)[0];
}

std::vector<std::string> fieldWallPatches(vtkPolyData* poly, const SourceLocation& file) {
    vtkAbstractArray* abstract = poly->GetFieldData()->GetAbstractArray("wallPatches");
    vtkStringArray* array = vtkStringArray::SafeDownCast(abstract);
    if (!array || array->GetNumberOfComponents() != 1)
        throw InputError(file, "wallPatches", "a field-data string array 'wallPatches'",
                         abstract ? describe(abstract) : "none");
    std::vector<std::string> names(static_cast<std::size_t>(array->GetNumberOfValues()));
    for (vtkIdType i = 0; i < array->GetNumberOfValues(); ++i)
        names[static_cast<std::size_t>(i)] = array->GetValue(i);
    return names;
}

template <int D> Cloud<D> toCloud(vtkPolyData* poly, const SourceLocation& file) {
    const int dimension = fieldDimension(poly, file);
    if (dimension != D)
        throw InputError(file, "dimension", "a " + std::to_string(D) + "D cloud", std::to_string(dimension) + "D");

    Cloud<D> cloud;
    cloud.wallPatches() = fieldWallPatches(poly, file);

    vtkPoints* points = poly->GetPoints();
    const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
    if (n > 0 && (points->GetDataType() != VTK_DOUBLE || !points->GetData()->HasStandardMemoryLayout()))
        throw InputError(file, "Points", "Float64 coordinates", points->GetData()->GetDataTypeAsString());

    // Every array is checked before any is copied, and values go straight from VTK's arrays into the
    // cloud's columns: for a million points, extra copies cost more than parsing the file.
    vtkPointData* pointData = poly->GetPointData();
    vtkDataArray* kindArray = requireArray(pointData, "kind", "point-data", Word::int32, 1, n, file);
    vtkDataArray* normalArray = requireArray(pointData, "normal", "point-data", Word::float64, 3, n, file);
    vtkDataArray* hArray = requireArray(pointData, "h", "point-data", Word::float64, 1, n, file);
    vtkDataArray* idArray = requireArray(pointData, "id", "point-data", Word::int64, 1, n, file);
    vtkDataArray* patchArray = requireArray(pointData, "patch", "point-data", Word::int32, 1, n, file);

    std::vector<std::pair<std::string, vtkDataArray*>> fields;
    for (int a = 0; a < pointData->GetNumberOfArrays(); ++a) {
        vtkAbstractArray* abstract = pointData->GetAbstractArray(a);
        const std::string name = abstract->GetName() ? abstract->GetName() : "";
        if (isCoreArray(name)) continue;
        const char* expected =
            "a named field: a Float64 point-data array with 1 or 3 components and one tuple per point";
        if (name.empty()) throw InputError(file, "(unnamed array)", expected, describe(abstract));
        if (std::any_of(fields.begin(), fields.end(), [&](const auto& f) { return f.first == name; }))
            throw InputError(file, name, "one point-data array of that name", "two");
        vtkDataArray* array = vtkDataArray::SafeDownCast(abstract);
        const int components = array ? array->GetNumberOfComponents() : 0;
        if (!array || !hasWord(array, Word::float64) || (components != 1 && components != 3) ||
            array->GetNumberOfTuples() != n || !array->HasStandardMemoryLayout())
            throw InputError(file, name, expected, describe(abstract));
        fields.emplace_back(name, array);
    }

    if (n == 0) {
        for (const auto& [name, array] : fields) {
            if (array->GetNumberOfComponents() == 1)
                cloud.scalarField(name);
            else
                cloud.vectorField(name);
        }
        return cloud;
    }

    const RawVectors<D> positions(points->GetData(), "Points", file);
    const RawValues<std::int32_t> kinds(kindArray);
    const RawVectors<D> normals(normalArray, "normal", file);
    const RawValues<double> h(hArray);
    const RawValues<std::int64_t> ids(idArray);
    const RawValues<std::int32_t> patch(patchArray);
    const auto nPatches = static_cast<std::int32_t>(cloud.wallPatches().size());
    cloud.reserve(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        const Vec<D> x = positions[i];
        if (!x.allFinite()) throw InputError(file, "Points", "finite coordinates", outOf(x, i));
        const double hi = h[i];
        if (!(hi > 0) || !std::isfinite(hi)) throw InputError(file, "h", "a spacing h > 0 and finite", outOf(hi, i));
        const std::int32_t kind = kinds[i];
        if (kind < 0 || kind > static_cast<std::int32_t>(PointKind::outflow))
            throw InputError(file, "kind", "0 (interior) to 4 (outflow)",
                             std::to_string(kind) + " at point " + std::to_string(i));
        const std::int32_t p = patch[i];
        if (p < -1 || p >= nPatches)
            throw InputError(file, "patch", "-1 or an index into the " + std::to_string(nPatches) + " wallPatches",
                             std::to_string(p) + " at point " + std::to_string(i));
        cloud.add(x, static_cast<PointKind>(kind), normals[i], hi, ids[i], p);
    }

    std::vector<std::int64_t> sorted = cloud.ids();
    std::sort(sorted.begin(), sorted.end());
    if (auto dup = std::adjacent_find(sorted.begin(), sorted.end()); dup != sorted.end())
        throw InputError(file, "id", "unique point ids", "id " + std::to_string(*dup) + " more than once");

    for (const auto& [name, array] : fields) {
        if (array->GetNumberOfComponents() == 1) {
            std::vector<double>& field = cloud.scalarField(name);
            const auto* values = static_cast<const double*>(array->GetVoidPointer(0));
            std::copy(values, values + n, field.begin());
            if (name == massField) {
                const auto bad =
                    std::find_if(field.begin(), field.end(), [](double m) { return !(m >= 0) || !std::isfinite(m); });
                if (bad != field.end())
                    throw InputError(file, name, "representative masses >= 0 and finite",
                                     outOf(*bad, static_cast<std::size_t>(bad - field.begin())));
            }
        } else {
            std::vector<Vec<D>>& field = cloud.vectorField(name);
            const RawVectors<D> values(array, name, file);
            for (std::size_t i = 0; i < field.size(); ++i)
                field[i] = values[i];
        }
    }
    return cloud;
}

// vtkXMLWriter writes into its protected `Stream` when a subclass sets it (VTK's own parallel
// writers do so) instead of opening FileName or a string. VTK rewinds that stream to 0 and seeks
// within it to fill in the appended-data offsets, so it must be a fresh, seekable stream.
class StreamPolyDataWriter : public vtkXMLPolyDataWriter {
public:
    static StreamPolyDataWriter* New();

    void setStream(std::ostream& os) { this->Stream = &os; }
};

vtkStandardNewMacro(StreamPolyDataWriter);

void runWriter(vtkXMLPolyDataWriter* writer, vtkPolyData* poly) {
    VtkMessageCapture messages;
    writer->SetInputData(poly);
    // Appended raw binary: no base64 inflation, and bytes go out exactly as they are in memory.
    // Uncompressed, because field values rarely compress and a million points must write in well
    // under a second.
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetHeaderTypeToUInt64(); // blocks past 4 GiB
    writer->SetCompressorTypeToNone();
    if (!writer->Write() || messages.failed() || writer->GetErrorCode() != 0)
        throw RuntimeError("cannot serialise the cloud as VTK XML PolyData: " +
                           (messages.failed() ? messages.error() : std::string("the VTK writer failed")));
}

// The shortest decimal that reads back as the same double: exact, and "0.05" rather than
// "0.050000000000000003".
std::string shortest(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

} // namespace

template <int D> void writeCloud(const Cloud<D>& cloud, std::ostream& os, double time) {
    vtkSmartPointer<vtkPolyData> poly = toPolyData(cloud, time);
    // Through a string: the caller's stream need not be seekable, nor start empty.
    auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    writer->WriteToOutputStringOn();
    runWriter(writer, poly);

    const std::string text = writer->GetOutputString();
    os.write(text.data(), static_cast<std::streamsize>(text.size()));
    os.flush();
    // A stream that failed would otherwise be a silently lost time step.
    if (!os) throw RuntimeError("cannot write the cloud: the output stream failed");
}

template <int D> void writeCloud(const Cloud<D>& cloud, const fs::path& file, double time) {
    writeAtomically(file, [&](std::ostream& os) {
        vtkSmartPointer<vtkPolyData> poly = toPolyData(cloud, time);
        auto writer = vtkSmartPointer<StreamPolyDataWriter>::New();
        // Straight into the fresh temporary file rather than through VTK's string output, which
        // copies the whole file three more times (string-stream growth, str(), GetOutputString):
        // several times slower for a million points. The bytes are the same.
        writer->setStream(os);
        try {
            runWriter(writer, poly);
        } catch (const RuntimeError&) {
            // VTK's own message is a dump of its pipeline request; the stream's failure is the cause to name
            // (writeAtomically adds the system's reason: a size limit, a full disk).
            if (!os) throw RuntimeError("cannot write the cloud: the output stream failed");
            throw;
        }
        if (!os) throw RuntimeError("cannot write the cloud: the output stream failed");
    });
}

template <int D> Cloud<D> readCloud(const fs::path& file) {
    vtkSmartPointer<vtkPolyData> poly = readPolyData(file, true);
    return toCloud<D>(poly, SourceLocation{file.string()});
}

int readCloudDimension(const fs::path& file) {
    vtkSmartPointer<vtkPolyData> poly = readPolyData(file, false);
    return fieldDimension(poly, SourceLocation{file.string()});
}

double readCloudTime(const fs::path& file) {
    vtkSmartPointer<vtkPolyData> poly = readPolyData(file, false);
    return fieldTime(poly, SourceLocation{file.string()});
}

void writePvd(const fs::path& caseDir) {
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\">\n"
        << "  <Collection>\n";
    for (const TimeDirectory& t : Case(caseDir).times()) {
        std::error_code ec;
        if (!fs::is_regular_file(caseDir / t.name / "cloud.vtp", ec)) continue;
        xml << "    <DataSet timestep=\"" << shortest(t.time) << "\" part=\"0\" file=\"" << t.name
            << "/cloud.vtp\"/>\n";
    }
    xml << "  </Collection>\n"
        << "</VTKFile>\n";
    const std::string text = xml.str();
    writeAtomically(caseDir / "cloud.pvd", [&](std::ostream& os) { os << text; });
}

template void writeCloud<2>(const Cloud<2>&, const fs::path&, double);
template void writeCloud<3>(const Cloud<3>&, const fs::path&, double);
template void writeCloud<2>(const Cloud<2>&, std::ostream&, double);
template void writeCloud<3>(const Cloud<3>&, std::ostream&, double);
template Cloud<2> readCloud<2>(const fs::path&);
template Cloud<3> readCloud<3>(const fs::path&);

} // namespace conflux
