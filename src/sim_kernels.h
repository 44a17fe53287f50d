/* The SUNDIALS kernels a touchdown spends its time in, compiled with the project's flags.
 * Debian's SUNDIALS 6.4.1 libraries are built without optimisation (-O0), so on RG-1 about half
 * the run went to its serial vector operations and its dense LU on 11 states (docs/model.md).
 * The replacements keep the operation order of SUNDIALS's, hence the same results. */
#ifndef SHIMMY_SIM_KERNELS_H
#define SHIMMY_SIM_KERNELS_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

/* Point the hot operations of serial vector v at ours; clones (CVODE's own vectors) copy
 * them. Call before CVodeInit. */
void sim_kernels_vector(N_Vector v);

/* The same for the copy and c A + I of the dense matrix A. */
void sim_kernels_matrix(SUNMatrix A);

/* Dense LU linear solver (partial pivoting) for the dense matrix A; NULL if out of memory. */
SUNLinearSolver sim_kernels_dense_solver(SUNMatrix A, SUNContext ctx);

#endif
