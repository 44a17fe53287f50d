/* Serial vector, dense matrix and dense LU kernels for CVODE (sim_kernels.h). Each follows
 * the arithmetic of its SUNDIALS counterpart operation by operation: a run gives the same
 * numbers as with the library's kernels, only faster. The fused operations follow what
 * N_VLinearCombination and N_VScaleAddMulti do for a serial vector without fused ops
 * enabled (N_VNew_Serial's default): N_VScale then one N_VLinearSum(c, X_k, 1, z, z) per
 * vector. Operations not set here stay SUNDIALS's. */
#include <math.h>
#include <stdlib.h>

#include <sunmatrix/sunmatrix_dense.h>

#include "sim_kernels.h"

/* ---- vectors ---- */

/* z = a x + b y; a = b and a = -b as a (x + y) and a (x - y), like N_VLinearSum_Serial */
static void kv_linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(z);
    const realtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    realtype *zd = NV_DATA_S(z);
    if (a == b)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
    else if (a == -b)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
    else
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
}

static void kv_const(realtype c, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(z);
    realtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c;
}

static void kv_scale(realtype c, N_Vector x, N_Vector z)
{
    sunindextype n = NV_LENGTH_S(z);
    const realtype *xd = NV_DATA_S(x);
    realtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c * xd[i];
}

/* sqrt(sum (x_i w_i)^2 / n), summed in index order */
static realtype kv_wrms_norm(N_Vector x, N_Vector w)
{
    sunindextype n = NV_LENGTH_S(x);
    const realtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
    realtype sum = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        realtype p = xd[i] * wd[i];
        sum += p * p;
    }
    sum /= (realtype)n;
    /* as SUNRsqrt: a NaN stays NaN, so that CVODE rejects the step or the iterate */
    return sum <= 0.0 ? 0.0 : sqrt(sum);
}

/* z = sum c_k X_k, accumulated in k order (z may be X_0, not another X_k) */
static int kv_linear_combination(int nv, realtype *c, N_Vector *X, N_Vector z)
{
    if (nv < 1)
        return -1;
    sunindextype n = NV_LENGTH_S(z);
    realtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++) {
        realtype s = c[0] * NV_DATA_S(X[0])[i];
        for (int k = 1; k < nv; k++)
            s = c[k] * NV_DATA_S(X[k])[i] + s;
        zd[i] = s;
    }
    return 0;
}

/* Z_k = a_k x + Y_k */
static int kv_scale_add_multi(int nv, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    if (nv < 1)
        return -1;
    sunindextype n = NV_LENGTH_S(x);
    const realtype *xd = NV_DATA_S(x);
    for (int k = 0; k < nv; k++) {
        const realtype *yd = NV_DATA_S(Y[k]);
        realtype *zd = NV_DATA_S(Z[k]);
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a[k] * xd[i] + yd[i];
    }
    return 0;
}

void sim_kernels_vector(N_Vector v)
{
    v->ops->nvlinearsum = kv_linear_sum;
    v->ops->nvconst = kv_const;
    v->ops->nvscale = kv_scale;
    v->ops->nvwrmsnorm = kv_wrms_norm;
    v->ops->nvlinearcombination = kv_linear_combination;
    v->ops->nvscaleaddmulti = kv_scale_add_multi;
}

/* ---- dense matrix ---- */

static int km_copy(SUNMatrix A, SUNMatrix B)
{
    sunindextype n = SM_LDATA_D(A);
    const realtype *a = SM_DATA_D(A);
    realtype *b = SM_DATA_D(B);
    if (SUNMatGetID(B) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_ROWS_D(B) ||
        SM_COLUMNS_D(A) != SM_COLUMNS_D(B))
        return SUNMAT_ILL_INPUT;
    for (sunindextype i = 0; i < n; i++)
        b[i] = a[i];
    return SUNMAT_SUCCESS;
}

/* A = c A + I */
static int km_scale_add_identity(realtype c, SUNMatrix A)
{
    sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
    for (sunindextype j = 0; j < n; j++) {
        realtype *col = SM_COLUMN_D(A, j);
        for (sunindextype i = 0; i < m; i++)
            col[i] *= c;
        if (j < m)
            col[j] += 1.0;
    }
    return SUNMAT_SUCCESS;
}

/* clones (CVODE's saved Jacobian) get our kernels too */
static SUNMatrix km_clone(SUNMatrix A)
{
    SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
    if (B)
        sim_kernels_matrix(B);
    return B;
}

void sim_kernels_matrix(SUNMatrix A)
{
    A->ops->clone = km_clone;
    A->ops->copy = km_copy;
    A->ops->scaleaddi = km_scale_add_identity;
}

/* ---- dense LU: column-oriented, the pivot the first largest |a_ik|, as SUNDIALS's ----
 * The substitutions skip the zero ends of the columns of L and U: the energy rows and columns
 * and the beta column of the Newton matrix are those of the identity, so the solves work on
 * the 7x7 gear block, with the same result (a zero term changes no sum). */

typedef struct {
    sunindextype n;
    sunindextype *pivot;
    sunindextype *l_end;   /* column k of L: multipliers nonzero below row l_end[k] only */
    sunindextype *u_begin; /* column k of U above the diagonal: nonzero from row u_begin[k] */
    sunindextype last_flag;
} lu_content;

static SUNLinearSolver_Type lu_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID lu_id(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}

static int lu_initialize(SUNLinearSolver S)
{
    ((lu_content *)S->content)->last_flag = 0;
    return SUNLS_SUCCESS;
}

/* factor A in place: P A = L U, L unit lower (multipliers below the diagonal) */
static int lu_setup(SUNLinearSolver S, SUNMatrix A)
{
    lu_content *c = S->content;
    sunindextype n = c->n;
    if (SUNMatGetID(A) != SUNMATRIX_DENSE || SM_ROWS_D(A) != n || SM_COLUMNS_D(A) != n)
        return c->last_flag = SUNLS_ILL_INPUT;
    realtype **col = SM_COLS_D(A);
    for (sunindextype k = 0; k < n; k++) {
        realtype *ck = col[k];
        sunindextype l = k;
        for (sunindextype i = k + 1; i < n; i++)
            if (fabs(ck[i]) > fabs(ck[l]))
                l = i;
        c->pivot[k] = l;
        if (ck[l] == 0.0) {
            c->last_flag = k + 1;
            return SUNLS_LUFACT_FAIL; /* recoverable: CVODE retries with a smaller step */
        }
        if (l != k)
            for (sunindextype j = 0; j < n; j++) {
                realtype t = col[j][l];
                col[j][l] = col[j][k];
                col[j][k] = t;
            }
        realtype inv = 1.0 / ck[k];
        for (sunindextype i = k + 1; i < n; i++)
            ck[i] *= inv;
        for (sunindextype j = k + 1; j < n; j++) {
            realtype *cj = col[j], akj = cj[k];
            if (akj != 0.0)
                for (sunindextype i = k + 1; i < n; i++)
                    cj[i] -= akj * ck[i];
        }
    }
    for (sunindextype k = 0; k < n; k++) {
        const realtype *ck = col[k];
        sunindextype e = n, b = 0;
        while (e > k + 1 && ck[e - 1] == 0.0)
            e--;
        while (b < k && ck[b] == 0.0)
            b++;
        c->l_end[k] = e;
        c->u_begin[k] = b;
    }
    c->last_flag = 0;
    return SUNLS_SUCCESS;
}

static int lu_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    (void)tol;
    lu_content *c = S->content;
    sunindextype n = c->n;
    realtype **col = SM_COLS_D(A), *xd = NV_DATA_S(x);
    const realtype *bd = NV_DATA_S(b);
    if (NV_LENGTH_S(x) != n || NV_LENGTH_S(b) != n)
        return c->last_flag = SUNLS_ILL_INPUT;
    for (sunindextype i = 0; i < n; i++)
        xd[i] = bd[i];
    for (sunindextype k = 0; k < n; k++) {
        sunindextype p = c->pivot[k];
        if (p != k) {
            realtype t = xd[k];
            xd[k] = xd[p];
            xd[p] = t;
        }
    }
    for (sunindextype k = 0; k + 1 < n; k++) {
        const realtype *ck = col[k];
        realtype xk = xd[k];
        for (sunindextype i = k + 1; i < c->l_end[k]; i++)
            xd[i] -= ck[i] * xk;
    }
    for (sunindextype k = n - 1; k > 0; k--) {
        const realtype *ck = col[k];
        xd[k] /= ck[k];
        realtype xk = xd[k];
        for (sunindextype i = c->u_begin[k]; i < k; i++)
            xd[i] -= ck[i] * xk;
    }
    xd[0] /= col[0][0];
    c->last_flag = 0;
    return SUNLS_SUCCESS;
}

static sunindextype lu_last_flag(SUNLinearSolver S)
{
    return ((lu_content *)S->content)->last_flag;
}

static int lu_free(SUNLinearSolver S)
{
    if (!S)
        return SUNLS_SUCCESS;
    lu_content *c = S->content;
    if (c) {
        free(c->pivot);
        free(c->l_end);
        free(c->u_begin);
    }
    free(c);
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
}

SUNLinearSolver sim_kernels_dense_solver(SUNMatrix A, SUNContext ctx)
{
    if (SUNMatGetID(A) != SUNMATRIX_DENSE || SM_ROWS_D(A) != SM_COLUMNS_D(A))
        return NULL;
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S)
        return NULL;
    lu_content *c = calloc(1, sizeof *c);
    S->content = c;
    if (c) {
        c->n = SM_ROWS_D(A);
        c->pivot = malloc((size_t)c->n * sizeof *c->pivot);
        c->l_end = malloc((size_t)c->n * sizeof *c->l_end);
        c->u_begin = malloc((size_t)c->n * sizeof *c->u_begin);
    }
    if (!c || !c->pivot || !c->l_end || !c->u_begin) {
        lu_free(S);
        return NULL;
    }
    S->ops->gettype = lu_type;
    S->ops->getid = lu_id;
    S->ops->initialize = lu_initialize;
    S->ops->setup = lu_setup;
    S->ops->solve = lu_solve;
    S->ops->lastflag = lu_last_flag;
    S->ops->free = lu_free;
    return S;
}
