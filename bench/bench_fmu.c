/* The FMU against the library, side by side in one run: an RG-1 touchdown (2 s) by
 * shimmy_simulate sampled every 1 ms, and by the FMU's Co-Simulation in steps of 1 ms and of
 * 0.1 ms through the project's importer (tests/fmi_import.c: dlopen, the fmi2 calls), reading
 * eight outputs after each step; and the FMU's instantiation and initialisation (the friction
 * table is built there, on one thread). The samples at 1 ms are the same numbers
 * (tests/test_fmu.c); this measures what the FMI boundary costs.
 *
 * usage: bench_fmu [REPEATS]   (default 9; medians reported) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_util.h"
#include "fmi_import.h"
#include "shimmy.h"

static const char *const names[8] = {"x", "y", "gamma", "w", "n_x", "n_y", "F_x", "N"};

/* One Co-Simulation run of T in steps of h; *init gets the seconds of instantiate to the end
 * of initialisation. */
static int cs_run(const fmu_t *fmu, double h, double T, double *init, double *run)
{
    fmu_log log = {0};
    fmi2CallbackFunctions cb = fmu_callbacks(&log);
    fmi2ValueReference vr[8];
    double v[8];
    for (int i = 0; i < 8; i++)
        vr[i] = fmu_vr(fmu, names[i]);
    double t0 = bench_now();
    fmi2Component c = fmu_instantiate(fmu, fmi2CoSimulation, "bench", &cb);
    if (!c || fmu->fn.SetupExperiment(c, fmi2False, 0, 0, fmi2True, T) ||
        fmu->fn.EnterInitializationMode(c) || fmu->fn.ExitInitializationMode(c)) {
        fprintf(stderr, "bench_fmu: initialisation: %s\n", log.last);
        return 1;
    }
    double t1 = bench_now();
    long n = (long)(T / h + 0.5);
    for (long k = 0; k < n; k++)
        if (fmu->fn.DoStep(c, (double)k * h, h, fmi2True) || fmu->fn.GetReal(c, vr, 8, v)) {
            fprintf(stderr, "bench_fmu: step %ld: %s\n", k, log.last);
            return 1;
        }
    *run = bench_now() - t1;
    *init = t1 - t0;
    fmu->fn.FreeInstance(c);
    return 0;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 9;
    if (reps < 1 || reps > 64)
        reps = 9;
    shimmy_config cfg;
    shimmy_error err;
    char dir[] = "/tmp/bench_fmu.XXXXXX", path[64], msg[1024];
    if (shimmy_config_rg1(&cfg, &err) || shimmy_config_set(&cfg, "run.output_step=1e-3", &err) ||
        !mkdtemp(dir)) {
        fprintf(stderr, "bench_fmu: %s\n", err.message);
        return 1;
    }
    snprintf(path, sizeof path, "%s/rg1.fmu", dir);
    shimmy_fmu_options opt = {"rg1", NULL, 1, NULL, 2};
    fmu_t *fmu = NULL;
    if (shimmy_fmu_export(&cfg, &opt, path, &err) || fmu_open(path, &fmu, msg, sizeof msg)) {
        fprintf(stderr, "bench_fmu: %s %s\n", err.message, msg);
        return 1;
    }
    double lib[64], init[64], cs1[64], cs01[64], dummy;
    shimmy_model *model = NULL;
    shimmy_summary sum;
    shimmy_sim_options so = {0};
    if (shimmy_model_make(&cfg, &model, &err))
        return 1;
    for (int i = 0; i < reps; i++) {
        double t0 = bench_now();
        if (shimmy_simulate_model(model, &so, &sum, &err))
            return 1;
        lib[i] = bench_now() - t0;
        if (cs_run(fmu, 1e-3, cfg.run.t_end, &init[i], &cs1[i]) ||
            cs_run(fmu, 1e-4, cfg.run.t_end, &dummy, &cs01[i]))
            return 1;
    }
    double L = bench_median(lib, reps), I = bench_median(init, reps);
    double C1 = bench_median(cs1, reps), C01 = bench_median(cs01, reps);
    printf("RG-1 touchdown, 2 s, median of %d (one thread)\n", reps);
    printf("  %-44s %8.2f ms\n", "shimmy_simulate, samples every 1 ms", 1e3 * L);
    printf("  %-44s %8.2f ms  (%.2f x)\n", "FMU Co-Simulation, 2000 steps of 1 ms", 1e3 * C1, C1 / L);
    printf("  %-44s %8.2f ms  (%.2f x)\n", "FMU Co-Simulation, 20000 steps of 0.1 ms", 1e3 * C01,
           C01 / L);
    printf("  %-44s %8.2f ms\n", "FMU instantiate + initialise (table built)", 1e3 * I);
    printf("  per step of 0.1 ms beyond the 1 ms run: %.2f us\n", 1e6 * (C01 - C1) / 18000.0);
    shimmy_model_delete(model);
    fmu_close(fmu);
    unlink(path);
    rmdir(dir);
    return 0;
}
