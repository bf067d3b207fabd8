// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/Communicator.hpp"
#include "linearSolvers/MpiSession.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

using namespace conflux;

// ctest's linearSolversParallel runs the *OnAnyNumberOfRanks* tests under mpiexec with CONFLUX_TEST_RANKS=2: they
// must run on that many ranks (two singletons would pass them as the serial case). Without the variable (the
// serial binary) it is the one rank.
TEST(Communicator, HasTheRanksCtestStartedOnAnyNumberOfRanks) {
    const char* asked = std::getenv("CONFLUX_TEST_RANKS");
    const int ranks = asked ? std::stoi(asked) : 1;
    const Communicator world = Communicator::world();
    EXPECT_EQ(world.size(), ranks);
    EXPECT_EQ(world.sum(1), ranks);
}

// The test binary runs as one process (no mpirun): the serial case is one rank.
TEST(Communicator, SerialRunIsOneRankWhoseReductionsAreIdentities) {
    const Communicator world = Communicator::world();
    EXPECT_EQ(world.rank(), 0);
    EXPECT_EQ(world.size(), 1);
    EXPECT_DOUBLE_EQ(world.sum(2.5), 2.5);
    EXPECT_DOUBLE_EQ(world.min(-1.5), -1.5);
    EXPECT_DOUBLE_EQ(world.max(3.25), 3.25);
    EXPECT_EQ(world.sum(7), 7);
    EXPECT_EQ(world.min(-7), -7);
    EXPECT_EQ(world.max(9), 9);
    EXPECT_EQ(world.sum(std::int64_t(1) << 40), std::int64_t(1) << 40);
    EXPECT_EQ(world.exclusiveSum(std::int64_t(42)), 0);
    EXPECT_NO_THROW(world.barrier());
}

TEST(Communicator, RoundTripsThroughItsFortranHandle) {
    const Communicator world = Communicator::world();
    const Communicator same = Communicator::fromFortranHandle(world.fortranHandle());
    EXPECT_EQ(same.size(), world.size());
    EXPECT_EQ(same.sum(1), world.size());
}

TEST(MpiSession, NestedSessionOwnsNothingAndLeavesMpiRunning) {
    {
        MpiSession nested;
        EXPECT_FALSE(nested.ownsMpi());
        EXPECT_FALSE(nested.ownsHypre());
        EXPECT_EQ(nested.world().size(), 1);
    }
    EXPECT_TRUE(MpiSession::mpiActive());
    EXPECT_EQ(Communicator::world().sum(1), 1);
}
