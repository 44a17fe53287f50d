/* Internal: the smooth vector fields of the nonlinear analysis (docs/bifurcation.md). */
#ifndef SHIMMY_FIELD_INTERNAL_H
#define SHIMMY_FIELD_INTERNAL_H

#include "shimmy.h"
#include "stability_internal.h"

enum { FIELD_VIEW_MAX = 32 }; /* entries of the simulation's view, at most */

struct shimmy_field {
    int model, n, np;
    shimmy_config cfg;          /* the field's own copy: generic parameters change it */
    char pname[2][64];
    int native[2];              /* 1: the model reads the value itself (speed, load) */
    double pcur[2];             /* values the model holds now */
    double pinit[2];            /* and held when it was made */
    double fd_cap[SHIMMY_FIELD_MAX]; /* largest difference step of each state (0: none) */
    const char *names[SHIMMY_FIELD_MAX];
    char namebuf[SHIMMY_FIELD_MAX][24];
    /* the models' data */
    stab_model sm;              /* classical: the linear model, A(V), and the accelerations a */
    double A[SHIMMY_FIELD_MAX * SHIMMY_FIELD_MAX]; /* unit of saturated deflection adds */
    double sat_col[3];
    double V, N;                /* classical and friction: speed; friction: normal load */
    shimmy_model *gear_model;   /* friction: the touchdown model and its view */
    shimmy_sim *sim;
    int nview;
    double view[FIELD_VIEW_MAX], view_rates[FIELD_VIEW_MAX];
    /* hooks: rates at the current parameters; an analytic Jacobian (NULL: differences) */
    int (*rates)(shimmy_field *f, const double *u, double *du, shimmy_error *err);
    int (*jacobian)(shimmy_field *f, const double *u, double *J, shimmy_error *err);
    int (*apply)(shimmy_field *f, int k, double value, shimmy_error *err); /* native slot k */
    int (*rebuild)(shimmy_field *f, shimmy_error *err); /* after a generic key changed */
    void (*guess)(const shimmy_field *f, double *u);    /* Newton's start for the steady state */
};

/* ---- field_models.c: the four models ---- */

/* Set up f (model, cfg copied, n, names, hooks) for its model; the parameters come after. */
int field_models_init(shimmy_field *f, shimmy_error *err);

/* Whether name is a key the model reads natively (1, slot k), through its configuration (0),
 * or not at all (-1). */
int field_models_param_kind(const shimmy_field *f, const char *name);

/* Free what the model holds (the friction model's simulation). */
void field_models_free(shimmy_field *f);

#endif
