// SPDX-License-Identifier: GPL-3.0-or-later
// system/gfdmSchemes: the header's snippet, defaults, -printDict text and every bad-input path
// (issue: GFDM operators, item 2).
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "gfdm/StencilSettings.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

using namespace conflux;

namespace {

StencilSettings read(const std::string& text) {
    return readStencilSettings(Dictionary::readString(text, "system/gfdmSchemes"));
}

/// The InputError message of reading `text` ("" if it is accepted).
std::string errorOf(const std::string& text) {
    try {
        read(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

class GfdmSchemes : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

} // namespace

TEST_F(GfdmSchemes, ReadsTheUsageSnippetOfItsHeader) {
    const StencilSettings s =
        read("stencil { basis quadratic; weightCoeff 10; widenFactor 1.25; maxCondition 1e10; neumann embedded; }\n");
    EXPECT_EQ(s.weightCoeff, 10);
    EXPECT_EQ(s.widenFactor, 1.25);
    EXPECT_EQ(s.maxCondition, 1e10);
    EXPECT_EQ(s.neumann, NeumannTreatment::embedded);
}

TEST_F(GfdmSchemes, ReadsNonDefaultValues) {
    const StencilSettings s =
        read("stencil { weightCoeff 6.25; widenFactor 1.5; maxCondition 1e8; neumann rowReplacement; }\n");
    EXPECT_EQ(s.weightCoeff, 6.25);
    EXPECT_EQ(s.widenFactor, 1.5);
    EXPECT_EQ(s.maxCondition, 1e8);
    EXPECT_EQ(s.neumann, NeumannTreatment::rowReplacement);
}

TEST_F(GfdmSchemes, FillsEveryDefaultAndLogsIt) {
    ::testing::internal::CaptureStdout();
    Log::setQuiet(false);
    const StencilSettings s = read("");
    Log::setQuiet(true);
    const std::string log = ::testing::internal::GetCapturedStdout();
    const StencilSettings defaults;
    EXPECT_EQ(s.weightCoeff, defaults.weightCoeff);
    EXPECT_EQ(s.widenFactor, defaults.widenFactor);
    EXPECT_EQ(s.maxCondition, defaults.maxCondition);
    EXPECT_EQ(s.neumann, defaults.neumann);
    EXPECT_NE(log.find("weightCoeff"), std::string::npos) << log;
}

TEST_F(GfdmSchemes, PrintsAnAnnotatedDefaultDictionary) {
    const std::string text = gfdmSchemesKeys().annotated();
    for (const char* key :
         {"stencil", "basis", "weightCoeff", "widenFactor", "maxCondition", "neumann", "rowReplacement"})
        EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
}

TEST_F(GfdmSchemes, RejectsAnUnknownKeySuggestingTheNearest) {
    const std::string e = errorOf("stencil { weightCoef 10; }\n");
    EXPECT_NE(e.find("system/gfdmSchemes"), std::string::npos) << e;
    EXPECT_NE(e.find(":1"), std::string::npos) << e;
    EXPECT_NE(e.find("weightCoeff"), std::string::npos) << e;
    EXPECT_NE(errorOf("stencils { }\n").find("stencil"), std::string::npos);
}

TEST_F(GfdmSchemes, RejectsANonPositiveWeightCoefficient) {
    for (const char* value : {"0", "-1", "abc"}) {
        const std::string e = errorOf(std::string("stencil\n{\n    weightCoeff ") + value + ";\n}\n");
        EXPECT_NE(e.find("weightCoeff"), std::string::npos) << value;
        EXPECT_NE(e.find(":3"), std::string::npos) << e;
    }
}

TEST_F(GfdmSchemes, RejectsAnUnknownNeumannTreatmentListingTheValidOnes) {
    const std::string e = errorOf("stencil { neumann embeded; }\n");
    EXPECT_NE(e.find("neumann"), std::string::npos) << e;
    EXPECT_NE(e.find("embedded"), std::string::npos) << e;
    EXPECT_NE(errorOf("stencil { neumann dirichlet; }\n").find("rowReplacement"), std::string::npos);
}

TEST_F(GfdmSchemes, RejectsOtherValuesOutOfRange) {
    // Each names its keyword and the line of the value (system/gfdmSchemes:3, or :1 for the stencil itself).
    for (const auto& [text, keyword] : std::vector<std::pair<std::string, std::string>>{
             {"stencil\n{\n    basis cubic;\n}\n", "basis"},
             {"stencil\n{\n    widenFactor 1;\n}\n", "widenFactor"},
             {"stencil\n{\n    widenFactor 0.8;\n}\n", "widenFactor"},
             {"stencil\n{\n    maxCondition 1;\n}\n", "maxCondition"},
             {"stencil 10;\n", "stencil"},
         }) {
        try {
            read(text);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const InputError& e) {
            EXPECT_EQ(e.keyword(), keyword) << e.what();
            EXPECT_EQ(e.where().str(), keyword == "stencil" ? "system/gfdmSchemes:1" : "system/gfdmSchemes:3") << e.what();
            EXPECT_NE(std::string(e.what()).find(e.where().str()), std::string::npos) << e.what();
        }
    }
}
