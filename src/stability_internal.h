/* Internal: the linear model of the classical stability analysis (docs/stability.md). */
#ifndef SHIMMY_STABILITY_INTERNAL_H
#define SHIMMY_STABILITY_INTERNAL_H

#include "gear_internal.h"
#include "shimmy.h"

/* Tyre state indices within the tyre block of z. */
enum { STAB_LAMBDA = 0, STAB_PHI = 1 };

/* The constant part of the linear model: built once per configuration. */
typedef struct {
    gear_model g;
    shimmy_tyre tyre;
    int nq;              /* unlocked gear coordinates */
    int coord[3];        /* SHIMMY_X, SHIMMY_Y or SHIMMY_GAMMA of each */
    int ns;              /* tyre states: 1 (schlippe: lambda), 2 (keldysh: lambda, phi) */
    int n;               /* 2 nq + ns: z = (q, q_dot, tyre) */
    double M[3][3];      /* mass matrix over (x, y, gamma) with the rolling constraint (full) */
    double Minv[3][3];   /* inverse of M restricted to the unlocked coordinates (nq x nq) */
} stab_model;

/* Build the constant part; SHIMMY_ECONFIG if the configuration cannot be analysed. */
int stab_model_init(stab_model *sm, const shimmy_config *cfg, shimmy_error *err);

/* A(V), row-major n x n (leading dimension n), V > 0. */
void stab_matrix(const stab_model *sm, double V, double *A);

/* Eigenvalues of A(V) in dgeev's order with the dominant coordinate of each (n values). */
int stab_eigen(const stab_model *sm, double V, double wr[], double wi[], int mode[],
               shimmy_error *err);

#endif
