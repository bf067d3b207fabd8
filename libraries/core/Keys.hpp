// SPDX-License-Identifier: GPL-3.0-or-later
// Keys: the declared keys of one dictionary (type, default or required, range, one-line doc).
//
// Usage (what a consumer declares; a test parses exactly this):
//     Keys keys("pointCloudDict", "Point cloud generation for pointCloudGenerate");
//     keys.integer("dimension", "space dimension").required().min(2).max(3);
//     keys.scalar("spacingRatio", "point spacing / h").defaultValue("0.37").min(0, false).max(1);
//     keys.word("movement", "point movement rule").defaultValue("secondOrder").oneOf({"firstOrder", "secondOrder"});
//     keys.vector("origin", "a point").dimensioned();          // 2 or 3 components, as the case
//     keys.selected("fluid", "the fluid region", shapeTable()).required();   // { type box; ... }
//     Dictionary d = keys.check(Dictionary::readFile("system/pointCloudDict"), {.dimension = 2});
//
// Notes: check() rejects unknown keys (suggesting the nearest declared one), wrong types, values out of
// range, vectors of the wrong size and missing required keys, each with file:line and the keyword; it
// returns a copy with every documented default filled in, and logs each default it used (nothing is
// defaulted silently). annotated() is the text `-printDict NAME` shows: the default dictionary with
// each key's doc, type, range and default as comments.
#pragma once

#include "core/Dictionary.hpp"

#include <optional>
#include <string>
#include <vector>

namespace conflux {

class TypeTable;

/// What check() needs to know beyond the dictionary itself.
struct CheckContext {
    int dimension = 0; ///< 2 or 3 for `dimensioned()` vectors; 0: any size
};

enum class ValueType { scalar, integer, boolean, word, string, vector, scalarList, wordList, vectorList, dictionary, dictionaryList };

/// One declared key. Built fluently from Keys; all setters return *this.
class KeySpec {
public:
    KeySpec(std::string name, ValueType type, std::string doc);

    KeySpec& required();
    /// The default, written as in a dictionary ("0.37", "yes", "(0 0 -9.81)", "secondOrder").
    KeySpec& defaultValue(std::string text);
    /// Optional without a default: absent is allowed and means "not used" (documented as such).
    KeySpec& optional();
    KeySpec& min(double value, bool inclusive = true);
    KeySpec& max(double value, bool inclusive = true);
    /// Shorthand for min(0, false).
    KeySpec& positive();
    KeySpec& oneOf(std::vector<std::string> words);
    /// A vector (or every vector of a list) must have exactly n components.
    KeySpec& size(int n);
    /// A vector (or every vector of a list) must have CheckContext::dimension components.
    KeySpec& dimensioned();
    /// For dictionary / dictionaryList keys with a fixed set of keys.
    KeySpec& keys(const class Keys& sub);
    /// For dictionary / dictionaryList keys chosen by their `type` entry from a table.
    KeySpec& selectedFrom(const TypeTable& table);

    const std::string& name() const { return name_; }
    ValueType type() const { return type_; }
    const std::string& doc() const { return doc_; }
    bool isRequired() const { return required_; }
    const std::optional<std::string>& defaultText() const { return default_; }

    /// "a scalar in (0, 1]", "a word, one of: a b c", ... (for messages and -printDict).
    std::string expected() const;

private:
    friend class Keys;
    std::string name_;
    ValueType type_;
    std::string doc_;
    bool required_ = false;
    std::optional<std::string> default_;
    std::optional<double> min_, max_;
    bool minInclusive_ = true, maxInclusive_ = true;
    std::vector<std::string> oneOf_;
    int size_ = 0;
    bool dimensioned_ = false;
    const class Keys* sub_ = nullptr;
    std::shared_ptr<const class Keys> ownedSub_; ///< keys(sub) keeps a copy, so a temporary Keys is safe
    const TypeTable* table_ = nullptr;
};

class Keys {
public:
    Keys(std::string name, std::string doc);

    KeySpec& scalar(const std::string& name, const std::string& doc);
    KeySpec& integer(const std::string& name, const std::string& doc);
    KeySpec& boolean(const std::string& name, const std::string& doc);
    KeySpec& word(const std::string& name, const std::string& doc);
    KeySpec& string(const std::string& name, const std::string& doc);
    KeySpec& vector(const std::string& name, const std::string& doc);
    KeySpec& scalarList(const std::string& name, const std::string& doc);
    KeySpec& wordList(const std::string& name, const std::string& doc);
    KeySpec& vectorList(const std::string& name, const std::string& doc);
    /// A sub-dictionary with fixed keys.
    KeySpec& dict(const std::string& name, const std::string& doc, const Keys& sub);
    /// A sub-dictionary whose entries the consumer checks itself (e.g. one entry per wall patch, named by
    /// the case): check() only requires that it is a dictionary.
    KeySpec& anyDict(const std::string& name, const std::string& doc);
    /// A list of sub-dictionaries with fixed keys.
    KeySpec& dictList(const std::string& name, const std::string& doc, const Keys& sub);
    /// A sub-dictionary whose keys depend on its `type` (looked up in table).
    KeySpec& selected(const std::string& name, const std::string& doc, const TypeTable& table);
    /// A list of such sub-dictionaries.
    KeySpec& selectedList(const std::string& name, const std::string& doc, const TypeTable& table);

    /// Validate d against the declared keys and return it with defaults filled in (recursively).
    Dictionary check(const Dictionary& d, const CheckContext& context = {}) const;

    /// The annotated default dictionary (for -printDict).
    std::string annotated(int indent = 0) const;

    const std::string& name() const { return name_; }
    const std::string& doc() const { return doc_; }
    const std::vector<KeySpec>& specs() const { return specs_; }
    const KeySpec* find(const std::string& key) const;

private:
    KeySpec& add(const std::string& name, ValueType type, const std::string& doc);
    std::string name_;
    std::string doc_;
    std::vector<KeySpec> specs_;
};

/// The declared keys of each type of one family (e.g. "shape": box, sphere, union, ...).
/// Selector<Base> (Selector.hpp) adds factories on top; this part is what checking and -printDict need.
class TypeTable {
public:
    TypeTable(std::string family, std::string doc);
    virtual ~TypeTable() = default;

    /// Declare a type; `keys` must not declare `type` itself (it is implied).
    void addType(const std::string& type, Keys keys);
    bool hasType(const std::string& type) const;
    /// The keys of `type`; InputError at `where` listing the valid names when unknown.
    const Keys& keysOf(const std::string& type, const SourceLocation& where) const;
    std::vector<std::string> typeNames() const;

    /// Check d (which must have a `type` word) against its type's keys; returns d with defaults.
    Dictionary check(const Dictionary& d, const CheckContext& context = {}) const;

    const std::string& family() const { return family_; }
    const std::string& doc() const { return doc_; }
    /// "box circle cylinder ..." with each type's doc, for -printDict FAMILY.
    std::string annotated() const;

private:
    std::string family_;
    std::string doc_;
    std::vector<std::pair<std::string, Keys>> types_;
};

/// Edit distance used to suggest the nearest valid name ("did you mean 'spacingRatio'?").
std::size_t editDistance(const std::string& a, const std::string& b);
/// "a b c": the words joined by the separator (for messages listing valid names).
std::string joinWords(const std::vector<std::string>& words, const std::string& separator = " ");
/// The nearest candidate to `word`, or "" when none is reasonably close.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

} // namespace conflux
