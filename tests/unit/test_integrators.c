/* The integrators: orders of convergence on a deterministic scene, the stiff
 * and coarse settings (Y x 100, dt x 100), and the south-pole aster driven on
 * to coverage 1.5. Release build only (physics suite). */
#include "helpers.h"
#include <string.h>

/* 30 growing cells packed in a disc, no noise, no division: a smooth ODE. */
#define CONV_SCENE                                                                        \
    "surface: {kind: plane}\neffects: {growth: {}, contact: {}}\n"                        \
    "initial: {kind: random, count: 30, radius: 7 um, length: 2.5 um}\nstop: {time: 0.3 " \
    "h}\nseed: 3\n"

typedef struct {
    uint64_t id;
    double x[3], u[3], l;
} cell_state;

static int final_state(const char *method, const char *dt, const char *extra, cell_state *out,
                       size_t *n, long *steps)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml, "%sintegrator: {method: %s, dt: %s%s}\n", CONV_SCENE, method, dt,
             extra);
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) return -1;
    s.t_end = sc.stop.time;
    cl_error err = {0};
    int rc = 0;
    while (!rc && s.t < sc.stop.time * (1 - 1e-12)) rc = cl_sim_step(&s, &err);
    if (rc) fprintf(stderr, "%s dt %s: %s\n", method, dt, err.msg);
    *n = s.c.n;
    *steps = (long)s.step;
    for (size_t i = 0; i < s.c.n; i++) {
        size_t k = s.c.id[i] - 1; /* ids 1..n: no divisions */
        out[k].id = s.c.id[i];
        memcpy(out[k].x, s.c.x + 3 * i, sizeof out[k].x);
        memcpy(out[k].u, s.c.u + 3 * i, sizeof out[k].u);
        out[k].l = s.c.l[i];
    }
    cl_sim_free(&s);
    cl_scene_free(&sc);
    return rc;
}

/* the largest error in any cell's centre or tips */
static double state_error(const cell_state *a, const cell_state *b, size_t n)
{
    double e = 0;
    for (size_t k = 0; k < n; k++) {
        double dx[3], du[3];
        cl_sub(a[k].x, b[k].x, dx);
        cl_sub(a[k].u, b[k].u, du);
        double ek = cl_norm(dx) + 0.5 * a[k].l * cl_norm(du);
        if (ek > e) e = ek;
    }
    return e;
}

static double fitted_order(const double *dt, const double *err, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < n; k++) {
        double x = log(dt[k]), y = log(err[k]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

static void test_convergence(void)
{
    static cell_state ref[64], st[64];
    size_t n = 0, m = 0;
    long steps;
    if (final_state("heun", "0.0009 s", "", ref, &n, &steps) != 0) {
        CHECK(0, "reference");
        return;
    }
    const char *dts[] = {"0.072 s", "0.036 s", "0.018 s", "0.009 s"};
    double dtv[] = {0.072, 0.036, 0.018, 0.009}, e_euler[4], e_heun[4], e_imp[4];
    for (int k = 0; k < 4; k++) {
        CHECK(final_state("euler", dts[k], "", st, &m, &steps) == 0 && m == n, "euler dt %s",
              dts[k]);
        e_euler[k] = state_error(st, ref, n);
        CHECK(final_state("heun", dts[k], "", st, &m, &steps) == 0 && m == n, "heun dt %s", dts[k]);
        e_heun[k] = state_error(st, ref, n);
        CHECK(final_state("implicit", dts[k], "", st, &m, &steps) == 0 && m == n, "implicit dt %s",
              dts[k]);
        e_imp[k] = state_error(st, ref, n);
        printf("dt %-8s euler error %.3e um   heun error %.3e um   implicit error %.3e um\n",
               dts[k], e_euler[k], e_heun[k], e_imp[k]);
    }
    double p_euler = fitted_order(dtv, e_euler, 4), p_heun = fitted_order(dtv, e_heun, 4),
           p_imp = fitted_order(dtv, e_imp, 4);
    printf("fitted order: euler %.3f, heun %.3f, implicit %.3f\n", p_euler, p_heun, p_imp);
    CHECK(p_imp >= 0.9 && p_imp <= 1.1, "linearly implicit Euler is first order: %g", p_imp);
    CHECK(p_euler >= 0.9 && p_euler <= 1.1, "explicit Euler is first order: %g", p_euler);
    CHECK(p_heun >= 1.8 && p_heun <= 2.2, "Heun is second order: %g", p_heun);
    /* adaptive: the error falls with the tolerance, and stays below it times
     * the number of steps (local errors add up at most linearly) */
    const char *tols[] = {"1e-6 um", "1e-7 um", "1e-8 um"};
    double tolv[] = {1e-6, 1e-7, 1e-8}, e_ad[3];
    for (int k = 0; k < 3; k++) {
        char extra[64];
        snprintf(extra, sizeof extra, ", tolerance: %s", tols[k]);
        CHECK(final_state("adaptive", "0.072 s", extra, st, &m, &steps) == 0 && m == n,
              "adaptive tol %s", tols[k]);
        e_ad[k] = state_error(st, ref, n);
        printf("adaptive tolerance %-10s error %.3e um in %ld steps\n", tols[k], e_ad[k], steps);
        CHECK(e_ad[k] <= tolv[k] * (double)steps, "adaptive error within the summed tolerance");
    }
    double p_ad = fitted_order(tolv, e_ad, 3);
    printf("adaptive: error ~ tolerance^%.3f\n", p_ad);
    CHECK(e_ad[2] < e_ad[1] && e_ad[1] < e_ad[0], "adaptive error falls with the tolerance");
    CHECK(p_ad > 0.5, "adaptive error follows the tolerance: %g", p_ad);
}

static int run_until(const char *yaml, long max_steps, cl_sim *s, cl_scene *sc, cl_error *err)
{
    if (make_sim(s, sc, yaml) != 0) return -1;
    int rc = 0;
    for (long k = 0; k < max_steps && !rc; k++) {
        if (sc->stop.cells && s->c.n >= (size_t)sc->stop.cells) break;
        if (sc->stop.coverage && cl_sim_coverage(s) >= sc->stop.coverage) break;
        rc = cl_sim_step(s, err);
        if (!rc && (k & 255) == 0) rc = cl_sim_check_invariants(s, err);
    }
    if (!rc) rc = cl_sim_check_invariants(s, err);
    return rc;
}

static void test_stiff(void)
{
    static const char *const cases[][2] = {
        {"Y x 100", "effects: {growth: {}, division: {}, contact: {stiffness: 400 MPa}, noise: "
                    "{form: white}}\nintegrator: {dt: 0.072 s%s}\n"},
        {"dt x 100", "effects: {growth: {}, division: {}, contact: {}, noise: {form: "
                     "white}}\nintegrator: {dt: 7.2 s%s}\n"},
    };
    for (int c = 0; c < 2; c++) {
        for (int adaptive = 0; adaptive < 3; adaptive++) {
            char yaml[1024], integ[256];
            static const char *const method[] = {"", ", method: adaptive, tolerance: 0.001 um",
                                                 ", method: implicit"};
            snprintf(integ, sizeof integ, cases[c][1], method[adaptive]);
            snprintf(yaml, sizeof yaml,
                     "surface: {kind: plane}\n%sinitial: {kind: single}\nstop: {cells: 100}\n",
                     integ);
            cl_scene sc;
            cl_sim s;
            cl_error err = {0};
            int rc = run_until(yaml, 20000000, &s, &sc, &err);
            if (adaptive == 2) {
                /* A-stable: runs at the coarse step; overlaps stay bounded */
                CHECK(rc == 0 && s.c.n >= 100, "%s, implicit: stable to 100 cells (%s)",
                      cases[c][0], err.msg);
                CHECK(s.guard.overlap < 0.5 * s.d0, "%s, implicit: overlap bounded: %g d0",
                      cases[c][0], s.guard.overlap / s.d0);
                CHECK(s.guard.floored == 0, "%s, implicit: every linear solve converged",
                      cases[c][0]);
                printf("%s, implicit: %llu steps, %.1f solver iterations per step, stability "
                       "number %.3g, largest overlap %.3g d0\n",
                       cases[c][0], (unsigned long long)s.step,
                       (double)s.guard.iterations / (double)s.step, s.guard.stability,
                       s.guard.overlap / s.d0);
            } else if (adaptive) {
                CHECK(rc == 0 && s.c.n >= 100, "%s, adaptive: stable to 100 cells (%s)",
                      cases[c][0], err.msg);
                CHECK(s.guard.stability <= 2.0, "%s, adaptive: within the stability limit: %g",
                      cases[c][0], s.guard.stability);
                CHECK(s.guard.floored == 0,
                      "%s, adaptive: every step met the tolerance (%llu did not)", cases[c][0],
                      (unsigned long long)s.guard.floored);
                printf("%s, adaptive: %llu steps (%llu repeated), dt %.3g..%.3g s, largest overlap "
                       "%.3g d0\n",
                       cases[c][0], (unsigned long long)s.step,
                       (unsigned long long)s.guard.rejected, s.guard.dt_lo * 3600,
                       s.guard.dt_hi * 3600, s.guard.overlap / s.d0);
            } else {
                CHECK(rc == 0 || (rc == CL_ENUMERIC && strstr(err.msg, "unstable at step") &&
                                  strstr(err.msg, "use the adaptive integrator")),
                      "%s, fixed: stable or stopped loudly: %s", cases[c][0], err.msg);
                if (rc == 0)
                    CHECK(s.guard.stability <= 2.0, "%s, fixed: ran, so stayed stable",
                          cases[c][0]);
                printf("%s, fixed step: %s\n", cases[c][0], rc ? err.msg : "ran to 100 cells");
            }
            cl_sim_free(&s);
            cl_scene_free(&sc);
        }
    }
}

static void test_aster(void)
{
    cl_scene sc;
    cl_sim s;
    cl_error err = {0};
    int rc = run_until("surface: {kind: sphere, radius: 14 um}\neffects: {growth: {}, division: "
                       "{}, contact: {}, noise: {}}\n"
                       "initial: {kind: single}\nstop: {coverage: 1.5}\n",
                       100000000, &s, &sc, &err);
    CHECK(rc == 0, "aster: runs to coverage 1.5 (%s)", err.msg);
    CHECK(cl_sim_coverage(&s) >= 1.5, "aster: reached coverage %g", cl_sim_coverage(&s));
    /* the compressed aster overlaps deeply (0.67 d0 at dt / 4; ~0.99 d0 at
     * the paper's dt, which is marginal there: docs/accuracy.md), but no
     * backbones pass through each other */
    CHECK(s.guard.overlap < s.d0, "aster: overlap bounded by d0: %g d0", s.guard.overlap / s.d0);
    CHECK(s.guard.stability < 2.0, "aster: stable at the paper's dt: %g", s.guard.stability);
    CHECK(s.guard.radius_error < 1e-9 && s.guard.axis_error < 1e-12, "aster: invariants %g %g",
          s.guard.radius_error, s.guard.axis_error);
    printf("aster: %zu cells at coverage %.3f, largest overlap %.3g d0, stability %.3g\n", s.c.n,
           cl_sim_coverage(&s), s.guard.overlap / s.d0, s.guard.stability);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

int main(void)
{
    test_convergence();
    test_stiff();
    test_aster();
    return T_DONE();
}
