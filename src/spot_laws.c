/* Spot and load laws: N(t), and a, b, f1, f2 against N as piecewise-linear tables. */
#include <math.h>

#include "spot_laws.h"

double shimmy_table_eval(const shimmy_table *t, double x)
{
    if (t->n <= 0)
        return NAN;
    if (x <= t->x[0])
        return t->y[0];
    if (x >= t->x[t->n - 1])
        return t->y[t->n - 1];
    int lo = 0, hi = t->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (t->x[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    double s = (x - t->x[lo]) / (t->x[hi] - t->x[lo]);
    return t->y[lo] + s * (t->y[hi] - t->y[lo]);
}

double spot_load_at(const shimmy_contact_config *c, double t)
{
    switch (c->load) {
    case SHIMMY_LOAD_RAMP: {
        double s = t >= c->load_rise_time ? 1.0 : (t <= 0 ? 0.0 : t / c->load_rise_time);
        return c->load_initial + s * (c->spot.N - c->load_initial);
    }
    case SHIMMY_LOAD_TABLE:
        return shimmy_table_eval(&c->load_table, t);
    case SHIMMY_LOAD_CONSTANT:
    default:
        return c->spot.N;
    }
}

void spot_at_load(const shimmy_contact_config *c, double N, shimmy_spot *spot)
{
    *spot = c->spot;
    spot->N = N;
    if (c->a_of_N.n) spot->a = shimmy_table_eval(&c->a_of_N, N);
    if (c->b_of_N.n) spot->b = shimmy_table_eval(&c->b_of_N, N);
    if (c->f1_of_N.n) spot->f1 = shimmy_table_eval(&c->f1_of_N, N);
    if (c->f2_of_N.n) spot->f2 = shimmy_table_eval(&c->f2_of_N, N);
}

void shimmy_spot_at(const shimmy_contact_config *c, double t, shimmy_spot *spot)
{
    spot_at_load(c, spot_load_at(c, t), spot);
}

int spot_laws_vary(const shimmy_contact_config *c)
{
    return c->load != SHIMMY_LOAD_CONSTANT || c->a_of_N.n > 0 || c->b_of_N.n > 0 ||
           c->f1_of_N.n > 0 || c->f2_of_N.n > 0;
}

/* Smallest and largest N the run's load law reaches. */
static void load_range(const shimmy_contact_config *c, double *nmin, double *nmax)
{
    *nmin = *nmax = c->spot.N;
    if (c->load == SHIMMY_LOAD_RAMP) {
        *nmin = fmin(c->load_initial, c->spot.N);
        *nmax = fmax(c->load_initial, c->spot.N);
    } else if (c->load == SHIMMY_LOAD_TABLE && c->load_table.n > 0) {
        *nmin = *nmax = c->load_table.y[0];
        for (int i = 1; i < c->load_table.n; i++) {
            *nmin = fmin(*nmin, c->load_table.y[i]);
            *nmax = fmax(*nmax, c->load_table.y[i]);
        }
    }
}

/* b/a is a ratio of two piecewise-linear functions of N: monotone between the nodes of
 * either table, so its extremes over [nmin, nmax] sit at the ends or at nodes inside. */
void spot_aspect_range(const shimmy_contact_config *c, int any_load, double *lo, double *hi)
{
    double loads[2 * SHIMMY_TABLE_MAX + 2];
    int n = 0;
    double nmin, nmax;
    load_range(c, &nmin, &nmax);
    if (any_load || c->load == SHIMMY_LOAD_LANDING) { /* the tyre's load: any */
        nmin = 0.0;
        nmax = INFINITY;
    }
    loads[n++] = nmin;
    if (isfinite(nmax))
        loads[n++] = nmax;
    const shimmy_table *tabs[2] = {&c->a_of_N, &c->b_of_N};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < tabs[k]->n; i++)
            if (tabs[k]->x[i] > nmin && tabs[k]->x[i] < nmax)
                loads[n++] = tabs[k]->x[i];
    *lo = INFINITY;
    *hi = 0.0;
    for (int i = 0; i < n; i++) {
        shimmy_spot s;
        spot_at_load(c, loads[i], &s);
        double r = s.b / s.a;
        *lo = fmin(*lo, r);
        *hi = fmax(*hi, r);
    }
}

double spot_a_max(const shimmy_contact_config *c)
{
    if (!c->a_of_N.n)
        return c->spot.a;
    double m = 0;
    for (int i = 0; i < c->a_of_N.n; i++)
        m = fmax(m, c->a_of_N.y[i]);
    return m;
}
