/* t.h: a minimal test harness. CHECK records a failure and goes on; a test
 * program exits non-zero when any check failed (meson counts programs). */
#ifndef T_H
#define T_H
#include <math.h>
#include <stdio.h>

static int t_failures, t_checks;
#define CHECK(cond, ...)                                                             \
    do {                                                                             \
        t_checks++;                                                                  \
        if (!(cond)) {                                                               \
            t_failures++;                                                            \
            fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                            \
            fputc('\n', stderr);                                                     \
        }                                                                            \
    } while (0)
#define CHECK_NEAR(a, b, tol, what)                                                                \
    do {                                                                                           \
        double a_ = (a), b_ = (b);                                                                 \
        CHECK(fabs(a_ - b_) <= (tol), "%s: %.17g vs %.17g (tol %g)", what, a_, b_, (double)(tol)); \
    } while (0)
#define T_DONE() (printf("%d checks, %d failed\n", t_checks, t_failures), t_failures ? 1 : 0)
#endif
