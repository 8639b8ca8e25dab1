/* Checkpoints: every per-cell array an exact resume needs (ids, parents,
 * positions, axes, lengths, growth rates, birth times, velocities, angular
 * velocities and their running averages) and every counter comes back from
 * a checkpoint exactly; a run interrupted and resumed from its checkpoint
 * ends in the same state, with the same analysed frames, as one that ran
 * through. */
#include "helpers.h"
#include "results/result_h5.h"
#include "results/result_read.h"
#include "runner/run_scene.h"
#include <glob.h>
#include <hdf5.h>
#include <stdint.h>
#include <string.h>
#include <unistd.h>

static char dir[64];

static char *in_dir(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", dir, name);
    return buf;
}

/* A value no other field or cell shares: field k, cell i, component d. */
static double mark(int k, size_t i, int d) { return 1000.0 * (k + 1) + i + 0.125 * d + 1.0 / 3.0; }

static void fill_cells(cl_cells *c)
{
    for (int k = 0; k < CL_NCELL_FIELDS; k++) {
        int comp = cl_cell_fields[k].comp;
        for (size_t i = 0; i < c->n; i++)
            for (int d = 0; d < comp; d++) {
                size_t j = (size_t)comp * i + (size_t)d;
                if (cl_cell_fields[k].is_u64)
                    ((uint64_t *)cl_cells_array(c, k))[j] = (uint64_t)mark(k, i, d) * 7u;
                else ((double *)cl_cells_array(c, k))[j] = mark(k, i, d);
            }
    }
}

static int same_u64(const uint64_t *a, const uint64_t *b, size_t n)
{
    return n == 0 || memcmp(a, b, n * sizeof *a) == 0;
}
static int same_f64(const double *a, const double *b, size_t n)
{
    return n == 0 || memcmp(a, b, n * sizeof *a) == 0;
}

/* The arrays a resume needs, named one by one: dropping any of them from
 * the checkpoint fails here. */
static void check_cells(const cl_cells *got, const cl_cells *want)
{
    size_t n = want->n;
    CHECK(got->n == n, "cells: %zu vs %zu", got->n, n);
    if (got->n != n) return;
    CHECK(same_u64(got->id, want->id, n), "id");
    CHECK(same_u64(got->parent, want->parent, n), "parent");
    CHECK(same_f64(got->x, want->x, 3 * n), "x");
    CHECK(same_f64(got->u, want->u, 3 * n), "u");
    CHECK(same_f64(got->l, want->l, n), "l");
    CHECK(same_f64(got->g, want->g, n), "g");
    CHECK(same_f64(got->birth, want->birth, n), "birth");
    CHECK(same_f64(got->v, want->v, 3 * n), "v");
    CHECK(same_f64(got->w, want->w, 3 * n), "w");
    CHECK(same_f64(got->va, want->va, 3 * n), "va");
    CHECK(same_f64(got->wa, want->wa, 3 * n), "wa");
    /* and whatever else cell_fields.def marks for checkpoints */
    for (int k = 0; k < CL_NCELL_FIELDS; k++) {
        if (!(cl_cell_fields[k].flags & CL_CELL_CKPT)) continue;
        size_t bytes = n * (size_t)cl_cell_fields[k].comp * cl_cell_fields[k].size;
        CHECK(n == 0 || memcmp(cl_cells_array(got, k), cl_cells_array(want, k), bytes) == 0,
              "field %s", cl_cell_fields[k].name);
    }
}

static void sample_state(cl_ckpt_state *st, const cl_sim *s, double *fbuf)
{
    memset(st, 0, sizeof *st);
    st->step = 123457;
    st->next_id = 9001;
    st->removed = 17;
    st->divisions = 77;
    st->cell_steps = (uint64_t)1 << 40;
    st->t = 2.0 / 3.0;
    st->wall_s = 12.5;
    st->dt = 1.0 / 7.0;
    st->draw = 0xfedcba9876543210u;
    st->guard = (cl_guard_record){.stability = 0.25,
                                  .stability_step = 11,
                                  .stability_bound = 0.5,
                                  .overlap = 0.01,
                                  .overlap_step = 12,
                                  .radius_error = 1e-9,
                                  .axis_error = 2e-9,
                                  .dt_lo = 1e-5,
                                  .dt_hi = 2e-5,
                                  .rejected = 3,
                                  .floored = 4,
                                  .iterations = 5};
    st->skin_level = 3;
    st->cells = s->c;
    st->next_cov = 2;
    st->next_every = 1.5;
    st->next_frame = 2.5;
    st->next_series = 0.75;
    st->nframes = 2;
    double *f[6];
    for (int k = 0; k < 6; k++) {
        f[k] = fbuf + 2 * k;
        f[k][0] = 0.5 + k;
        f[k][1] = -1.25 - k;
    }
    st->f_time = f[0];
    st->f_coverage = f[1];
    st->f_rho_bulk = f[2];
    st->f_n = f[3];
    st->f_target = f[4];
    st->f_rho_rate_flux = f[5];
    snprintf(st->key, sizeof st->key, "%s",
             "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef");
}

static void check_state(const cl_ckpt_state *got, const cl_ckpt_state *want)
{
    CHECK(got->step == want->step && got->next_id == want->next_id &&
              got->removed == want->removed && got->divisions == want->divisions &&
              got->cell_steps == want->cell_steps,
          "counters");
    CHECK(got->t == want->t && got->wall_s == want->wall_s && got->dt == want->dt &&
              got->draw == want->draw,
          "time, wall time, dt, draw");
    CHECK(memcmp(&got->guard, &want->guard, sizeof got->guard) == 0, "guard record");
    CHECK(got->skin_level == want->skin_level, "skin level: %d", got->skin_level);
    CHECK(got->next_cov == want->next_cov && got->next_every == want->next_every &&
              got->next_frame == want->next_frame && got->next_series == want->next_series,
          "next due");
    CHECK(got->nframes == want->nframes, "frames: %zu", got->nframes);
    if (got->nframes == want->nframes) {
        size_t m = want->nframes;
        CHECK(same_f64(got->f_time, want->f_time, m) &&
                  same_f64(got->f_coverage, want->f_coverage, m) &&
                  same_f64(got->f_rho_bulk, want->f_rho_bulk, m) &&
                  same_f64(got->f_n, want->f_n, m),
              "frame scalars");
        CHECK(got->f_target && got->f_rho_rate_flux && same_f64(got->f_target, want->f_target, m) &&
                  same_f64(got->f_rho_rate_flux, want->f_rho_rate_flux, m),
              "frame targets, flux rates");
    }
    CHECK(strcmp(got->key, want->key) == 0, "key: %s", got->key);
    check_cells(&got->cells, &want->cells);
}

/* Sets the checkpoint's cell count to n. */
static void set_count(const char *ckpt_path, unsigned long long n)
{
    hid_t f = H5Fopen(ckpt_path, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t sp = H5Screate(H5S_SCALAR), a = -1;
    if (f >= 0 && H5Adelete_by_name(f, "/checkpoint", "n", H5P_DEFAULT) >= 0)
        a = H5Acreate_by_name(f, "/checkpoint", "n", H5T_NATIVE_ULLONG, sp, H5P_DEFAULT,
                              H5P_DEFAULT, H5P_DEFAULT);
    CHECK(a >= 0 && H5Awrite(a, H5T_NATIVE_ULLONG, &n) >= 0, "set the cell count to %llu", n);
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    if (f >= 0) H5Fclose(f);
}

/* A checkpoint whose cell count disagrees with its datasets, or without one
 * of the per-cell datasets, is refused, naming the dataset, and leaves no
 * working file behind. */
static void refused(const char *ckpt_path, const char *res_path, const char *name)
{
    cl_result *r = NULL;
    cl_ckpt_state got;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_result_resume(&r, res_path, ckpt_path, &got, &err);
    char quoted[32];
    snprintf(quoted, sizeof quoted, "'%s'", name);
    CHECK(rc == CL_EIO && r == NULL && strstr(err.msg, quoted) && strstr(err.file, "checkpoint.h5"),
          "refused: rc %d, %s: %s", rc, err.file, err.msg);
    CHECK(got.cells.n == 0 && got.cells.id == NULL && got.f_time == NULL,
          "nothing half-read is kept");
    char pattern[200];
    snprintf(pattern, sizeof pattern, "%s.tmp.*", res_path);
    glob_t g;
    int left = glob(pattern, 0, NULL, &g) == 0 ? (int)g.gl_pathc : 0;
    if (left || g.gl_pathv) globfree(&g);
    CHECK(left == 0 && access(res_path, F_OK) != 0, "no working file left (%d)", left);
    if (rc == 0) {
        cl_ckpt_state_free(&got);
        cl_result_abort(r);
    }
}

/* A checkpoint written before the list's skin was kept resumes at the
 * scene's skin (level 0). */
static void without_skin_level(const char *ckpt_path, const char *res_path)
{
    hid_t f = H5Fopen(ckpt_path, H5F_ACC_RDWR, H5P_DEFAULT);
    CHECK(f >= 0 && H5Adelete_by_name(f, "/checkpoint", "list_skin_level", H5P_DEFAULT) >= 0,
          "drop list_skin_level from the checkpoint");
    if (f >= 0) H5Fclose(f);
    cl_result *r = NULL;
    cl_ckpt_state got;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_result_resume(&r, res_path, ckpt_path, &got, &err);
    CHECK(rc == 0 && got.skin_level == 0, "older checkpoint: rc %d (%s), skin level %d", rc,
          err.msg, rc == 0 ? got.skin_level : -1);
    if (rc == 0) {
        cl_ckpt_state_free(&got);
        cl_result_abort(r);
    }
}

static void damaged(const char *ckpt_path, const char *res_path, size_t ncells)
{
    set_count(ckpt_path, 1ull << 50); /* no allocation of that size is tried */
    refused(ckpt_path, res_path, "id");
    set_count(ckpt_path, ncells + 1);
    refused(ckpt_path, res_path, "id");
    set_count(ckpt_path, ncells);
    hid_t f = H5Fopen(ckpt_path, H5F_ACC_RDWR, H5P_DEFAULT);
    CHECK(f >= 0 && H5Ldelete(f, "/checkpoint/wa", H5P_DEFAULT) >= 0,
          "drop wa from the checkpoint");
    if (f >= 0) H5Fclose(f);
    refused(ckpt_path, res_path, "wa");
}

static const char *ROUND_TRIP_SCENE =
    "surface: {kind: plane}\neffects: {growth: {}, division: {length: 6 um}}\nstop: {steps: 1}\n"
    "initial: {kind: single}\noutput: {stress: true}\nseed: 5\n";

/* Checkpoint written and read back through the result writer. */
static void round_trip(size_t ncells)
{
    cl_sim s;
    cl_scene sc;
    if (make_sim(&s, &sc, ROUND_TRIP_SCENE) != 0) {
        CHECK(0, "scene");
        return;
    }
    const double x[3] = {0, 0, 0}, u[3] = {1, 0, 0};
    while (s.c.n < ncells) cl_cells_push(&s.c, 100 + s.c.n, 0, x, u, 2.0, 1.0, 0.0);
    s.c.n = ncells;
    fill_cells(&s.c);
    cl_error err;
    cl_error_clear(&err);
    CHECK(cl_sim_ready(&s, &err) == 0, "ready: %s", err.msg);
    char res_path[128], ckpt_path[128], res2_path[128], sha[65];
    cl_result *res = NULL, *res2 = NULL;
    int rc = cl_result_open(&res, in_dir(res_path, sizeof res_path, "result.h5"), &s, "{}", &err);
    CHECK(rc == 0, "open result: %s", err.msg);
    double fbuf[12];
    cl_ckpt_state st, got;
    sample_state(&st, &s, fbuf);
    if (!rc) rc = cl_result_frame(res, &s, &err);
    if (!rc)
        rc = cl_result_checkpoint(res, &st, in_dir(ckpt_path, sizeof ckpt_path, "checkpoint.h5"), 0,
                                  sha, &err);
    CHECK(rc == 0 && strlen(sha) == 64, "checkpoint written: %s", err.msg);
    if (!rc)
        rc = cl_result_resume(&res2, in_dir(res2_path, sizeof res2_path, "resumed.h5"), ckpt_path,
                              &got, &err);
    CHECK(rc == 0, "checkpoint read: %s", err.msg);
    if (!rc) {
        check_state(&got, &st);
        for (int k = 0; k < CL_NCELL_FIELDS; k++)
            if (!(cl_cell_fields[k].flags & CL_CELL_CKPT) && ncells > 0)
                CHECK(((const unsigned char *)cl_cells_array(&got.cells, k))[0] == 0,
                      "%s (not kept) reads as zero", cl_cell_fields[k].name);
        cl_ckpt_state_free(&got);
        cl_result_abort(res2);
    }
    if (!rc) without_skin_level(ckpt_path, res2_path);
    if (!rc && ncells > 0) damaged(ckpt_path, res2_path, ncells);
    if (res) cl_result_abort(res);
    unlink(ckpt_path);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

/* ---- exact resume through the runner ---- */

static const char *RESUME_SCENE =
    "surface: {kind: sphere, radius: 6 um}\ncells: {diameter: 1 um, drag: 200 Pa*h}\n"
    "effects: {growth: {rate: 3 um/h, spread: 0.5}, division: {length: 3 um},"
    " contact: {stiffness: 4 MPa}, noise: {form: per_step, amplitude: 1000 pN}}\n"
    "integrator: {method: euler, dt: 0.72 s}\ninitial: {kind: single}\nstop: {steps: 7500}\n"
    "output: {frame_every: 0.1 h, series_every: 0.02 h}\n"
    "analysis: {coverages: [], every: 0.25 h,"
    " velocity_window: 0.02 h, observables: [order, velocity, strain]}\nseed: 3\n";

static volatile sig_atomic_t stop_flag;
static uint64_t stop_at;

static int stop_later(void *ctx, const cl_run_progress *p, cl_error *err)
{
    (void)ctx;
    (void)err;
    if (p->step >= stop_at) stop_flag = 1;
    return 0;
}

static int run_once(const cl_scene *sc, const char *out, int resume, cl_run_summary *sum,
                    cl_error *err)
{
    char ckpt[128];
    snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", out);
    cl_run_opts o = {.out_dir = out,
                     .checkpoint = ckpt,
                     .ckpt_every_steps = 1 << 30,
                     .resume = resume,
                     .stop = &stop_flag,
                     .heartbeat_s = 0,
                     .on_heartbeat = stop_later};
    return cl_run_scene(sc, &o, sum, err);
}

static void check_same_slices(const char *a, const char *b, int frames)
{
    for (int f = 0; f < frames; f++) {
        char group[64];
        snprintf(group, sizeof group, "/analysis/frames/%03d/slices", f);
        cl_rtable ta, tb;
        cl_error err;
        cl_error_clear(&err);
        if (cl_rtable_read(a, group, &ta, &err) != 0) {
            CHECK(0, "%s %s: %s", a, group, err.msg);
            continue;
        }
        if (cl_rtable_read(b, group, &tb, &err) != 0) {
            CHECK(0, "%s %s: %s", b, group, err.msg);
            cl_rtable_free(&ta);
            continue;
        }
        int same = ta.nrows == tb.nrows && ta.ncols == tb.ncols;
        for (int c = 0; same && c < ta.ncols; c++)
            same = memcmp(ta.col[c], tb.col[c], ta.nrows * sizeof(double)) == 0;
        CHECK(same, "frame %d's slices equal after the resume", f);
        cl_rtable_free(&ta);
        cl_rtable_free(&tb);
    }
}

static void exact_resume(void)
{
    cl_scene sc;
    if (load_scene(&sc, RESUME_SCENE) != 0) {
        CHECK(0, "scene");
        return;
    }
    char through[128], resumed[128], fa[160], fb[160];
    in_dir(through, sizeof through, "through");
    in_dir(resumed, sizeof resumed, "resumed");
    cl_run_summary ref, part, rest;
    cl_error err;
    cl_error_clear(&err);
    stop_at = UINT64_MAX;
    stop_flag = 0;
    int rc = run_once(&sc, through, 0, &ref, &err);
    CHECK(rc == 0, "uninterrupted run: %s", err.msg);
    CHECK(ref.cells >= 4 && ref.frames >= 4,
          "the colony grows (%zu cells) and is analysed (%d frames)", ref.cells, ref.frames);
    stop_at = 3000;
    stop_flag = 0;
    rc = run_once(&sc, resumed, 0, &part, &err);
    CHECK(rc == CL_EINTR && part.checkpoints == 1,
          "interrupted with a checkpoint (rc %d, %d checkpoints)", rc, part.checkpoints);
    stop_at = UINT64_MAX;
    stop_flag = 0;
    cl_error_clear(&err);
    rc = run_once(&sc, resumed, 1, &rest, &err);
    CHECK(rc == 0, "resumed run: %s", err.msg);
    CHECK(rest.resumed_at_step_valid && rest.resumed_at_step >= 3000 && rest.resumed_at_step < 7500,
          "resumed at step %llu", (unsigned long long)rest.resumed_at_step);
    CHECK(strcmp(rest.digest, ref.digest) == 0, "digest after the resume %s vs %s", rest.digest,
          ref.digest);
    CHECK(rest.frames == ref.frames && rest.k_g == ref.k_g, "frames %d vs %d, k_g %.17g vs %.17g",
          rest.frames, ref.frames, rest.k_g, ref.k_g);
    snprintf(fa, sizeof fa, "%s/result.h5", through);
    snprintf(fb, sizeof fb, "%s/result.h5", resumed);
    check_same_slices(fa, fb, ref.frames);
    unlink(fa);
    unlink(fb);
    snprintf(fb, sizeof fb, "%s/checkpoint.h5", resumed);
    unlink(fb);
    snprintf(fb, sizeof fb, "%s/checkpoint.h5.prev", resumed);
    unlink(fb);
    rmdir(through);
    rmdir(resumed);
    cl_scene_free(&sc);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/colony-ckpt-XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    round_trip(37);
    round_trip(1);
    round_trip(0);
    exact_resume();
    rmdir(dir);
    return T_DONE();
}
