// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/MpiSession.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "linearSolvers/CallCheck.hpp"

#include <HYPRE_utilities.h>
#include <mpi.h>

namespace conflux {

namespace {

// hypre has no "is initialised" query in 2.26, so the sessions remember whether one of them did it.
bool hypreRunning = false;

} // namespace

MpiSession::MpiSession() { start(nullptr, nullptr); }

MpiSession::MpiSession(int& argc, char**& argv) { start(&argc, &argv); }

void MpiSession::start(int* argc, char*** argv) {
    int initialised = 0, finalised = 0;
    checkMpi(MPI_Initialized(&initialised), "MPI_Initialized");
    checkMpi(MPI_Finalized(&finalised), "MPI_Finalized");
    if (finalised) throw RuntimeError("MpiSession: MPI was already finalised and cannot be initialised again");
    if (!initialised) {
        int provided = 0;
        checkMpi(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
        ownsMpi_ = true;
        // Errors become return codes (checked by checkMpi) instead of aborting every rank silently.
        checkMpi(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
        if (provided < MPI_THREAD_FUNNELED)
            Log::warning("MPI provides thread level " + std::to_string(provided) +
                         " < MPI_THREAD_FUNNELED; run local loops single-threaded");
    }
    if (!hypreRunning) {
        checkHypre(HYPRE_Init(), "HYPRE_Init");
        hypreRunning = true;
        ownsHypre_ = true;
    }
    world_ = Communicator::world();
}

MpiSession::~MpiSession() {
    // Destructors must not throw: failures at shutdown are reported and otherwise ignored.
    if (ownsHypre_) {
        if (HYPRE_Finalize() != 0) Log::warning("HYPRE_Finalize reported an error");
        hypreRunning = false;
    }
    if (ownsMpi_) {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised && MPI_Finalize() != MPI_SUCCESS) Log::warning("MPI_Finalize reported an error");
    }
}

bool MpiSession::mpiActive() {
    int initialised = 0, finalised = 0;
    checkMpi(MPI_Initialized(&initialised), "MPI_Initialized");
    checkMpi(MPI_Finalized(&finalised), "MPI_Finalized");
    return initialised && !finalised;
}

} // namespace conflux
