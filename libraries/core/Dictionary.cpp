// SPDX-License-Identifier: GPL-3.0-or-later
// Dictionary: entries, typed look-ups and writing back. The parser is in DictionaryParser.cpp.
#include "core/Dictionary.hpp"

#include "core/Keys.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace conflux {

namespace detail {
Dictionary rescoped(const Dictionary& d, const std::string& name);
}

namespace {

std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

// Entries written on one line, for tokens inside lists and for messages.
std::string inlineEntries(const Dictionary& d) {
    std::string out = "{";
    for (const std::string& key : d.keys()) {
        const Entry& e = d.entry(key);
        out += ' ';
        out += key;
        for (const Token& t : e.tokens) {
            out += ' ';
            out += t.str();
        }
        if (!d.isDict(key)) out += ";";
    }
    return out + " }";
}

std::string joined(const std::vector<Token>& tokens) {
    std::string out;
    for (const Token& t : tokens) {
        if (!out.empty()) out += ' ';
        out += t.str();
    }
    return out;
}

std::string got(const std::vector<Token>& tokens) {
    return tokens.empty() ? "nothing" : "'" + joined(tokens) + "'";
}

// The single token of an entry; a typed look-up of a multi-token entry is a type error.
const Token& single(const Entry& e, const std::string& expected) {
    if (e.tokens.size() != 1) throw InputError(e.where, e.key, expected, got(e.tokens));
    return e.tokens.front();
}

double scalarOf(const Entry& e, const Token& t, const std::string& expected) {
    if (t.kind != Token::Kind::number) throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
    return t.number;
}

// An integer must be written as one ("2", "-7", or an integral value such as "1e3") and fit in T.
template <class T> T integerOf(const Entry& e, const Token& t) {
    const std::string expected = "an integer";
    const SourceLocation& where = e.where;
    if (t.kind != Token::Kind::number) throw InputError(where, e.key, expected, "'" + t.str() + "'");
    long long value = 0;
    const char* first = t.text.data() + (t.text.starts_with('+') ? 1 : 0);
    const char* last = t.text.data() + t.text.size();
    auto [end, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range) {
        throw InputError(where, e.key, expected + " that fits in " + std::to_string(sizeof(T) * 8) + " bits",
                         "'" + t.text + "'");
    }
    if (ec != std::errc() || end != last) {
        // Not written as an integer: accept an exactly integral number (1e3), reject 1.5.
        const double x = t.number;
        if (!std::isfinite(x) || std::floor(x) != x) throw InputError(where, e.key, expected, "'" + t.text + "'");
        if (std::fabs(x) >= 9.2e18) {
            throw InputError(where, e.key, expected + " that fits in " + std::to_string(sizeof(T) * 8) + " bits",
                             "'" + t.text + "'");
        }
        value = static_cast<long long>(x);
    }
    if (value < std::numeric_limits<T>::min() || value > std::numeric_limits<T>::max()) {
        throw InputError(where, e.key, expected + " that fits in " + std::to_string(sizeof(T) * 8) + " bits",
                         "'" + t.text + "'");
    }
    return static_cast<T>(value);
}

bool switchOf(const Entry& e) {
    const std::string expected = "a switch (yes/no/on/off/true/false)";
    const Token& t = single(e, expected);
    if (t.kind == Token::Kind::word) {
        if (t.text == "yes" || t.text == "on" || t.text == "true") return true;
        if (t.text == "no" || t.text == "off" || t.text == "false") return false;
    }
    throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
}

std::string textOf(const Entry& e) {
    const std::string expected = "a word or a quoted string";
    const Token& t = single(e, expected);
    if (t.kind != Token::Kind::word && t.kind != Token::Kind::string)
        throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
    return t.text;
}

const Token& listOf(const Entry& e, const std::string& expected) {
    const Token& t = single(e, expected);
    if (t.kind != Token::Kind::list) throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
    return t;
}

std::string vectorExpected(int size) {
    return size > 0 ? "a vector of " + std::to_string(size) + " components" : "a vector (a list of numbers)";
}

// `t` is a list of numbers with `size` components (any size when 0).
Eigen::VectorXd vectorOf(const Entry& e, const Token& t, int size) {
    const std::string expected = vectorExpected(size);
    if (t.kind != Token::Kind::list) throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
    if (size > 0 && static_cast<int>(t.items.size()) != size)
        throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
    Eigen::VectorXd v(static_cast<Eigen::Index>(t.items.size()));
    for (std::size_t i = 0; i < t.items.size(); ++i) {
        if (t.items[i].kind != Token::Kind::number) throw InputError(e.where, e.key, expected, "'" + t.str() + "'");
        v[static_cast<Eigen::Index>(i)] = t.items[i].number;
    }
    return v;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Token

std::string Token::str() const {
    switch (kind) {
    case Kind::string:
        return quoted(text);
    case Kind::list:
        return "(" + joined(items) + ")";
    case Kind::dictionary:
        return dictionary ? inlineEntries(*dictionary) : "{ }";
    case Kind::number:
        if (text.empty()) { // a token built in code rather than read: write its value
            std::ostringstream os;
            os.precision(15);
            os << number;
            return os.str();
        }
        break;
    case Kind::word:
        break;
    }
    return text;
}

std::string Token::kindName() const {
    switch (kind) {
    case Kind::word:
        return "a word";
    case Kind::string:
        return "a quoted string";
    case Kind::number:
        return "a number";
    case Kind::list:
        return "a list";
    case Kind::dictionary:
        return "a dictionary";
    }
    return "a token";
}

// ---------------------------------------------------------------------------------------------
// Dictionary: entries

Dictionary::Dictionary(std::string name, SourceLocation where) : name_(std::move(name)), where_(std::move(where)) {}

bool Dictionary::has(const std::string& key) const {
    return index_.count(key) != 0;
}

std::vector<std::string> Dictionary::keys() const {
    std::vector<std::string> out;
    out.reserve(entries_.size());
    for (const Entry& e : entries_)
        out.push_back(e.key);
    return out;
}

const Entry& Dictionary::entry(const std::string& key) const {
    auto it = index_.find(key);
    if (it == index_.end()) {
        std::string detail = "an entry in " + name_ + " (key not found";
        const std::string suggestion = nearest(key, keys());
        if (!suggestion.empty()) detail += "; did you mean '" + suggestion + "'?";
        throw InputError(where_, key, detail + ")");
    }
    return entries_[it->second];
}

SourceLocation Dictionary::whereOf(const std::string& key) const {
    auto it = index_.find(key);
    return it == index_.end() ? where_ : entries_[it->second].where;
}

bool Dictionary::isDict(const std::string& key) const {
    auto it = index_.find(key);
    if (it == index_.end()) return false;
    const Entry& e = entries_[it->second];
    return e.tokens.size() == 1 && e.tokens.front().kind == Token::Kind::dictionary && e.tokens.front().dictionary;
}

const Dictionary& Dictionary::subDict(const std::string& key) const {
    const Entry& e = entry(key);
    if (!isDict(key)) throw InputError(e.where, key, "a sub-dictionary { ... }", got(e.tokens));
    return *e.tokens.front().dictionary;
}

std::vector<const Dictionary*> Dictionary::dictList(const std::string& key) const {
    const Entry& e = entry(key);
    const std::string expected = "a list of sub-dictionaries ( { ... } { ... } )";
    const Token& list = listOf(e, expected);
    std::vector<const Dictionary*> out;
    for (const Token& item : list.items) {
        if (item.kind != Token::Kind::dictionary || !item.dictionary)
            throw InputError(e.where, key, expected, got(e.tokens));
        out.push_back(item.dictionary.get());
    }
    return out;
}

void Dictionary::set(const std::string& key, std::vector<Token> tokens, SourceLocation where) {
    set(Entry{key, std::move(tokens), std::move(where)});
}

void Dictionary::set(Entry entry) {
    auto it = index_.find(entry.key);
    if (it != index_.end()) {
        entries_[it->second] = std::move(entry); // a repeated key replaces the earlier one, in place
        return;
    }
    index_[entry.key] = entries_.size();
    entries_.push_back(std::move(entry));
}

void Dictionary::setDict(const std::string& key, const Dictionary& sub) {
    Token t;
    t.kind = Token::Kind::dictionary;
    t.where = sub.where();
    t.dictionary = std::make_shared<Dictionary>(detail::rescoped(sub, name_ + "/" + key));
    // Keep the location of an entry being replaced (a checked sub-dictionary stays where it was read).
    SourceLocation where = has(key) ? whereOf(key) : sub.where();
    set(Entry{key, {std::move(t)}, std::move(where)});
}

void Dictionary::remove(const std::string& key) {
    auto it = index_.find(key);
    if (it == index_.end()) return;
    entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(it->second));
    index_.clear();
    for (std::size_t i = 0; i < entries_.size(); ++i)
        index_[entries_[i].key] = i;
}

std::string Dictionary::str(int indent) const {
    const std::string pad(static_cast<std::size_t>(std::max(indent, 0)), ' ');
    std::string out;
    for (const Entry& e : entries_) {
        if (isDict(e.key)) {
            out += pad + e.key + "\n" + pad + "{\n" + e.tokens.front().dictionary->str(indent + 4) + pad + "}\n";
            continue;
        }
        std::string line = pad + e.key;
        line += std::string(e.key.size() < 16 ? 16 - e.key.size() : 1, ' ');
        out += line + joined(e.tokens) + ";\n";
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Typed look-ups

template <class T> T Dictionary::get(const std::string& key) const {
    const Entry& e = entry(key);
    if constexpr (std::is_same_v<T, double>) {
        return scalarOf(e, single(e, "a scalar"), "a scalar");
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long>) {
        return integerOf<T>(e, single(e, "an integer"));
    } else if constexpr (std::is_same_v<T, bool>) {
        return switchOf(e);
    } else if constexpr (std::is_same_v<T, std::string>) {
        return textOf(e);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
        const std::string expected = "a list of scalars";
        std::vector<double> out;
        for (const Token& item : listOf(e, expected).items) {
            if (item.kind != Token::Kind::number) throw InputError(e.where, key, expected, got(e.tokens));
            out.push_back(item.number);
        }
        return out;
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
        const std::string expected = "a list of words";
        std::vector<std::string> out;
        for (const Token& item : listOf(e, expected).items) {
            if (item.kind != Token::Kind::word && item.kind != Token::Kind::string)
                throw InputError(e.where, key, expected, got(e.tokens));
            out.push_back(item.text);
        }
        return out;
    } else {
        static_assert(std::is_same_v<T, std::vector<Eigen::VectorXd>>, "unsupported Dictionary::get type");
        return getVectorList(key, 0);
    }
}

Eigen::VectorXd Dictionary::getVector(const std::string& key, int size) const {
    const Entry& e = entry(key);
    return vectorOf(e, single(e, vectorExpected(size)), size);
}

std::vector<Eigen::VectorXd> Dictionary::getVectorList(const std::string& key, int size) const {
    const Entry& e = entry(key);
    const std::string expected =
        size > 0 ? "a list of vectors of " + std::to_string(size) + " components" : "a list of vectors";
    std::vector<Eigen::VectorXd> out;
    for (const Token& item : listOf(e, expected).items) {
        if (item.kind != Token::Kind::list) throw InputError(e.where, key, expected, got(e.tokens));
        out.push_back(vectorOf(e, item, size));
    }
    return out;
}

template double Dictionary::get<double>(const std::string&) const;
template int Dictionary::get<int>(const std::string&) const;
template long Dictionary::get<long>(const std::string&) const;
template bool Dictionary::get<bool>(const std::string&) const;
template std::string Dictionary::get<std::string>(const std::string&) const;
template std::vector<double> Dictionary::get<std::vector<double>>(const std::string&) const;
template std::vector<std::string> Dictionary::get<std::vector<std::string>>(const std::string&) const;
template std::vector<Eigen::VectorXd> Dictionary::get<std::vector<Eigen::VectorXd>>(const std::string&) const;

// ---------------------------------------------------------------------------------------------
// Re-scoping: a sub-dictionary copied under a new key (by setDict or by `$name` substitution) takes
// the scoped name of its new place, and owns its nested dictionaries (no sharing with the source).

namespace detail {

namespace {
Token rescopedToken(const Token& t, const std::string& base) {
    Token out = t;
    if (t.kind == Token::Kind::dictionary && t.dictionary) {
        out.dictionary = std::make_shared<Dictionary>(rescoped(*t.dictionary, base));
    } else if (t.kind == Token::Kind::list) {
        for (std::size_t i = 0; i < out.items.size(); ++i)
            out.items[i] = rescopedToken(t.items[i], base + "[" + std::to_string(i) + "]");
    }
    return out;
}
} // namespace

Dictionary rescoped(const Dictionary& d, const std::string& name) {
    Dictionary out(name, d.where());
    for (const std::string& key : d.keys()) {
        Entry e = d.entry(key);
        for (Token& t : e.tokens)
            t = rescopedToken(t, name + "/" + key);
        out.set(std::move(e));
    }
    return out;
}

} // namespace detail

} // namespace conflux
