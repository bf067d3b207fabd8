// SPDX-License-Identifier: GPL-3.0-or-later
// ResultTable: the .dat format of DESIGN "Data on disk", the console table, column look-up; gnuplotQuoted.
#include "core/ResultTable.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace conflux;
using conflux::test::TempDir;

TEST(ResultTable, DatHasTheHeaderTheCommentsAndOneRowPerAdd) {
    ResultTable t({"time", "volume", "error"});
    t.comment("volume in m^2");
    t.addRow({0, 0.5, 0});
    t.addRow({0.25, 0.123456789012, std::nan("")});
    EXPECT_EQ(t.dat(), "# time volume error\n# volume in m^2\n0 0.5 0\n0.25 0.123456789 nan\n");
}

TEST(ResultTable, WriteIsAtomicAndLeavesNoTemporaryFile) {
    TempDir dir;
    ResultTable t({"time", "x"});
    t.addRow({1, 2});
    const auto file = dir.path() / "postProcessing" / "tool" / "x.dat";
    t.write(file);
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), "# time x\n1 2\n");
    std::size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(file.parent_path()))
        files += e.is_regular_file();
    EXPECT_EQ(files, 1u);
}

TEST(ResultTable, ConsoleTextAlignsColumnsRight) {
    ResultTable t({"time", "mass"});
    t.addRow({0.5, 1234.5});
    t.addRow({10, 2});
    EXPECT_EQ(t.text(), "time    mass\n 0.5  1234.5\n  10       2");
}

TEST(ResultTable, ColumnNumbersAreOneBasedAndRowsChecked) {
    ResultTable t({"time", "a", "b"});
    EXPECT_EQ(t.columnNumber("time"), 1u);
    EXPECT_EQ(t.columnNumber("b"), 3u);
    EXPECT_THROW(t.columnNumber("c"), std::invalid_argument);
    EXPECT_THROW(t.addRow({1, 2}), std::invalid_argument);
}

TEST(ResultTable, GnuplotQuotingDoublesSingleQuotes) {
    EXPECT_EQ(gnuplotQuoted("/tmp/it's.dat"), "'/tmp/it''s.dat'");
}
