// SPDX-License-Identifier: GPL-3.0-or-later
// CallCheck: the one place where the return codes of hypre and MPI calls are checked.
//
// Usage:
//     checkHypre(HYPRE_IJMatrixAssemble(ij), "HYPRE_IJMatrixAssemble");
//     checkMpi(MPI_Allreduce(...), "MPI_Allreduce");
//
// Notes: a non-zero code throws RuntimeError naming the call and the library's own description of the
// error ("hypre: HYPRE_IJMatrixCreate failed (code 12): [Error in argument 2]"). hypre keeps a sticky
// global error flag, which checkHypre clears after reporting, so one failure does not poison later
// calls. hypre's "method did not converge" flag is not an error here: the solvers measure convergence
// themselves (LinearSolver), so checkHypre clears it and returns. The codes are plain ints so that this
// header stays free of hypre and MPI headers.
#pragma once

#include <string>
#include <string_view>

namespace conflux {

/// Throws RuntimeError unless code is 0 (or only hypre's did-not-converge flag, which it clears).
void checkHypre(int code, std::string_view call);
/// hypre's description of every flag set in code, e.g. "[Generic error] [Error in argument 2]".
std::string describeHypreError(int code);

/// Throws RuntimeError unless code is MPI_SUCCESS, with MPI's error string.
void checkMpi(int code, std::string_view call);

} // namespace conflux
