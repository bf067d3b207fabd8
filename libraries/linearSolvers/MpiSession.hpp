// SPDX-License-Identifier: GPL-3.0-or-later
// MpiSession: MPI and hypre for the lifetime of one object, created at the top of main.
//
// Usage (configures nothing):
//     int main(int argc, char** argv) {
//         MpiSession mpi(argc, argv);           // MPI_Init_thread (if needed), then HYPRE_Init
//         const Communicator& world = mpi.world();
//         ...                                   // LinearSolver, reductions, ...
//     }                                         // HYPRE_Finalize, then MPI_Finalize
//
// Notes: a session initialises only what is not initialised yet and finalises, in reverse order, only
// what it initialised itself, so a nested session (a library, a test) is harmless. MPI is asked for
// MPI_THREAD_FUNNELED (OpenMP threads may run between MPI calls; only the main thread calls MPI) and
// is switched to return error codes, which checkMpi turns into RuntimeError. Run without mpirun it is
// the one-rank (serial) case. MPI cannot be initialised again after it was finalised: one owning
// session per process.
#pragma once

#include "linearSolvers/Communicator.hpp"

#include <optional>

namespace conflux {

class MpiSession {
public:
    /// Without the command line (tests, utilities that take no MPI arguments).
    MpiSession();
    /// MPI may remove its own arguments from argc/argv.
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    /// Whether this session initialised MPI (and will finalise it).
    bool ownsMpi() const { return ownsMpi_; }
    /// Whether this session initialised hypre (and will finalise it).
    bool ownsHypre() const { return ownsHypre_; }
    const Communicator& world() const { return *world_; }

    /// Whether MPI is initialised and not yet finalised (by anyone).
    static bool mpiActive();

private:
    void start(int* argc, char*** argv);
    bool ownsMpi_ = false;
    bool ownsHypre_ = false;
    std::optional<Communicator> world_;
};

} // namespace conflux
