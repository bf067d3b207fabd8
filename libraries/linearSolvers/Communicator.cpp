// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/Communicator.hpp"

#include "core/Error.hpp"
#include "linearSolvers/CallCheck.hpp"

#include <mpi.h>

namespace conflux {

namespace {

MPI_Comm comm(int handle) { return MPI_Comm_f2c(handle); }

template <class T>
T allReduce(int handle, T value, MPI_Datatype type, MPI_Op op) {
    T result{};
    checkMpi(MPI_Allreduce(&value, &result, 1, type, op, comm(handle)), "MPI_Allreduce");
    return result;
}

} // namespace

Communicator::Communicator(int handle) : handle_(handle) {
    int initialised = 0, finalised = 0;
    checkMpi(MPI_Initialized(&initialised), "MPI_Initialized");
    checkMpi(MPI_Finalized(&finalised), "MPI_Finalized");
    if (!initialised || finalised)
        throw RuntimeError("MPI is not initialised: create an MpiSession (in main) before using a Communicator");
    checkMpi(MPI_Comm_rank(comm(handle), &rank_), "MPI_Comm_rank");
    checkMpi(MPI_Comm_size(comm(handle), &size_), "MPI_Comm_size");
}

Communicator Communicator::world() {
    int initialised = 0;
    checkMpi(MPI_Initialized(&initialised), "MPI_Initialized");
    // MPI_Comm_c2f needs an initialised MPI; the constructor reports the missing session.
    return Communicator(initialised ? static_cast<int>(MPI_Comm_c2f(MPI_COMM_WORLD)) : 0);
}

Communicator Communicator::fromFortranHandle(int handle) { return Communicator(handle); }

double Communicator::sum(double v) const { return allReduce(handle_, v, MPI_DOUBLE, MPI_SUM); }
double Communicator::min(double v) const { return allReduce(handle_, v, MPI_DOUBLE, MPI_MIN); }
double Communicator::max(double v) const { return allReduce(handle_, v, MPI_DOUBLE, MPI_MAX); }
int Communicator::sum(int v) const { return allReduce(handle_, v, MPI_INT, MPI_SUM); }
int Communicator::min(int v) const { return allReduce(handle_, v, MPI_INT, MPI_MIN); }
int Communicator::max(int v) const { return allReduce(handle_, v, MPI_INT, MPI_MAX); }
std::int64_t Communicator::sum(std::int64_t v) const { return allReduce(handle_, v, MPI_INT64_T, MPI_SUM); }
std::int64_t Communicator::min(std::int64_t v) const { return allReduce(handle_, v, MPI_INT64_T, MPI_MIN); }
std::int64_t Communicator::max(std::int64_t v) const { return allReduce(handle_, v, MPI_INT64_T, MPI_MAX); }

std::int64_t Communicator::exclusiveSum(std::int64_t value) const {
    std::int64_t result = 0;
    checkMpi(MPI_Exscan(&value, &result, 1, MPI_INT64_T, MPI_SUM, comm(handle_)), "MPI_Exscan");
    // MPI leaves rank 0's result undefined.
    return rank_ == 0 ? 0 : result;
}

void Communicator::barrier() const { checkMpi(MPI_Barrier(comm(handle_)), "MPI_Barrier"); }

} // namespace conflux
