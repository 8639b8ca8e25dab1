/* Precision targets: the seed rule (n = ceil(s^2/e^2) over the target's
 * slices, within [pilot, max], sparse and near-zero slices left out), its
 * coverage over 1,000 synthetic two-stage ensembles of known variance, the
 * sweep syntax (seeds expanded to max, those past the pilot held; every
 * refusal at its line and column) and the checks against a scene. */
#include "analysis/precision.h"
#include "input/sweep.h"
#include "runner/precision.h"
#include "helpers.h"
#include <stdint.h>
#include <string.h>

/* ---- the rule ---- */

static void rule(void)
{
    CHECK(cl_precision_seeds_needed(0.2, 0.05) == 16, "0.2^2/0.05^2 = 16 seeds, not 17");
    CHECK(cl_precision_seeds_needed(0.21, 0.05) == 18, "17.64 -> 18");
    CHECK(cl_precision_seeds_needed(0.0, 0.05) == 0, "no spread: no seed needed");
    CHECK(isinf(cl_precision_seeds_needed(0.1, 0.0)), "a goal of 0 cannot be met");

    cl_precision_slice sl[4] = {{8, 0.5, 0.1}, {8, 0.3, 0.3}, {8, -0.2, 0.2}, {5, 0.1, 0.9}};
    cl_precision_decision d;
    cl_precision_decide(sl, 4, 8, 96, 0.05, 0, &d);
    CHECK(d.seeds == 36 && d.setter == 1 && !d.unmet, "slice 1 sets 0.09/0.0025 = 36: %ld, %ld",
          d.seeds, d.setter);
    CHECK(d.sparse == 1 && d.first_sparse == 3, "slice 3 (5 of 8 seeds) is too sparse");
    cl_precision_decide(sl, 3, 8, 20, 0.05, 0, &d);
    CHECK(d.seeds == 20 && d.unmet && d.wanted == 36, "unmet: stops at the maximum");
    cl_precision_decide(sl, 1, 8, 96, 0.05, 0, &d);
    CHECK(d.seeds == 8 && !d.unmet && d.wanted == 4, "the pilot is the least: %ld", d.seeds);
    /* relative: 10% of |mean|; slice 3's mean 0.1 is within 2 SE (0.9/sqrt 5) of 0 */
    cl_precision_slice r[3] = {{8, 0.5, 0.1}, {8, 0.04, 0.2}, {8, -1.0, 0.5}};
    cl_precision_decide(r, 3, 8, 96, 0.1, 1, &d);
    CHECK(d.near_zero == 1 && d.first_near_zero == 1, "slice 1's mean is near 0: left out");
    CHECK(d.seeds == 25 && d.setter == 2, "0.25/(0.1*1)^2 = 25 at slice 2: %ld", d.seeds);
    cl_precision_slice none[2] = {{1, 0.5, 0.0}, {3, 0.5, 0.1}};
    cl_precision_decide(none, 2, 4, 30, 0.05, 0, &d);
    CHECK(d.seeds == 30 && d.setter < 0 && d.sparse == 2, "nothing to estimate: the maximum");
}

/* ---- coverage of mean +- 1.96 SE over synthetic two-stage ensembles ---- */

static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static double uniform01(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}
static double normal(void)
{
    return sqrt(-2.0 * log(uniform01())) * cos(6.283185307179586 * uniform01());
}

#define NSL 3
/* over `sweeps` synthetic sweeps: the pooled coverage at least pooled_min, each slice's at
   least slice_min */
static void coverage(int sweeps, double pooled_min, double slice_min)
{
    const double mu[NSL] = {0.3, -0.1, 0.6}, sigma[NSL] = {0.10, 0.20, 0.15};
    const double goal = 0.03;
    const long pilot = 10, max = 400;
    static double x[NSL][400];
    rng_state = 0x9e3779b97f4a7c15u * (uint64_t)sweeps; /* each set its own draws */
    long covered[NSL] = {0}, met = 0, seeds_sum = 0;
    for (int s = 0; s < sweeps; s++) {
        cl_precision_slice sl[NSL];
        for (int k = 0; k < NSL; k++) {
            double m = 0, q = 0;
            for (long i = 0; i < pilot; i++) {
                x[k][i] = mu[k] + sigma[k] * normal();
                m += x[k][i];
            }
            m /= (double)pilot;
            for (long i = 0; i < pilot; i++) q += (x[k][i] - m) * (x[k][i] - m);
            sl[k] = (cl_precision_slice){pilot, m, sqrt(q / (double)(pilot - 1))};
        }
        cl_precision_decision d;
        cl_precision_decide(sl, NSL, pilot, max, goal, 0, &d);
        seeds_sum += d.seeds;
        int all = 1;
        for (int k = 0; k < NSL; k++) {
            for (long i = pilot; i < d.seeds; i++) x[k][i] = mu[k] + sigma[k] * normal();
            double m = 0, q = 0;
            for (long i = 0; i < d.seeds; i++) m += x[k][i];
            m /= (double)d.seeds;
            for (long i = 0; i < d.seeds; i++) q += (x[k][i] - m) * (x[k][i] - m);
            double se = sqrt(q / (double)(d.seeds - 1) / (double)d.seeds);
            covered[k] += fabs(m - mu[k]) <= 1.96 * se;
            all &= se <= goal * 1.25;
        }
        met += all;
    }
    /* the figure, over the 3,000 intervals; each slice's alone varies by about 0.008
       between sets of 1,000 sweeps, and the slice whose pilot sets the seeds sits lowest
       (0.935 over 20,000 sweeps: n follows its own pilot's spread) */
    long all_covered = covered[0] + covered[1] + covered[2];
    CHECK((double)all_covered / (NSL * sweeps) >= pooled_min,
          "mean +- 1.96 SE covers the truth in %.3f of %d intervals (>= %g)",
          (double)all_covered / (NSL * sweeps), NSL * sweeps, pooled_min);
    for (int k = 0; k < NSL; k++)
        CHECK((double)covered[k] / sweeps >= slice_min, "slice %d: covered in %.3f of %d sweeps (>= %g)",
              k, (double)covered[k] / sweeps, sweeps, slice_min);
    /* the largest variance sets the seeds: about 0.2^2 / 0.03^2 = 44.4 */
    double mean_seeds = (double)seeds_sum / sweeps;
    CHECK(mean_seeds > 40 && mean_seeds < 50, "mean seeds %.1f near 44.4", mean_seeds);
    CHECK(met >= 0.9 * sweeps, "the standard error reached is within 25%% of the goal in %ld of %d",
          met, sweeps);
    printf("coverage over %d sweeps: %.3f %.3f %.3f, mean seeds %.1f\n", sweeps,
           (double)covered[0] / sweeps, (double)covered[1] / sweeps, (double)covered[2] / sweeps,
           mean_seeds);
}

/* ---- the sweep syntax ---- */

static const char BASE[] =
    "sweep: p\n"
    "scene:\n"
    "  surface: {kind: sphere, radius: 9 um}\n"
    "  effects: {growth: {rate: 3 um/h}, division: {length: 3 um}, contact: {}}\n"
    "  integrator: {dt: 0.1 s}\n"
    "  initial: {kind: single}\n"
    "  stop: {coverage: 0.5}\n"
    "  analysis: {coverages: [0.25, 0.5], slices: 6, observables: [order, density]}\n";

/* loads BASE + tail; 0 or the error's code, with its message in msg */
static int load(const char *tail, cl_sweep *sw, char *msg, size_t size)
{
    char text[4000];
    snprintf(text, sizeof text, "%s%s", BASE, tail);
    cl_error e;
    cl_error_clear(&e);
    int rc = cl_sweep_load_string(sw, text, "p.yaml", &e);
    if (rc) cl_error_format(&e, msg, size);
    else msg[0] = 0;
    return rc;
}

static void refused(const char *tail, const char *want, const char *what)
{
    cl_sweep sw;
    char msg[2000];
    int rc = load(tail, &sw, msg, sizeof msg);
    CHECK(rc == CL_EINPUT && strstr(msg, want), "%s: refused with '%s', got %d '%s'", what, want,
          rc, msg);
    if (!rc) cl_sweep_free(&sw);
}

static void syntax(void)
{
    cl_sweep sw;
    char msg[2000];
    int rc = load("axes: {effects.growth.spread: [0.3, 0.5]}\n"
                  "precision:\n"
                  "  observable: S\n"
                  "  frame: {coverage: 0.5}\n"
                  "  slices: upper-half\n"
                  "  standard_error: 0.05\n"
                  "  seeds: {pilot: 3, max: 7, first: 11}\n",
                  &sw, msg, sizeof msg);
    CHECK(rc == 0, "a precision sweep loads: %s", msg);
    if (!rc) {
        CHECK(sw.njobs == 14 && sw.ntargets == 1, "2 groups x 7 seeds: %zu", sw.njobs);
        long held = 0, first = 0;
        for (size_t k = 0; k < sw.njobs; k++) {
            held += sw.jobs[k].held;
            first += sw.jobs[k].seed == 11;
            CHECK(sw.jobs[k].precision == 1, "every job has the target");
            CHECK(sw.jobs[k].held == (sw.jobs[k].seed >= 14), "seed %llu held only past the pilot",
                  (unsigned long long)sw.jobs[k].seed);
        }
        CHECK(held == 8 && first == 2, "4 held of each group's 7, seeds from 11: %ld", held);
        const char *want = "{\"frame\":{\"coverage\":0.5},\"observable\":[\"S\"],"
                           "\"seeds\":{\"first\":11,\"max\":7,\"pilot\":3},\"slices\":\"upper-"
                           "half\",\"standard_error\":0.050000000000000003}";
        CHECK(!strcmp(sw.targets[0].json, want), "canonical JSON: %s", sw.targets[0].json);
        cl_precision back;
        cl_error e;
        cl_error_clear(&e);
        CHECK(cl_precision_parse_json(sw.targets[0].json, "db", &back, &e) == 0 &&
                  !strcmp(back.json, want) && back.pilot == 3 && back.first_seed == 11,
              "its JSON reads back the same");
        free(back.json);
        /* checked against the group's scene */
        cl_scene sc;
        if (load_scene(&sc, "surface: {kind: sphere, radius: 9 um}\n"
                            "effects: {growth: {}, division: {length: 3 um}, contact: {}}\n"
                            "integrator: {dt: 0.1 s}\ninitial: {kind: single}\n"
                            "analysis: {coverages: [0.25, 0.5], slices: 6, observables: [order]}\n"
                            "stop: {coverage: 0.5}\n") == 0) {
            CHECK(cl_precision_check(&sw.targets[0], &sc, &e) == 0, "the target fits its scene");
            long a, b;
            cl_precision_slice_range(&sw.targets[0], &sc, &a, &b);
            CHECK(a == 0 && b == 2, "upper half of 6 slices: 0..2, got %ld..%ld", a, b);
            cl_precision t = sw.targets[0];
            snprintf(t.observables[0], sizeof t.observables[0], "rho_local");
            CHECK(cl_precision_check(&t, &sc, &e) == CL_EINPUT && strstr(e.msg, "rho_local") &&
                      e.line == 11,
                  "an observable the scene does not analyse: %s (line %d)", e.msg, e.line);
            t = sw.targets[0];
            t.frame = 0.75;
            CHECK(cl_precision_check(&t, &sc, &e) == CL_EINPUT &&
                      strstr(e.msg, "no frame at coverage 0.75") && e.line == 12,
                  "a frame it never takes: %s", e.msg);
            t.frame = 2;
            t.by_time = 1;
            CHECK(cl_precision_check(&t, &sc, &e) == CL_EINPUT && strstr(e.msg, "by time"),
                  "a time frame without a cadence: %s", e.msg);
            t = sw.targets[0];
            t.slices_kind = CL_SLICES_RANGE;
            t.slice_from = 2;
            t.slice_to = 6;
            CHECK(cl_precision_check(&t, &sc, &e) == CL_EINPUT && strstr(e.msg, "slice 6") &&
                      e.line == 13,
                  "slices out of range: %s", e.msg);
            cl_scene_free(&sc);
        }
        cl_sweep_free(&sw);
    }
    const char *ok = "  observable: S\n  frame: {coverage: 0.5}\n";
    char t[1000];
    snprintf(t, sizeof t,
             "axes: {seed: [1, 2]}\nprecision:\n%s  standard_error: 0.05\n"
             "  seeds: {pilot: 3, max: 7}\n",
             ok);
    refused(t, "p.yaml:9:8: seed is given here and by the precision target", "seed axis too");
    snprintf(t, sizeof t, "precision:\n%s  standard_error: 0\n  seeds: {pilot: 3, max: 7}\n", ok);
    refused(t, "p.yaml:12:19: precision.standard_error must be a number above 0", "SE 0");
    snprintf(t, sizeof t, "precision:\n%s  relative_error: 120%%\n  seeds: {pilot: 3, max: 7}\n",
             ok);
    refused(t, "relative_error must be above 0 and below 1", "relative 1.2");
    snprintf(t, sizeof t, "precision:\n%s  standard_error: 0.1\n  seeds: {pilot: 8, max: 7}\n", ok);
    refused(t, "precision.seeds.max (7) is below the pilot (8)", "max < pilot");
    snprintf(t, sizeof t, "precision:\n%s  standard_error: 0.1\n  seeds: {pilot: 1, max: 7}\n", ok);
    refused(t, "precision.seeds.pilot must be a whole number from 2", "pilot 1");
    snprintf(t, sizeof t,
             "precision:\n%s  standard_error: 0.1\n  relative_error: 0.1\n  seeds: {pilot: 2, "
             "max: 7}\n",
             ok);
    refused(t, "standard_error or relative_error, not both", "both errors");
    snprintf(t, sizeof t,
             "precision:\n%s  standard_error: 0.1\n  slices: {from: 3, to: 1}\n"
             "  seeds: {pilot: 2, max: 7}\n",
             ok);
    refused(t, "no range of slices", "slices backwards");
    refused("precision: {observable: S, frame: {coverage: 0.5}, seeds: {pilot: 2, max: 3}}\n",
            "precision needs standard_error or relative_error", "no error");
    refused("precision: {observable: S, frame: {at: 0.5}, standard_error: 1, seeds: {pilot: 2, "
            "max: 3}}\n",
            "precision.frame must be {coverage: C} or {time: T}", "frame key");
    refused("precision: {observable: 'S-1', frame: {coverage: 0.5}, standard_error: 1, seeds: "
            "{pilot: 2, max: 3}}\n",
            "expected a column name", "observable name");
    refused("cases:\n"
            "  - precision: {observable: S, frame: {coverage: 0.5}, standard_error: 0.1, seeds: "
            "{pilot: 2, max: 3}}\n"
            "  - precision: {observable: S, frame: {coverage: 0.5}, standard_error: 0.2, seeds: "
            "{pilot: 2, max: 3}}\n",
            "comes from this precision target and from another", "two targets, one group");
}

int main(void)
{
    rule();
    /* the figure asked for: 1,000 sweeps, >= 0.93 over their intervals; each slice's coverage
       alone varies by about 0.008 between sets of 1,000 */
    coverage(1000, 0.93, 0.91);
    /* and tighter, over 10,000 (about 0.0025 a slice, 0.0014 pooled): each slice >= 0.925
       (the slice whose own pilot sets n sits near 0.935), pooled >= 0.935 */
    coverage(10000, 0.935, 0.925);
    syntax();
    return T_DONE();
}
