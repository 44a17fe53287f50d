/* The kernels of src/sim_kernels.c against the SUNDIALS operations they replace, to the bit:
 * vector operations (with the aliasings CVODE uses), the fused operations against the library's
 * fallback, NaN propagation in the WRMS norm, matrix copy and c A + I, and the dense LU against
 * SUNLinSol_Dense on random matrices with the zero blocks of the Newton matrix. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "check.h"
#include "sim_kernels.h"

enum { N = 11 };

static unsigned long long rng = 88172645463325252ULL;

static double uniform(void) /* xorshift64 in [-1, 1) */
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1p-52 - 1.0;
}

static void fill(N_Vector v)
{
    double *d = N_VGetArrayPointer(v);
    for (int i = 0; i < N; i++)
        d[i] = uniform() * pow(10.0, 3.0 * uniform());
}

static int same(N_Vector a, N_Vector b)
{
    return memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b), N * sizeof(double)) == 0;
}

/* ours (k) and the library's (l) vectors, same data */
typedef struct {
    N_Vector k[4], l[4];
} pair;

static void pair_fill(pair *p)
{
    for (int j = 0; j < 4; j++) {
        fill(p->l[j]);
        memcpy(N_VGetArrayPointer(p->k[j]), N_VGetArrayPointer(p->l[j]), N * sizeof(double));
    }
}

static void test_vectors(SUNContext ctx)
{
    pair p;
    N_Vector proto = N_VNew_Serial(N, ctx);
    sim_kernels_vector(proto);
    for (int j = 0; j < 4; j++) {
        p.k[j] = N_VClone(proto); /* clones carry our operations */
        p.l[j] = N_VNew_Serial(N, ctx);
    }
    CHECK(p.k[0]->ops->nvlinearsum != p.l[0]->ops->nvlinearsum, "clone has our linear sum");
    const double coef[][2] = {{1, 1},     {1, -1},  {-1, 1}, {-1, -1}, {0.3, 0.3}, {0.3, -0.3},
                              {1, 0.7},   {0.7, 1}, {-1, 0.7}, {0.7, -1}, {0.37, -2.1}, {0, 0}};
    int bad = 0;
    for (int trial = 0; trial < 20; trial++)
        for (size_t c = 0; c < sizeof coef / sizeof coef[0]; c++) {
            double a = coef[c][0], b = coef[c][1];
            /* z distinct, z = y, z = x: the library takes other branches when aliased */
            for (int alias = 0; alias < 3; alias++) {
                pair_fill(&p);
                int z = alias == 0 ? 2 : alias == 1 ? 1 : 0;
                N_VLinearSum(a, p.k[0], b, p.k[1], p.k[z]);
                N_VLinearSum(a, p.l[0], b, p.l[1], p.l[z]);
                bad += !same(p.k[z], p.l[z]);
            }
            pair_fill(&p);
            N_VScale(a, p.k[0], p.k[1]);
            N_VScale(a, p.l[0], p.l[1]);
            bad += !same(p.k[1], p.l[1]);
            N_VScale(b, p.k[0], p.k[0]);
            N_VScale(b, p.l[0], p.l[0]);
            bad += !same(p.k[0], p.l[0]);
            N_VConst(a, p.k[2]);
            N_VConst(a, p.l[2]);
            bad += !same(p.k[2], p.l[2]);
            double wk = N_VWrmsNorm(p.k[0], p.k[1]), wl = N_VWrmsNorm(p.l[0], p.l[1]);
            bad += memcmp(&wk, &wl, sizeof wk) != 0;
            /* fused: against the library's fallback (N_VNew_Serial has fused ops off) */
            for (int nv = 1; nv <= 3; nv++) {
                double cs[3] = {a, b, uniform()};
                pair_fill(&p);
                N_VLinearCombination(nv, cs, p.k, p.k[3]);
                N_VLinearCombination(nv, cs, p.l, p.l[3]);
                bad += !same(p.k[3], p.l[3]);
                N_VLinearCombination(nv, cs, p.k, p.k[0]); /* z = X_0 */
                N_VLinearCombination(nv, cs, p.l, p.l[0]);
                bad += !same(p.k[0], p.l[0]);
                pair_fill(&p);
                N_VScaleAddMulti(nv, cs, p.k[3], p.k, p.k); /* Z = Y */
                N_VScaleAddMulti(nv, cs, p.l[3], p.l, p.l);
                for (int j = 0; j < nv; j++)
                    bad += !same(p.k[j], p.l[j]);
            }
        }
    CHECK(bad == 0, "%d vector results differ from the library's", bad);
    /* a NaN in the error gives a NaN norm (CVODE then rejects), as SUNRsqrt does */
    N_VConst(1.0, p.k[0]);
    N_VConst(1.0, p.k[1]);
    N_VGetArrayPointer(p.k[0])[4] = NAN;
    CHECK(isnan(N_VWrmsNorm(p.k[0], p.k[1])), "NaN norm for a NaN entry");
    N_VConst(0.0, p.k[0]);
    CHECK(N_VWrmsNorm(p.k[0], p.k[1]) == 0.0, "zero norm of zero");
    N_VConst(-2.0, p.k[0]);
    CHECK(N_VWrmsNorm(p.k[0], p.k[1]) == 2.0, "norm of -2 with weight 1");
    double c1 = 1.0;
    CHECK(N_VLinearCombination(0, &c1, p.k, p.k[3]) != 0, "no vectors refused");
    for (int j = 0; j < 4; j++) {
        N_VDestroy(p.k[j]);
        N_VDestroy(p.l[j]);
    }
    N_VDestroy(proto);
}

/* A Newton-like matrix: the gear block dense, rows and columns 7.. those of the identity
 * except a coupling column, as in the touchdown's M = I - gamma J. */
static void newton_like(SUNMatrix A, int singular)
{
    SUNMatZero(A);
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            double *e = &SM_ELEMENT_D(A, i, j);
            if (i < 7 && j < 7)
                *e = uniform() + (i == j ? 3.0 * uniform() : 0.0);
            else if (i == j)
                *e = 1.0;
            else if (j == 6 && i >= 7)
                *e = uniform();
        }
    if (singular) /* column 3 zero: an exact zero pivot there */
        for (int i = 0; i < N; i++)
            SM_ELEMENT_D(A, i, 3) = 0.0;
}

static void test_matrix_and_lu(SUNContext ctx)
{
    SUNMatrix A = SUNDenseMatrix(N, N, ctx), L = SUNDenseMatrix(N, N, ctx);
    sim_kernels_matrix(A);
    SUNMatrix B = SUNMatClone(A), C = SUNMatClone(L);
    CHECK(B && B->ops->copy == A->ops->copy && B->ops->copy != L->ops->copy,
          "a clone carries our copy");
    N_Vector b = N_VNew_Serial(N, ctx), xk = N_VNew_Serial(N, ctx), xl = N_VNew_Serial(N, ctx);
    SUNLinearSolver ours = sim_kernels_dense_solver(A, ctx), lib = SUNLinSol_Dense(b, L, ctx);
    CHECK(ours && SUNLinSolInitialize(ours) == SUNLS_SUCCESS, "our solver made");
    SUNLinSolInitialize(lib);
    int bad = 0;
    for (int trial = 0; trial < 200; trial++) {
        newton_like(A, 0);
        SUNMatCopy(A, L);
        double g = 0.01 + uniform();
        SUNMatCopy(A, B); /* ours */
        SUNMatCopy(L, C); /* the library's */
        SUNMatScaleAddI(-g, B);
        SUNMatScaleAddI(-g, C);
        bad += memcmp(SM_DATA_D(B), SM_DATA_D(C), N * N * sizeof(double)) != 0;
        SUNMatCopy(B, A);
        SUNMatCopy(C, L);
        int sk = SUNLinSolSetup(ours, A), sl = SUNLinSolSetup(lib, L);
        bad += sk != sl;
        bad += memcmp(SM_DATA_D(A), SM_DATA_D(L), N * N * sizeof(double)) != 0;
        fill(b);
        SUNLinSolSolve(ours, A, xk, b, 0.0);
        SUNLinSolSolve(lib, L, xl, b, 0.0);
        bad += !same(xk, xl);
        /* residual of the solve against the unfactored matrix */
        SUNMatMatvec(C, xk, xl);
        double r = 0, bn = 0;
        for (int i = 0; i < N; i++) {
            r = fmax(r, fabs(N_VGetArrayPointer(xl)[i] - N_VGetArrayPointer(b)[i]));
            bn = fmax(bn, fabs(N_VGetArrayPointer(b)[i]));
        }
        bad += !(r <= 1e-9 * bn);
    }
    CHECK(bad == 0, "%d matrix or LU results differ from the library's (or a residual is large)",
          bad);
    newton_like(A, 1);
    SUNMatCopy(A, L);
    int sk = SUNLinSolSetup(ours, A), sl = SUNLinSolSetup(lib, L);
    CHECK(sk == SUNLS_LUFACT_FAIL && sk == sl, "singular: %d (library %d)", sk, sl);
    CHECK(SUNLinSolLastFlag(ours) == SUNLinSolLastFlag(lib) && SUNLinSolLastFlag(ours) == 4,
          "zero pivot column %ld (library %ld)", (long)SUNLinSolLastFlag(ours),
          (long)SUNLinSolLastFlag(lib));
    SUNMatrix W = SUNDenseMatrix(N - 1, N - 1, ctx);
    CHECK(SUNLinSolSetup(ours, W) == SUNLS_ILL_INPUT, "wrong size refused");
    SUNMatDestroy(W);
    SUNMatrix R = SUNDenseMatrix(N, N - 1, ctx);
    CHECK(sim_kernels_dense_solver(R, ctx) == NULL, "non-square refused");
    SUNMatDestroy(R);
    SUNLinSolFree(ours);
    SUNLinSolFree(lib);
    N_VDestroy(b);
    N_VDestroy(xk);
    N_VDestroy(xl);
    SUNMatDestroy(A);
    SUNMatDestroy(B);
    SUNMatDestroy(C);
    SUNMatDestroy(L);
}

int main(void)
{
    SUNContext ctx;
    if (SUNContext_Create(NULL, &ctx) != 0) {
        fprintf(stderr, "SUNContext_Create failed\n");
        return 1;
    }
    test_vectors(ctx);
    test_matrix_and_lu(ctx);
    SUNContext_Free(&ctx);
    return check_report("test_sim_kernels");
}
