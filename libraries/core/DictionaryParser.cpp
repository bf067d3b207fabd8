// SPDX-License-Identifier: GPL-3.0-or-later
// DictionaryParser: the OpenFOAM-syntax subset of Dictionary.hpp, read into a Dictionary.
//
// Two stages: a lexer turns one file's text into lexemes with line numbers (comments dropped), and a
// recursive-descent parser builds the entries, expanding `$name` against the dictionaries being built
// (this scope, then the enclosing ones) and reading `#include` files into the current scope.
//
// Text that is not a dictionary's: a UTF-8 byte-order mark at the start of a file (what some Windows editors
// write) is skipped silently, as most tools do, since it carries nothing; a NUL byte anywhere is an error
// naming the file and its line (a binary or damaged file: read on, it became garbage keywords). A key written
// twice in one dictionary of one file is a warning naming the file, both lines and the key, and the last
// entry is used (as in OpenFOAM; scripts and tests override a key by appending it). Overriding a key that
// came from a `$name` merge or from an `#include`d file is the usual idiom and says nothing.
#include "core/Dictionary.hpp"

#include "core/Keys.hpp"
#include "core/Log.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

namespace conflux {

namespace detail {
Dictionary rescoped(const Dictionary& d, const std::string& name); // Dictionary.cpp
}

namespace fs = std::filesystem;

namespace {

struct Lexeme {
    enum class Type {
        word,
        string,
        number,
        openBrace,
        closeBrace,
        openParen,
        closeParen,
        semicolon,
        directive,
        variable,
        end
    };
    Type type = Type::end;
    std::string text; ///< word, string contents, number as written, directive or variable name
    double number = 0;
    int line = 0;
};

// A number as OpenFOAM writes one: 1, -2.5, 1e-5, .5, +3. (Not inf, nan or hex: those are words.)
bool isNumber(const std::string& s) {
    std::size_t i = 0;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])))
        ++i, ++digits;
    if (i < s.size() && s[i] == '.') {
        ++i;
        while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])))
            ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        std::size_t expDigits = 0;
        while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])))
            ++i, ++expDigits;
        if (expDigits == 0) return false;
    }
    return i == s.size();
}

bool isDelimiter(char c) {
    return std::isspace(static_cast<unsigned char>(c)) || c == '{' || c == '}' || c == '(' || c == ')' || c == ';' ||
           c == '"' || c == '$';
}

class Lexer {
public:
    Lexer(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {}

    std::vector<Lexeme> run() {
        if (text_.starts_with("\xEF\xBB\xBF")) pos_ = 3; // a UTF-8 byte-order mark: nothing to read
        if (const std::size_t nul = text_.find('\0'); nul != std::string::npos) {
            const auto line = 1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
            throw InputError::syntax(here(static_cast<int>(line)),
                                     "a NUL byte (character 0): a dictionary is text (a binary or damaged file?)");
        }
        std::vector<Lexeme> out;
        for (;;) {
            skipSpaceAndComments();
            if (pos_ >= text_.size()) break;
            out.push_back(next());
        }
        Lexeme end;
        end.line = line_;
        out.push_back(end);
        return out;
    }

private:
    SourceLocation here(int line) const { return {file_, line}; }

    void skipSpaceAndComments() {
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == '\n') {
                ++line_;
                ++pos_;
            } else if (std::isspace(static_cast<unsigned char>(c))) {
                ++pos_;
            } else if (text_.compare(pos_, 2, "//") == 0) {
                while (pos_ < text_.size() && text_[pos_] != '\n')
                    ++pos_;
            } else if (text_.compare(pos_, 2, "/*") == 0) {
                const int start = line_;
                const std::size_t close = text_.find("*/", pos_ + 2);
                if (close == std::string::npos)
                    throw InputError::syntax(here(start), "unterminated comment: '/*' is never closed by '*/'");
                for (std::size_t i = pos_; i < close; ++i)
                    line_ += text_[i] == '\n';
                pos_ = close + 2;
            } else {
                break;
            }
        }
    }

    // A run of word characters, stopping before a delimiter or a comment.
    std::string wordAt() {
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !isDelimiter(text_[pos_]) && text_.compare(pos_, 2, "//") != 0 &&
               text_.compare(pos_, 2, "/*") != 0)
            ++pos_;
        return text_.substr(start, pos_ - start);
    }

    Lexeme next() {
        Lexeme l;
        l.line = line_;
        const char c = text_[pos_];
        using T = Lexeme::Type;
        switch (c) {
        case '{':
            l.type = T::openBrace;
            ++pos_;
            return l;
        case '}':
            l.type = T::closeBrace;
            ++pos_;
            return l;
        case '(':
            l.type = T::openParen;
            ++pos_;
            return l;
        case ')':
            l.type = T::closeParen;
            ++pos_;
            return l;
        case ';':
            l.type = T::semicolon;
            ++pos_;
            return l;
        case '"':
            l.type = T::string;
            l.text = stringAt();
            return l;
        case '$':
            l.type = T::variable;
            l.text = variableAt();
            return l;
        default:
            break;
        }
        l.text = wordAt();
        if (c == '#') {
            l.type = T::directive;
        } else if (isNumber(l.text)) {
            l.type = T::number;
            const std::string digits = l.text.starts_with('+') ? l.text.substr(1) : l.text;
            auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), l.number);
            if (ec != std::errc() || end != digits.data() + digits.size())
                throw InputError::syntax(here(l.line), "number '" + l.text + "' is out of range");
        } else {
            l.type = T::word;
        }
        return l;
    }

    // A quoted string; \" and \\ are escapes, any other backslash is kept as written.
    std::string stringAt() {
        const int start = line_;
        std::string out;
        ++pos_;
        while (pos_ < text_.size() && text_[pos_] != '"') {
            char c = text_[pos_++];
            if (c == '\\' && pos_ < text_.size() && (text_[pos_] == '"' || text_[pos_] == '\\')) c = text_[pos_++];
            if (c == '\n') ++line_;
            out += c;
        }
        if (pos_ >= text_.size()) throw InputError::syntax(here(start), "unterminated string: '\"' is never closed");
        ++pos_;
        return out;
    }

    // `$name`, `$sub/name`, `$sub.name` or `${name}`.
    std::string variableAt() {
        const int start = line_;
        ++pos_;
        std::string name;
        if (pos_ < text_.size() && text_[pos_] == '{') {
            const std::size_t close = text_.find('}', pos_);
            if (close == std::string::npos) throw InputError::syntax(here(start), "unterminated '${': '}' is missing");
            name = text_.substr(pos_ + 1, close - pos_ - 1);
            pos_ = close + 1;
        } else {
            name = wordAt();
        }
        if (name.empty()) throw InputError::syntax(here(start), "'$' must be followed by a keyword name");
        return name;
    }

    std::string text_;
    std::string file_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

std::string describe(const Lexeme& l) {
    using T = Lexeme::Type;
    switch (l.type) {
    case T::word:
    case T::number:
        return "'" + l.text + "'";
    case T::string:
        return "\"" + l.text + "\"";
    case T::openBrace:
        return "'{'";
    case T::closeBrace:
        return "'}'";
    case T::openParen:
        return "'('";
    case T::closeParen:
        return "')'";
    case T::semicolon:
        return "';'";
    case T::directive:
        return "'" + l.text + "'";
    case T::variable:
        return "'$" + l.text + "'";
    case T::end:
        return "end of file";
    }
    return "?";
}

// "'}' at line 9", or "end of file".
std::string describeAt(const Lexeme& l) {
    return l.type == Lexeme::Type::end ? describe(l) : describe(l) + " at line " + std::to_string(l.line);
}

std::string readText(const fs::path& file, const SourceLocation& where, const std::string& what) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InputError::syntax(where, what);
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in.good() && !in.eof()) throw InputError::syntax(where, what);
    return text.str();
}

} // namespace

class DictionaryParser {
public:
    /// Parse `text` as the file `file` (its directory anchors relative #include paths).
    static Dictionary parse(const std::string& text, const std::string& file, const fs::path& canonical) {
        DictionaryParser p;
        if (!canonical.empty()) p.chain_.push_back({canonical, file});
        Dictionary top(file, SourceLocation{file, 0});
        Source src{file, Lexer(text, file).run()};
        p.scopes_.push_back(&top);
        p.written_.emplace_back();
        p.parseEntries(src, top, nullptr, "");
        return detail::rescoped(top, file);
    }

private:
    struct Source {
        std::string file;
        std::vector<Lexeme> lexemes;
        std::size_t pos = 0;
        const Lexeme& peek() const { return lexemes[pos]; }
        const Lexeme& take() { return pos + 1 < lexemes.size() ? lexemes[pos++] : lexemes.back(); }
        SourceLocation at(const Lexeme& l) const { return {file, l.line}; }
    };
    struct Included {
        fs::path canonical;
        std::string display;
    };

    static Token tokenOf(const Source& src, const Lexeme& l) {
        Token t;
        t.kind = l.type == Lexeme::Type::number   ? Token::Kind::number
                 : l.type == Lexeme::Type::string ? Token::Kind::string
                                                  : Token::Kind::word;
        t.text = l.text;
        t.number = l.number;
        t.where = src.at(l);
        return t;
    }

    static bool isValue(const Lexeme& l) {
        return l.type == Lexeme::Type::word || l.type == Lexeme::Type::string || l.type == Lexeme::Type::number;
    }

    // Entries up to the `}` closing `opener` (or the end of the source when opener is null).
    void parseEntries(Source& src, Dictionary& d, const Lexeme* opener, const std::string& openerKey) {
        using T = Lexeme::Type;
        for (;;) {
            const Lexeme& l = src.take();
            switch (l.type) {
            case T::end:
                if (opener)
                    throw InputError(src.at(*opener), openerKey, "'}' to close the dictionary opened here",
                                     "end of file");
                return;
            case T::closeBrace:
                if (opener) return;
                throw InputError::syntax(src.at(l), "unexpected '}' (no dictionary is open)");
            case T::semicolon:
                break; // a stray ';' (e.g. after `}`) is harmless
            case T::directive:
                directive(src, d, l);
                break;
            case T::variable:
                merge(src, d, l);
                break;
            case T::openParen:
                throw InputError::syntax(src.at(l), "expected a keyword, got '('");
            case T::closeParen:
                throw InputError::syntax(src.at(l), "unexpected ')' (no list is open)");
            case T::openBrace:
                throw InputError::syntax(src.at(l), "expected a keyword before '{'");
            case T::word:
                // The optional header at the top of a file (the main one or an included one) is
                // metadata: read for its syntax, never stored among the keys.
                if (!opener && l.text == "FoamFile" && src.peek().type == T::openBrace) {
                    subDict(src, d.name() + "/FoamFile", l.text);
                    break;
                }
                parseEntry(src, d, l);
                break;
            case T::string:
            case T::number:
                parseEntry(src, d, l);
                break;
            }
        }
    }

    // `key { ... }` or `key token... ;`
    void parseEntry(Source& src, Dictionary& d, const Lexeme& keyLexeme) {
        using T = Lexeme::Type;
        const std::string& key = keyLexeme.text;
        Entry e{key, {}, src.at(keyLexeme)};
        if (src.peek().type == T::openBrace) {
            e.tokens.push_back(subDict(src, d.name() + "/" + key, key));
            store(d, std::move(e));
            return;
        }
        for (;;) {
            const Lexeme& l = src.take();
            if (l.type == T::semicolon) break;
            if (isValue(l)) {
                e.tokens.push_back(tokenOf(src, l));
            } else if (l.type == T::openParen) {
                e.tokens.push_back(list(src, l, key, d.name() + "/" + key));
            } else if (l.type == T::variable) {
                for (Token& t : expand(src, l, key))
                    e.tokens.push_back(std::move(t));
            } else if (l.type == T::closeParen) {
                throw InputError(src.at(l), key, "';' at the end of the entry", "unexpected ')' (no list is open)");
            } else {
                // `a 1` followed by `}`, another `{`, a directive or the end: the ';' of this entry is missing.
                throw InputError(e.where, key, "';' at the end of the entry", describeAt(l));
            }
        }
        store(d, std::move(e));
    }

    // d.set(e), with the warning for a key written twice in d in one file (see the top of this file).
    void store(Dictionary& d, Entry e) {
        auto& written = written_.back();
        const auto [earlier, first] = written.try_emplace(e.key, e.where);
        if (!first) {
            if (earlier->second.file == e.where.file)
                Log::warning(e.where.str() + ": keyword '" + e.key + "' is given twice in " + d.name() +
                             " (lines " + std::to_string(earlier->second.line) + " and " +
                             std::to_string(e.where.line) + "): the last one, line " + std::to_string(e.where.line) +
                             ", is used");
            earlier->second = e.where;
        }
        d.set(std::move(e));
    }

    // A `{ ... }` starting at the next lexeme, read as a dictionary token in the current scope.
    Token subDict(Source& src, const std::string& name, const std::string& key) {
        const Lexeme& open = src.take();
        const Nesting nesting(*this, src, open, key);
        Dictionary sub(name, src.at(open));
        scopes_.push_back(&sub);
        written_.emplace_back();
        parseEntries(src, sub, &open, key);
        written_.pop_back();
        scopes_.pop_back();
        Token t;
        t.kind = Token::Kind::dictionary;
        t.where = src.at(open);
        t.dictionary = std::make_shared<Dictionary>(std::move(sub));
        return t;
    }

    // `( item ... )` after `open`: numbers, words, strings, lists, dictionaries and `$name` expansions.
    Token list(Source& src, const Lexeme& open, const std::string& key, const std::string& name) {
        using T = Lexeme::Type;
        const Nesting nesting(*this, src, open, key);
        Token t;
        t.kind = Token::Kind::list;
        t.where = src.at(open);
        for (;;) {
            const Lexeme& l = src.peek();
            const std::string itemName = name + "[" + std::to_string(t.items.size()) + "]";
            if (l.type == T::closeParen) {
                src.take();
                return t;
            }
            if (isValue(l)) {
                t.items.push_back(tokenOf(src, src.take()));
            } else if (l.type == T::openParen) {
                const Lexeme& inner = src.take();
                t.items.push_back(list(src, inner, key, itemName));
            } else if (l.type == T::openBrace) {
                t.items.push_back(subDict(src, itemName, key));
            } else if (l.type == T::variable) {
                for (Token& item : expand(src, src.take(), key))
                    t.items.push_back(std::move(item));
            } else {
                throw InputError(src.at(open), key, "')' to close the list opened here", describeAt(l));
            }
        }
    }

    // The entry `name` refers to: a key defined earlier in this scope or an enclosing one, or a
    // scoped `sub/name` / `sub.name` (the first part looked up the same way, the rest inside it).
    const Entry* lookup(const std::string& name) const {
        for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s)
            if ((*s)->has(name)) return &(*s)->entry(name);
        std::vector<std::string> parts;
        std::size_t start = 0;
        for (std::size_t i = 0; i <= name.size(); ++i) {
            if (i == name.size() || name[i] == '/' || name[i] == '.') {
                parts.push_back(name.substr(start, i - start));
                start = i + 1;
            }
        }
        if (parts.size() < 2) return nullptr;
        for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s) {
            if (!(*s)->has(parts.front())) continue;
            const Dictionary* d = *s;
            for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
                if (!d->isDict(parts[i])) return nullptr;
                d = &d->subDict(parts[i]);
            }
            return d->has(parts.back()) ? &d->entry(parts.back()) : nullptr;
        }
        return nullptr;
    }

    std::vector<Token> expand(const Source& src, const Lexeme& variable, const std::string& key) {
        const Entry* e = lookup(variable.text);
        if (!e) {
            std::vector<std::string> known;
            for (const Dictionary* s : scopes_)
                for (const std::string& k : s->keys())
                    known.push_back(k);
            std::string got = "undefined '$" + variable.text + "'";
            const std::string suggestion = nearest(variable.text, known);
            if (!suggestion.empty()) got += "; did you mean '$" + suggestion + "'?";
            throw InputError(
                src.at(variable), key.empty() ? "$" + variable.text : key,
                "'$" + variable.text + "' to name a keyword defined earlier in this or an enclosing dictionary", got);
        }
        return e->tokens;
    }

    // `$name` in place of an entry: the entries of the dictionary `name` are merged into d.
    void merge(Source& src, Dictionary& d, const Lexeme& variable) {
        const std::vector<Token> tokens = expand(src, variable, "");
        if (tokens.size() != 1 || tokens.front().kind != Token::Kind::dictionary) {
            std::string got;
            for (const Token& t : tokens) {
                if (!got.empty()) got += ' ';
                got += t.str();
            }
            throw InputError(src.at(variable), "$" + variable.text, "a dictionary to merge into " + d.name(),
                             "'" + got + "'");
        }
        const Dictionary& from = *tokens.front().dictionary;
        for (const std::string& k : from.keys())
            d.set(from.entry(k));
    }

    void directive(Source& src, Dictionary& d, const Lexeme& l) {
        if (l.text != "#include")
            throw InputError::syntax(src.at(l), "unknown directive '" + l.text + "' (only #include is supported)");
        const Lexeme& name = src.take();
        if (name.type != Lexeme::Type::string && name.type != Lexeme::Type::word)
            throw InputError::syntax(src.at(l), "#include: expected a file name in quotes, got " + describeAt(name));
        include(src, d, l, name.text);
    }

    void include(Source& src, Dictionary& d, const Lexeme& at, const std::string& name) {
        fs::path target = name;
        if (target.is_relative()) target = fs::path(src.file).parent_path() / target;
        const std::string display = target.lexically_normal().string();
        std::error_code ec;
        if (!fs::is_regular_file(target, ec))
            throw InputError::syntax(src.at(at), "#include \"" + name + "\": cannot open the file '" + display + "'");
        const fs::path canonical = fs::weakly_canonical(target, ec);
        for (const Included& open : chain_) {
            if (open.canonical != canonical) continue;
            std::string chain;
            for (const Included& c : chain_)
                chain += c.display + " -> ";
            throw InputError::syntax(src.at(at), "recursive #include \"" + name + "\": " + chain + display);
        }
        Source inner{display, Lexer(readText(target, src.at(at),
                                             "#include \"" + name + "\": cannot read the file '" + display + "'"),
                                    display)
                                  .run()};
        chain_.push_back({canonical, display});
        parseEntries(inner, d, nullptr, "");
        chain_.pop_back();
    }

    std::vector<Included> chain_;     ///< files being read, outermost first (recursive #include check)
    std::vector<Dictionary*> scopes_; ///< dictionaries being built, outermost first ($name look-up)
    /// Per scope, where each key was last written as an entry (not merged by `$name`): duplicate warnings.
    std::vector<std::map<std::string, SourceLocation>> written_;

    // Dictionaries and lists are read recursively: a file nesting them thousands deep (a 40 KB file of
    // `a { a { ...`) overflowed the stack. No case needs more than a handful of levels.
    static constexpr int maxNesting = 100;
    int depth_ = 0;
    struct Nesting {
        Nesting(DictionaryParser& p, const Source& src, const Lexeme& open, const std::string& key) : parser(p) {
            if (parser.depth_ >= maxNesting)
                throw InputError(src.at(open), key.empty() ? std::string("nesting") : key,
                                 "dictionaries and lists nested at most " + std::to_string(maxNesting) + " levels deep",
                                 "a deeper one");
            ++parser.depth_;
        }
        ~Nesting() { --parser.depth_; }
        Nesting(const Nesting&) = delete;
        Nesting& operator=(const Nesting&) = delete;
        DictionaryParser& parser;
    };
};

Dictionary Dictionary::readFile(const fs::path& file) {
    const std::string display = file.lexically_normal().string();
    const std::string text =
        readText(file, SourceLocation{display, 0}, "cannot open the dictionary file (missing or unreadable)");
    std::error_code ec;
    return DictionaryParser::parse(text, display, fs::weakly_canonical(file, ec));
}

Dictionary Dictionary::readString(const std::string& text, const std::string& name) {
    return DictionaryParser::parse(text, name, {});
}

} // namespace conflux
