// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/StlFile.hpp"

#include "core/AtomicFile.hpp"

#include <Eigen/Geometry> // cross()

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <map>
#include <sstream>

namespace conflux {

namespace {

/// The whitespace-separated tokens of an ASCII STL with their line numbers.
class Tokens {
public:
    Tokens(const std::string& text, std::filesystem::path path) : path_(std::move(path)) {
        int line = 1;
        std::size_t i = 0;
        while (i < text.size()) {
            const char c = text[i];
            if (c == '\n') { ++line; ++i; continue; }
            if (std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
            std::size_t j = i;
            while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
            tokens_.push_back({text.substr(i, j - i), line});
            i = j;
        }
        lastLine_ = line;
    }

    bool done() const { return next_ >= tokens_.size(); }
    int line() const { return done() ? lastLine_ : tokens_[next_].line; }
    const std::string& peek() const { return tokens_[next_].text; }

    /// The next token, which must be `word` (case-insensitive, as STL writers differ).
    void expect(const std::string& word) {
        if (done()) fail("'" + word + "'", "the end of the file (a truncated file?)");
        if (!same(tokens_[next_].text, word)) fail("'" + word + "'", "'" + tokens_[next_].text + "'");
        ++next_;
    }
    double number(const char* what) {
        if (done()) fail(what, "the end of the file (a truncated file?)");
        const std::string& s = tokens_[next_].text;
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end != s.c_str() + s.size() || !std::isfinite(v)) fail(what, "'" + s + "'");
        ++next_;
        return v;
    }
    /// The rest of the current token's line (a solid's name), consumed.
    std::string restOfLine() {
        std::string name;
        const int l = tokens_[next_ - 1].line;
        while (!done() && tokens_[next_].line == l) {
            if (!name.empty()) name += ' ';
            name += tokens_[next_++].text;
        }
        return name;
    }
    [[noreturn]] void fail(const std::string& expected, const std::string& got) const {
        throw InputError::syntax({path_.string(), line()}, "expected " + expected + " in an ASCII STL file, got " + got);
    }
    static bool same(const std::string& a, const std::string& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (std::tolower(static_cast<unsigned char>(a[k])) != std::tolower(static_cast<unsigned char>(b[k]))) return false;
        return true;
    }

private:
    struct Token {
        std::string text;
        int line;
    };
    std::vector<Token> tokens_;
    std::size_t next_ = 0;
    int lastLine_ = 1;
    std::filesystem::path path_;
};

int regionIndex(StlFile& stl, const std::string& name) {
    for (std::size_t r = 0; r < stl.regions.size(); ++r)
        if (stl.regions[r] == name) return static_cast<int>(r);
    stl.regions.push_back(name);
    return static_cast<int>(stl.regions.size() - 1);
}

void readAscii(const std::string& text, StlFile& stl) {
    Tokens tokens(text, stl.path);
    int unnamed = 0;
    while (!tokens.done()) {
        tokens.expect("solid");
        std::string name = tokens.restOfLine();
        if (name.empty()) {
            name = stl.path.stem().string();
            if (unnamed++) name.append("_").append(std::to_string(unnamed));
        }
        const int region = regionIndex(stl, name);
        while (!tokens.done() && Tokens::same(tokens.peek(), "facet")) {
            const int line = tokens.line();
            tokens.expect("facet");
            tokens.expect("normal");
            for (int k = 0; k < 3; ++k) tokens.number("a component of the facet normal");
            tokens.expect("outer");
            tokens.expect("loop");
            std::array<Eigen::Vector3d, 3> t;
            for (auto& v : t) {
                tokens.expect("vertex");
                for (int k = 0; k < 3; ++k) v[k] = tokens.number("a vertex coordinate");
            }
            tokens.expect("endloop");
            tokens.expect("endfacet");
            stl.triangles.push_back(t);
            stl.region.push_back(region);
            stl.line.push_back(line);
        }
        tokens.expect("endsolid");
        tokens.restOfLine(); // the optional name after endsolid
    }
}

float floatAt(const std::string& bytes, std::size_t at) {
    // STL is little-endian; so is every machine Conflux builds on (x86-64, aarch64).
    float f;
    std::memcpy(&f, bytes.data() + at, sizeof f);
    return f;
}

void readBinary(const std::string& bytes, std::uint32_t count, StlFile& stl) {
    stl.binary = true;
    stl.regions.push_back(stl.path.stem().string());
    stl.triangles.reserve(count);
    for (std::uint32_t t = 0; t < count; ++t) {
        const std::size_t at = 84 + 50 * static_cast<std::size_t>(t) + 12; // after the normal
        std::array<Eigen::Vector3d, 3> tri;
        for (int v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k) {
                const double x = floatAt(bytes, at + 12 * v + 4 * k);
                if (!std::isfinite(x)) {
                    std::ostringstream os;
                    os << "triangle " << t + 1 << " of the binary STL file has a coordinate that is not finite (" << x << ")";
                    throw InputError::syntax({stl.path.string(), 0}, os.str());
                }
                tri[v][k] = x;
            }
        stl.triangles.push_back(tri);
        stl.region.push_back(0);
    }
}

} // namespace

StlFile readStl(const std::filesystem::path& path) {
    StlFile stl;
    stl.path = path;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError::syntax({path.string(), 0}, "cannot open the STL file (missing or unreadable)");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty()) throw InputError::syntax({path.string(), 0}, "the STL file is empty");

    std::uint32_t count = 0;
    if (bytes.size() >= 84) std::memcpy(&count, bytes.data() + 80, 4);
    const bool sizeFitsBinary = bytes.size() >= 84 && bytes.size() == 84 + 50 * static_cast<std::size_t>(count);
    const std::size_t first = bytes.find_first_not_of(" \t\r\n");
    const bool looksAscii = first != std::string::npos && Tokens::same(bytes.substr(first, 5), "solid");
    if (sizeFitsBinary) {
        readBinary(bytes, count, stl);
    } else if (looksAscii) {
        readAscii(bytes, stl);
    } else {
        std::ostringstream os;
        os << "a binary STL file of 84 + 50 n bytes, n being the triangle count of its header";
        if (bytes.size() >= 84)
            os << " (n = " << count << ": " << 84 + 50 * static_cast<std::size_t>(count) << " bytes), got "
               << bytes.size() << " bytes (a truncated or damaged file?)";
        else
            os << ", got a file of " << bytes.size() << " bytes that is neither binary nor ASCII ('solid ...')";
        throw InputError::syntax({path.string(), 0}, "expected " + os.str());
    }
    if (stl.triangles.empty()) throw InputError::syntax({path.string(), 0}, "the STL file has no triangles");
    return stl;
}

void writeStl(const StlFile& stl, const std::filesystem::path& path, bool binary) {
    auto normalOf = [](const std::array<Eigen::Vector3d, 3>& t) {
        const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
        return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    };
    auto regionOf = [&](std::size_t t) { return stl.region.empty() ? 0 : stl.region[t]; };
    writeAtomically(path, [&](std::ostream& os) {
        if (binary) {
            std::string header = "binary STL written by Conflux: " + (stl.regions.empty() ? std::string("surface") : stl.regions[0]);
            header.resize(80, ' ');
            os.write(header.data(), 80);
            const auto count = static_cast<std::uint32_t>(stl.triangles.size());
            os.write(reinterpret_cast<const char*>(&count), 4);
            for (const auto& t : stl.triangles) {
                float f[12];
                const Eigen::Vector3d n = normalOf(t);
                for (int k = 0; k < 3; ++k) f[k] = static_cast<float>(n[k]);
                for (int v = 0; v < 3; ++v)
                    for (int k = 0; k < 3; ++k) f[3 + 3 * v + k] = static_cast<float>(t[v][k]);
                os.write(reinterpret_cast<const char*>(f), sizeof f);
                const std::uint16_t attribute = 0;
                os.write(reinterpret_cast<const char*>(&attribute), 2);
            }
            return;
        }
        os << std::setprecision(17);
        const std::size_t regions = std::max<std::size_t>(1, stl.regions.size());
        for (std::size_t r = 0; r < regions; ++r) {
            const std::string name = stl.regions.empty() ? "surface" : stl.regions[r];
            os << "solid " << name << "\n";
            for (std::size_t t = 0; t < stl.triangles.size(); ++t) {
                if (static_cast<std::size_t>(regionOf(t)) != r) continue;
                const Eigen::Vector3d n = normalOf(stl.triangles[t]);
                os << "  facet normal " << n[0] << " " << n[1] << " " << n[2] << "\n    outer loop\n";
                for (const auto& v : stl.triangles[t]) os << "      vertex " << v[0] << " " << v[1] << " " << v[2] << "\n";
                os << "    endloop\n  endfacet\n";
            }
            os << "endsolid " << name << "\n";
        }
    });
}

} // namespace conflux
