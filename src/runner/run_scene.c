/* run_scene.c: one scene run to its stop: the simulation stepped, frames and
 * analysis written to the result file, checkpoints at the sweep's cadence and on
 * a stop request, and a run resumed from a checkpoint ending with the digest an
 * uninterrupted run has. The one place the core, the analysis and the result
 * file meet. */
#include "run_scene.h"
#include "../analysis/derived.h"
#include "../analysis/frame.h"
#include "../core/sha256.h"
#include "../effects/effects.h"
#include "../base/fsutil.h"
#include "../base/peak_memory.h"
#include "../results/result_h5.h"
#include "../results/result_layout.h"
#include "../input/scene_yaml.h"
#include "stall.h"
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
static double eta_s(const cl_scene *sc, const cl_sim *s, double cov, double cov0,
                    double cell_steps_per_s)
{
    double k = s->t > 0 && s->c.n > 1 ? log((double)s->c.n) / s->t : 0.0;
    double left_t = INFINITY;
    if (sc->stop.time > 0) left_t = fmin(left_t, sc->stop.time - s->t);
    if (sc->stop.steps > 0)
        left_t = fmin(left_t, ((double)sc->stop.steps - (double)s->step) * s->dt);
    if (k > 0 && sc->stop.cells > 0)
        left_t = fmin(left_t, log((double)sc->stop.cells / (double)s->c.n) / k);
    if (sc->stop.coverage > 0 && cov > cov0 && s->t > 0) {
        double kc = log(cov / cov0) / s->t;
        if (kc > 0) left_t = fmin(left_t, log(sc->stop.coverage / cov) / kc);
    }
    if (!isfinite(left_t) || cell_steps_per_s <= 0) return NAN;
    double cs = k > 1e-9 ? (double)s->c.n * expm1(k * left_t) / (k * s->dt)
                         : (double)s->c.n * left_t / s->dt;
    return cs / cell_steps_per_s;
}

typedef struct {
    cl_frame *frames; /* only their scalars are kept once written */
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

/* The frame's two defect tables, when it has the observable; a frame whose
 * topological check failed says so on both. */
static int write_defects(cl_result *res, const cl_frame *f, long k, cl_error *err)
{
    cl_table local, merged;
    if (!cl_frame_defect_tables(f, &local, &merged)) return 0;
    char path[2][128];
    cl_result_frame_table(path[0], sizeof path[0], k, "defects_local");
    cl_result_frame_table(path[1], sizeof path[1], k, "defects");
    int rc = cl_result_table(res, path[0], &local, err);
    if (!rc) rc = cl_result_table(res, path[1], &merged, err);
    if (rc || f->defects.ok) return rc;
    char msg[256];
    snprintf(msg, sizeof msg,
             "topological check failed: total charge %.6g, boundary winding %.6g, %zu charges off "
             "a multiple of 1/2 (largest deviation %.3g)%s",
             f->defects.total, f->defects.boundary, f->defects.noff, f->defects.max_dev,
             f->defects.complete && f->defect_params.R > 0 ? ", on a covered sphere (expected 2)"
                                                           : "");
    for (int t = 0; t < 2 && !rc; t++) rc = cl_result_group_attr(res, path[t], "warning", msg, err);
    return rc;
}

static int take_frame(analysis_state *a, cl_result *res, const cl_sim *s, double target,
                      int by_time, cl_error *err)
{
    if (frames_reserve(a, a->n + 1, err)) return CL_ENOMEM;
    if (s->scene->output.analysis_frames) {
        int rc = cl_result_frame(res, s, err);
        if (rc) return rc;
    }
    cl_frame *f = &a->frames[a->n];
    if (cl_frame_compute(f, s, target, by_time) != 0)
        return cl_fail(err, CL_ENOMEM, "out of memory analysing a frame");
    a->n++;
    cl_table cells, slices;
    cl_frame_tables(f, &cells, &slices);
    char path[128];
    cl_result_frame_table(path, sizeof path, (long)a->n - 1, "cells");
    int rc = cl_result_table(res, path, &cells, err);
    cl_result_frame_table(path, sizeof path, (long)a->n - 1, "slices");
    if (!rc) rc = cl_result_table(res, path, &slices, err);
    if (!rc) rc = write_defects(res, f, (long)a->n - 1, err);
    cl_frame_release_arrays(f);
    return rc;
}

/* Frames due now: every coverage target reached, and the time cadence. */
static int analyse_due(analysis_state *a, cl_result *res, const cl_sim *s, double cov,
                       cl_error *err)
{
    const cl_scene *sc = s->scene;
    int rc = 0;
    while (!rc && a->next_cov < sc->analysis.ncoverages &&
           cov >= sc->analysis.coverages[a->next_cov])
        rc = take_frame(a, res, s, sc->analysis.coverages[a->next_cov++], 0, err);
    if (!rc && sc->analysis.every > 0 && s->t >= a->next_every * (1.0 - 1e-12)) {
        rc = take_frame(a, res, s, a->next_every, 1, err);
        while (a->next_every <= s->t * (1.0 + 1e-12)) a->next_every += sc->analysis.every;
    }
    return rc;
}

static const char *observable_list(unsigned obs, char *buf, size_t size)
{
#define OBS_NAME(id, name) #name,
    static const char *const names[] = {CL_OBSERVABLES(OBS_NAME)};
#undef OBS_NAME
    size_t off = 0;
    buf[0] = 0;
    for (int i = 0; i < CL_NOBS; i++)
        if (obs & (1u << i))
            off += (size_t)snprintf(buf + off, off < size ? size - off : 0, "%s%s", off ? "," : "",
                                    names[i]);
    return buf;
}

/* Frames whose defects failed their topological check (frames from a
 * checkpoint that did not keep it count as passed). */
static double defect_check_failures(const analysis_state *a)
{
    double n = 0;
    for (size_t k = 0; k < a->n; k++) n += a->frames[k].defects_failed == 1.0;
    return n;
}

static int write_derived(analysis_state *a, cl_result *res, const cl_scene *sc, cl_run_summary *sum,
                         cl_error *err)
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
    sum->defect_check_failed = NAN;
    if (sc->analysis.observables & CL_OBS_DEFECTS) {
        sum->defect_check_failed = defect_check_failures(a);
        cl_table_attr(&t, "defect_check_failed", "", sum->defect_check_failed);
    }
    int rc = cl_result_table(res, CL_RESULT_ANALYSIS, &t, err);
    char obs[128];
    if (!rc)
        rc = cl_result_group_attr(res, CL_RESULT_ANALYSIS, "geometry",
                                  cl_geometry_name(cl_scene_geometry(sc)), err);
    if (!rc)
        rc = cl_result_group_attr(res, CL_RESULT_ANALYSIS, "observables",
                                  observable_list(sc->analysis.observables, obs, sizeof obs), err);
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
    return cl_result_table(res, CL_RESULT_GUARDS, &t, err);
}

static void progress_of(const cl_sim *s, double cov, double wall, double wall_before,
                        cl_run_progress *p)
{
    p->step = s->step;
    p->t = s->t;
    p->coverage = cov;
    p->cells = s->c.n;
    p->wall_s = wall;
    p->attempt_s = wall - wall_before;
}

/* The runner's whole state, as a checkpoint stores it. */
static void state_of(const cl_sim *s, const analysis_state *an, const cl_run_opts *o,
                     double next_frame, double next_series, uint64_t cell_steps, double wall,
                     cl_ckpt_state *st, double *fbuf)
{
    memset(st, 0, sizeof *st);
    st->step = s->step;
    st->t = s->t;
    st->next_id = s->next_id;
    st->removed = s->removed;
    st->divisions = s->divisions;
    st->cell_steps = cell_steps;
    st->wall_s = wall;
    st->dt = s->dt;
    st->draw = s->draw;
    st->guard = s->guard;
    st->skin_level = s->nl.skin_level;
    st->cells = s->c; /* lent: the writer reads the fields marked CL_CELL_CKPT */
    st->next_cov = an->next_cov;
    st->next_every = an->next_every;
    st->next_frame = next_frame;
    st->next_series = next_series;
    st->nframes = an->n;
    st->f_time = fbuf;
    st->f_coverage = fbuf + an->n;
    st->f_rho_bulk = fbuf + 2 * an->n;
    st->f_n = fbuf + 3 * an->n;
    st->f_target = fbuf + 4 * an->n;
    st->f_rho_rate_flux = fbuf + 5 * an->n;
    st->f_defects_failed = fbuf + 6 * an->n;
    for (size_t k = 0; k < an->n; k++) {
        fbuf[k] = an->frames[k].time;
        fbuf[an->n + k] = an->frames[k].coverage;
        fbuf[2 * an->n + k] = an->frames[k].rho_bulk;
        fbuf[3 * an->n + k] = (double)an->frames[k].n;
        fbuf[4 * an->n + k] = an->frames[k].by_time ? -1.0 - an->frames[k].target
                                                    : an->frames[k].target; /* by time: < 0 */
        fbuf[5 * an->n + k] = an->frames[k].rho_rate_flux;
        fbuf[6 * an->n + k] = an->frames[k].defects_failed;
    }
    snprintf(st->key, sizeof st->key, "%s", o->key ? o->key : "");
}

static int restore(cl_sim *s, analysis_state *an, const cl_ckpt_state *st, cl_error *err)
{
    cl_cells *c = &s->c;
    if (cl_cells_reserve(c, st->cells.n + 64) != 0) return cl_fail(err, CL_ENOMEM, "out of memory");
    cl_cells_copy(c, &st->cells, CL_CELL_CKPT);
    c->n = st->cells.n;
    s->step = st->step;
    s->t = st->t;
    s->next_id = st->next_id;
    s->removed = st->removed;
    s->divisions = st->divisions;
    s->dt = s->dt_next = st->dt;
    s->draw = st->draw;
    s->guard = st->guard;
    cl_nlist_set_skin_level(&s->nl, st->skin_level); /* the list is built below */
    an->next_cov = st->next_cov;
    an->next_every = st->next_every;
    if (frames_reserve(an, st->nframes, err)) return CL_ENOMEM;
    for (size_t k = 0; k < st->nframes; k++) {
        memset(&an->frames[k], 0, sizeof an->frames[k]);
        an->frames[k].time = st->f_time[k];
        an->frames[k].coverage = st->f_coverage[k];
        an->frames[k].rho_bulk = st->f_rho_bulk[k];
        an->frames[k].n = (size_t)st->f_n[k];
        double tg =
            st->f_target ? st->f_target[k] : NAN; /* NaN: a checkpoint written before it was kept */
        an->frames[k].by_time = tg < 0;
        an->frames[k].target = tg < 0 ? -1.0 - tg : tg;
        an->frames[k].rho_rate_flux = st->f_rho_rate_flux ? st->f_rho_rate_flux[k] : NAN;
        an->frames[k].defects_failed = st->f_defects_failed ? st->f_defects_failed[k] : NAN;
    }
    an->n = st->nframes;
    return cl_sim_ready(s, err);
}

static int checkpoint_now(cl_result *res, const cl_sim *s, const analysis_state *an,
                          const cl_stall_mark *mark, const cl_run_opts *o, double next_frame,
                          double next_series, uint64_t cell_steps, double wall, double wall_before,
                          double cov, int count, cl_error *err)
{
    cl_ckpt_state st;
    double *fbuf = malloc((7 * an->n + 1) * sizeof *fbuf);
    if (!fbuf) return cl_fail(err, CL_ENOMEM, "out of memory");
    state_of(s, an, o, next_frame, next_series, cell_steps, wall, &st, fbuf);
    st.stall_t = mark->t;
    st.stall_cells = mark->cells;
    st.stall_coverage = mark->coverage;
    int fault = count == o->fault_kill_at ? 1 : (count == o->fault_enospc_at ? 2 : 0);
    char sha[65];
    int rc = cl_result_checkpoint(res, &st, o->checkpoint, fault, sha, err);
    free(fbuf);
    if (!rc && o->on_checkpoint) {
        cl_run_progress p;
        progress_of(s, cov, wall, wall_before, &p);
        rc = o->on_checkpoint(o->ctx, o->checkpoint, sha, &p, err);
    }
    return rc;
}

/* One run in progress: the simulation, its output, and the clocks that
 * say when the next series point, frame, checkpoint and progress line are due. */
typedef struct {
    const cl_scene *sc;
    const cl_run_opts *o;
    cl_run_summary *sum;
    cl_sim s;
    analysis_state an;
    cl_result *res; /* NULL: no result file */
    double next_frame, next_series; /* simulated time of the next frame and series point */
    double wall_before; /* wall seconds of the runs before a resume */
    uint64_t cell_steps, ckpt_step;
    double t0, last_draw, last_ckpt, last_beat; /* wall clock */
    double cov0, cov;
    cl_stall_mark stall; /* the last progress towards the stop; cells 0: not marked yet */
    /* two marks (wall clock, cell-steps) of the progress line, 30 to 60 s
     * apart: the ETA takes the rate since the older one */
    double mark_t[2];
    uint64_t mark_cs[2];
} run;

/* Continues from the checkpoint: the working result file and the state. */
static int resume_run(run *r, cl_error *err)
{
    const cl_run_opts *o = r->o;
    cl_ckpt_state st;
    int rc = cl_result_resume(&r->res, r->sum->result, o->checkpoint, &st, err);
    if (rc) return rc;
    if (o->key && strcmp(st.key, o->key) != 0)
        rc = cl_fail_at(err, CL_EINPUT, o->checkpoint, 0, 0,
                        "checkpoint belongs to job %.16s, not %.16s", st.key, o->key);
    if (!rc) rc = restore(&r->s, &r->an, &st, err);
    r->next_frame = st.next_frame;
    r->next_series = st.next_series;
    r->cell_steps = st.cell_steps;
    r->wall_before = st.wall_s;
    r->stall = (cl_stall_mark){st.stall_t, st.stall_cells, st.stall_coverage};
    r->sum->resumed_at_step_valid = 1;
    r->sum->resumed_at_step = st.step;
    cl_ckpt_state_free(&st);
    return rc;
}

/* The result file's name in its directory. */
#define RESULT_NAME "result.h5"

/* A job's directory belongs to the worker holding its lease: the working
 * files of an earlier attempt that was killed go, the result's and the
 * checkpoint's (killed while writing one). */
static int discard_killed_attempt(const cl_run_opts *o, cl_error *err)
{
    int rc = cl_remove_prefixed(o->out_dir, RESULT_NAME CL_RESULT_WORKING, err);
    return rc ? rc : cl_result_checkpoint_discard_working(o->checkpoint, err);
}

/* The result file: out_dir/result.h5, new or (resuming) from the checkpoint. */
static int open_output(run *r, cl_error *err)
{
    const cl_run_opts *o = r->o;
    if (!o->out_dir) return 0;
    int rc = cl_mkdir_p(o->out_dir, err);
    if (rc) return rc;
    int len = snprintf(r->sum->result, sizeof r->sum->result, "%s/" RESULT_NAME, o->out_dir);
    if (len < 0 || (size_t)len >= sizeof r->sum->result)
        return cl_fail_at(err, CL_EINPUT, o->out_dir, 0, 0,
                          "output directory path too long (at most %zu bytes)",
                          sizeof r->sum->result - sizeof "/" RESULT_NAME);
    if (o->checkpoint && (rc = discard_killed_attempt(o, err)) != 0) return rc;
    if (o->resume && o->checkpoint) return resume_run(r, err);
    char *json = cl_scene_to_json(r->sc);
    rc = cl_result_open(&r->res, r->sum->result, &r->s, json, err);
    free(json);
    return rc;
}

/* Everything due at this step: the series point, the frame, the analysis. */
static int write_due(run *r, int stop, cl_error *err)
{
    const cl_scene *sc = r->sc;
    cl_sim *s = &r->s;
    int rc = 0;
    if (!r->res) return 0;
    if (s->t >= r->next_series * (1.0 - 1e-12) || stop) {
        if ((rc = cl_sim_check_invariants(s, err)) != 0 ||
            (rc = cl_result_series(r->res, s, err)) != 0)
            return rc;
        while (r->next_series <= s->t * (1.0 + 1e-12)) r->next_series += sc->output.series_every;
    }
    if (s->t >= r->next_frame * (1.0 - 1e-12) || stop) {
        if ((rc = cl_result_frame(r->res, s, err)) != 0) return rc;
        while (r->next_frame <= s->t * (1.0 + 1e-12)) r->next_frame += sc->output.frame_every;
    }
    if (sc->analysis.on) {
        double ta = now_s();
        rc = analyse_due(&r->an, r->res, s, r->cov, err);
        r->sum->analysis_s += now_s() - ta;
    }
    return rc;
}

/* At a consistent point (everything due for this step written): the
 * checkpoint when one is due or the run was interrupted, and the heartbeat. */
static int checkpoint_due(run *r, int interrupted, cl_error *err)
{
    const cl_run_opts *o = r->o;
    cl_sim *s = &r->s;
    if (!r->res || !o->checkpoint || (!interrupted && (s->step & 255) != 0)) return 0;
    double t = now_s(), wall = r->wall_before + t - r->t0;
    int due =
        interrupted ||
        (o->ckpt_every_steps > 0 && s->step - r->ckpt_step >= (uint64_t)o->ckpt_every_steps) ||
        (o->ckpt_every_seconds > 0 && t - r->last_ckpt >= o->ckpt_every_seconds);
    int rc = 0;
    if (due && s->step != r->ckpt_step) {
        rc =
            checkpoint_now(r->res, s, &r->an, &r->stall, o, r->next_frame, r->next_series,
                           r->cell_steps, wall, r->wall_before, r->cov, ++r->sum->checkpoints, err);
        if (rc) return rc;
        r->ckpt_step = s->step;
        r->last_ckpt = now_s();
    }
    if (o->on_heartbeat && t - r->last_beat >= o->heartbeat_s) {
        cl_run_progress p;
        progress_of(s, r->cov, wall, r->wall_before, &p);
        if ((rc = o->on_heartbeat(o->ctx, &p, err)) != 0) return rc;
        r->last_beat = t;
    }
    return 0;
}

/* The progress line on stderr, redrawn at most four times a second. */
static void draw_progress(run *r)
{
    const cl_sim *s = &r->s;
    if (!r->o->progress || (s->step & 255) != 0) return;
    double t = now_s();
    if (t - r->last_draw <= 0.25) return;
    double rate = (double)r->cell_steps / (t - r->t0 + r->wall_before);
    /* the ETA from the recent rate: a colony's cost per cell-step can climb
     * as it grows (a large flat colony packs denser), and the rate since the
     * start would promise too little */
    if (t - r->mark_t[1] >= 30.0) {
        r->mark_t[0] = r->mark_t[1];
        r->mark_cs[0] = r->mark_cs[1];
        r->mark_t[1] = t;
        r->mark_cs[1] = r->cell_steps;
    }
    double recent = t - r->mark_t[0] >= 10.0
                        ? (double)(r->cell_steps - r->mark_cs[0]) / (t - r->mark_t[0])
                        : rate;
    double eta = eta_s(r->sc, s, r->cov, r->cov0, recent);
    char etab[32];
    if (isfinite(eta)) snprintf(etab, sizeof etab, "%.0f s", eta);
    else snprintf(etab, sizeof etab, "?");
    fprintf(stderr,
            "\r  t=%.3f h  cells=%zu  coverage=%.3f  steps/s=%.0f  cell-steps/s=%.3g  ETA %s   ",
            s->t, s->c.n, r->cov, (double)s->step / (t - r->t0 + r->wall_before), rate, etab);
    fflush(stderr);
    r->last_draw = t;
}

/* A run that can no longer reach its stop (stall.h) fails, with a
 * checkpoint of where it stood (for inspection). */
static int stall_due(run *r, cl_error *err)
{
    int rc = cl_stall_check(&r->stall, &r->s, r->cov, err);
    if (rc != CL_ESTALL) return rc;
    cl_error ckpt_err;
    cl_error_clear(&ckpt_err);
    if (checkpoint_due(r, 1, &ckpt_err) != 0) {
        char why[1200], msg[sizeof err->msg];
        cl_error_format(&ckpt_err, why, sizeof why);
        snprintf(msg, sizeof msg, "%s (and its checkpoint failed: %s)", err->msg, why);
        memcpy(err->msg, msg, sizeof msg);
    }
    return rc;
}

/* Steps until the stop condition, writing what is due on the way. */
static int step_to_stop(run *r, cl_error *err)
{
    const cl_run_opts *o = r->o;
    cl_sim *s = &r->s;
    r->t0 = r->last_draw = r->last_ckpt = r->last_beat = now_s();
    r->mark_t[0] = r->mark_t[1] = r->t0;
    r->mark_cs[0] = r->mark_cs[1] = r->cell_steps;
    r->cov0 = r->cov = cl_sim_coverage(s);
    r->ckpt_step = s->step;
    if (r->stall.cells == 0)
        cl_stall_mark_now(&r->stall, s, r->cov); /* new, or an older checkpoint */
    for (;;) {
        int stop = reached_stop(r->sc, s, r->cov), rc;
        if ((rc = write_due(r, stop, err)) != 0) return rc;
        if (stop) return 0;
        if ((rc = stall_due(r, err)) != 0) return rc;
        int interrupted = o->stop && *o->stop;
        if ((rc = checkpoint_due(r, interrupted, err)) != 0) return rc;
        if (interrupted)
            return cl_fail(err, CL_EINTR, "interrupted at step %llu (t = %g h)",
                           (unsigned long long)s->step, s->t);
        r->cell_steps += s->c.n;
        if ((rc = cl_sim_step(s, err)) != 0) return rc;
        r->cov = cl_sim_coverage(s);
        draw_progress(r);
    }
}

/* The summary of the finished run; then the guards, the derived figures
 * and the digest into the result file, which is closed and published. */
static int finish_run(run *r, cl_error *err)
{
    cl_run_summary *sum = r->sum;
    const cl_sim *s = &r->s;
    unsigned char dg[32];
    if (cl_sim_digest(s, dg)) return cl_fail(err, CL_ENOMEM, "out of memory for the state digest");
    cl_sha256_hex(dg, sum->digest);
    sum->attempt_s = now_s() - r->t0;
    sum->wall_s = r->wall_before + sum->attempt_s;
    sum->t = s->t;
    sum->coverage = r->cov;
    sum->steps = s->step;
    sum->cell_steps = r->cell_steps;
    sum->cells = s->c.n;
    sum->removed = s->removed;
    sum->rebuilds = s->nl.builds;
    sum->refreshes = s->nl.refreshes;
    sum->pairs = s->nl.npairs - s->nl.ndead;
    sum->skin = s->nl.skin;
    sum->frames = (int)r->an.n;
    sum->guard = s->guard;
    sum->peak_memory_mib = cl_peak_memory_mib();
    if (!r->res) return 0;
    int rc = write_guards(r->res, s, err);
    if (!rc && r->sc->analysis.on) rc = write_derived(&r->an, r->res, r->sc, sum, err);
    if (rc) return rc;
    rc = cl_result_close(r->res, s, sum->digest, sum->wall_s, err);
    r->res = NULL;
    return rc;
}

int cl_run_scene(const cl_scene *sc, const cl_run_opts *o, cl_run_summary *sum, cl_error *err)
{
    run r = {.sc = sc, .o = o, .sum = sum};
    memset(sum, 0, sizeof *sum);
    sum->peak_memory_mib = NAN;
    cl_peak_memory_reset(); /* a worker runs job after job: each its own peak */
    int rc = cl_scene_compile(&r.s, sc, err);
    if (rc) return rc;
    rc = open_output(&r, err);
    if (!rc && sc->stop.time > 0) r.s.t_end = sc->stop.time;
    if (!rc) rc = step_to_stop(&r, err);
    if (!rc && o->progress) fprintf(stderr, "\r%*s\r", 100, "");
    if (!rc) rc = finish_run(&r, err);
    if (r.res) cl_result_abort(r.res);
    free(r.an.frames);
    cl_sim_free(&r.s);
    return rc;
}
