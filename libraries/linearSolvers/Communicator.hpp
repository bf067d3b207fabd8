// SPDX-License-Identifier: GPL-3.0-or-later
// Communicator: the ranks of a parallel run and the global reductions between them. The serial run is
// the same code on one rank.
//
// Usage (configures nothing; the run's communicator comes from the MPI session):
//     MpiSession mpi(argc, argv);
//     const Communicator& world = mpi.world();
//     const double volume = world.sum(localVolume);
//     const std::int64_t firstRow = world.exclusiveSum(std::int64_t(myRows));   // global numbering
//
// Notes: every reduction is collective: all ranks must call it, in the same order. Return codes go
// through checkMpi (RuntimeError with MPI's message); MpiSession makes MPI return codes instead of
// aborting. The MPI handle is kept as its Fortran integer (MPI_Comm_c2f) so that this header does not
// need mpi.h; a Communicator is a small value that may be copied freely while MPI is initialised.
#pragma once

#include <cstdint>

namespace conflux {

class Communicator {
public:
    /// All processes of the run (MPI_COMM_WORLD). RuntimeError when MPI is not initialised.
    static Communicator world();
    /// An existing communicator given by its Fortran handle (MPI_Comm_c2f).
    static Communicator fromFortranHandle(int handle);

    int rank() const { return rank_; }
    int size() const { return size_; }
    /// The Fortran handle; MPI_Comm_f2c turns it back into an MPI_Comm.
    int fortranHandle() const { return handle_; }

    double sum(double value) const;
    double min(double value) const;
    double max(double value) const;
    int sum(int value) const;
    int min(int value) const;
    int max(int value) const;
    std::int64_t sum(std::int64_t value) const;
    std::int64_t min(std::int64_t value) const;
    std::int64_t max(std::int64_t value) const;
    /// The sum over the ranks below this one (0 on rank 0): the first global index of this rank's items.
    std::int64_t exclusiveSum(std::int64_t value) const;
    void barrier() const;

private:
    explicit Communicator(int handle);
    int handle_ = 0;
    int rank_ = 0;
    int size_ = 1;
};

} // namespace conflux
