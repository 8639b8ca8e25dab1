/* An outcome's slice rows against its job's scene: the pure check refuses
 * each kind of row a run of the scene cannot make and names it; the scene's
 * observables are the columns a real frame of each geometry has; a real
 * run's rows pass, and its result file holds the digest it ends with. */
#include "jobdb/outcome_check.h"
#include "analysis/frame.h"
#include "runner/collect_checks.h"
#include "runner/run_scene.h"
#include "results/result_read.h"
#include "helpers.h"
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void row(cl_outcome *o, int frame, double target, long slice, const char *obs)
{
    cl_outcome_slice s = {.frame = frame, .target = target, .slice = slice, .n = 1, .value = 0.5};
    snprintf(s.observable, sizeof s.observable, "%s", obs);
    cl_error e;
    if (cl_outcome_add_slice(o, &s, &e)) CHECK(0, "out of memory");
}

/* refused with a message holding want (NULL: accepted) */
static void expect(const cl_outcome *o, const cl_outcome_scene *sc, const char *want,
                   const char *what)
{
    cl_error e;
    cl_error_clear(&e);
    int rc = cl_outcome_check_scene(o, sc, "x/outcome.txt", &e);
    if (!want) {
        CHECK(rc == 0, "%s: accepted (got %s)", what, e.msg);
        return;
    }
    CHECK(rc == CL_EINPUT && strstr(e.msg, want) && !strcmp(e.file, "x/outcome.txt"),
          "%s: refused with '%s' (rc %d: %s)", what, want, rc, e.msg);
}

static void pure_check(void)
{
    static const char *const obs[] = {"S", "rho_local"};
    static const double cov[] = {0.2, 0.4};
    const cl_outcome_scene sc = {.analysed = 1,
                                 .observables = obs,
                                 .nobservables = 2,
                                 .slices = 4,
                                 .coverages = cov,
                                 .ncoverages = 2,
                                 .every = 0.5,
                                 .until = 2,
                                 .time_frames = 5};
    cl_outcome o;
    cl_outcome_init(&o);
    /* what a run makes: the frames in the order they are taken, coverage and time targets */
    o.frames = 4;
    const double targets[] = {0, 0.2, 0.5, 0.4};
    for (int f = 0; f < 4; f++)
        for (long s = 0; s < 4; s++) {
            row(&o, f, targets[f], s, "S");
            row(&o, f, targets[f], s, "rho_local");
        }
    expect(&o, &sc, NULL, "a run's rows");
    for (int k = 0; k < 8; k++) /* frame 2 at 1.5 h, the cadence's sum off by rounding */
        o.slices[16 + k].target = 1.5 * (1 + 1e-12);
    expect(&o, &sc, NULL, "a time target off by rounding");

    struct {
        const char *field, *value, *want;
    } bad[] = {
        {"observable", "defects_plus", "does not analyse defects_plus"},
        {"slice", "4", "not below the scene's 4 slices"},
        {"slice", "-1", "not below the scene's 4 slices"},
        {"target", "0.3", "none of the scene's 2 coverage targets nor a multiple"},
        {"target", "2.5", "none of the scene's"}, /* past stop.time */
        {"target", "0.75", "none of the scene's"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        cl_outcome b;
        cl_outcome_init(&b);
        b.frames = 1;
        row(&b, 0, 0.2, 0, "S");
        row(&b, 0, 0.2, 1, "S");
        cl_outcome_slice *s = &b.slices[1];
        if (!strcmp(bad[k].field, "observable"))
            snprintf(s->observable, sizeof s->observable, "%s", bad[k].value);
        else if (!strcmp(bad[k].field, "slice")) s->slice = atol(bad[k].value);
        else s->target = s[-1].target = atof(bad[k].value);
        char what[80];
        snprintf(what, sizeof what, "%s %s", bad[k].field, bad[k].value);
        expect(&b, &sc, bad[k].want, what);
        expect(&b, &sc, "slice row ", what); /* the row is named */
        cl_outcome_free(&b);
    }

    /* frames: more than the scene takes, or rows for more than its frames */
    cl_outcome f;
    cl_outcome_init(&f);
    f.frames = 8;
    expect(&f, &sc, "8 analysed frames, but the job's scene takes at most 7", "too many frames");
    f.frames = 1;
    for (int k = 0; k < 9; k++) row(&f, 0, 0.2, k % 4, k < 4 ? "S" : "rho_local");
    expect(&f, &sc, "9 slice rows, but the job's scene makes at most 8", "too many rows");
    cl_outcome_free(&f);

    /* a frame with two targets, a target taken by two frames */
    cl_outcome t;
    cl_outcome_init(&t);
    t.frames = 2;
    row(&t, 0, 0.2, 0, "S");
    row(&t, 0, 0.4, 1, "S");
    expect(&t, &sc, "frame 0 has slice rows for two targets", "two targets in a frame");
    t.slices[1] = (cl_outcome_slice){.frame = 1, .target = 0.2, .slice = 0, .observable = "S"};
    expect(&t, &sc, "frames 0 and 1 both have target 0.2", "one target in two frames");
    /* a coverage equal to a time target is taken twice, not three times */
    static const double half[] = {0.5};
    cl_outcome_scene both = sc;
    both.coverages = half;
    both.ncoverages = 1;
    t.slices[0].target = t.slices[1].target = 0.5;
    expect(&t, &both, NULL, "a coverage and a time target at 0.5");
    t.frames = 3;
    row(&t, 2, 0.5, 0, "S");
    expect(&t, &both, "both have target 0.5", "three frames at 0.5");
    cl_outcome_free(&t);

    /* a scene without analysis: no frames, no rows */
    const cl_outcome_scene none = {0};
    cl_outcome n;
    cl_outcome_init(&n);
    expect(&n, &none, NULL, "nothing, without analysis");
    n.frames = 1;
    row(&n, 0, 0.2, 0, "S");
    expect(&n, &none, "the job's scene has no analysis", "a row without analysis");
    cl_outcome_free(&n);
    cl_outcome_free(&o);
}

/* the slices table's value columns of a real frame of the scene, the same as
   cl_outcome_expect_of names for it */
static void columns_of(const char *what, const char *yaml, int by_time)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) {
        CHECK(0, "%s: scene", what);
        return;
    }
    cl_frame f;
    CHECK(cl_frame_compute(&f, &s, by_time ? 0 : 0.5, by_time) == 0, "%s: a frame", what);
    cl_table cells, slices;
    cl_frame_tables(&f, &cells, &slices);
    cl_outcome_expect an;
    cl_outcome_expect_of(&sc, &an);
    CHECK(an.s.analysed && an.s.nobservables == slices.ncols - 3, "%s: %d columns, named %d", what,
          slices.ncols - 3, an.s.nobservables);
    for (int c = 3; c < slices.ncols && c - 3 < an.s.nobservables; c++)
        CHECK(!strcmp(slices.col[c].name, an.s.observables[c - 3]), "%s: column %s, named %s", what,
              slices.col[c].name, an.s.observables[c - 3]);
    CHECK(f.nslices <= an.s.slices, "%s: %d slices, at most %ld", what, f.nslices, an.s.slices);
    cl_frame_free(&f);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

static void scene_columns(void)
{
#define ALL "observables: [order, velocity, density, pressure, strain, defects]"
    columns_of("sphere",
               "surface: {kind: sphere, radius: 10 um}\neffects: {}\ninitial: {kind: random, "
               "count: 60, radius: 100 um, length: 1 um}\nstop: {steps: 1}\n"
               "analysis: {coverages: [0.5], slices: 12, " ALL "}\n",
               0);
    columns_of("wall",
               "surface: {kind: plane}\neffects: {wall: {radius: 30 um, stiffness: 4 MPa}}\n"
               "initial: {kind: ring, count: 36, radius: 28.5 um, orientation: tangential}\n"
               "stop: {steps: 1}\nanalysis: {coverages: [0.5], slices: 7, " ALL "}\n",
               0);
    columns_of("channel",
               "surface: {kind: plane}\neffects: {channel: {width: 30 um, outlet: 40 um}}\n"
               "initial: {kind: random, count: 20, radius: 12 um}\nstop: {steps: 1}\n"
               "analysis: {coverages: [0.5], slices: 9, " ALL "}\n",
               0);
    columns_of("free colony, the default observables",
               "surface: {kind: plane}\neffects: {}\ninitial: {kind: random, count: 20, radius: 12 "
               "um}\nstop: {steps: 1}\nanalysis: {coverages: [], every: 1 h, bin_width: 5 um}\n",
               1);
#undef ALL
    cl_scene sc;
    if (load_scene(&sc, "surface: {kind: sphere, radius: 10 um}\neffects: {}\ninitial: {kind: "
                        "single}\nstop: {steps: 1}\nanalysis: {coverages: [0.5], observables: "
                        "[order]}\n") == 0) {
        cl_outcome_expect an;
        cl_outcome_expect_of(&sc, &an);
        int has_velocity = 0;
        for (int k = 0; k < an.s.nobservables; k++)
            has_velocity |= !strcmp(an.s.observables[k], "theta_dot");
        CHECK(an.s.nobservables > 0 && !has_velocity, "order alone: no velocity column");
        CHECK(an.s.slices == 20 && an.s.ncoverages == 1 && an.s.every == 0,
              "the default 20 slices, one coverage, no cadence");
        cl_scene_free(&sc);
    }
    if (load_scene(&sc, "surface: {kind: sphere, radius: 10 um}\neffects: {}\ninitial: {kind: "
                        "single}\nstop: {steps: 1}\n") == 0) {
        cl_outcome_expect an;
        cl_outcome_expect_of(&sc, &an);
        CHECK(!an.s.analysed && an.s.nobservables == 0, "no analysis: nothing");
        cl_scene_free(&sc);
    }
}

/* a real run's rows (coverage and time frames) pass; its result file holds its digest */
static void real_run(void)
{
    const char *yaml =
        "surface: {kind: sphere, radius: 9 um}\ncells: {diameter: 1 um, drag: 200 Pa*h}\n"
        "effects: {growth: {rate: 3 um/h, spread: 0.5}, division: {length: 6 um}, contact: "
        "{stiffness: 4 MPa}}\nintegrator: {dt: 0.072 s}\ninitial: {kind: random, count: 30, "
        "radius: 100 um, length: 2 um}\nstop: {time: 0.3 h}\n"
        "analysis: {coverages: [0.05, 0.1, 0.9], every: 0.1 h, slices: 6}\nseed: 3\n";
    cl_scene sc;
    if (load_scene(&sc, yaml) != 0) {
        CHECK(0, "run scene");
        return;
    }
    char dir[] = "/tmp/colony-outcome-check-XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0, "mkdtemp");
        cl_scene_free(&sc);
        return;
    }
    cl_run_opts ro = {.out_dir = dir};
    cl_run_summary sum;
    cl_error e;
    cl_error_clear(&e);
    int rc = cl_run_scene(&sc, &ro, &sum, &e);
    CHECK(rc == 0, "the run: %s", e.msg);
    cl_outcome o;
    cl_outcome_init(&o);
    o.frames = sum.frames;
    if (!rc) rc = cl_result_slice_rows(sum.result, cl_outcome_add_slice_row, &o, &e);
    CHECK(rc == 0 && o.nslices > 0, "its slice rows: %s", e.msg);
    int by_time = 0, by_coverage = 0;
    for (size_t k = 0; k < o.nslices; k++) {
        by_time |= o.slices[k].target == 0.1;
        by_coverage |= o.slices[k].target == 0.05;
    }
    CHECK(sum.frames >= 5 && by_time && by_coverage,
          "frames on both the coverages and the cadence (%d frames)", sum.frames);
    char *json = cl_scene_to_json(&sc);
    cl_error_clear(&e);
    CHECK(json && cl_collect_rows(json, &o, "x/outcome.txt", &e) == 0, "the run's rows pass: %s",
          e.msg);
    /* the same rows under scenes analysed otherwise: refused */
    static const struct {
        const char *analysis, *want;
    } others[] = {
        {"coverages: [0.05, 0.1, 0.9], every: 0.1 h, slices: 200, observables: [order]",
         "does not analyse"},
        {"coverages: [0.05, 0.1, 0.9], every: 0.1 h, slices: 5",
         "at most 540"}, /* 6 frames of 5 slices, 18 columns */
        {"coverages: [0.05, 0.1, 0.9], every: 0.07 h, slices: 6",
         "none of the scene's 3 coverage targets"},
        {"coverages: [0.05], every: 0.1 h, slices: 6", "but the job's scene takes at most 5"},
    };
    for (size_t k = 0; k < sizeof others / sizeof others[0]; k++) {
        char y[600];
        snprintf(y, sizeof y,
                 "surface: {kind: sphere, radius: 9 um}\neffects: {}\ninitial: {kind: single}\n"
                 "stop: {time: 0.3 h}\nanalysis: {%s}\n",
                 others[k].analysis);
        cl_scene other;
        cl_error_clear(&e);
        if (load_scene(&other, y) != 0) {
            CHECK(0, "scene %s", others[k].analysis);
            continue;
        }
        char *oj = cl_scene_to_json(&other);
        CHECK(oj && cl_collect_rows(oj, &o, "x/outcome.txt", &e) == CL_EINPUT &&
                  strstr(e.msg, others[k].want),
              "%s: refused with '%s' (%s)", others[k].analysis, others[k].want, e.msg);
        free(oj);
        cl_scene_free(&other);
    }
    CHECK(cl_collect_rows("{\"surface\": 3}", &o, "x/outcome.txt", &e) == CL_EINPUT &&
              strstr(e.msg, "the job's scene does not decode"),
          "a scene that does not decode: refused (%s)", e.msg);
    free(json);
    cl_outcome_free(&o);

    cl_error_clear(&e);
    CHECK(cl_collect_result(sum.result, sum.digest, &e) == 0, "the result holds its digest: %s",
          e.msg);
    char other_digest[65];
    memset(other_digest, '7', 64);
    other_digest[64] = 0;
    CHECK(cl_collect_result(sum.result, other_digest, &e) == CL_EINPUT &&
              strstr(e.msg, "but the job's result file holds digest") &&
              !strcmp(e.file, sum.result),
          "another digest: refused (%s)", e.msg);
    char text[1200];
    snprintf(text, sizeof text, "%s/text.h5", dir);
    FILE *t = fopen(text, "w");
    if (t) {
        fputs("not a result\n", t);
        fclose(t);
    }
    CHECK(cl_collect_result(text, sum.digest, &e) == CL_EINPUT &&
              strstr(e.msg, "result file cannot be read"),
          "a text file: refused (%s)", e.msg);
    unlink(text);
    unlink(sum.result);
    rmdir(dir);
    cl_scene_free(&sc);
}

int main(void)
{
    pure_check();
    scene_columns();
    real_run();
    return T_DONE();
}
