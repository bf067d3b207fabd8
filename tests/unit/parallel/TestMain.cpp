// SPDX-License-Identifier: GPL-3.0-or-later
// The parallel tests share one MpiSession: MPI can be initialised only once per process.
#include "core/Log.hpp"
#include "linearSolvers/MpiSession.hpp"

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    conflux::MpiSession mpi(argc, argv);
    conflux::Log::setQuiet(true);
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
