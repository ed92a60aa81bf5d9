#pragma once
// The dense direct SUNLinearSolver that make_cvodes_integrator gives CVODES for the Newton matrix
// of bdf (the wrapper in cvodes_integrator.cpp, the LU in sim/dense_lu.hpp): the algorithm, pivot
// choice and operation order of SUNDIALS' own SUNLinSol_Dense (denseGETRF / denseGETRS: column
// oriented, the first largest |a_ik| as pivot, rows swapped across the whole matrix, in place in
// the SUNDenseMatrix), so the results and CVODES' step sequence are the same; but its inner loops
// run over contiguous memory with compile-time-visible bounds, which the compiler vectorises
// (SUNDIALS' go through column-pointer arrays): −10-14 % of an n = 10 snake run (docs/benchmarks.md).
// Exposed for the tests and bench/.

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace eelab {

// For n×n SUNDenseMatrix systems. Free with SUNLinSolFree. Setup returns SUNLS_LUFACT_FAIL (> 0,
// recoverable) on a zero pivot, as SUNLinSol_Dense.
SUNLinearSolver make_dense_lu_solver(SUNContext ctx, sunindextype n);

}  // namespace eelab
