/* Sweep throughput: RG-1 touchdowns per second through shimmy_sweep_run (journal with fsync
 * included) with 1 and 2 jobs side by side, the speed-up, and the time 10^4 cases would take;
 * the same with stick = setvalued and the time of 10^5 (issue 12's goal). Also the engine's own
 * cost per case (a case that does nothing).
 * usage: bench_sweep [CASES (default 200)] [DIR (default /tmp)] [REPEATS (default 2, best of)] */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_util.h"
#include "shimmy.h"

static int empty_case(void *user, size_t index, const shimmy_config *cfg,
                      const shimmy_friction *friction, const shimmy_sim_options *options,
                      shimmy_summary *summary, shimmy_error *err)
{
    return SHIMMY_OK;
}

/* Remove a sweep directory (files only: journal, sweep.csv, lock); no shell, any name. */
static int remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct dirent *e;
    int rc = 0;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        rc |= unlink(path);
    }
    closedir(d);
    return rc | rmdir(dir);
}

/* Seconds for one sweep of `cases` RG-1 cases over (h, f1) in a fresh directory. */
static double time_sweep(int cases, int jobs, shimmy_sweep_case_fn fn, const char *root,
                         const char *tag, const char *set)
{
    shimmy_config base;
    shimmy_error err = {0};
    shimmy_sweep *s = NULL;
    if (shimmy_config_rg1(&base, &err) || (set && shimmy_config_set(&base, set, &err)) ||
        shimmy_sweep_create(&base, "bench", &s, &err)) {
        fprintf(stderr, "bench_sweep: %s\n", err.message);
        exit(1);
    }
    int nf = 10, nh = cases / nf > 0 ? cases / nf : 1;
    char v1[128], v2[128];
    snprintf(v1, sizeof v1, "contact.rolling_h=0:12:%d", nh);
    snprintf(v2, sizeof v2, "contact.f1=0.3:0.9:%d", nf);
    if (nh == 1)
        snprintf(v1, sizeof v1, "contact.rolling_h=5");
    if (shimmy_sweep_vary(s, v1, &err) || shimmy_sweep_vary(s, v2, &err)) {
        fprintf(stderr, "bench_sweep: %s\n", err.message);
        exit(1);
    }
    char dir[512];
    snprintf(dir, sizeof dir, "%s/bench_sweep.%ld.%s.%d", root, (long)getpid(), tag, jobs);
    shimmy_sweep_options opt = {.jobs = jobs, .plots = 0, .run_case = fn};
    shimmy_sweep_report rep;
    double t0 = bench_now();
    int rc = shimmy_sweep_run(s, dir, &opt, &rep, &err);
    double dt = bench_now() - t0;
    if (rc || rep.failed) {
        fprintf(stderr, "bench_sweep: %s (%zu failed)\n", err.message, rep.failed);
        exit(1);
    }
    if (remove_dir(dir) != 0)
        fprintf(stderr, "bench_sweep: could not remove %s\n", dir);
    shimmy_sweep_free(s);
    return dt;
}

int main(int argc, char **argv)
{
    int cases = argc > 1 ? atoi(argv[1]) : 200;
    const char *root = argc > 2 ? argv[2] : "/tmp";
    int repeats = argc > 3 ? atoi(argv[3]) : 2;
    if (cases < 10 || repeats < 1) {
        fprintf(stderr, "usage: bench_sweep [CASES >= 10] [DIR] [REPEATS >= 1]\n");
        return 2;
    }
    cases -= cases % 10;
    printf("bench_sweep: %d RG-1 touchdowns (h 0..12 x f1 0.3..0.9, t_end 2 s), journal in %s, "
           "best of %d\n",
           cases, root, repeats);
    double e1 = time_sweep(cases, 1, empty_case, root, "empty", NULL);
    printf("  engine alone (empty case, 1 job): %.3f ms per case (config, journal line, fsync)\n",
           1e3 * e1 / cases);
    /* alternate 1 and 2 jobs, best of `repeats`: other load on the machine hits both alike */
    double t1 = 1e300, t2 = 1e300, s1 = 1e300, s2 = 1e300;
    const char *sv = "contact.stick=setvalued";
    for (int r = 0; r < repeats; r++) {
        double a = time_sweep(cases, 1, NULL, root, "rg1", NULL);
        double b = time_sweep(cases, 2, NULL, root, "rg1", NULL);
        double c = time_sweep(cases, 1, NULL, root, "sv", sv);
        double d = time_sweep(cases, 2, NULL, root, "sv", sv);
        t1 = a < t1 ? a : t1;
        t2 = b < t2 ? b : t2;
        s1 = c < s1 ? c : s1;
        s2 = d < s2 ? d : s2;
    }
    printf("  %-6s %10s %10s %12s %16s\n", "jobs", "seconds", "cases/s", "ms/case", "10^4 cases, s");
    printf("  %-6d %10.3f %10.1f %12.2f %16.1f\n", 1, t1, cases / t1, 1e3 * t1 / cases,
           1e4 * t1 / cases);
    printf("  %-6d %10.3f %10.1f %12.2f %16.1f\n", 2, t2, cases / t2, 1e3 * t2 / cases,
           1e4 * t2 / cases);
    printf("  speed-up 1 -> 2 jobs: %.2f (goal >= 1.8); 10^4 cases on 2 jobs: %.1f s (goal <= 60)\n",
           t1 / t2, 1e4 * t2 / cases);
    printf("  stick = setvalued:\n");
    printf("  %-6d %10.3f %10.1f %12.2f %16.1f\n", 1, s1, cases / s1, 1e3 * s1 / cases,
           1e4 * s1 / cases);
    printf("  %-6d %10.3f %10.1f %12.2f %16.1f\n", 2, s2, cases / s2, 1e3 * s2 / cases,
           1e4 * s2 / cases);
    printf("  setvalued on 2 jobs: %.2f times the regularised law's cases per second; 10^5 cases: "
           "%.0f s (goal <= 60)\n",
           t2 / s2, 1e5 * s2 / cases);
    return 0;
}
