// SPDX-License-Identifier: GPL-3.0-or-later
// Dictionary: OpenFOAM-syntax text dictionaries with typed look-ups and file:line errors.
//
// Usage (the syntax subset we read):
//     FoamFile { version 2.0; format ascii; class dictionary; object pointCloudDict; }   // optional header
//     dimension   2;                        // key value;
//     h           0.01;
//     origin      (0 0 0);                  // a vector is a list of numbers
//     names       (left right top);         // a list of words
//     fluid       { type box; min (0 0); max (1 2); }     // sub-dictionary
//     zones       ( { type sphere; radius 1; } { type box; min (0 0); max (1 1); } );  // list of dictionaries
//     hFine       $h;                       // substitution of an earlier key (this scope or enclosing ones)
//     width       $fluid/max;               // scoped substitution ($fluid.max also works)
//     #include    "geometryDict"            // relative to the including file
//     /* block comments */ and // line comments
//
//     Dictionary d = Dictionary::readFile("system/pointCloudDict");
//     double h = d.get<double>("h");
//     Eigen::VectorXd o = d.getVector("origin", 3);
//     const Dictionary& fluid = d.subDict("fluid");
//
// Notes: every look-up failure throws InputError with the file:line of the entry (or of the dictionary
// when the key is missing), the keyword and what was expected. Keys keep their order of appearance; a
// repeated key replaces the earlier one (as in OpenFOAM), with a warning when both entries are in one
// dictionary of one file (see DictionaryParser.cpp). A UTF-8 byte-order mark is skipped; a NUL byte is an
// error. Lists of dictionaries are read with dictList(). The declared-keys check (unknown keys, ranges, defaults) is in Keys.hpp.
#pragma once

#include "core/Error.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

class Dictionary;

/// One value token or group: a word, a quoted string, a number, a list ( ... ) or a dictionary { ... }.
struct Token {
    enum class Kind { word, string, number, list, dictionary };
    Kind kind = Kind::word;
    std::string text;                          ///< word, string contents, or the number as written
    double number = 0;                         ///< when kind == number
    std::vector<Token> items;                  ///< when kind == list
    std::shared_ptr<Dictionary> dictionary;    ///< when kind == dictionary
    SourceLocation where;

    /// The token as it would be written back (for messages and -printDict).
    std::string str() const;
    /// "a word", "a number", "a list", ... (for messages).
    std::string kindName() const;
};

/// One `key value...;` entry, or a sub-dictionary `key { ... }` (then a single dictionary token).
struct Entry {
    std::string key;
    std::vector<Token> tokens;
    SourceLocation where;
};

class Dictionary {
public:
    Dictionary() = default;
    explicit Dictionary(std::string name, SourceLocation where = {});

    /// Read a dictionary file. Throws InputError for a missing file or any syntax error.
    static Dictionary readFile(const std::filesystem::path& file);
    /// Parse text as if it were the file `name` (used by tests and -printDict round trips).
    static Dictionary readString(const std::string& text, const std::string& name = "<string>");

    /// The scope name used in messages: "system/pointCloudDict" or "system/pointCloudDict/fluid".
    const std::string& name() const { return name_; }
    /// Where the dictionary starts (the file, and the line of its opening brace for sub-dictionaries).
    const SourceLocation& where() const { return where_; }

    bool has(const std::string& key) const;
    /// Keys in order of appearance.
    std::vector<std::string> keys() const;
    /// The entry of key; InputError "expected ... (key not found)" if missing.
    const Entry& entry(const std::string& key) const;
    /// The location of key's entry, or of the dictionary when absent.
    SourceLocation whereOf(const std::string& key) const;

    bool isDict(const std::string& key) const;
    const Dictionary& subDict(const std::string& key) const;
    /// A list of dictionaries: `key ( {..} {..} );`. An empty list gives an empty vector.
    std::vector<const Dictionary*> dictList(const std::string& key) const;

    /// Typed look-up of a single-token entry. T is one of: double, int, long, bool (yes/no/on/off/
    /// true/false), std::string (a word or a quoted string), std::vector<double>,
    /// std::vector<std::string> (list of words), std::vector<Eigen::VectorXd> (list of vectors).
    template <class T>
    T get(const std::string& key) const;

    /// A vector `(x y [z])` with exactly `size` components (size 0: any size).
    Eigen::VectorXd getVector(const std::string& key, int size = 0) const;
    /// A list of vectors, each with `size` components.
    std::vector<Eigen::VectorXd> getVectorList(const std::string& key, int size = 0) const;

    /// Add or replace an entry (used to fill in documented defaults).
    void set(const std::string& key, std::vector<Token> tokens, SourceLocation where = {});
    void set(Entry entry);
    /// Add a sub-dictionary (its name is re-scoped under this one).
    void setDict(const std::string& key, const Dictionary& sub);
    void remove(const std::string& key);

    /// Write back in dictionary syntax (indented), e.g. for logging the dictionary actually used.
    std::string str(int indent = 0) const;

private:
    friend class DictionaryParser;
    std::string name_;
    SourceLocation where_;
    std::vector<Entry> entries_;
    std::map<std::string, std::size_t> index_;
};

extern template double Dictionary::get<double>(const std::string&) const;
extern template int Dictionary::get<int>(const std::string&) const;
extern template long Dictionary::get<long>(const std::string&) const;
extern template bool Dictionary::get<bool>(const std::string&) const;
extern template std::string Dictionary::get<std::string>(const std::string&) const;
extern template std::vector<double> Dictionary::get<std::vector<double>>(const std::string&) const;
extern template std::vector<std::string> Dictionary::get<std::vector<std::string>>(const std::string&) const;
extern template std::vector<Eigen::VectorXd> Dictionary::get<std::vector<Eigen::VectorXd>>(const std::string&) const;

} // namespace conflux
