/* Fuzz the friction resultants (src/contact*.c) of every method: exact, table, pade and
 * ellipsoid (include/shimmy.h, "Contact spot and dry friction"; docs/contact.md, docs/model.md
 * section 2).
 *
 * Input: one byte (bits 0-1 the pressure: uniform, hertz, power, power; bit 2 the table method
 * too; bit 3 any b/a the configuration accepts), then up to 11 doubles (8 bytes each, native
 * order; missing ones are 0): v1, v2, omega, a, s, p, f1, f2, t, N, delta.
 * The kinematics are kept to |x| <= 1e300 (x outside: its remainder by 1e300; not finite: 0).
 * The spot is brought into what the configuration accepts ([contact]: a, b in (0, 10] m, p in
 * [0, 50], f1, f2 in (0, 10], |h| <= 1e6 with |h| a <= 1, N in [0, 1e9], delta in [0, 1e3]),
 * each by a remainder, so that tiny and extreme values stay reachable: b = min(a 2^s, 10) with s
 * the remainder of the fifth double by 12 (b/a within 2^+-12; with bit 3 by 1100: any b/a of
 * a, b in (0, 10]), h = t' min(1e6, 1/a) with t' the remainder of t by 1. A spot the library's
 * own domain check refuses (shimmy_spot_check: b/a bounds, ...) is skipped, as is a method whose
 * law shimmy_friction_make refuses for it; both must say why. A table law costs ~0.02-1.4 s to
 * build under the sanitizers, so the table method gets the spot with b/a rounded to a power of
 * 2^(1/4) and a power profile's p to a multiple of 1/4 (the laws are kept and reused), and only
 * when bit 2 asks for it: the other methods run at speed.
 *
 * Oracle, for each method (the table prepared for its spot's own b/a, as `shimmy contact`
 * does): the outputs are finite; N is the spot's and My = -h N a^2 / (2 (p + 2)); the friction
 * power F1 v1 + F2 v2 + Mz omega is <= 0 (to round-off: 1e-11 f N |(v1, v2, a omega)|; the
 * table to its documented accuracy, 1e-4 of that); reversing (v1, v2, omega) reverses F and
 * Mz, and mirroring the spot about xi1, (v1, -v2, -omega), gives (F1, -F2, -Mz) (to
 * round-off); the array call gives the single call's bits; no motion, no friction;
 * shimmy_contact_exact agrees with the prepared exact law. For b/a in [1/6, 6] and p <= 20 the
 * table is within 1e-3 f N of the exact resultants of its spot (docs/contact.md measures 1.1e-4
 * at worst). Results below 1e-300 count as round-off of subnormal products. A hang (the exact
 * method on some spot) is a libFuzzer timeout. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

enum { NMETHOD = 4 };

/* Table laws kept from input to input for the shapes (pressure exponent, b/a) seen last:
 * the fuzzer comes back to the spots of its corpus again and again. Least recently used goes
 * first. */
enum { NCACHE = 24 };
static struct {
    shimmy_friction *law;
    double p, aspect;
    unsigned long used;
} cache[NCACHE];
static unsigned long clock_now;

static void free_table(void)
{
    for (int i = 0; i < NCACHE; i++)
        shimmy_friction_delete(cache[i].law);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    atexit(free_table);
    return 0;
}

static double get_double(const uint8_t *data, size_t size, size_t i)
{
    double x = 0.0;
    if (8 * i + 8 <= size)
        memcpy(&x, data + 8 * i, 8);
    return x;
}

/* A kinematic value, |x| <= 1e300. */
static double kinematic(double x)
{
    if (!isfinite(x))
        return 0.0;
    return fabs(x) > 1e300 ? fmod(x, 1e300) : x;
}

/* A value in (0, hi] (zero and non-finite: dflt). */
static double positive(double x, double hi, double dflt)
{
    x = fabs(x);
    if (!isfinite(x) || x == 0.0)
        return dflt;
    if (x > hi)
        x = fmod(x, hi);
    return x == 0.0 ? hi : x;
}

/* A value in [0, hi] (non-finite: 0). */
static double nonnegative(double x, double hi)
{
    x = fabs(x);
    if (!isfinite(x))
        return 0.0;
    return x > hi ? fmod(x, hi) : x;
}

static int finite_load(const shimmy_contact_load *L)
{
    return isfinite(L->F1) && isfinite(L->F2) && isfinite(L->Mz) && isfinite(L->N) &&
           isfinite(L->My);
}

static void describe(char *buf, size_t n, const shimmy_spot *s, double v1, double v2, double w)
{
    snprintf(buf, n,
             "spot a=%.17g b=%.17g pressure=%d p=%.17g f1=%.17g f2=%.17g h=%.17g N=%.17g "
             "delta=%.17g; v1=%.17g v2=%.17g omega=%.17g",
             s->a, s->b, (int)s->pressure, s->exponent, s->f1, s->f2, s->h, s->N, s->delta, v1,
             v2, w);
}

static int is_cached(const shimmy_friction *law)
{
    for (int i = 0; i < NCACHE; i++)
        if (law && cache[i].law == law)
            return 1;
    return 0;
}

/* The law of method m for spot (prepared for its b/a); NULL if the library refuses it. */
static shimmy_friction *law_for(shimmy_friction_method m, const shimmy_spot *spot)
{
    shimmy_error err = {0};
    shimmy_friction *law = NULL;
    const double aspect = spot->b / spot->a;
    int slot = 0;
    if (m == SHIMMY_FRICTION_TABLE) {
        for (int i = 0; i < NCACHE; i++) {
            if (cache[i].law && cache[i].p == spot->exponent && cache[i].aspect == aspect) {
                cache[i].used = ++clock_now;
                return cache[i].law;
            }
            if (cache[i].used < cache[slot].used)
                slot = i;
        }
    }
    int rc = shimmy_friction_make(m, spot, aspect, aspect, &law, &err);
    if (rc) { /* outside the method's domain: it must say so */
        fuzz_check_error("shimmy_friction_make", rc, &err);
        if (law)
            fuzz_fail("shimmy_friction_make failed (%s) but returned a law", err.message);
        return NULL;
    }
    if (m == SHIMMY_FRICTION_TABLE) {
        shimmy_friction_delete(cache[slot].law);
        cache[slot].law = law;
        cache[slot].p = spot->exponent;
        cache[slot].aspect = aspect;
        cache[slot].used = ++clock_now;
    }
    return law;
}

/* |a - b| <= tol, or both the same non-finite value. */
static int near(double a, double b, double tol) { return fabs(a - b) <= tol || a == b; }

/* Check one method on spot; 0 if its law is refused for this spot. */
static int check_method(shimmy_friction_method m, const shimmy_spot *spot, double v1, double v2,
                        double w, shimmy_contact_load *out)
{
    const char *name = shimmy_friction_method_name(m);
    char what[512];
    describe(what, sizeof what, spot, v1, v2, w);
    shimmy_friction *law = law_for(m, spot);
    if (!law)
        return 0;
    shimmy_contact_load L, R, M;
    shimmy_friction_eval(law, spot, v1, v2, w, &L);
    if (!finite_load(&L))
        fuzz_fail("%s: resultants not finite: F1=%g F2=%g Mz=%g N=%g My=%g (%s)", name, L.F1,
                  L.F2, L.Mz, L.N, L.My, what);
    if (L.N != spot->N)
        fuzz_fail("%s: N = %.17g for a spot of N = %.17g (%s)", name, L.N, spot->N, what);
    const double my = -spot->h * spot->N * spot->a * spot->a / (2.0 * (spot->exponent + 2.0));
    if (!near(L.My, my, 1e-12 * fabs(my) + 1e-300))
        fuzz_fail("%s: My = %.17g, expected %.17g (%s)", name, L.My, my, what);

    /* friction power, in long double (no overflow of the products) */
    const long double p1 = (long double)L.F1 * v1, p2 = (long double)L.F2 * v2,
                      p3 = (long double)L.Mz * w;
    const long double power = p1 + p2 + p3;
    /* round-off of the products, and of the moments in units of f N q, q = |(v1, v2, a omega)|
     * (exact: ~1e-13; the table: its interpolation error): a term the friction power would
     * hold may underflow (a subnormal a takes Mz omega to 0) and leave only that round-off */
    const double aw = spot->a * w;
    const long double q = sqrtl((long double)v1 * v1 + (long double)v2 * v2 +
                                (long double)spot->a * spot->a * (long double)w * w);
    const long double fnq = (long double)(spot->f1 + spot->f2) * spot->N * q;
    long double tol = 1e-9L * (fabsl(p1) + fabsl(p2) + fabsl(p3)) +
                      (m == SHIMMY_FRICTION_TABLE ? 1e-4L : 1e-11L) * fnq;
    if (power > tol)
        fuzz_fail("%s: friction power F.v + Mz omega = %Lg > 0 (F1 v1 = %Lg, F2 v2 = %Lg, "
                  "Mz omega = %Lg; %s)",
                  name, power, p1, p2, p3, what);

    if (v1 == 0.0 && v2 == 0.0 && aw == 0.0 && (L.F1 != 0.0 || L.F2 != 0.0 || L.Mz != 0.0))
        fuzz_fail("%s: friction without motion (%s)", name, what);

    /* symmetries, to round-off in units of f N (a for the torque) */
    /* (results below 1e-300 are round-off of subnormal products) */
    const double f = fmax(spot->f1, spot->f2), tf = 1e-9 * f * spot->N + 1e-300,
                 tm = 1e-9 * f * spot->N * spot->a + 1e-300;
    shimmy_friction_eval(law, spot, -v1, -v2, -w, &R);
    if (!near(R.F1, -L.F1, tf) || !near(R.F2, -L.F2, tf) || !near(R.Mz, -L.Mz, tm))
        fuzz_fail("%s: reversal gives (%.17g, %.17g, %.17g), not minus (%.17g, %.17g, %.17g) "
                  "(%s)",
                  name, R.F1, R.F2, R.Mz, L.F1, L.F2, L.Mz, what);
    shimmy_friction_eval(law, spot, v1, -v2, -w, &M);
    if (!near(M.F1, L.F1, tf) || !near(M.F2, -L.F2, tf) || !near(M.Mz, -L.Mz, tm))
        fuzz_fail("%s: mirror about xi1 gives (%.17g, %.17g, %.17g) for (%.17g, %.17g, %.17g) "
                  "(%s)",
                  name, M.F1, M.F2, M.Mz, L.F1, L.F2, L.Mz, what);

    /* the array call: the same bits */
    const ptrdiff_t stride[3] = {0, 0, 0};
    shimmy_contact_load A;
    shimmy_error err = {0};
    int rc = shimmy_friction_eval_array(law, spot, 1, &v1, &v2, &w, stride, &A, &err);
    if (rc)
        fuzz_fail("%s: shimmy_friction_eval_array refused finite kinematics: %s (%s)", name,
                  err.message, what);
    if (memcmp(&A, &L, sizeof A) != 0)
        fuzz_fail("%s: shimmy_friction_eval_array differs from shimmy_friction_eval (%s)", name,
                  what);
    *out = L;
    if (!is_cached(law))
        shimmy_friction_delete(law);
    return 1;
}

/* The table method on spot rounded (b/a to a power of 2^(1/4), p to a multiple of 1/4). */
static void check_table(const shimmy_spot *spot, double v1, double v2, double w)
{
    shimmy_spot ts = *spot;
    const double k = round(4.0 * log2(spot->b / spot->a));
    ts.b = ts.a * exp2(k / 4.0);
    if (ts.b > 10.0) {
        ts.b = 10.0;
        ts.a = ts.b / exp2(k / 4.0);
    }
    if (ts.pressure == SHIMMY_PRESSURE_POWER)
        ts.exponent = round(4.0 * ts.exponent) / 4.0;
    if (!(fabs(ts.h) * ts.a <= 1.0))
        ts.h = copysign(1.0 / ts.a, ts.h) * (1.0 - 1e-15);
    shimmy_error err = {0};
    int rc = shimmy_spot_check(&ts, &err);
    if (rc) {
        fuzz_check_error("shimmy_spot_check", rc, &err);
        return;
    }
    shimmy_contact_load T, X;
    if (!check_method(SHIMMY_FRICTION_TABLE, &ts, v1, v2, w, &T))
        return;
    /* its accuracy where docs/contact.md measured it */
    const double aspect = ts.b / ts.a;
    if (!(aspect >= 1.0 / 6.0 && aspect <= 6.0 && ts.exponent <= 20.0))
        return;
    rc = shimmy_contact_exact(&ts, v1, v2, w, &X, &err);
    if (rc)
        fuzz_fail("shimmy_contact_exact refused a valid spot: %s", err.message);
    const double tol = 1e-3 * fmax(ts.f1, ts.f2) * ts.N; /* below 1e-300: subnormal round-off */
    if (!near(T.F1, X.F1, tol + 1e-300) || !near(T.F2, X.F2, tol + 1e-300) ||
        !near(T.Mz, X.Mz, tol * ts.a + 1e-300)) {
        char what[512];
        describe(what, sizeof what, &ts, v1, v2, w);
        fuzz_fail("table (%.17g, %.17g, %.17g) off the exact (%.17g, %.17g, %.17g) by more "
                  "than 1e-3 f N (%s)",
                  T.F1, T.F2, T.Mz, X.F1, X.F2, X.Mz, what);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const unsigned kind = data[0] & 3, with_table = (data[0] & 4) != 0,
                   any_aspect = (data[0] & 8) != 0;
    data++;
    size--;
    const double v1 = kinematic(get_double(data, size, 0));
    const double v2 = kinematic(get_double(data, size, 1));
    const double w = kinematic(get_double(data, size, 2));
    shimmy_spot spot;
    memset(&spot, 0, sizeof spot);
    spot.a = positive(get_double(data, size, 3), 10.0, 0.08);
    double s = get_double(data, size, 4);
    s = isfinite(s) ? fmod(s, any_aspect ? 1100.0 : 12.0) : 0.0;
    spot.b = fmin(spot.a * exp2(s), 10.0);
    spot.pressure = kind == 0 ? SHIMMY_PRESSURE_UNIFORM
                              : kind == 1 ? SHIMMY_PRESSURE_HERTZ : SHIMMY_PRESSURE_POWER;
    spot.exponent =
        kind == 0 ? 0.0 : kind == 1 ? 0.5 : nonnegative(get_double(data, size, 5), 50.0);
    spot.f1 = positive(get_double(data, size, 6), 10.0, 0.6);
    spot.f2 = positive(get_double(data, size, 7), 10.0, 0.5);
    /* h from t in [-1, 1]: |h| a <= 1 and |h| <= 1e6 */
    double t = get_double(data, size, 8);
    t = isfinite(t) ? fmod(t, 1.0) : 0.0;
    spot.h = t * fmin(1e6, 1.0 / spot.a);
    if (!(fabs(spot.h) * spot.a <= 1.0)) /* rounding of 1/a */
        spot.h = nextafter(spot.h, 0.0);
    spot.N = nonnegative(get_double(data, size, 9), 1e9);
    spot.delta = nonnegative(get_double(data, size, 10), 1e3);

    shimmy_error err = {0};
    int rc = shimmy_spot_check(&spot, &err);
    if (rc) { /* outside the library's domain: it must say why */
        fuzz_check_error("shimmy_spot_check", rc, &err);
        return 0;
    }
    shimmy_contact_load L[NMETHOD];
    int have[NMETHOD] = {0};
    /* the closed-form laws, then the reference */
    static const shimmy_friction_method order[3] = {SHIMMY_FRICTION_ELLIPSOID,
                                                    SHIMMY_FRICTION_PADE, SHIMMY_FRICTION_EXACT};
    for (int i = 0; i < 3; i++)
        have[order[i]] = check_method(order[i], &spot, v1, v2, w, &L[order[i]]);

    if (have[SHIMMY_FRICTION_EXACT]) { /* the one-shot exact call agrees with the prepared law */
        shimmy_contact_load X;
        rc = shimmy_contact_exact(&spot, v1, v2, w, &X, &err);
        if (rc)
            fuzz_fail("shimmy_contact_exact refused a valid spot: %s", err.message);
        const shimmy_contact_load *E = &L[SHIMMY_FRICTION_EXACT];
        const double fN = fmax(spot.f1, spot.f2) * spot.N;
        if (!near(X.F1, E->F1, 1e-12 * fN + 1e-300) || !near(X.F2, E->F2, 1e-12 * fN + 1e-300) ||
            !near(X.Mz, E->Mz, 1e-12 * fN * spot.a + 1e-300))
            fuzz_fail("shimmy_contact_exact (%.17g, %.17g, %.17g) differs from the exact law "
                      "(%.17g, %.17g, %.17g)",
                      X.F1, X.F2, X.Mz, E->F1, E->F2, E->Mz);
    }
    if (with_table)
        check_table(&spot, v1, v2, w);
    return 0;
}
