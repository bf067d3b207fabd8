// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/Expression.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <sstream>

namespace conflux {

enum class Expression::Op : unsigned char {
    constant, variable, add, subtract, multiply, divide, power, negate,
    less, lessEqual, greater, greaterEqual, equal, notEqual,
    sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, exp, log, log10, sqrt, abs, floor, ceil, step,
    atan2, pow, min, max
};

namespace {

using Op = Expression::Op;
using Instruction = Expression::Instruction;

const std::map<std::string, Op>& unaryFunctions() {
    static const std::map<std::string, Op> table{
        {"sin", Op::sin},     {"cos", Op::cos},     {"tan", Op::tan},     {"asin", Op::asin},   {"acos", Op::acos},
        {"atan", Op::atan},   {"sinh", Op::sinh},   {"cosh", Op::cosh},   {"tanh", Op::tanh},   {"exp", Op::exp},
        {"log", Op::log},     {"log10", Op::log10}, {"sqrt", Op::sqrt},   {"abs", Op::abs},     {"floor", Op::floor},
        {"ceil", Op::ceil},   {"step", Op::step}};
    return table;
}

const std::map<std::string, Op>& binaryFunctions() {
    static const std::map<std::string, Op> table{{"atan2", Op::atan2}, {"pow", Op::pow}, {"min", Op::min}, {"max", Op::max}};
    return table;
}

std::string quoted(const std::string& text) {
    std::string q;
    q.reserve(text.size() + 2);
    q.push_back('\'');
    q.append(text);
    q.push_back('\'');
    return q;
}

// Recursive descent straight into postfix order: each rule emits its operands, then its operator.
class Parser {
public:
    Parser(const std::string& text, const std::vector<std::string>& variables, const SourceLocation& where,
           const std::string& keyword)
        : text_(text), variables_(variables), where_(where), keyword_(keyword) {}

    std::vector<Instruction> program() {
        comparison();
        skipSpace();
        if (pos_ < text_.size()) fail("an operator or the end of the expression");
        return std::move(out_);
    }

private:
    void comparison() {
        additive();
        skipSpace();
        static const std::pair<const char*, Op> operators[] = {{"<=", Op::lessEqual}, {">=", Op::greaterEqual},
                                                               {"==", Op::equal},     {"!=", Op::notEqual},
                                                               {"<", Op::less},       {">", Op::greater}};
        for (const auto& [symbol, op] : operators) {
            if (text_.compare(pos_, std::char_traits<char>::length(symbol), symbol) == 0) {
                pos_ += std::char_traits<char>::length(symbol);
                additive();
                emit(op);
                return;
            }
        }
    }

    void additive() {
        term();
        for (;;) {
            skipSpace();
            if (accept('+')) term(), emit(Op::add);
            else if (accept('-')) term(), emit(Op::subtract);
            else return;
        }
    }

    void term() {
        unary();
        for (;;) {
            skipSpace();
            if (accept('*')) unary(), emit(Op::multiply);
            else if (accept('/')) unary(), emit(Op::divide);
            else return;
        }
    }

    void unary() {
        skipSpace();
        if (accept('-')) {
            unary();
            emit(Op::negate);
        } else if (accept('+')) {
            unary();
        } else {
            power();
        }
    }

    void power() {
        primary();
        skipSpace();
        if (accept('^')) { // right associative: 2^3^2 = 2^9; the exponent may be signed (2^-1)
            unary();
            emit(Op::power);
        }
    }

    void primary() {
        skipSpace();
        if (pos_ >= text_.size()) fail("a number, a variable, a function or '('");
        const char c = text_[pos_];
        if (accept('(')) {
            comparison();
            expect(')');
            return;
        }
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
            const char* begin = text_.c_str() + pos_;
            char* end = nullptr;
            const double value = std::strtod(begin, &end);
            if (end == begin) fail("a number");
            pos_ += static_cast<std::size_t>(end - begin);
            out_.push_back({Op::constant, value, 0});
            return;
        }
        if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
            const std::size_t start = pos_;
            while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
            const std::string name = text_.substr(start, pos_ - start);
            skipSpace();
            if (pos_ < text_.size() && text_[pos_] == '(') {
                function(name, start);
                return;
            }
            const auto v = std::find(variables_.begin(), variables_.end(), name);
            if (v != variables_.end()) {
                out_.push_back({Op::variable, 0, static_cast<std::size_t>(v - variables_.begin())});
            } else if (name == "pi") {
                out_.push_back({Op::constant, std::numbers::pi, 0});
            } else if (name == "e") {
                out_.push_back({Op::constant, std::numbers::e, 0});
            } else {
                pos_ = start;
                std::string known;
                for (const std::string& n : variables_) known += n + ", ";
                fail("a variable (" + known + "or the constants pi, e)", quoted(name));
            }
            return;
        }
        fail("a number, a variable, a function or '('");
    }

    void function(const std::string& name, std::size_t start) {
        const auto u = unaryFunctions().find(name);
        const auto b = binaryFunctions().find(name);
        if (u == unaryFunctions().end() && b == binaryFunctions().end()) {
            pos_ = start;
            fail("a function: sin cos tan asin acos atan sinh cosh tanh exp log log10 sqrt abs floor ceil step "
                 "(one argument) or atan2 pow min max (two)",
                 quoted(name));
        }
        expect('(');
        comparison();
        if (b != binaryFunctions().end()) {
            expect(',');
            comparison();
            expect(')');
            emit(b->second);
        } else {
            expect(')');
            emit(u->second);
        }
    }

    void emit(Op op) { out_.push_back({op, 0, 0}); }
    void skipSpace() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    bool accept(char c) {
        skipSpace();
        if (pos_ < text_.size() && text_[pos_] == c) {
            ++pos_;
            return true;
        }
        return false;
    }
    void expect(char c) {
        if (!accept(c)) fail(quoted(std::string(1, c)));
    }

    [[noreturn]] void fail(const std::string& expected, std::string got = "") const {
        if (got.empty()) got = pos_ < text_.size() ? quoted(text_.substr(pos_, 12)) : std::string("the end of the expression");
        std::ostringstream os;
        os << expected << " at column " << pos_ + 1 << " of the expression \"" << text_ << "\"";
        throw InputError(where_, keyword_, os.str(), got);
    }

    const std::string& text_;
    const std::vector<std::string>& variables_;
    const SourceLocation& where_;
    const std::string& keyword_;
    std::size_t pos_ = 0;
    std::vector<Instruction> out_;
};

double apply(Op op, double a) {
    switch (op) {
    case Op::negate: return -a;
    case Op::sin: return std::sin(a);
    case Op::cos: return std::cos(a);
    case Op::tan: return std::tan(a);
    case Op::asin: return std::asin(a);
    case Op::acos: return std::acos(a);
    case Op::atan: return std::atan(a);
    case Op::sinh: return std::sinh(a);
    case Op::cosh: return std::cosh(a);
    case Op::tanh: return std::tanh(a);
    case Op::exp: return std::exp(a);
    case Op::log: return std::log(a);
    case Op::log10: return std::log10(a);
    case Op::sqrt: return std::sqrt(a);
    case Op::abs: return std::abs(a);
    case Op::floor: return std::floor(a);
    case Op::ceil: return std::ceil(a);
    case Op::step: return a >= 0 ? 1.0 : 0.0;
    default: return a;
    }
}

double apply(Op op, double a, double b) {
    switch (op) {
    case Op::add: return a + b;
    case Op::subtract: return a - b;
    case Op::multiply: return a * b;
    case Op::divide: return a / b;
    case Op::power:
    case Op::pow: return std::pow(a, b);
    case Op::less: return a < b;
    case Op::lessEqual: return a <= b;
    case Op::greater: return a > b;
    case Op::greaterEqual: return a >= b;
    case Op::equal: return a == b;
    case Op::notEqual: return a != b;
    case Op::atan2: return std::atan2(a, b);
    case Op::min: return std::min(a, b);
    case Op::max: return std::max(a, b);
    default: return a;
    }
}

bool isBinary(Op op) {
    switch (op) {
    case Op::add: case Op::subtract: case Op::multiply: case Op::divide: case Op::power: case Op::pow:
    case Op::less: case Op::lessEqual: case Op::greater: case Op::greaterEqual: case Op::equal: case Op::notEqual:
    case Op::atan2: case Op::min: case Op::max:
        return true;
    default:
        return false;
    }
}

} // namespace

Expression Expression::parse(const std::string& text, const std::vector<std::string>& variables,
                             const SourceLocation& where, const std::string& keyword) {
    Expression e;
    e.text_ = text;
    e.program_ = Parser(text, variables, where, keyword).program();
    return e;
}

Expression Expression::constant(double value) {
    Expression e;
    std::ostringstream os;
    os.precision(17);
    os << value;
    e.text_ = os.str();
    e.program_.push_back({Op::constant, value, 0});
    return e;
}

bool Expression::isConstant() const {
    return std::none_of(program_.begin(), program_.end(), [](const Instruction& i) { return i.op == Op::variable; });
}

double Expression::operator()(std::span<const double> values) const {
    // The stack never exceeds the program's length; small programs stay on the machine stack.
    double small[32] = {};
    std::vector<double> large;
    double* stack = small;
    if (program_.size() > 32) {
        large.resize(program_.size());
        stack = large.data();
    }
    std::size_t top = 0;
    for (const Instruction& in : program_) {
        if (in.op == Op::constant) {
            stack[top++] = in.value;
        } else if (in.op == Op::variable) {
            stack[top++] = values[in.slot];
        } else if (isBinary(in.op)) {
            --top;
            stack[top - 1] = apply(in.op, stack[top - 1], stack[top]);
        } else {
            stack[top - 1] = apply(in.op, stack[top - 1]);
        }
    }
    return stack[0];
}

} // namespace conflux
