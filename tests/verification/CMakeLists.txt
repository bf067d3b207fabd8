# SPDX-License-Identifier: GPL-3.0-or-later
# Verification: convergence against analytic solutions, with observed orders and wall times.
# ctest runs the coarse study; `verifyGfdm -full -out DIR` runs the whole one.
conflux_executable(verifyGfdm SOURCES gfdmConvergence.cpp LIBS gfdm linearSolvers)
add_test(NAME verification.gfdmConvergence COMMAND verifyGfdm -out ${CMAKE_BINARY_DIR}/verification)
