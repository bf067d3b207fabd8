# Verification: convergence against analytic solutions, with observed orders and wall times.
# ctest runs the coarse study; `verifyGfdm -full` (or `make verification`) runs the whole one.
conflux_executable(verifyGfdm SOURCES gfdmConvergence.cpp LIBS gfdm linearSolvers)
if(TARGET verifyGfdm)
  add_test(NAME verification.gfdmConvergence COMMAND verifyGfdm -out ${CMAKE_BINARY_DIR}/verification)
endif()
