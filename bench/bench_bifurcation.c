/* Limit cycles of the nose-gear benchmark two ways, side by side in one run: continuation with
 * AUTO-07p (one analysis over the whole speed range: every cycle, stable or not, the Hopf
 * points) against the brute force that a simulation tool offers, a long CVODE simulation to the
 * settled cycle at each speed of a grid (stable cycles only). Also the accuracy of one against
 * the other at 30 m/s.
 * usage: bench_bifurcation [SPEEDS]   (speeds of the brute-force grid, default 20) */
#include "bench_util.h"

static const char *nose_path(char *buf, size_t size)
{
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    snprintf(buf, size, "%s/examples/nosegear.ini", d ? d : ".");
    return buf;
}

int main(int argc, char **argv)
{
    int speeds = argc > 1 ? atoi(argv[1]) : 20;
    char path[1024];
    nose_path(path, sizeof path);
    shimmy_error err;
    shimmy_bif_options o;
    shimmy_bif_options_default(&o);
    o.model = SHIMMY_FIELD_NOSEGEAR;
    snprintf(o.param[0], sizeof o.param[0], "nosegear.speed");
    o.start[0] = 0.5, o.stop[0] = 100, o.nat = 1, o.at[0] = 30;
    shimmy_bifurcation r;
    double t0 = bench_now();
    if (shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err)) {
        printf("continuation failed: %s\n", err.message);
        return 1;
    }
    double t_cont = bench_now() - t0, amp_cont = NAN, per_cont = NAN;
    int cycles = 0, hopf = 0;
    for (size_t i = 0; i < r.npoints; i++) {
        const shimmy_bif_point *p = &r.points[i];
        int kind = r.branches[p->branch].kind;
        cycles += kind == SHIMMY_BRANCH_CYCLES;
        hopf += kind == SHIMMY_BRANCH_EQUILIBRIA && p->type == SHIMMY_POINT_HB;
        if (kind == SHIMMY_BRANCH_CYCLES && p->type == SHIMMY_POINT_UZ && isnan(amp_cont))
            amp_cont = p->amplitude[0], per_cont = p->period;
    }
    /* brute force: settle at each speed of a grid over the unstable band, from a disturbance */
    shimmy_config cfg;
    shimmy_field *f = NULL;
    if (shimmy_config_load(path, 0, &cfg, &err) ||
        shimmy_field_make(&cfg, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", NULL, &f, &err)) {
        printf("field: %s\n", err.message);
        return 1;
    }
    shimmy_settle_options so;
    shimmy_settle_options_default(&so);
    so.t_settle = 60, so.rtol = 1e-8, so.atol = 1e-10;
    int settled = 0;
    t0 = bench_now();
    for (int k = 0; k < speeds; k++) {
        double par[2] = {10 + 45.0 * k / (speeds > 1 ? speeds - 1 : 1), 0};
        double u0[5] = {0.05, 0, 0, 0, 0};
        shimmy_settled s;
        if (shimmy_field_settle(f, par, u0, &so, &s, &err) == SHIMMY_OK && s.periodic)
            settled++;
    }
    double t_brute = bench_now() - t0;
    double par30[2] = {30, 0}, u0[5] = {0.05, 0, 0, 0, 0};
    shimmy_settled s30;
    so.t_settle = 120, so.rtol = 1e-10, so.atol = 1e-12;
    shimmy_field_settle(f, par30, u0, &so, &s30, &err);
    printf("nose gear, 0.5-100 m/s (examples/nosegear.ini)\n");
    printf("| method | wall s | what it gives |\n|---|---|---|\n");
    printf("| continuation (AUTO-07p, NTST 40) | %.3f | %d Hopf points, %d cycles on %zu branches, "
           "stable and unstable, AUTO itself %.3f s |\n", t_cont, hopf, cycles, r.nbranches,
           r.auto_seconds);
    printf("| brute force, %d speeds x 60 s of CVODE (rtol 1e-8) | %.3f | %d settled cycles, "
           "stable ones only |\n", speeds, t_brute, settled);
    printf("per speed: continuation %.4f s a point of the cycle branches, brute force %.3f s a "
           "speed (%.0f times)\n", t_cont / (cycles > 0 ? cycles : 1), t_brute / speeds,
           (t_brute / speeds) / (t_cont / (cycles > 0 ? cycles : 1)));
    printf("at 30 m/s: psi amplitude %.9f (continuation) vs %.9f (simulation, 120 s, rtol 1e-10): "
           "relative %.2g; period %.9f vs %.9f: relative %.2g\n", amp_cont, s30.amplitude[0],
           fabs(amp_cont - s30.amplitude[0]) / amp_cont, per_cont, s30.period,
           fabs(per_cont - s30.period) / per_cont);
    shimmy_field_delete(f);
    shimmy_bifurcation_free(&r);
    return 0;
}
