// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the linearSolvers tests: exception capture from the core tests' support.
#pragma once

#include "../core/TestSupport.hpp"

#include <string>
#include <utility>

namespace conflux {

using test::messageOf;

/// The message of the RuntimeError that f throws.
template <class F> std::string runtimeError(F&& f) { return messageOf<RuntimeError>(std::forward<F>(f)); }

} // namespace conflux
