// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/CallCheck.hpp"

#include "core/Error.hpp"

#include <HYPRE_utilities.h>
#include <mpi.h>

namespace conflux {

std::string describeHypreError(int code) {
    // HYPRE_DescribeError overwrites its buffer for each flag it knows, so a code with several flags
    // set would be described by its last one only: describe them one at a time.
    std::string text;
    const int argumentBits = code & ~(HYPRE_ERROR_GENERIC | HYPRE_ERROR_MEMORY | HYPRE_ERROR_CONV);
    for (int flag : {HYPRE_ERROR_GENERIC, HYPRE_ERROR_MEMORY, HYPRE_ERROR_ARG, HYPRE_ERROR_CONV}) {
        if (!(code & flag)) continue;
        char buffer[256] = {};
        HYPRE_DescribeError(flag == HYPRE_ERROR_ARG ? argumentBits : flag, buffer);
        std::string part(buffer);
        while (!part.empty() && part.back() == ' ') part.pop_back();
        if (!text.empty()) text += ' ';
        text += part;
    }
    return text.empty() ? "[unknown error]" : text;
}

void checkHypre(int code, std::string_view call) {
    if (code == 0) return;
    if (code == HYPRE_ERROR_CONV) {
        HYPRE_ClearError(HYPRE_ERROR_CONV);
        return;
    }
    const std::string description = describeHypreError(code);
    HYPRE_ClearAllErrors();
    throw RuntimeError("hypre: " + std::string(call) + " failed (code " + std::to_string(code) + "): " + description);
}

void checkMpi(int code, std::string_view call) {
    if (code == MPI_SUCCESS) return;
    char buffer[MPI_MAX_ERROR_STRING] = {};
    int length = 0;
    if (MPI_Error_string(code, buffer, &length) != MPI_SUCCESS) length = 0;
    throw RuntimeError("MPI: " + std::string(call) + " failed (code " + std::to_string(code) +
                       "): " + std::string(buffer, static_cast<std::size_t>(length)));
}

} // namespace conflux
