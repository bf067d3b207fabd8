// SPDX-License-Identifier: GPL-3.0-or-later
#include "ParallelTestSupport.hpp"

#include "core/Error.hpp"
#include "parallel/CloudParts.hpp"

#include <gtest/gtest.h>

using namespace conflux;

namespace {

template <int D> void expectSameClouds(const Cloud<D>& a, const Cloud<D>& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.positions(), b.positions());
    EXPECT_EQ(a.kinds(), b.kinds());
    EXPECT_EQ(a.normals(), b.normals());
    EXPECT_EQ(a.h(), b.h());
    EXPECT_EQ(a.ids(), b.ids());
    EXPECT_EQ(a.patch(), b.patch());
    EXPECT_EQ(a.wallPatches(), b.wallPatches());
    EXPECT_EQ(a.scalarFields(), b.scalarFields());
    EXPECT_EQ(a.vectorFields(), b.vectorFields());
    EXPECT_EQ(a.nextId(), b.nextId());
}

} // namespace

// merge(split(c)) is c, column for column, also with an empty part and a removed point (ids with a gap).
TEST(CloudParts, MergingTheSplitCloudGivesItBack) {
    Cloud<3> c = test::randomCloud<3>(500);
    std::vector<bool> gone(c.size(), false);
    gone[17] = gone[300] = true;
    c.remove(gone);
    std::vector<int> part(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) part[i] = c.positions()[i][0] < 1 ? 0 : 2; // part 1 empty
    const std::vector<Cloud<3>> pieces = splitCloud(c, part, 3);
    ASSERT_EQ(pieces.size(), 3u);
    EXPECT_EQ(pieces[1].size(), 0u);
    EXPECT_TRUE(pieces[1].hasScalarField("p"));
    EXPECT_EQ(pieces[0].size() + pieces[2].size(), c.size());
    expectSameClouds(mergeClouds(pieces, {"a", "b", "c"}), c);
}

TEST(CloudParts, AnIdInTwoPiecesOrPiecesOfOtherFieldsAreInputErrorsNamingTheFiles) {
    const Cloud<2> c = test::randomCloud<2>(50);
    std::vector<int> part(c.size(), 0);
    part[3] = 1;
    std::vector<Cloud<2>> pieces = splitCloud(c, part, 2);
    pieces[1].ids()[0] = pieces[0].ids()[5];
    try {
        mergeClouds(pieces, {"processor0/0/cloud.vtp", "processor1/0/cloud.vtp"});
        FAIL() << "a repeated id was merged";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("processor1/0/cloud.vtp"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("also in processor0/0/cloud.vtp"), std::string::npos) << e.what();
    }
    pieces = splitCloud(c, part, 2);
    pieces[1].scalarField("extra");
    EXPECT_THROW(mergeClouds(pieces, {"a", "b"}), InputError);
    pieces = splitCloud(c, part, 2);
    pieces[0].wallPatches() = {"other"};
    EXPECT_THROW(mergeClouds(pieces, {"a", "b"}), InputError);
}
