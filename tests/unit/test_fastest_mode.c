/* The contacts' fastest mode (core/fastest_mode.c): the tridiagonal
 * eigenvalue against its closed form, three cells pressed end to end
 * (their fastest mode is 1.5 times the fastest pair's rate), a grown colony
 * (between the pair's rate and the watch's upper bound, independent of the
 * cells' memory order), and the guard that stops a fixed explicit step
 * whose fastest mode is past the limit while every single contact is
 * within it; and the same on a subset of the cells (a colony larger than
 * the estimate takes): the principal submatrix's closed form, never above
 * the whole colony's, independent of memory order. */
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
    CHECK(cl_fastest_mode_prepare(&s->mode, s) == 0, "prepared");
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
    CHECK(!s.mode.partial && s.mode.nsub == 3, "all three cells taken");

    /* on two cells: the middle one (nearest the centre) and the end one of
     * lower id, the other end held still. Along the axis that principal
     * submatrix is k [[1,-1],[-1,2]]: its largest eigenvalue (3 + sqrt 5)/2
     * times k mu, against the pair's 2 k mu */
    cl_mode_max_cells = 2;
    linearise(&s);
    CHECK(s.mode.partial && s.mode.nsub == 2 && s.mode.jac.n == 2,
          "two cells, both contacts of the middle one: %zu cells, %zu contacts", s.mode.nsub,
          s.mode.jac.n);
    CHECK(s.mode.cells[0] == 1 && s.mode.cells[1] == 0, "the middle cell, then the first end");
    double sub = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    CHECK_NEAR(sub / s.watch.pair_rate, (3.0 + sqrt(5.0)) / 4.0, 1e-9,
               "principal submatrix of the chain: fastest mode over pair");
    CHECK(sub <= mode, "never above the whole chain's: %g vs %g", sub, mode);
    cl_mode_scratch_free(&s.mode);
    cl_mode_max_cells = CL_MODE_MAX_CELLS;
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
    printf("colony of %zu cells: %zu contacts; rates (1/h): pair %.4g, fastest mode %.4g, bound "
           "%.4g\n",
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
    linearise(&s);
    double again = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    CHECK(again == mode, "memory order does not matter: %.17g vs %.17g", again, mode);

    /* half the colony, the other half held still */
    size_t all_contacts = s.mode.jac.n;
    cl_mode_max_cells = s.c.n / 2;
    linearise(&s);
    double half = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    printf("its %zu central cells: %zu contacts, fastest mode %.4g (1/h)\n", s.mode.nsub,
           s.mode.jac.n, half);
    CHECK(s.mode.partial && s.mode.nsub == s.c.n / 2 && s.mode.jac.n < all_contacts,
          "a subset: %zu cells, %zu of %zu contacts", s.mode.nsub, s.mode.jac.n, all_contacts);
    CHECK(half <= mode * (1 + 1e-9), "the subset's %g is not above the colony's %g", half, mode);
    CHECK(half > 0.8 * mode, "the central cells hold most of the fastest mode: %g of %g", half,
          mode);
    for (size_t i = 0; i < s.c.n; i++) order[i] = (uint32_t)(s.c.n - 1 - i);
    CHECK(cl_cells_permute(&s.c, order) == 0 && cl_nlist_build(&s.nl, &s.c) == 0, "permuted");
    linearise(&s);
    double half_again = cl_fastest_mode_rate(&s.mode, &s, &s.mode.jac);
    CHECK(half_again == half, "the subset does not depend on memory order: %.17g vs %.17g",
          half_again, half);
    free(order);
    cl_mode_max_cells = CL_MODE_MAX_CELLS;
    linearise(&s);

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
    CHECK(rc == CL_ENUMERIC && strstr(err.msg, "fastest mode"), "the step loop stops: rc %d %s", rc,
          err.msg);
    /* in a colony larger than the estimate takes, on its central cells */
    cl_mode_max_cells = s.c.n / 2;
    s.step = 2 * CL_MODE_EVERY;
    s.dt = 2.0 * 1.2 / mode;
    s.guard.stability = 0;
    cl_error_clear(&err);
    rc = cl_sim_step(&s, &err);
    printf("%s\n", err.msg);
    CHECK(rc == CL_ENUMERIC && strstr(err.msg, "fastest mode") &&
              strstr(err.msg, "cells nearest the colony's centre"),
          "the subset's estimate stops it too, and says so: rc %d %s", rc, err.msg);
    cl_mode_max_cells = CL_MODE_MAX_CELLS;
    s.dt = dt;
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
