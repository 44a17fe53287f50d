/* Minimal test harness: every CHECK counts; main returns non-zero if any failed and prints
 * "N passed, N failed" as its closing line (read by CI). */
#ifndef SHIMMY_CHECK_H
#define SHIMMY_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_passed, check_failed;

#define CHECK(cond, ...)                                                                       \
    do {                                                                                       \
        if (cond) {                                                                            \
            check_passed++;                                                                    \
        } else {                                                                               \
            check_failed++;                                                                    \
            fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond);           \
            fprintf(stderr, __VA_ARGS__);                                                      \
            fputc('\n', stderr);                                                               \
        }                                                                                      \
    } while (0)

/* |got - want| <= tol, with both printed on failure. */
#define CHECK_NEAR(got, want, tol, what)                                                       \
    do {                                                                                       \
        double check_g_ = (got), check_w_ = (want), check_t_ = (tol);                          \
        CHECK(fabs(check_g_ - check_w_) <= check_t_, "%s: got %.17g want %.17g (diff %.3g, tol %.3g)", \
              (what), check_g_, check_w_, fabs(check_g_ - check_w_), check_t_);                \
    } while (0)

static inline int check_report(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, check_passed, check_failed);
    return check_failed ? 1 : 0;
}

#endif
