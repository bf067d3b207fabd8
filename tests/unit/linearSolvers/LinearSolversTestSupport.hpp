// Helpers shared by the linearSolvers tests.
#pragma once

#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <string>

namespace conflux {

/// The message of the RuntimeError that f throws; a test failure when it throws none.
template <class F> std::string runtimeError(F&& f) {
    try {
        f();
    } catch (const RuntimeError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a RuntimeError";
    return "";
}

} // namespace conflux
