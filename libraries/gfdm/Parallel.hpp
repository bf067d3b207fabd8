// SPDX-License-Identifier: GPL-3.0-or-later
// Parallel: the one way gfdm splits per-point work over threads: contiguous blocks of points, one per
// OpenMP thread, so that each thread walks a compact piece of the Morton-ordered cloud and keeps its
// own workspace. Internal to the library's sources.
//
// Usage:
//     forBlocks(n, [&](std::size_t begin, std::size_t end) {
//         Workspace w;                                  // one per thread
//         for (std::size_t i = begin; i < end; ++i) ...;
//     });
//
// Notes: without OpenMP, or below `minimum` points (thread start-up costs more than the work), the
// body runs once on [0, n). The body must not throw (exceptions cannot leave an OpenMP region).
#pragma once

#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace conflux {

template <class Body> void forBlocks(std::size_t n, Body&& body, std::size_t minimum = 2048) {
#ifdef _OPENMP
    if (n >= minimum && omp_get_max_threads() > 1) {
#pragma omp parallel
        {
            const auto t = static_cast<std::size_t>(omp_get_thread_num());
            const auto nt = static_cast<std::size_t>(omp_get_num_threads());
            body(n * t / nt, n * (t + 1) / nt);
        }
        return;
    }
#else
    (void)minimum;
#endif
    body(std::size_t{0}, n);
}

} // namespace conflux
