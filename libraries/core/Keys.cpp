// SPDX-License-Identifier: GPL-3.0-or-later
// Keys: declared keys, their check against a dictionary, and the annotated default (-printDict).
#include "core/Keys.hpp"

#include "core/Log.hpp"

#include <algorithm>
#include <cctype>
#include <exception>
#include <sstream>

namespace conflux {

namespace detail {
Dictionary rescoped(const Dictionary& d, const std::string& name); // Dictionary.cpp
}

namespace {

std::string number(double x) {
    std::ostringstream os;
    os.precision(12);
    os << x;
    return os.str();
}


std::string got(const Entry& e) {
    std::string out;
    for (const Token& t : e.tokens) {
        if (!out.empty()) out += ' ';
        out += t.str();
    }
    return "'" + out + "'";
}

std::string withArticle(const std::string& noun) {
    const bool vowel = !noun.empty() && std::string("aeiou").find(noun.front()) != std::string::npos;
    return (vowel ? "an " : "a ") + noun;
}

// `key            value;   // comment` — the value starts at column 16, the comment after at least
// two spaces (short values are padded to 8 so comments of simple keys line up).
std::string annotatedLine(const std::string& pad, const std::string& key, const std::string& value,
                          const std::string& comment) {
    std::string line = pad + key + std::string(key.size() < 16 ? 16 - key.size() : 1, ' ') + value;
    line += std::string(value.size() < 8 ? 8 - value.size() : 2, ' ');
    return line + "// " + comment + "\n";
}

// The defaults used while checking one dictionary and everything nested in it (sub-dictionaries,
// selected types). They are logged once the outermost check has passed: a dictionary that is rejected
// logs no defaults, so the fatal error is not buried under lines about keys that were never used.
class DefaultsLog {
public:
    DefaultsLog() { ++depth_; }
    ~DefaultsLog() {
        if (--depth_ > 0) return;
        if (std::uncaught_exceptions() == 0)
            for (const auto& [dictionary, key, value] : pending_)
                Log::defaulted(dictionary, key, value);
        pending_.clear();
    }
    DefaultsLog(const DefaultsLog&) = delete;
    DefaultsLog& operator=(const DefaultsLog&) = delete;

    void add(const std::string& dictionary, const std::string& key, const std::string& value) {
        pending_.push_back({dictionary, key, value});
    }

private:
    struct Pending {
        std::string dictionary, key, value;
    };
    static thread_local int depth_;
    static thread_local std::vector<Pending> pending_;
};
thread_local int DefaultsLog::depth_ = 0;
thread_local std::vector<DefaultsLog::Pending> DefaultsLog::pending_;

} // namespace

// ---------------------------------------------------------------------------------------------
// KeySpec

KeySpec::KeySpec(std::string name, ValueType type, std::string doc)
    : name_(std::move(name)), type_(type), doc_(std::move(doc)) {}

KeySpec& KeySpec::required() {
    required_ = true;
    default_.reset();
    return *this;
}

KeySpec& KeySpec::defaultValue(std::string text) {
    default_ = std::move(text);
    required_ = false;
    return *this;
}

KeySpec& KeySpec::optional() {
    required_ = false;
    default_.reset();
    return *this;
}

KeySpec& KeySpec::min(double value, bool inclusive) {
    min_ = value;
    minInclusive_ = inclusive;
    return *this;
}

KeySpec& KeySpec::max(double value, bool inclusive) {
    max_ = value;
    maxInclusive_ = inclusive;
    return *this;
}

KeySpec& KeySpec::positive() {
    return min(0, false);
}

KeySpec& KeySpec::oneOf(std::vector<std::string> words) {
    oneOf_ = std::move(words);
    return *this;
}

KeySpec& KeySpec::size(int n) {
    size_ = n;
    return *this;
}

KeySpec& KeySpec::dimensioned() {
    dimensioned_ = true;
    return *this;
}

KeySpec& KeySpec::keys(const Keys& sub) {
    ownedSub_ = std::make_shared<const Keys>(sub);
    sub_ = ownedSub_.get();
    return *this;
}

KeySpec& KeySpec::selectedFrom(const TypeTable& table) {
    table_ = &table;
    return *this;
}

std::string KeySpec::expected() const {
    std::string range;
    if (min_ && max_) {
        range = std::string(" in ") + (minInclusive_ ? "[" : "(") + number(*min_) + ", " + number(*max_) +
                (maxInclusive_ ? "]" : ")");
    } else if (min_) {
        range = (minInclusive_ ? " >= " : " > ") + number(*min_);
    } else if (max_) {
        range = (maxInclusive_ ? " <= " : " < ") + number(*max_);
    }
    const std::string choices = oneOf_.empty() ? "" : "one of: " + joinWords(oneOf_);
    const std::string components = size_ > 0      ? " of " + std::to_string(size_) + " components"
                                   : dimensioned_ ? " of 2 or 3 components (the space dimension)"
                                                  : "";
    std::string noun;
    switch (type_) {
    case ValueType::scalar:
        noun = "scalar" + range;
        break;
    case ValueType::integer:
        noun = "integer" + range;
        break;
    case ValueType::boolean:
        noun = "switch (yes/no/on/off/true/false)";
        break;
    case ValueType::word:
        noun = "word" + (choices.empty() ? "" : ", " + choices);
        break;
    case ValueType::string:
        noun = "string";
        break;
    case ValueType::vector:
        noun = "vector" + components + (range.empty() ? "" : ", each component" + range);
        break;
    case ValueType::scalarList:
        noun = "list of scalars" + (range.empty() ? "" : ", each" + range);
        break;
    case ValueType::wordList:
        noun = "list of words" + (choices.empty() ? "" : ", each " + choices);
        break;
    case ValueType::vectorList:
        noun = "list of vectors" + components;
        break;
    case ValueType::dictionary:
        noun = table_ ? table_->family() + " sub-dictionary { type ...; }" : "sub-dictionary { ... }";
        break;
    case ValueType::dictionaryList:
        noun = table_ ? "list of " + table_->family() + " sub-dictionaries ( { type ...; } ... )"
                      : "list of sub-dictionaries ( { ... } ... )";
        break;
    }
    return withArticle(noun);
}

// ---------------------------------------------------------------------------------------------
// Keys: declaration

Keys::Keys(std::string name, std::string doc) : name_(std::move(name)), doc_(std::move(doc)) {}

KeySpec& Keys::add(const std::string& name, ValueType type, const std::string& doc) {
    CONFLUX_ASSERT(!find(name) && "a key is declared twice");
    specs_.emplace_back(name, type, doc);
    return specs_.back();
}

KeySpec& Keys::scalar(const std::string& name, const std::string& doc) {
    return add(name, ValueType::scalar, doc);
}
KeySpec& Keys::integer(const std::string& name, const std::string& doc) {
    return add(name, ValueType::integer, doc);
}
KeySpec& Keys::boolean(const std::string& name, const std::string& doc) {
    return add(name, ValueType::boolean, doc);
}
KeySpec& Keys::word(const std::string& name, const std::string& doc) {
    return add(name, ValueType::word, doc);
}
KeySpec& Keys::string(const std::string& name, const std::string& doc) {
    return add(name, ValueType::string, doc);
}
KeySpec& Keys::vector(const std::string& name, const std::string& doc) {
    return add(name, ValueType::vector, doc);
}
KeySpec& Keys::scalarList(const std::string& name, const std::string& doc) {
    return add(name, ValueType::scalarList, doc);
}
KeySpec& Keys::wordList(const std::string& name, const std::string& doc) {
    return add(name, ValueType::wordList, doc);
}
KeySpec& Keys::vectorList(const std::string& name, const std::string& doc) {
    return add(name, ValueType::vectorList, doc);
}

KeySpec& Keys::dict(const std::string& name, const std::string& doc, const Keys& sub) {
    return add(name, ValueType::dictionary, doc).keys(sub);
}
KeySpec& Keys::anyDict(const std::string& name, const std::string& doc) {
    return add(name, ValueType::dictionary, doc);
}
KeySpec& Keys::dictList(const std::string& name, const std::string& doc, const Keys& sub) {
    return add(name, ValueType::dictionaryList, doc).keys(sub);
}
KeySpec& Keys::selected(const std::string& name, const std::string& doc, const TypeTable& table) {
    return add(name, ValueType::dictionary, doc).selectedFrom(table);
}
KeySpec& Keys::selectedList(const std::string& name, const std::string& doc, const TypeTable& table) {
    return add(name, ValueType::dictionaryList, doc).selectedFrom(table);
}

const KeySpec* Keys::find(const std::string& key) const {
    auto it = std::find_if(specs_.begin(), specs_.end(), [&](const KeySpec& s) { return s.name() == key; });
    return it == specs_.end() ? nullptr : &*it;
}

// ---------------------------------------------------------------------------------------------
// Keys: checking

Dictionary Keys::check(const Dictionary& d, const CheckContext& context) const {
    DefaultsLog defaults;
    std::vector<std::string> declared;
    for (const KeySpec& s : specs_)
        declared.push_back(s.name_);

    for (const std::string& key : d.keys()) {
        if (find(key)) continue;
        const std::string suggestion = nearest(key, declared);
        const std::string hint =
            suggestion.empty() ? "; valid keywords are: " + joinWords(declared) : "; did you mean '" + suggestion + "'?";
        throw InputError(d.whereOf(key), key, "a keyword of " + d.name(), "unknown keyword '" + key + "'" + hint);
    }

    // The typed look-ups of Dictionary know the syntax; this re-throws their errors with the key's
    // full expectation ("an integer in [2, 3]" rather than "an integer").
    auto typed = [](const KeySpec& s, const Entry& e, const std::string& expected, auto&& lookUp) {
        try {
            return lookUp();
        } catch (const InputError&) {
            throw InputError(e.where, s.name_, expected, got(e));
        }
    };
    auto inRange = [](const KeySpec& s, double x) {
        if (s.min_ && (s.minInclusive_ ? x < *s.min_ : x <= *s.min_)) return false;
        if (s.max_ && (s.maxInclusive_ ? x > *s.max_ : x >= *s.max_)) return false;
        return true;
    };
    auto checkWord = [](const KeySpec& s, const Entry& e, const std::string& word, const std::string& expected) {
        if (s.oneOf_.empty() || std::find(s.oneOf_.begin(), s.oneOf_.end(), word) != s.oneOf_.end()) return;
        const std::string suggestion = nearest(word, s.oneOf_);
        throw InputError(e.where, s.name_, expected,
                         "'" + word + "'" + (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
    };
    auto checkVector = [&](const KeySpec& s, const Entry& e, const Eigen::VectorXd& v, const std::string& expected) {
        if (s.dimensioned_ && context.dimension == 0 && v.size() != 2 && v.size() != 3)
            throw InputError(e.where, s.name_, expected, got(e));
        for (Eigen::Index i = 0; i < v.size(); ++i)
            if (!inRange(s, v[i])) throw InputError(e.where, s.name_, expected, got(e));
    };
    auto checkSub = [&](const KeySpec& s, const Dictionary& sub) {
        if (s.sub_) return s.sub_->check(sub, context);
        if (s.table_) return s.table_->check(sub, context);
        return sub;
    };

    Dictionary out = d;
    for (const KeySpec& s : specs_) {
        const std::string& key = s.name_;
        if (!d.has(key)) {
            if (s.default_) {
                // Parsed on its own, then re-scoped so that defaulted sub-dictionaries are named
                // (in messages and the log) as if they had been written here.
                const Dictionary parsed =
                    Dictionary::readString(key + " " + *s.default_ + "\n;", "default of " + name_ + "/" + key);
                out.set(key, detail::rescoped(parsed, d.name()).entry(key).tokens, d.where());
                defaults.add(d.name(), key, *s.default_);
            } else if (s.required_) {
                throw InputError(d.where(), key, s.expected() + " (required; not found in " + d.name() + ")");
            } else {
                continue; // optional: absent means not used
            }
        }

        const Entry e = out.entry(key);
        const int n = s.size_ > 0 ? s.size_ : s.dimensioned_ ? context.dimension : 0;
        std::string expected = s.expected();
        if (s.dimensioned_ && n > 0) {
            const std::string from = "of 2 or 3 components (the space dimension)";
            expected.replace(expected.find(from), from.size(),
                             "of " + std::to_string(n) + " components (the space dimension)");
        }

        switch (s.type_) {
        case ValueType::scalar: {
            const double x = typed(s, e, expected, [&] { return out.get<double>(key); });
            if (!inRange(s, x)) throw InputError(e.where, key, expected, got(e));
            break;
        }
        case ValueType::integer: {
            const long x = typed(s, e, expected, [&] { return out.get<long>(key); });
            if (!inRange(s, static_cast<double>(x))) throw InputError(e.where, key, expected, got(e));
            break;
        }
        case ValueType::boolean:
            typed(s, e, expected, [&] { return out.get<bool>(key); });
            break;
        case ValueType::word: {
            if (e.tokens.size() != 1 || e.tokens.front().kind != Token::Kind::word)
                throw InputError(e.where, key, expected, got(e));
            checkWord(s, e, e.tokens.front().text, expected);
            break;
        }
        case ValueType::string:
            typed(s, e, expected, [&] { return out.get<std::string>(key); });
            break;
        case ValueType::vector:
            checkVector(s, e, typed(s, e, expected, [&] { return out.getVector(key, n); }), expected);
            break;
        case ValueType::scalarList:
            for (double x : typed(s, e, expected, [&] { return out.get<std::vector<double>>(key); }))
                if (!inRange(s, x)) throw InputError(e.where, key, expected, got(e));
            break;
        case ValueType::wordList:
            for (const std::string& w : typed(s, e, expected, [&] { return out.get<std::vector<std::string>>(key); }))
                checkWord(s, e, w, expected);
            break;
        case ValueType::vectorList:
            for (const Eigen::VectorXd& v : typed(s, e, expected, [&] { return out.getVectorList(key, n); }))
                checkVector(s, e, v, expected);
            break;
        case ValueType::dictionary:
            if (!out.isDict(key)) throw InputError(e.where, key, expected, got(e));
            out.setDict(key, checkSub(s, out.subDict(key)));
            break;
        case ValueType::dictionaryList: {
            const auto dicts = typed(s, e, expected, [&] { return out.dictList(key); });
            Token list = e.tokens.front(); // dictList() has checked it is one list of dictionaries
            for (std::size_t i = 0; i < dicts.size(); ++i)
                list.items[i].dictionary = std::make_shared<Dictionary>(checkSub(s, *dicts[i]));
            out.set(key, {std::move(list)}, e.where);
            break;
        }
        }
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Keys: the annotated default dictionary

std::string Keys::annotated(int indent) const {
    const std::string pad(static_cast<std::size_t>(std::max(indent, 0)), ' ');
    std::string out = pad + "// " + name_ + ": " + doc_ + "\n";
    for (const KeySpec& s : specs_) {
        // The type without its article: "scalar in (0, 1]".
        const std::string expected = s.expected();
        const std::string noun = expected.substr(expected.find(' ') + 1);
        // "the doc (required; the type)": what the key means first, then what it takes.
        std::string hint;
        if (s.table_) {
            hint = ", one of: " + joinWords(s.table_->typeNames()) + "; run -printDict " + s.table_->family() +
                   " or -printDict TYPE for their keys";
        }
        const std::string status = s.required_ ? "required; " : s.default_ ? "default; " : "optional; ";
        const std::string comment = (s.doc_.empty() ? std::string() : s.doc_ + " ") + "(" + status + noun + hint + ")";

        const std::string choices = "<one of: " + joinWords(s.oneOf_) + ">";
        const std::string xyz = s.size_ == 1     ? "(<x>)"
                                : s.size_ == 2   ? "(<x> <y>)"
                                : s.size_ == 3   ? "(<x> <y> <z>)"
                                : s.dimensioned_ ? "(<x> <y> [<z>])"
                                                 : "(<x> <y> ...)";
        std::string placeholder;
        switch (s.type_) {
        case ValueType::scalar:
            placeholder = "<scalar>";
            break;
        case ValueType::integer:
            placeholder = "<integer>";
            break;
        case ValueType::boolean:
            placeholder = "<yes|no>";
            break;
        case ValueType::word:
            placeholder = s.oneOf_.empty() ? "<word>" : choices;
            break;
        case ValueType::string:
            placeholder = "\"<string>\"";
            break;
        case ValueType::vector:
            placeholder = xyz;
            break;
        case ValueType::scalarList:
            placeholder = "(<scalar> ...)";
            break;
        case ValueType::wordList:
            placeholder = s.oneOf_.empty() ? "(<word> ...)" : "(" + choices + " ...)";
            break;
        case ValueType::vectorList:
            placeholder = "(" + xyz + " ...)";
            break;
        case ValueType::dictionary:
            placeholder = s.table_ ? "{ type <one of: " + joinWords(s.table_->typeNames()) + ">; }" : "{ }";
            break;
        case ValueType::dictionaryList:
            placeholder = s.table_ ? "( { type <one of: " + joinWords(s.table_->typeNames()) + ">; } )" : "( )";
            break;
        }

        // Sub-dictionaries with fixed keys are written out in full, so their defaults show.
        if (s.sub_ && s.type_ == ValueType::dictionary) {
            out += pad + "// " + s.name_ + ": " + comment + "\n" + pad + s.name_ + "\n" + pad + "{\n" +
                   s.sub_->annotated(indent + 4) + pad + "}\n";
            continue;
        }
        if (s.sub_ && s.type_ == ValueType::dictionaryList) {
            out += pad + "// " + s.name_ + ": " + comment + "\n" + pad + s.name_ + "\n" + pad + "(\n" + pad +
                   "    {\n" + s.sub_->annotated(indent + 8) + pad + "    }\n" + pad + ");\n";
            continue;
        }
        const std::string value = s.default_ ? *s.default_ : placeholder;
        const bool braces = s.type_ == ValueType::dictionary; // `key { ... }` needs no ';'
        out += annotatedLine(pad, s.name_, braces ? value : value + ";", comment);
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Suggestions

// Optimal string alignment distance: insertions, deletions, substitutions and adjacent
// transpositions cost 1 ("spacingRatoi" is one edit from "spacingRatio").
std::size_t editDistance(const std::string& a, const std::string& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[n][m];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
    auto lower = [](std::string s) {
        for (char& c : s)
            c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return s;
    };
    // Close means a third of the word's letters or fewer are wrong (at least one); a difference of
    // case only always counts as close.
    const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
    std::string best;
    std::size_t bestDistance = limit + 1;
    for (const std::string& c : candidates) {
        if (c == word) continue;
        const std::size_t dist = lower(c) == lower(word) ? 0 : editDistance(word, c);
        if (dist < bestDistance) {
            best = c;
            bestDistance = dist;
        }
    }
    return best;
}

std::string joinWords(const std::vector<std::string>& list, const std::string& separator) {
    std::string out;
    for (const std::string& w : list) {
        if (!out.empty()) out += separator;
        out += w;
    }
    return out;
}

} // namespace conflux
