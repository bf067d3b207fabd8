// SPDX-License-Identifier: GPL-3.0-or-later
// Expression: a scalar formula of named variables, read from a dictionary string ("0.5*y", "sin(pi*x)").
//
// Usage:
//     Expression e = Expression::parse("1 - (y/0.2)^2", {"x", "y"}, where, "velocity");
//     double u = e({0.3, 0.1});                  // the variables' values in the order given to parse
//
// Grammar: numbers (1, 2.5, 1e-3), the variables, the constants pi and e, + - * / and ^ (power, right
// associative, above unary minus as in -x^2 = -(x^2)), parentheses, comparisons < <= > >= == != (1 or 0),
// and the functions sin cos tan asin acos atan sinh cosh tanh exp log log10 sqrt abs floor ceil (one
// argument), atan2 pow min max (two), step(x) (1 for x >= 0, else 0).
//
// Notes: parse() throws InputError at `where` naming the keyword, the column and what was expected (an
// unknown name lists the variables). Evaluation is a walk over a compiled postfix program; NaN and inf
// are returned as computed (the caller decides whether they are allowed).
#pragma once

#include "core/Error.hpp"

#include <span>
#include <string>
#include <vector>

namespace conflux {

class Expression {
public:
    /// Compile `text` over `variables`. InputError at `where` (keyword `keyword`) on any syntax error.
    static Expression parse(const std::string& text, const std::vector<std::string>& variables,
                            const SourceLocation& where, const std::string& keyword);
    /// A constant (what a plain number in a dictionary becomes).
    static Expression constant(double value);

    /// The value for these variable values (one per variable, in parse order).
    double operator()(std::span<const double> values) const;
    /// Whether the expression uses no variable.
    bool isConstant() const;
    /// The expression as written (or the constant's digits).
    const std::string& text() const { return text_; }

    enum class Op : unsigned char;
    struct Instruction {
        Op op;
        double value = 0;     // constants
        std::size_t slot = 0; // variables
    };

private:
    std::string text_;
    std::vector<Instruction> program_;
};

} // namespace conflux
