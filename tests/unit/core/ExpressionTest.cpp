// SPDX-License-Identifier: GPL-3.0-or-later
// Expression: values against the same formulas in C++, precedence, and the messages of bad formulas.
#include "core/Expression.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace conflux::test {
namespace {

const SourceLocation here{"system/setFieldsDict", 7};

double eval(const std::string& text, double x = 0.3, double y = -0.7) {
    const double values[] = {x, y};
    return Expression::parse(text, {"x", "y"}, here, "velocity")(values);
}

TEST(Expression, ArithmeticFollowsTheUsualPrecedence) {
    EXPECT_EQ(eval("1 + 2*3"), 7);
    EXPECT_EQ(eval("(1 + 2)*3"), 9);
    EXPECT_EQ(eval("2^3^2"), 512);    // right associative
    EXPECT_EQ(eval("-2^2"), -4);      // the power binds tighter than the sign
    EXPECT_EQ(eval("2^-1"), 0.5);
    EXPECT_EQ(eval("8/4/2"), 1);      // left associative
    EXPECT_EQ(eval("1 - 2 - 3"), -4);
    EXPECT_EQ(eval("+x"), 0.3);
    EXPECT_EQ(eval("1e-3*2"), 0.002);
    EXPECT_EQ(eval(".5"), 0.5);
}

TEST(Expression, VariablesFunctionsAndConstantsGiveWhatCppGives) {
    const double x = 0.3, y = -0.7;
    EXPECT_DOUBLE_EQ(eval("2*(0.2 - y)"), 2 * (0.2 - y));
    EXPECT_DOUBLE_EQ(eval("sin(pi*x) * exp(y)"), std::sin(std::numbers::pi * x) * std::exp(y));
    EXPECT_DOUBLE_EQ(eval("sqrt(x^2 + y^2)"), std::sqrt(x * x + y * y));
    EXPECT_DOUBLE_EQ(eval("atan2(y, x)"), std::atan2(y, x));
    EXPECT_DOUBLE_EQ(eval("max(x, y) + min(x, y)"), x + y);
    EXPECT_DOUBLE_EQ(eval("pow(abs(y), 1.5)"), std::pow(0.7, 1.5));
    EXPECT_DOUBLE_EQ(eval("log(e) + log10(1000) + floor(2.5) + ceil(2.5)"), 1 + 3 + 2 + 3);
    EXPECT_DOUBLE_EQ(eval("tanh(x) + cosh(y) + sinh(x) + tan(y) + asin(x) + acos(x) + atan(y)"),
                     std::tanh(x) + std::cosh(y) + std::sinh(x) + std::tan(y) + std::asin(x) + std::acos(x) + std::atan(y));
}

TEST(Expression, ComparisonsAndStepGiveOneOrZero) {
    EXPECT_EQ(eval("x > 0.2"), 1);
    EXPECT_EQ(eval("x < 0.2"), 0);
    EXPECT_EQ(eval("x >= 0.3") + eval("x <= 0.3") + eval("x == 0.3") + eval("x != 0.3"), 3);
    EXPECT_EQ(eval("2*(y < 0) + 1"), 3);
    EXPECT_EQ(eval("step(x - 0.3)") + eval("step(y)"), 1);
}

TEST(Expression, ConstantsAreMarkedAndKeepTheirText) {
    EXPECT_TRUE(Expression::parse("2*pi", {"x"}, here, "u").isConstant());
    EXPECT_FALSE(Expression::parse("2*x", {"x"}, here, "u").isConstant());
    EXPECT_EQ(Expression::parse("2*x", {"x"}, here, "u").text(), "2*x");
    const Expression c = Expression::constant(0.1);
    EXPECT_EQ(c(std::span<const double>{}), 0.1);
    EXPECT_EQ(c.text(), "0.10000000000000001");
}

TEST(Expression, LongFormulasEvaluate) {
    std::string text = "x";
    for (int k = 0; k < 50; ++k) text = "(" + text + " + 1)";
    EXPECT_DOUBLE_EQ(eval(text), 50.3);
}

TEST(Expression, BadFormulasNameTheFileTheKeywordAndTheColumn) {
    std::string m = inputError([] { eval("2*z"); });
    EXPECT_TRUE(contains(m, "system/setFieldsDict:7")) << m;
    EXPECT_TRUE(contains(m, "keyword 'velocity'")) << m;
    EXPECT_TRUE(contains(m, "a variable (x, y, or the constants pi, e) at column 3")) << m;
    EXPECT_TRUE(contains(m, "got 'z'")) << m;
    m = inputError([] { eval("sinn(x)"); });
    EXPECT_TRUE(contains(m, "a function: sin cos")) << m;
    EXPECT_TRUE(contains(m, "got 'sinn'")) << m;
    m = inputError([] { eval("(1 + x"); });
    EXPECT_TRUE(contains(m, "')' at column 7")) << m;
    EXPECT_TRUE(contains(m, "got the end of the expression")) << m;
    m = inputError([] { eval("1 + "); });
    EXPECT_TRUE(contains(m, "a number, a variable, a function or '('")) << m;
    m = inputError([] { eval("x y"); });
    EXPECT_TRUE(contains(m, "an operator or the end of the expression at column 3")) << m;
    m = inputError([] { eval("atan2(x)"); });
    EXPECT_TRUE(contains(m, "',' at column 8")) << m;
    m = inputError([] { eval(""); });
    EXPECT_TRUE(contains(m, "at column 1")) << m;
    m = inputError([] { eval("2 # 3"); });
    EXPECT_TRUE(contains(m, "got '# 3'")) << m;
}

TEST(Expression, NotANumberIsReturnedForTheCallerToJudge) {
    EXPECT_TRUE(std::isnan(eval("sqrt(y)")));
    EXPECT_TRUE(std::isinf(eval("1/(x - x)")));
}

} // namespace
} // namespace conflux::test
