/* The C side of bench/bench_python.py: RG-1's friction law evaluated on the rows of a file, by
 * a plain loop of shimmy_friction_eval and by one shimmy_friction_eval_array call.
 *
 * usage: friction_loop FILE METHOD REPEATS [OUT]
 *
 * FILE holds raw little-endian doubles v1, v2, omega, row by row. The spot is RG-1's at its
 * nominal load, as pyshimmy.Spot.from_config() and `shimmy contact` make it, and the law is
 * prepared for its b/a alone. Both ways are timed best of REPEATS (one thread) on the same
 * three input arrays into the same kind of output array; their outputs must be equal to the
 * bit (exit 1 if not). OUT, if given, gets the loop's resultants as raw doubles F1, F2, Mz, N,
 * My row by row. One line on stdout, key=value.
 *
 * Linked to libshimmy.so (the target shimmy_shared), the library the Python package loads.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "shimmy.h"

_Static_assert(sizeof(shimmy_contact_load) == 5 * sizeof(double),
               "OUT is written as rows of five doubles");

static void die(const char *what)
{
    fprintf(stderr, "friction_loop: %s\n", what);
    exit(2);
}

/* The rows of FILE split into three arrays; returns the row count. */
static size_t read_rows(const char *path, double **v1, double **v2, double **omega)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        die("cannot open the input file");
    if (fseek(f, 0, SEEK_END) != 0)
        die("cannot seek the input file");
    const long bytes = ftell(f);
    rewind(f);
    if (bytes <= 0 || bytes % (long)(3 * sizeof(double)) != 0)
        die("the input file is not a whole number of rows of three doubles");
    const size_t n = (size_t)bytes / (3 * sizeof(double));
    double *rows = malloc((size_t)bytes);
    *v1 = malloc(n * sizeof(double));
    *v2 = malloc(n * sizeof(double));
    *omega = malloc(n * sizeof(double));
    if (!rows || !*v1 || !*v2 || !*omega)
        die("out of memory");
    if (fread(rows, sizeof(double), 3 * n, f) != 3 * n)
        die("cannot read the input file");
    fclose(f);
    for (size_t i = 0; i < n; i++) {
        (*v1)[i] = rows[3 * i];
        (*v2)[i] = rows[3 * i + 1];
        (*omega)[i] = rows[3 * i + 2];
    }
    free(rows);
    return n;
}

int main(int argc, char **argv)
{
    if (argc < 4 || argc > 5) {
        fprintf(stderr, "usage: friction_loop FILE METHOD REPEATS [OUT]\n");
        return 2;
    }
    shimmy_friction_method method;
    if (shimmy_friction_method_parse(argv[2], &method) != SHIMMY_OK)
        die("METHOD: expected exact, table, pade or ellipsoid");
    const int repeats = atoi(argv[3]);
    if (repeats < 1)
        die("REPEATS: expected a positive count");

    double *v1, *v2, *omega;
    const size_t n = read_rows(argv[1], &v1, &v2, &omega);

    /* RG-1's spot at its nominal load, as pyshimmy.Spot.from_config() makes it */
    shimmy_config cfg;
    shimmy_error err = {0};
    if (shimmy_config_rg1(&cfg, &err) != SHIMMY_OK)
        die(err.message);
    shimmy_contact_config nominal = cfg.contact;
    nominal.load = SHIMMY_LOAD_CONSTANT;
    shimmy_spot spot;
    shimmy_spot_at(&nominal, 0.0, &spot);
    shimmy_friction *fr = NULL;
    const double aspect = spot.b / spot.a;
    if (shimmy_friction_make(method, &spot, aspect, aspect, &fr, &err) != SHIMMY_OK)
        die(err.message);

    shimmy_contact_load *loop = malloc(n * sizeof *loop), *array = malloc(n * sizeof *array);
    double *t_loop = malloc((size_t)repeats * sizeof(double));
    double *t_array = malloc((size_t)repeats * sizeof(double));
    if (!loop || !array || !t_loop || !t_array)
        die("out of memory");
    const ptrdiff_t stride[3] = {1, 1, 1};
    for (int r = 0; r < repeats; r++) {
        double t0 = bench_now();
        for (size_t i = 0; i < n; i++)
            shimmy_friction_eval(fr, &spot, v1[i], v2[i], omega[i], &loop[i]);
        t_loop[r] = bench_now() - t0;
        t0 = bench_now();
        if (shimmy_friction_eval_array(fr, &spot, n, v1, v2, omega, stride, array, &err) !=
            SHIMMY_OK)
            die(err.message);
        t_array[r] = bench_now() - t0;
    }
    double best_loop = t_loop[0], best_array = t_array[0];
    for (int r = 1; r < repeats; r++) {
        best_loop = t_loop[r] < best_loop ? t_loop[r] : best_loop;
        best_array = t_array[r] < best_array ? t_array[r] : best_array;
    }
    const double median_loop = bench_median(t_loop, repeats);
    const double median_array = bench_median(t_array, repeats);

    const int equal = memcmp(loop, array, n * sizeof *loop) == 0;
    double checksum = 0.0;
    for (size_t i = 0; i < n; i++)
        checksum += loop[i].F1 + loop[i].F2 + loop[i].Mz + loop[i].N + loop[i].My;
    const double ns = 1e9 / (double)n;
    printf("method=%s n=%zu repeats=%d loop_ns=%.3f array_ns=%.3f loop_median_ns=%.3f "
           "array_median_ns=%.3f checksum=%.17g bitwise_equal=%s\n",
           shimmy_friction_method_name(method), n, repeats, best_loop * ns, best_array * ns,
           median_loop * ns, median_array * ns, checksum, equal ? "yes" : "no");

    if (argc == 5) {
        FILE *f = fopen(argv[4], "wb");
        if (!f || fwrite(loop, sizeof *loop, n, f) != n || fclose(f) != 0)
            die("cannot write the output file");
    }
    shimmy_friction_delete(fr);
    free(v1);
    free(v2);
    free(omega);
    free(loop);
    free(array);
    free(t_loop);
    free(t_array);
    if (!equal) {
        fprintf(stderr, "friction_loop: the loop and the array call differ\n");
        return 1;
    }
    return 0;
}
