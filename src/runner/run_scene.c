#include "run_scene.h"
#include "../core/sha256.h"
#include "../effects/effects.h"
#include "../io/fsutil.h"
#include "../io/result_h5.h"
#include "../io/scene_yaml.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int reached_stop(const cl_scene *sc, const cl_sim *s, double cov)
{
    if (sc->stop.steps > 0 && s->step >= (uint64_t)sc->stop.steps) return 1;
    if (sc->stop.time > 0 && s->t >= sc->stop.time * (1.0 - 1e-12)) return 1;
    if (sc->stop.cells > 0 && s->c.n >= (size_t)sc->stop.cells) return 1;
    if (sc->stop.coverage > 0 && cov >= sc->stop.coverage) return 1;
    return 0;
}

/* Seconds left, from the growth rate seen so far and the current speed. */
static double eta_s(const cl_scene *sc, const cl_sim *s, double cov, double cov0, double cell_steps_per_s)
{
    double k = s->t > 0 && s->c.n > 1 ? log((double)s->c.n) / s->t : 0.0;
    double left_t = INFINITY;
    if (sc->stop.time > 0) left_t = fmin(left_t, sc->stop.time - s->t);
    if (sc->stop.steps > 0) left_t = fmin(left_t, ((double)sc->stop.steps - (double)s->step) * s->dt);
    if (k > 0 && sc->stop.cells > 0) left_t = fmin(left_t, log((double)sc->stop.cells / (double)s->c.n) / k);
    if (sc->stop.coverage > 0 && cov > cov0 && s->t > 0) {
        double kc = log(cov / cov0) / s->t;
        if (kc > 0) left_t = fmin(left_t, log(sc->stop.coverage / cov) / kc);
    }
    if (!isfinite(left_t) || cell_steps_per_s <= 0) return NAN;
    double cs = k > 1e-9 ? (double)s->c.n * expm1(k * left_t) / (k * s->dt) : (double)s->c.n * left_t / s->dt;
    return cs / cell_steps_per_s;
}

int cl_run_scene(const cl_scene *sc, const cl_run_opts *o, cl_run_summary *sum, cl_error *err)
{
    memset(sum, 0, sizeof *sum);
    cl_sim s;
    int rc = cl_scene_compile(&s, sc, err);
    if (rc) return rc;
    cl_result *res = NULL;
    if (o->out_dir) {
        if ((rc = cl_mkdir_p(o->out_dir, err)) != 0) goto done;
        snprintf(sum->result, sizeof sum->result, "%s/result.h5", o->out_dir);
        char *json = cl_scene_to_json(sc);
        rc = cl_result_open(&res, sum->result, &s, json, err);
        free(json);
        if (rc) goto done;
    }
    double t0 = now_s(), last_draw = t0, cov0 = cl_sim_coverage(&s);
    double next_frame = 0.0, next_series = 0.0;
    uint64_t cell_steps = 0;
    double cov = cov0;
    for (;;) {
        int stop = reached_stop(sc, &s, cov);
        if (res && (s.t >= next_series * (1.0 - 1e-12) || stop)) {
            long bad = cl_sim_find_nonfinite(&s);
            if (bad >= 0) {
                rc = cl_fail(err, CL_ENUMERIC, "numerical failure at step %llu (t = %g h): cell %llu has a non-finite position, axis or length",
                             (unsigned long long)s.step, s.t, (unsigned long long)s.c.id[bad]);
                goto done;
            }
            if ((rc = cl_result_series(res, &s, err)) != 0) goto done;
            while (next_series <= s.t * (1.0 + 1e-12)) next_series += sc->output.series_every;
        }
        if (res && (s.t >= next_frame * (1.0 - 1e-12) || stop)) {
            if ((rc = cl_result_frame(res, &s, err)) != 0) goto done;
            while (next_frame <= s.t * (1.0 + 1e-12)) next_frame += sc->output.frame_every;
        }
        if (stop) break;
        cell_steps += s.c.n;
        if ((rc = cl_sim_step(&s, err)) != 0) goto done;
        cov = cl_sim_coverage(&s);
        if (o->progress && (s.step & 255) == 0) {
            double t = now_s();
            if (t - last_draw > 0.25) {
                double rate = (double)cell_steps / (t - t0);
                double eta = eta_s(sc, &s, cov, cov0, rate);
                char etab[32];
                if (isfinite(eta)) snprintf(etab, sizeof etab, "%.0f s", eta); else snprintf(etab, sizeof etab, "?");
                fprintf(stderr, "\r  t=%.3f h  cells=%zu  coverage=%.3f  steps/s=%.0f  cell-steps/s=%.3g  ETA %s   ",
                        s.t, s.c.n, cov, (double)s.step / (t - t0), rate, etab);
                fflush(stderr);
                last_draw = t;
            }
        }
    }
    if (o->progress) fprintf(stderr, "\r%*s\r", 100, "");
    unsigned char dg[32];
    cl_sim_digest(&s, dg);
    cl_sha256_hex(dg, sum->digest);
    sum->wall_s = now_s() - t0;
    sum->t = s.t;
    sum->coverage = cov;
    sum->steps = s.step;
    sum->cell_steps = cell_steps;
    sum->cells = s.c.n;
    sum->removed = s.removed;
    sum->rebuilds = s.nl.builds;
    if (res) {
        rc = cl_result_close(res, &s, sum->digest, sum->wall_s, err);
        res = NULL;
    }
done:
    if (res) cl_result_abort(res);
    cl_sim_free(&s);
    return rc;
}
