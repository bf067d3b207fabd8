// SPDX-License-Identifier: GPL-3.0-or-later
// TypeTable: the declared keys of each type of a family, selected by a dictionary's `type` entry.
#include "core/Keys.hpp"

#include <algorithm>

namespace conflux {

namespace {

std::string withArticle(const std::string& noun) {
    const bool vowel = !noun.empty() && std::string("aeiou").find(noun.front()) != std::string::npos;
    return (vowel ? "an " : "a ") + noun;
}
} // namespace

TypeTable::TypeTable(std::string family, std::string doc) : family_(std::move(family)), doc_(std::move(doc)) {}

void TypeTable::addType(const std::string& type, Keys keys) {
    CONFLUX_ASSERT(!keys.find("type") && "a type's keys must not declare `type` (it is implied)");
    auto it = std::find_if(types_.begin(), types_.end(), [&](const auto& t) { return t.first == type; });
    if (it != types_.end()) {
        it->second = std::move(keys); // re-registering a type replaces it
        return;
    }
    types_.emplace_back(type, std::move(keys));
}

bool TypeTable::hasType(const std::string& type) const {
    return std::any_of(types_.begin(), types_.end(), [&](const auto& t) { return t.first == type; });
}

const Keys& TypeTable::keysOf(const std::string& type, const SourceLocation& where) const {
    for (const auto& t : types_)
        if (t.first == type) return t.second;
    const std::string suggestion = nearest(type, typeNames());
    throw InputError(where, "type", withArticle(family_ + " type, one of: " + joinWords(typeNames())),
                     "unknown type '" + type + "'" +
                         (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
}

std::vector<std::string> TypeTable::typeNames() const {
    std::vector<std::string> names;
    for (const auto& t : types_)
        names.push_back(t.first);
    std::sort(names.begin(), names.end());
    return names;
}

Dictionary TypeTable::check(const Dictionary& d, const CheckContext& context) const {
    const std::string expected = withArticle(family_ + " type, one of: " + joinWords(typeNames()));
    if (!d.has("type")) throw InputError(d.where(), "type", expected + " (required; not found in " + d.name() + ")");
    const Entry& typeEntry = d.entry("type");
    if (typeEntry.tokens.size() != 1 || typeEntry.tokens.front().kind != Token::Kind::word) {
        std::string got;
        for (const Token& t : typeEntry.tokens) {
            if (!got.empty()) got += ' ';
            got += t.str();
        }
        throw InputError(typeEntry.where, "type", expected, "'" + got + "'");
    }
    const Keys& keys = keysOf(typeEntry.tokens.front().text, typeEntry.where);

    // `type` is implied for every type: check the rest, then put `type` back in front.
    Dictionary body = d;
    body.remove("type");
    const Dictionary checked = keys.check(body, context);
    Dictionary out(d.name(), d.where());
    out.set(typeEntry);
    for (const std::string& key : checked.keys())
        out.set(checked.entry(key));
    return out;
}

std::string TypeTable::annotated() const {
    std::string out = "// " + family_ + ": " + doc_ + "\n";
    out += "// Chosen by `type`; one of: " + joinWords(typeNames()) + ". Each type's keys follow.\n";
    for (const std::string& type : typeNames()) {
        const Keys& keys = keysOf(type, {});
        // Keys::annotated opens with its "// name: doc" line; `type` goes right after it.
        std::string body = keys.annotated(4);
        const std::size_t header = body.find('\n') + 1;
        body.insert(header, "    type            " + type + ";\n");
        out += "\n" + type + "\n{\n" + body + "}\n";
    }
    return out;
}

} // namespace conflux
