// SPDX-License-Identifier: GPL-3.0-or-later
// CloudFileChecks: a cloud.vtp's structure checked before VTK reads it (see the header).
#include "cloud/CloudFileChecks.hpp"

#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace conflux {

namespace fs = std::filesystem;

namespace {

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
    const char* type = array->GetAttribute("type");
    if (ascii && type && std::string(type) == "String") {
        // ASCII strings are character codes, each string ended by a 0. VTK's reader stores every string it ends
        // without checking it against the array's size: one 0 too many wrote past a one-string field array (a
        // heap overflow in vtkXMLReader::ReadArrayValues, found by fuzzCloud). The 0s must be the strings declared.
        if (values < 0) return;
        std::int64_t strings = 0, after = 0;
        std::istringstream words(inlineText);
        for (std::string w; words >> w;) {
            const bool end = w == "0";
            strings += end;
            after = end ? 0 : after + 1;
        }
        if (strings != values || after != 0)
            throw InputError::syntax(where, says + std::to_string(strings) + " strings" +
                                                (after ? " and " + std::to_string(after) + " characters of one not ended by 0" : "") +
                                                ", the header's sizes give " + std::to_string(values) + expected);
        return;
    }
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

} // namespace

void checkCloudFile(const fs::path& file, const SourceLocation& where, VtkMessageCapture& messages) {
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
                // Strings (size 0) are counted by their ends in ASCII; their base64 blocks are left to VTK.
                const bool countable = size > 0 || (format == "ascii" && type == "String");
                checkInline(is, where, e, format == "ascii", countable && tuples >= 0 ? tuples * components : -1, size,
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

} // namespace conflux
