/* Hard cases that must stay finite or fail loudly: daughters born on top of
 * another cell, a cell inserted deep into three others, cells at the poles
 * through the whole pipeline, parameters at the edge of validity, a channel
 * that loses every cell, a lone cell; and the guards' messages. Short runs:
 * this program also runs under the sanitizers. */
#include "helpers.h"
#include "runner/run_scene.h"
#include <string.h>
#include <unistd.h>

/* Runs up to n steps; returns the step's error code (0: all ran). Tracks the
 * largest overlap seen after the first `settle` steps. */
static int run_watch(cl_sim *s, long n, long settle, double *late_overlap, cl_error *err)
{
    *late_overlap = 0.0;
    for (long k = 0; k < n; k++) {
        int rc = cl_sim_step(s, err);
        if (rc) return rc;
        if (k >= settle && s->watch.overlap > *late_overlap) *late_overlap = s->watch.overlap;
        if ((k & 63) == 0 && (rc = cl_sim_check_invariants(s, err)) != 0) return rc;
    }
    return cl_sim_check_invariants(s, err);
}

static void test_daughters_on_top(void)
{
    cl_scene sc;
    cl_sim s;
    cl_error err = {0};
    /* cell 1 divides at the first step; cell 2 lies exactly on its backbone,
     * so both daughters are born overlapping it with r = 0 (the crossing
     * fallback normal) */
    if (make_sim(
            &s, &sc,
            "surface: {kind: plane}\neffects: {growth: {}, division: {length: 6 um}, contact: {}}\n"
            "initial: {kind: list, cells: [{position: [0 um, 0 um], length: 5.99999 um}, "
            "{position: [0 um, 0 um], length: 2.5 um}]}\n"
            "stop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    double late;
    int rc = run_watch(&s, 4000, 2000, &late, &err);
    CHECK(rc == 0, "daughters on top: runs (%s)", err.msg);
    CHECK(s.c.n == 3, "divided once: %zu cells", s.c.n);
    CHECK(s.guard.overlap <= s.d0 * (1 + 1e-12), "overlap never beyond d0: %g", s.guard.overlap);
    CHECK(s.guard.overlap > 0.9 * s.d0, "the daughters were born fully overlapping: %g",
          s.guard.overlap);
    CHECK(late < 0.05 * s.d0, "pushed apart: overlap %g d0 after 2000 steps", late / s.d0);
    printf("daughters on top: overlap %.3g d0 at birth, %.3g d0 after 2000 steps, stability %.3g\n",
           s.guard.overlap / s.d0, late / s.d0, s.guard.stability);
    CHECK(s.guard.stability < 2.0, "stable at the paper's dt: %g", s.guard.stability);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

static void test_inserted_cell(void)
{
    cl_scene sc;
    cl_sim s;
    cl_error err = {0};
    /* the cell at the origin overlaps the one above, the one below and the
     * one beyond its tip by d0/2 each */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {contact: {}}\n"
                 "initial: {kind: list, cells: [{position: [0 um, 0 um], length: 2.5 um}, "
                 "{position: [0 um, 0.5 um], length: 2.5 um},"
                 " {position: [0 um, -0.5 um], length: 2.5 um}, {position: [3 um, 0 um], length: "
                 "2.5 um}]}\nstop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    s.watch_due = 1;
    cl_sim_evaluate_forces(&s);
    CHECK_NEAR(s.watch.overlap, 0.5 * s.d0, 1e-12, "inserted half a diameter deep");
    double late, first = 0;
    int rc = cl_sim_step(&s, &err); /* step 0 is watched */
    first = s.watch.overlap;
    if (!rc) rc = run_watch(&s, 3000, 1000, &late, &err);
    CHECK(rc == 0, "inserted cell: runs (%s)", err.msg);
    CHECK(first <= 0.5 * s.d0 + 1e-12, "overlap bounded by its start");
    CHECK(late < 0.05 * s.d0, "relaxed: overlap %g d0", late / s.d0);
    for (size_t i = 0; i < s.c.n; i++)
        CHECK(fabs(s.c.x[3 * i + 2]) == 0.0 && s.c.u[3 * i + 2] == 0.0, "stays in the plane");
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

/* A scene run through cl_run_scene with a result file; returns its rc. */
static int run_file(const char *yaml, const char *dir, cl_run_summary *sum, cl_error *err)
{
    cl_scene sc;
    if (load_scene(&sc, yaml)) return -1;
    cl_run_opts o = {.out_dir = dir};
    int rc = cl_run_scene(&sc, &o, sum, err);
    cl_scene_free(&sc);
    return rc;
}

static void test_poles_pipeline(const char *tmp)
{
    cl_run_summary sum;
    cl_error err = {0};
    char dir[512];
    snprintf(dir, sizeof dir, "%s/poles", tmp);
    /* a cell exactly at each pole, one lying along the axis through the
     * other's neighbourhood, with noise, analysis and output on */
    int rc = run_file("surface: {kind: sphere, radius: 10 um}\neffects: {growth: {}, division: {}, "
                      "contact: {}, noise: {form: white}}\n"
                      "initial: {kind: list, cells: [{position: [0 um, 0 um, 10 um]}, {position: "
                      "[0 um, 0 um, -10 um], angle: 90 deg},"
                      " {position: [0 um, 1 um, 10 um]}]}\n"
                      "stop: {time: 0.5 h}\noutput: {frame_every: 0.1 h, stress: true}\nanalysis: "
                      "{every: 0.1 h, coverages: []}\n",
                      dir, &sum, &err);
    CHECK(rc == 0, "poles: whole pipeline runs (%s)", err.msg);
    CHECK(sum.frames == 5 || sum.frames == 6, "poles: analysed frames %d", sum.frames);
    CHECK(sum.guard.radius_error < 1e-9 && sum.guard.axis_error < 1e-12, "poles: invariants %g %g",
          sum.guard.radius_error, sum.guard.axis_error);
    char path[600];
    snprintf(path, sizeof path, "%s/result.h5", dir);
    CHECK(access(path, F_OK) == 0, "poles: result written");
}

static void test_edges(const char *tmp)
{
    cl_run_summary sum;
    cl_error err = {0};
    char dir[512];
    /* a channel whose two cells push each other out through both outlets */
    snprintf(dir, sizeof dir, "%s/empty-channel", tmp);
    int rc = run_file(
        "surface: {kind: plane}\neffects: {contact: {}, channel: {width: 4 um, outlet: 0.4 um}}\n"
        "initial: {kind: list, cells: [{position: [-0.3 um, 0 um], angle: 90 deg, length: 0.5 um},"
        " {position: [0.3 um, 0 um], angle: 90 deg, length: 0.5 um}]}\n"
        "stop: {time: 0.2 h}\nanalysis: {every: 0.05 h, coverages: []}\n",
        dir, &sum, &err);
    CHECK(rc == 0, "empty channel runs (%s)", err.msg);
    CHECK(sum.cells == 0 && sum.removed == 2, "empty channel: %zu cells, %llu removed", sum.cells,
          (unsigned long long)sum.removed);
    /* a lone cell that never touches another */
    snprintf(dir, sizeof dir, "%s/lone", tmp);
    rc = run_file("surface: {kind: plane}\neffects: {growth: {}, contact: {}, noise: {}}\ninitial: "
                  "{kind: single}\n"
                  "stop: {time: 0.2 h}\nanalysis: {every: 0.1 h}\n",
                  dir, &sum, &err);
    CHECK(rc == 0, "lone cell runs (%s)", err.msg);
    CHECK(sum.cells == 1 && sum.guard.overlap == 0.0 && sum.guard.stability == 0.0,
          "lone cell: no contact");
    /* the sphere radius just above the tip-lift limit for l_d = 6 um
     * (R > (l_d^2 - d0^2) / (4 d0) = 8.75 um) */
    snprintf(dir, sizeof dir, "%s/tiplift", tmp);
    rc = run_file("surface: {kind: sphere, radius: 8.7501 um}\neffects: {growth: {}, division: {}, "
                  "contact: {}, noise: {}}\ninitial: {kind: single}\n"
                  "stop: {cells: 40}\n",
                  dir, &sum, &err);
    CHECK(rc == 0, "sphere at the tip-lift limit runs (%s)", err.msg);
    /* a division length just above d0: newborns of backbone 0.01 um, whose
     * rotation is stiff; the fixed step either stays stable or stops with
     * the guard's message; the adaptive step stays stable */
    snprintf(dir, sizeof dir, "%s/short-fixed", tmp);
    rc = run_file("surface: {kind: plane}\neffects: {growth: {}, division: {length: 1.02 um}, "
                  "contact: {}}\ninitial: {kind: single}\n"
                  "stop: {cells: 64}\n",
                  dir, &sum, &err);
    CHECK(rc == 0 || (rc == CL_ENUMERIC && strstr(err.msg, "unstable at step")),
          "short cells, fixed step: %s", rc ? err.msg : "ran");
    printf("short cells, fixed step: %s\n", rc ? err.msg : "ran to 64 cells");
    snprintf(dir, sizeof dir, "%s/short-adaptive", tmp);
    rc = run_file("surface: {kind: plane}\neffects: {growth: {}, division: {length: 1.02 um}, "
                  "contact: {}}\ninitial: {kind: single}\n"
                  "integrator: {method: adaptive, dt_min: 1e-6 s}\nstop: {cells: 64}\n",
                  dir, &sum, &err);
    CHECK(rc == 0, "short cells, adaptive: runs (%s)", err.msg);
    CHECK(sum.guard.stability <= 2.0, "short cells, adaptive: stability %g", sum.guard.stability);
    printf("short cells, adaptive: %llu steps, dt %.3g..%.3g s, %llu repeated, stability %.3g\n",
           (unsigned long long)sum.steps, sum.guard.dt_lo * 3600, sum.guard.dt_hi * 3600,
           (unsigned long long)sum.guard.rejected, sum.guard.stability);
}

/* Before the first step the virial is zero, not garbage: a frame analysed
 * at step 0 reads it (its pressure was once NaN now and then, which the
 * database refuses) */
static void test_virial_at_start(void)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {contact: {}}\noutput: {stress: true}\n"
                 "initial: {kind: random, count: 50, radius: 10 um}\nstop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    int zero = 1;
    for (size_t q = 0; q < 9 * s.c.n; q++) zero &= s.virial[q] == 0.0;
    CHECK(zero, "virial zero before the first force evaluation");
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

static void test_guard_messages(void)
{
    cl_scene sc;
    cl_sim s;
    cl_error err = {0};
    /* a packed ring stepped at 100x the paper's dt: the guard stops it and
     * names the step, the cells and the remedy */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}}\n"
                 "initial: {kind: ring, count: 12, radius: 4.2 um, length: 2.5 um}\nintegrator: "
                 "{dt: 7.2 s}\nstop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    int rc = 0;
    for (long k = 0; k < 20000 && !rc; k++) rc = cl_sim_step(&s, &err);
    CHECK(rc == CL_ENUMERIC, "dt x 100 stops: rc %d", rc);
    CHECK(strstr(err.msg, "unstable at step ") && strstr(err.msg, "between cells ") &&
              strstr(err.msg, "lower integrator.dt or use the adaptive integrator"),
          "message: %s", err.msg);
    cl_sim_free(&s);
    cl_scene_free(&sc);
    /* the overlap limit, when set, stops the run with its own message */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {contact: {}}\nguards: {max_overlap: 0.3 um}\n"
                 "initial: {kind: list, cells: [{position: [0 um, 0 um]}, {position: [0 um, 0.5 "
                 "um]}]}\nstop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    rc = cl_sim_step(&s, &err);
    CHECK(rc == CL_ENUMERIC &&
              strstr(err.msg, "overlap 0.5 d0 between cells 1 and 2 exceeds guards.max_overlap"),
          "overlap limit: %s", err.msg);
    cl_sim_free(&s);
    cl_scene_free(&sc);
    /* a non-finite position is named by its cell */
    if (make_sim(&s, &sc,
                 "surface: {kind: plane}\neffects: {contact: {}}\ninitial: {kind: list, cells: "
                 "[{position: [0 um, 0 um]}, {position: [5 um, 0 um]}]}\n"
                 "stop: {steps: 1}\n") != 0) {
        CHECK(0, "scene");
        return;
    }
    s.c.x[3] = NAN;
    rc = cl_sim_check_invariants(&s, &err);
    CHECK(rc == CL_ENUMERIC && strstr(err.msg, "cell 2 has a non-finite"), "NaN named: %s",
          err.msg);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

/* Every integrator's result is independent of the neighbour list's skin
 * (other rebuild times and pair orders) and of the cells' memory order:
 * the implicit step's solver sums in fixed point, like the contacts. */
static void test_order_independence(void)
{
    static const char *const methods[] = {"euler", "heun", "adaptive, tolerance: 0.01 um",
                                          "euler_stable", "implicit, dt: 0.36 s"};
    for (int m = 0; m < 5; m++) {
        char yaml[1024], a[65] = "", b[65] = "", c[65] = "";
        for (int run = 0; run < 3; run++) {
            snprintf(yaml, sizeof yaml,
                     "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                     "noise: {form: white}}\n"
                     "initial: {kind: random, count: 70, radius: 19 um, length: 5.9 um}\nstop: "
                     "{steps: 1}\nseed: 4\n"
                     "integrator: {method: %s}\nneighbours: {skin: %s}\n",
                     methods[m], run == 1 ? "0.25 um" : "0.5 um");
            cl_scene sc;
            cl_sim s;
            if (make_sim(&s, &sc, yaml) != 0) {
                CHECK(0, "scene %s", methods[m]);
                return;
            }
            run_steps(&s, 300);
            if (run == 2) {
                uint32_t *order = malloc(s.c.n * sizeof *order);
                for (size_t i = 0; i < s.c.n; i++) order[i] = (uint32_t)(s.c.n - 1 - i);
                cl_cells_permute(&s.c, order);
                cl_nlist_build(&s.nl, &s.c);
                free(order);
            }
            run_steps(&s, 300);
            sim_digest_hex(&s, run == 0 ? a : run == 1 ? b : c);
            cl_sim_free(&s);
            cl_scene_free(&sc);
        }
        CHECK(strcmp(a, b) == 0, "%s: digest independent of the skin: %s %s", methods[m], a, b);
        CHECK(strcmp(a, c) == 0, "%s: digest independent of memory order: %s %s", methods[m], a, c);
    }
}

int main(void)
{
    char tmp[] = "/tmp/colony-stability-XXXXXX";
    if (!mkdtemp(tmp)) return 1;
    test_daughters_on_top();
    test_inserted_cell();
    test_poles_pipeline(tmp);
    test_edges(tmp);
    test_guard_messages();
    test_virial_at_start();
    test_order_independence();
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmp);
    return T_DONE();
}
