/* Threads within one simulation: the state (digest) and the guards' figures
 * do not depend on the thread count, for each geometry and kernel variant;
 * bad thread counts are refused with a message naming their source. */
#include "core/threads.h"
#include "helpers.h"
#include <string.h>

typedef struct {
    char digest[65];
    cl_guard_record g;
    size_t n;
    uint64_t builds;
} outcome;

static int run(const char *yaml, int threads, long steps, outcome *o)
{
    cl_threads_use(threads);
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) return -1;
    int rc = run_steps(&s, steps);
    sim_digest_hex(&s, o->digest);
    o->g = s.guard;
    o->n = s.c.n;
    o->builds = s.nl.builds;
    cl_sim_free(&s);
    cl_scene_free(&sc);
    cl_threads_use(1);
    return rc;
}

static void same_for_all_counts(const char *what, const char *yaml, long steps, int touching)
{
    outcome one, o;
    if (run(yaml, 1, steps, &one)) {
        CHECK(0, "%s: runs on one thread", what);
        return;
    }
    for (int t = 2; t <= 3; t++) {
        if (run(yaml, t, steps, &o)) {
            CHECK(0, "%s: runs on %d threads", what, t);
            continue;
        }
        CHECK(!strcmp(o.digest, one.digest),
              "%s: digest on %d threads equals one thread's (%.16s vs %.16s)", what, t, o.digest,
              one.digest);
        CHECK(o.g.stability == one.g.stability && o.g.stability_bound == one.g.stability_bound &&
                  o.g.overlap == one.g.overlap && o.g.overlap_step == one.g.overlap_step &&
                  o.g.stability_step == one.g.stability_step,
              "%s: guard figures on %d threads equal one thread's", what, t);
    }
    printf("%s: %zu cells after %ld steps, %llu list builds, digest %.16s\n", what, one.n, steps,
           (unsigned long long)one.builds, one.digest);
    if (touching)
        CHECK(one.g.overlap > 0, "%s: cells were in contact (the test exercises the contact sums)",
              what);
}

int main(void)
{
    cl_threads_min_cells = 1; /* split even these small colonies */
    same_for_all_counts("plane, random, white noise",
                        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                        "noise: {form: white}}\n"
                        "initial: {kind: random, count: 300, radius: 28 um, length: 2.5 um}\nstop: "
                        "{steps: 150}\nseed: 3\n",
                        150, 1);
    same_for_all_counts("plane with stress (virial kernel)",
                        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                        "noise: {}}\noutput: {stress: true}\n"
                        "initial: {kind: random, count: 300, radius: 28 um, length: 2.5 um}\nstop: "
                        "{steps: 100}\nseed: 4\n",
                        100, 1);
    same_for_all_counts("channel (periodic kernel)",
                        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                        "noise: {}, channel: {width: 60 um, outlet: 30 um}}\n"
                        "initial: {kind: random, count: 200, radius: 23 um, length: 2.5 um}\nstop: "
                        "{steps: 100}\nseed: 5\n",
                        100, 1);
    same_for_all_counts("sphere",
                        "surface: {kind: sphere, radius: 14 um}\neffects: {growth: {}, division: "
                        "{}, contact: {}, noise: {}}\n"
                        "initial: {kind: random, count: 90, radius: 14 um, length: 2.5 um}\nstop: "
                        "{steps: 150}\nseed: 2\n",
                        150, 0); /* sphere: the per-cell loops; its cells do not touch yet */
    same_for_all_counts(
        "sphere, fast growth (sphere kernel)",
        "surface: {kind: sphere, radius: 14 um}\neffects: {growth: {rate: 1000 um/h}, "
        "division: {}, contact: {}, noise: {}}\n"
        "initial: {kind: random, count: 90, radius: 14 um, length: 2.5 um}\nstop: "
        "{steps: 150}\nseed: 2\n",
        150, 1);
    same_for_all_counts("heun",
                        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, "
                        "noise: {}}\nintegrator: {method: heun}\n"
                        "initial: {kind: random, count: 300, radius: 28 um, length: 2.5 um}\nstop: "
                        "{steps: 60}\nseed: 6\n",
                        60, 1);

    cl_error err;
    int n = 0;
    CHECK(cl_threads_parse("3", "--threads", &n, &err) == 0 && n == 3, "parses 3");
    CHECK(cl_threads_parse("0", "--threads", &n, &err) != 0 && strstr(err.msg, "--threads") &&
              strstr(err.msg, "1 to"),
          "refuses 0, naming the option: %s", err.msg);
    CHECK(cl_threads_parse("2x", "--threads", &n, &err) != 0, "refuses 2x");
    CHECK(cl_threads_parse("", "--threads", &n, &err) != 0, "refuses an empty count");
    setenv("COLONY_THREADS", "lots", 1);
    CHECK(cl_threads_default(&n, &err) != 0 && strstr(err.msg, "COLONY_THREADS"),
          "a bad COLONY_THREADS is refused, naming it: %s", err.msg);
    setenv("COLONY_THREADS", "2", 1);
    CHECK(cl_threads_default(&n, &err) == 0 && n == 2, "COLONY_THREADS=2 gives 2");
    unsetenv("COLONY_THREADS");
    CHECK(cl_threads_default(&n, &err) == 0 && n == 1, "the default is one thread");
    CHECK(cl_threads_cores() >= 1, "at least one core");
    /* the size from which loops split: the machine's own measurement, else ours */
    setenv("COLONY_THREADS_MIN_CELLS", "512", 1);
    CHECK(cl_threads_min_cells_default(&err) == 0 && cl_threads_min_cells == 512 &&
              cl_threads_for(511) == 1,
          "COLONY_THREADS_MIN_CELLS=512 sets the threshold");
    cl_threads_use(2);
    CHECK(cl_threads_for(512) == 2 && cl_threads_for(511) == 1,
          "loops of 512 cells split, of 511 not");
    cl_threads_use(1);
    const char *bad[] = {"0", "-3", "many", "12k", " ", "1e3", "99999999999", ""};
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        setenv("COLONY_THREADS_MIN_CELLS", bad[k], 1);
        const size_t before = cl_threads_min_cells;
        int rc = cl_threads_min_cells_default(&err);
        /* an empty value is the same as none */
        if (!*bad[k])
            CHECK(rc == 0 && cl_threads_min_cells == CL_THREADS_MIN_CELLS,
                  "an empty COLONY_THREADS_MIN_CELLS gives the built-in threshold");
        else
            CHECK(rc != 0 && strstr(err.msg, "COLONY_THREADS_MIN_CELLS") &&
                      cl_threads_min_cells == before,
                  "COLONY_THREADS_MIN_CELLS='%s' refused, naming it, the threshold kept: %s",
                  bad[k], err.msg);
    }
    unsetenv("COLONY_THREADS_MIN_CELLS");
    CHECK(cl_threads_min_cells_default(&err) == 0 && cl_threads_min_cells == CL_THREADS_MIN_CELLS,
          "unset, the built-in threshold (%zu)", cl_threads_min_cells);
    return T_DONE();
}
