#include "run_scene.h"
#include "../analysis/derived.h"
#include "../analysis/frame.h"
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

typedef struct {
    cl_frame *frames;   /* only their scalars are kept once written */
    size_t n, cap;
    int next_cov;
    double next_every;
} analysis_state;

static int frames_reserve(analysis_state *a, size_t n, cl_error *err)
{
    if (n <= a->cap) return 0;
    size_t cap = a->cap ? 2 * a->cap : 16;
    while (cap < n) cap *= 2;
    cl_frame *f = realloc(a->frames, cap * sizeof *f);
    if (!f) return cl_fail(err, CL_ENOMEM, "out of memory");
    a->frames = f;
    a->cap = cap;
    return 0;
}

static int take_frame(analysis_state *a, cl_result *res, const cl_sim *s, double target, int by_time, cl_error *err)
{
    if (frames_reserve(a, a->n + 1, err)) return CL_ENOMEM;
    if (s->scene->output.analysis_frames) {
        int rc = cl_result_frame(res, s, err);
        if (rc) return rc;
    }
    cl_frame *f = &a->frames[a->n];
    if (cl_frame_compute(f, s, target, by_time) != 0) return cl_fail(err, CL_ENOMEM, "out of memory analysing a frame");
    a->n++;
    cl_table cells, slices;
    cl_frame_tables(f, &cells, &slices);
    char path[128];
    snprintf(path, sizeof path, "/analysis/frames/%03zu/cells", a->n - 1);
    int rc = cl_result_table(res, path, &cells, err);
    snprintf(path, sizeof path, "/analysis/frames/%03zu/slices", a->n - 1);
    if (!rc) rc = cl_result_table(res, path, &slices, err);
    cl_frame_release_arrays(f);
    return rc;
}

/* Frames due now: every coverage target reached, and the time cadence. */
static int analyse_due(analysis_state *a, cl_result *res, const cl_sim *s, double cov, cl_error *err)
{
    const cl_scene *sc = s->scene;
    int rc = 0;
    while (!rc && a->next_cov < sc->analysis.ncoverages && cov >= sc->analysis.coverages[a->next_cov])
        rc = take_frame(a, res, s, sc->analysis.coverages[a->next_cov++], 0, err);
    if (!rc && sc->analysis.every > 0 && s->t >= a->next_every * (1.0 - 1e-12)) {
        rc = take_frame(a, res, s, a->next_every, 1, err);
        while (a->next_every <= s->t * (1.0 + 1e-12)) a->next_every += sc->analysis.every;
    }
    return rc;
}

static const char *observable_list(unsigned obs, char *buf, size_t size)
{
    static const char *const names[] = {"order", "velocity", "density", "pressure", "strain"};
    size_t off = 0;
    buf[0] = 0;
    for (int i = 0; i < 5; i++)
        if (obs & (1u << i)) off += (size_t)snprintf(buf + off, off < size ? size - off : 0, "%s%s", off ? "," : "", names[i]);
    return buf;
}

static int write_derived(analysis_state *a, cl_result *res, const cl_scene *sc, cl_run_summary *sum, cl_error *err)
{
    cl_derived d;
    const double *ts_t, *ts_n;
    size_t ts_len;
    cl_result_series_data(res, &ts_t, &ts_n, &ts_len);
    cl_derived_compute(&d, sc, ts_t, ts_n, ts_len, a->frames, a->n);
    cl_table t = {.name = "analysis"};
    cl_table_attr(&t, "k_g", "1/h", d.k_g);
    cl_table_attr(&t, "rho_rate", "1/h", d.rho_rate);
    cl_table_attr(&t, "gamma", "", d.gamma);
    cl_table_attr(&t, "density_strain", "1/h", d.density_strain);
    cl_table_attr(&t, "rho_frames", "", d.rho_frames);
    cl_table_attr(&t, "rho_rate_bulk", "1/h", d.rho_rate_bulk);
    cl_table_attr(&t, "rho_rate_paper", "1/h", d.rho_rate_paper);
    cl_table_attr(&t, "rho_frames_paper", "", d.rho_frames_paper);
    cl_table_attr(&t, "gamma_paper", "", d.gamma_paper);
    if (cl_scene_geometry(sc) == CL_GEOM_SPHERE) {
        cl_table_attr(&t, "rho_rate_flux", "1/h", d.rho_rate_flux);
        cl_table_attr(&t, "rho_frames_flux", "", d.rho_frames_flux);
        cl_table_attr(&t, "gamma_flux", "", d.gamma_flux);
    }
    cl_table_attr(&t, "k_g_paper", "1/h", d.k_g_paper);
    cl_table_attr(&t, "k_g_euler_lotka", "1/h", d.k_g_euler_lotka);
    cl_table_attr(&t, "frames", "", (double)a->n);
    int rc = cl_result_table(res, "/analysis", &t, err);
    char obs[128];
    if (!rc) rc = cl_result_group_attr(res, "/analysis", "geometry", cl_geometry_name(cl_scene_geometry(sc)), err);
    if (!rc) rc = cl_result_group_attr(res, "/analysis", "observables", observable_list(sc->analysis.observables, obs, sizeof obs), err);
    sum->k_g = d.k_g;
    sum->rho_rate = d.rho_rate;
    sum->gamma = d.gamma;
    sum->rho_frames = d.rho_frames;
    sum->k_g_paper = d.k_g_paper;
    sum->k_g_euler_lotka = d.k_g_euler_lotka;
    sum->density_strain = d.density_strain;
    sum->rho_rate_bulk = d.rho_rate_bulk;
    sum->rho_rate_paper = d.rho_rate_paper;
    sum->rho_rate_flux = cl_scene_geometry(sc) == CL_GEOM_SPHERE ? d.rho_rate_flux : NAN;
    return rc;
}

/* The guards' figures over the whole run, as attributes of /guards. */
static int write_guards(cl_result *res, const cl_sim *s, cl_error *err)
{
    const cl_guard_record *g = &s->guard;
    cl_table t = {.name = "guards"};
    cl_table_attr(&t, "stability", "", g->stability);
    cl_table_attr(&t, "stability_step", "", (double)g->stability_step);
    cl_table_attr(&t, "stability_bound", "", g->stability_bound);
    cl_table_attr(&t, "max_overlap", "um", g->overlap);
    cl_table_attr(&t, "max_overlap_step", "", (double)g->overlap_step);
    cl_table_attr(&t, "radius_error", "um", g->radius_error);
    cl_table_attr(&t, "axis_error", "", g->axis_error);
    cl_table_attr(&t, "dt_min", "h", g->dt_lo);
    cl_table_attr(&t, "dt_max", "h", g->dt_hi);
    cl_table_attr(&t, "rejected_steps", "", (double)g->rejected);
    cl_table_attr(&t, "floored_steps", "", (double)g->floored);
    cl_table_attr(&t, "solver_iterations", "", (double)g->iterations);
    return cl_result_table(res, "/guards", &t, err);
}

static void progress_of(const cl_sim *s, double cov, double wall, cl_run_progress *p)
{
    p->step = s->step;
    p->t = s->t;
    p->coverage = cov;
    p->cells = s->c.n;
    p->wall_s = wall;
}

/* The runner's whole state, as a checkpoint stores it. */
static void state_of(const cl_sim *s, const analysis_state *an, const cl_run_opts *o, double next_frame, double next_series,
                     uint64_t cell_steps, double wall, cl_ckpt_state *st, double *fbuf)
{
    memset(st, 0, sizeof *st);
    const cl_cells *c = &s->c;
    st->step = s->step; st->t = s->t; st->next_id = s->next_id; st->removed = s->removed; st->divisions = s->divisions;
    st->cell_steps = cell_steps; st->wall_s = wall; st->n = c->n;
    st->dt = s->dt; st->draw = s->draw; st->guard = s->guard;
    st->id = c->id; st->parent = c->parent; st->x = c->x; st->u = c->u; st->l = c->l; st->g = c->g; st->birth = c->birth;
    st->v = c->v; st->w = c->w; st->va = c->va; st->wa = c->wa;
    st->next_cov = an->next_cov; st->next_every = an->next_every; st->next_frame = next_frame; st->next_series = next_series;
    st->nframes = an->n;
    st->f_time = fbuf; st->f_coverage = fbuf + an->n; st->f_rho_bulk = fbuf + 2 * an->n; st->f_n = fbuf + 3 * an->n;
    st->f_target = fbuf + 4 * an->n; st->f_rho_rate_flux = fbuf + 5 * an->n;
    for (size_t k = 0; k < an->n; k++) {
        fbuf[k] = an->frames[k].time;
        fbuf[an->n + k] = an->frames[k].coverage;
        fbuf[2 * an->n + k] = an->frames[k].rho_bulk;
        fbuf[3 * an->n + k] = (double)an->frames[k].n;
        fbuf[4 * an->n + k] = an->frames[k].by_time ? -1.0 - an->frames[k].target : an->frames[k].target; /* by time: < 0 */
        fbuf[5 * an->n + k] = an->frames[k].rho_rate_flux;
    }
    snprintf(st->key, sizeof st->key, "%s", o->key ? o->key : "");
}

static int restore(cl_sim *s, analysis_state *an, const cl_ckpt_state *st, cl_error *err)
{
    cl_cells *c = &s->c;
    if (cl_cells_reserve(c, st->n + 64) != 0) return cl_fail(err, CL_ENOMEM, "out of memory");
    c->n = st->n;
    memcpy(c->id, st->id, st->n * sizeof *c->id);
    memcpy(c->parent, st->parent, st->n * sizeof *c->parent);
    memcpy(c->x, st->x, 3 * st->n * sizeof *c->x);
    memcpy(c->u, st->u, 3 * st->n * sizeof *c->u);
    memcpy(c->v, st->v, 3 * st->n * sizeof *c->v);
    memcpy(c->w, st->w, 3 * st->n * sizeof *c->w);
    memcpy(c->va, st->va, 3 * st->n * sizeof *c->va);
    memcpy(c->wa, st->wa, 3 * st->n * sizeof *c->wa);
    memcpy(c->l, st->l, st->n * sizeof *c->l);
    memcpy(c->g, st->g, st->n * sizeof *c->g);
    memcpy(c->birth, st->birth, st->n * sizeof *c->birth);
    s->step = st->step; s->t = st->t; s->next_id = st->next_id; s->removed = st->removed; s->divisions = st->divisions;
    s->dt = s->dt_next = st->dt; s->draw = st->draw; s->guard = st->guard;
    an->next_cov = st->next_cov;
    an->next_every = st->next_every;
    if (frames_reserve(an, st->nframes, err)) return CL_ENOMEM;
    for (size_t k = 0; k < st->nframes; k++) {
        memset(&an->frames[k], 0, sizeof an->frames[k]);
        an->frames[k].time = st->f_time[k];
        an->frames[k].coverage = st->f_coverage[k];
        an->frames[k].rho_bulk = st->f_rho_bulk[k];
        an->frames[k].n = (size_t)st->f_n[k];
        double tg = st->f_target ? st->f_target[k] : NAN; /* NaN: a checkpoint written before it was kept */
        an->frames[k].by_time = tg < 0;
        an->frames[k].target = tg < 0 ? -1.0 - tg : tg;
        an->frames[k].rho_rate_flux = st->f_rho_rate_flux ? st->f_rho_rate_flux[k] : NAN;
    }
    an->n = st->nframes;
    return cl_sim_ready(s, err);
}

static int checkpoint_now(cl_result *res, const cl_sim *s, const analysis_state *an, const cl_run_opts *o, double next_frame, double next_series,
                          uint64_t cell_steps, double wall, double cov, int count, cl_error *err)
{
    cl_ckpt_state st;
    double *fbuf = malloc((6 * an->n + 1) * sizeof *fbuf);
    if (!fbuf) return cl_fail(err, CL_ENOMEM, "out of memory");
    state_of(s, an, o, next_frame, next_series, cell_steps, wall, &st, fbuf);
    int fault = count == o->fault_kill_at ? 1 : (count == o->fault_enospc_at ? 2 : 0);
    char sha[65];
    int rc = cl_result_checkpoint(res, &st, o->checkpoint, fault, sha, err);
    free(fbuf);
    if (!rc && o->on_checkpoint) {
        cl_run_progress p;
        progress_of(s, cov, wall, &p);
        rc = o->on_checkpoint(o->ctx, o->checkpoint, sha, &p, err);
    }
    return rc;
}

int cl_run_scene(const cl_scene *sc, const cl_run_opts *o, cl_run_summary *sum, cl_error *err)
{
    analysis_state an = {0};
    memset(sum, 0, sizeof *sum);
    cl_sim s;
    int rc = cl_scene_compile(&s, sc, err);
    if (rc) return rc;
    cl_result *res = NULL;
    double next_frame = 0.0, next_series = 0.0, wall_before = 0.0;
    uint64_t cell_steps = 0;
    if (o->out_dir) {
        if ((rc = cl_mkdir_p(o->out_dir, err)) != 0) goto done;
        snprintf(sum->result, sizeof sum->result, "%s/result.h5", o->out_dir);
    }
    if (o->resume && o->checkpoint && o->out_dir) {
        cl_ckpt_state st;
        if ((rc = cl_result_resume(&res, sum->result, o->checkpoint, &st, err)) != 0) goto done;
        if (o->key && strcmp(st.key, o->key) != 0)
            rc = cl_fail_at(err, CL_EINPUT, o->checkpoint, 0, 0, "checkpoint belongs to job %.16s, not %.16s", st.key, o->key);
        if (!rc) rc = restore(&s, &an, &st, err);
        next_frame = st.next_frame;
        next_series = st.next_series;
        cell_steps = st.cell_steps;
        wall_before = st.wall_s;
        sum->resumed_at_step_valid = 1;
        sum->resumed_at_step = st.step;
        cl_ckpt_state_free(&st);
        if (rc) goto done;
    } else if (o->out_dir) {
        char *json = cl_scene_to_json(sc);
        rc = cl_result_open(&res, sum->result, &s, json, err);
        free(json);
        if (rc) goto done;
    }
    if (sc->stop.time > 0) s.t_end = sc->stop.time;
    double t0 = now_s(), last_draw = t0, last_ckpt = t0, last_beat = t0, cov0 = cl_sim_coverage(&s);
    uint64_t ckpt_step = s.step;
    double cov = cov0;
    for (;;) {
        int stop = reached_stop(sc, &s, cov);
        if (res && (s.t >= next_series * (1.0 - 1e-12) || stop)) {
            if ((rc = cl_sim_check_invariants(&s, err)) != 0) goto done;
            if ((rc = cl_result_series(res, &s, err)) != 0) goto done;
            while (next_series <= s.t * (1.0 + 1e-12)) next_series += sc->output.series_every;
        }
        if (res && (s.t >= next_frame * (1.0 - 1e-12) || stop)) {
            if ((rc = cl_result_frame(res, &s, err)) != 0) goto done;
            while (next_frame <= s.t * (1.0 + 1e-12)) next_frame += sc->output.frame_every;
        }
        if (res && sc->analysis.on) {
            double ta = now_s();
            if ((rc = analyse_due(&an, res, &s, cov, err)) != 0) goto done;
            sum->analysis_s += now_s() - ta;
        }
        if (stop) break;
        /* a consistent point: everything due for this step is written */
        int interrupted = o->stop && *o->stop;
        if (res && o->checkpoint && (interrupted || (s.step & 255) == 0)) {
            double t = now_s();
            int due = interrupted || (o->ckpt_every_steps > 0 && s.step - ckpt_step >= (uint64_t)o->ckpt_every_steps) ||
                      (o->ckpt_every_seconds > 0 && t - last_ckpt >= o->ckpt_every_seconds);
            if (due && s.step != ckpt_step) {
                if ((rc = checkpoint_now(res, &s, &an, o, next_frame, next_series, cell_steps, wall_before + t - t0, cov, ++sum->checkpoints, err)) != 0) goto done;
                ckpt_step = s.step;
                last_ckpt = now_s();
            }
            if (o->on_heartbeat && t - last_beat >= o->heartbeat_s) {
                cl_run_progress p;
                progress_of(&s, cov, wall_before + t - t0, &p);
                if ((rc = o->on_heartbeat(o->ctx, &p, err)) != 0) goto done;
                last_beat = t;
            }
        }
        if (interrupted) { rc = cl_fail(err, CL_EINTR, "interrupted at step %llu (t = %g h)", (unsigned long long)s.step, s.t); goto done; }
        cell_steps += s.c.n;
        if ((rc = cl_sim_step(&s, err)) != 0) goto done;
        cov = cl_sim_coverage(&s);
        if (o->progress && (s.step & 255) == 0) {
            double t = now_s();
            if (t - last_draw > 0.25) {
                double rate = (double)cell_steps / (t - t0 + wall_before);
                double eta = eta_s(sc, &s, cov, cov0, rate);
                char etab[32];
                if (isfinite(eta)) snprintf(etab, sizeof etab, "%.0f s", eta); else snprintf(etab, sizeof etab, "?");
                fprintf(stderr, "\r  t=%.3f h  cells=%zu  coverage=%.3f  steps/s=%.0f  cell-steps/s=%.3g  ETA %s   ",
                        s.t, s.c.n, cov, (double)s.step / (t - t0 + wall_before), rate, etab);
                fflush(stderr);
                last_draw = t;
            }
        }
    }
    if (o->progress) fprintf(stderr, "\r%*s\r", 100, "");
    unsigned char dg[32];
    cl_sim_digest(&s, dg);
    cl_sha256_hex(dg, sum->digest);
    sum->wall_s = wall_before + now_s() - t0;
    sum->t = s.t;
    sum->coverage = cov;
    sum->steps = s.step;
    sum->cell_steps = cell_steps;
    sum->cells = s.c.n;
    sum->removed = s.removed;
    sum->rebuilds = s.nl.builds;
    sum->frames = (int)an.n;
    sum->guard = s.guard;
    if (res && (rc = write_guards(res, &s, err)) != 0) goto done;
    if (res && sc->analysis.on && (rc = write_derived(&an, res, sc, sum, err)) != 0) goto done;
    if (res) {
        rc = cl_result_close(res, &s, sum->digest, sum->wall_s, err);
        res = NULL;
    }
done:
    if (res) cl_result_abort(res);
    free(an.frames);
    cl_sim_free(&s);
    return rc;
}
