// Helpers shared by the linearSolvers tests.
#pragma once

#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

namespace conflux {

/// The message of the exception of type E that f throws; a test failure when it throws none.
template <class E, class F> std::string messageOf(F&& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an exception";
    return "";
}

/// The message of the RuntimeError that f throws.
template <class F> std::string runtimeError(F&& f) { return messageOf<RuntimeError>(std::forward<F>(f)); }

} // namespace conflux
