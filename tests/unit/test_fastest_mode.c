/* The contacts' fastest mode (core/fastest_mode.c): the tridiagonal
 * eigenvalue against its closed form, three cells pressed end to end
 * (their fastest mode is 1.5 times the fastest pair's rate), a grown colony
 * (between the pair's rate and the watch's upper bound, independent of the
 * cells' memory order), and the guard that stops a fixed explicit step
 * whose fastest mode is past the limit while every single contact is
 * within it. */
#include "helpers.h"
#include "core/fastest_mode.h"
#include <math.h>
#include <string.h>

static void test_tridiagonal(void)
{
    /* the path Laplacian: eigenvalues 2 - 2 cos(j pi / (k + 1)) */
    enum { K = 12 };
    double a[K], b[K];
    for (int i = 0; i < K; i++) {
        a[i] = 2.0;
        b[i] = -1.0;
    }
    double want = 2.0 - 2.0 * cos(K * M_PI / (K + 1));
    CHECK_NEAR(cl_tridiagonal_max(a, b, K), want, 1e-11, "path Laplacian's largest eigenvalue");
    CHECK_NEAR(cl_tridiagonal_max(a, b, 1), 2.0, 1e-12, "one by one");
    double a2[2] = {1.0, 3.0}, b2[1] = {2.0}; /* eigenvalues 2 -+ sqrt(5) */
    CHECK_NEAR(cl_tridiagonal_max(a2, b2, 2), 2.0 + sqrt(5.0), 1e-11, "two by two");
}

/* The linearisation of s's contacts now, with the watch. */
static void linearise(cl_sim *s)
{
    s->mode.jac.n = 0;
    s->mode.jac.failed = 0;
    s->report.record_next = &s->mode.jac;
    s->watch_due = 1;
    cl_sim_evaluate_forces(s);
}

static void test_chain(void)
{
    cl_scene sc;
    cl_sim s;
    /* backbones 2.5 um on the x axis, centres 3.3 um apart: each pair
     * overlaps by 0.2 um, tip to tip */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {contact: {}}\n"
                 "initial: {kind: list, cells: [{position: [-3.3 um, 0 um], length: 2.5 um}, "
                 "{position: [0 um, 0 um], length: 2.5 um}, {position: [3.3 um, 0 um], length: "
                 "2.5 um}]}\nstop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    linearise(&s);
    CHECK(s.mode.jac.n == 2, "two contacts linearised: %zu", s.mode.jac.n);
    CHECK(s.report.jac == NULL && s.report.record_next == NULL, "recorded once only");
    double mode = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    /* along the axis K = k [[1,-1,0],[-1,2,-1],[0,-1,1]] at equal mobility:
     * eigenvalues 0, 1, 3 times k mu; a pair alone relaxes at 2 k mu */
    CHECK_NEAR(mode / s.watch.pair_rate, 1.5, 1e-9, "chain of three: fastest mode over pair");
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

static const char *colony_yaml =
    "surface: {kind: plane}\nseed: 3\neffects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
    "initial: {kind: single}\nstop: {cells: 200}\n";

static void test_colony(void)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, colony_yaml) != 0) {
        CHECK(0, "scene");
        return;
    }
    while (s.c.n < 200)
        if (run_steps(&s, 1000) != 0) break;
    linearise(&s);
    double mode = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    printf("colony of %zu cells: %zu contacts; rates (1/h): pair %.4g, fastest mode %.4g, bound %.4g\n",
           s.c.n, s.mode.jac.n, s.watch.pair_rate, mode, s.watch.rate);
    CHECK(mode >= s.watch.pair_rate * (1 - 1e-6), "mode %g at least the pair's rate %g", mode,
          s.watch.pair_rate);
    CHECK(mode <= s.watch.rate * (1 + 1e-9), "mode %g at most the upper bound %g", mode,
          s.watch.rate);
    CHECK(mode > 1.05 * s.watch.pair_rate, "crowded: the mode beats the pair (%g / %g)", mode,
          s.watch.pair_rate);
    /* the same cells in reverse memory order (and the list built again) */
    uint32_t *order = malloc(s.c.n * sizeof *order);
    for (size_t i = 0; i < s.c.n; i++) order[i] = (uint32_t)(s.c.n - 1 - i);
    CHECK(cl_cells_permute(&s.c, order) == 0 && cl_nlist_build(&s.nl, &s.c) == 0, "permuted");
    free(order);
    linearise(&s);
    double again = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    CHECK(again == mode, "memory order does not matter: %.17g vs %.17g", again, mode);

    /* the guard: a step within the limit for every single contact but not
     * for the fastest mode */
    double dt = 2.0 * 1.02 / mode; /* dt lambda_mode = 2.04 */
    cl_error err = {0};
    s.mode_due = 1;
    s.mode_rate = mode;
    s.watch_due = 1;
    CHECK(dt * s.watch.pair_rate < 2.0, "the pair alone is within the limit: %g",
          dt * s.watch.pair_rate);
    int rc = cl_guards_check_step(&s, dt, &err);
    CHECK(rc == CL_ENUMERIC && strstr(err.msg, "the contacts' fastest mode") &&
              strstr(err.msg, "2.04 times that"),
          "stopped by the fastest mode: rc %d, %s", rc, err.msg);
    CHECK_NEAR(s.guard.stability, 2.04, 1e-9, "recorded as the run's stability");
    s.mode_due = 0;
    s.guard.stability = 0;
    cl_error_clear(&err);
    CHECK(cl_guards_check_step(&s, dt, &err) == 0, "the pair guard alone lets it pass");

    /* end to end: the step loop schedules the check once the bound passed
     * the limit, on a step that is a multiple of CL_MODE_EVERY */
    s.step = CL_MODE_EVERY;
    s.dt = dt;
    s.guard.stability_bound = 3.0;
    cl_error_clear(&err);
    rc = cl_sim_step(&s, &err);
    CHECK(rc == CL_ENUMERIC && strstr(err.msg, "fastest mode"), "the step loop stops: rc %d %s",
          rc, err.msg);
    s.step = CL_MODE_EVERY + 8; /* watched, but not a multiple: no estimate */
    s.guard.stability = 0;
    cl_error_clear(&err);
    rc = cl_sim_step(&s, &err);
    CHECK(rc == 0 && !s.mode_due, "no estimate off the schedule: rc %d %s", rc, err.msg);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

int main(void)
{
    test_tridiagonal();
    test_chain();
    test_colony();
    return T_DONE();
}
