// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzDictionary: the dictionary parser (libraries/core/DictionaryParser.cpp) and the typed look-ups of
// Dictionary.cpp on arbitrary text.
//
// An input is up to four files separated by a line `//@@`: the first is the dictionary read, the others are
// written beside it as inc1, inc2 and inc3, which it (and they) can `#include` (tests/fuzz/dictionary.dict
// gives libFuzzer the separator, the directives and `$` forms). Every InputError is an accepted outcome; any
// other exception, a crash, a sanitizer report, a leak or a hang is a finding.
#include "FuzzSupport.hpp"

#include "core/Dictionary.hpp"
#include "core/Error.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace {

using namespace conflux;

// One typed look-up of each entry (which one turns with the entry's place, so that over the corpus every
// look-up meets every kind of value; trying all eleven on each entry, most of them throwing, made the target
// ten times slower), recursively; each may throw InputError.
void exercise(const Dictionary& d, int depth) {
    std::size_t turn = static_cast<std::size_t>(depth);
    for (const std::string& key : d.keys()) {
        (void)d.whereOf(key).str();
        if (d.isDict(key)) {
            if (depth < 8) exercise(d.subDict(key), depth + 1);
            continue;
        }
        try {
            switch (turn++ % 11) {
            case 0: (void)d.get<double>(key); break;
            case 1: (void)d.get<int>(key); break;
            case 2: (void)d.get<long>(key); break;
            case 3: (void)d.get<bool>(key); break;
            case 4: (void)d.get<std::string>(key); break;
            case 5: (void)d.get<std::vector<double>>(key); break;
            case 6: (void)d.get<std::vector<std::string>>(key); break;
            case 7: (void)d.get<std::vector<Eigen::VectorXd>>(key); break;
            case 8: (void)d.getVector(key, 3); break;
            case 9: (void)d.getVectorList(key, 2); break;
            default:
                for (const Dictionary* sub : d.dictList(key))
                    if (depth < 8) exercise(*sub, depth + 1);
            }
        } catch (const InputError&) {
        }
    }
    (void)d.str();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path& dir = fuzz::scratch();
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    constexpr std::string_view separator = "\n//@@\n";
    static const std::array<std::string, 4> names = {"dict", "inc1", "inc2", "inc3"};
    std::size_t start = 0;
    for (std::size_t part = 0; part < names.size(); ++part) {
        const std::filesystem::path file = dir / names[part];
        if (start > input.size()) {
            std::error_code ec;
            std::filesystem::remove(file, ec); // an #include of a missing file is a path too
            continue;
        }
        std::size_t end = part + 1 < names.size() ? input.find(separator, start) : std::string_view::npos;
        if (end == std::string_view::npos) end = input.size();
        fuzz::write(file, std::string(input.substr(start, end - start)));
        start = end == input.size() ? input.size() + 1 : end + separator.size();
    }
    try {
        const Dictionary d = Dictionary::readFile(dir / "dict");
        exercise(d, 0);
        // What str() writes back reads again (the form -printDict and the logs use).
        const Dictionary again = Dictionary::readString(d.str(), "<str>");
        (void)again;
    } catch (const InputError&) {
    }
    return 0;
}
