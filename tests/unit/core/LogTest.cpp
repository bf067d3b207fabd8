// SPDX-License-Identifier: GPL-3.0-or-later
// Log and Error: the formats that scripts and users read.
#include "TestSupport.hpp"

#include "core/Log.hpp"

using namespace conflux;
using conflux::test::contains;

TEST(Log, PrintsInfoToStdoutUnlessQuiet) {
    Log::setQuiet(false);
    testing::internal::CaptureStdout();
    Log::info("1234 points");
    Log::defaulted("system/pointCloudDict", "spacingRatio", "0.37");
    Log::setQuiet(true);
    Log::info("hidden");
    EXPECT_TRUE(Log::quiet());
    Log::setQuiet(false);
    EXPECT_EQ(testing::internal::GetCapturedStdout(),
              "1234 points\nsystem/pointCloudDict: spacingRatio not given, using the default 0.37\n");
}

TEST(Log, PrintsWarningsAndFatalErrorsToStderr) {
    Log::setQuiet(true); // never silences warnings or fatal errors
    testing::internal::CaptureStderr();
    Log::warning("3 isolated points");
    Log::fatal("it broke");
    Log::setQuiet(false);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "--> WARNING: 3 isolated points\n--> FATAL ERROR: it broke\n");
}

TEST(Error, FormatsInputErrorsWithFileLineAndKeyword) {
    const InputError e({"system/pointCloudDict", 12}, "spacingRatio", "a scalar in (0, 1]", "'abc'");
    EXPECT_STREQ(e.what(), "system/pointCloudDict:12: keyword 'spacingRatio': expected a scalar in (0, 1], got 'abc'");
    EXPECT_EQ(e.keyword(), "spacingRatio");
    EXPECT_EQ(e.where().line, 12);
    EXPECT_STREQ(InputError({"f", 0}, "k", "x").what(), "f: keyword 'k': expected x");
    EXPECT_STREQ(InputError::syntax({"f", 3}, "unexpected '}'").what(), "f:3: unexpected '}'");
    EXPECT_EQ((SourceLocation{"f", 0}).str(), "f");
}
