/* frame_defects.c: a particle frame's defects (frame_defects.h), read back
 * through the results layer's table reader. Analysed frames and particle
 * frames are matched by step, the exact key of a state; two analysed frames
 * of one step (two coverage targets crossed in one step) hold the same state,
 * and the first is taken. */
#include "frame_defects.h"
#include "../results/result_layout.h"
#include "../results/result_read.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* whether the comma-separated list names word */
static int names(const char *list, const char *word)
{
    size_t n = strlen(word);
    for (const char *p = list; p && *p;) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len == n && !strncmp(p, word, n)) return 1;
        p = end ? end + 1 : NULL;
    }
    return 0;
}

/* whether the result's analysis named the defects observable (*yes), and its analysed frames */
static int has_defects(const char *file, int *yes, int *count, cl_error *err)
{
    *yes = 0;
    int rc = cl_result_frame_count(file, count, err);
    if (rc || *count <= 0) return rc;
    cl_rtable a;
    if ((rc = cl_rtable_read(file, CL_RESULT_ANALYSIS, &a, err))) return rc;
    const char *obs = cl_rtable_sattr(&a, "observables");
    *yes = obs && names(obs, "defects");
    cl_rtable_free(&a);
    return 0;
}

int cl_defect_index_open(const char *file, cl_defect_index *ix, cl_error *err)
{
    memset(ix, 0, sizeof *ix);
    int yes = 0, count = 0;
    int rc = has_defects(file, &yes, &count, err);
    if (rc || !yes) return rc;
    ix->step = malloc((size_t)count * sizeof *ix->step);
    if (!ix->step) return cl_fail(err, CL_ENOMEM, "out of memory");
    for (int k = 0; k < count && !rc; k++) {
        char path[64];
        cl_rtable t;
        cl_result_frame_table(path, sizeof path, k, "slices");
        if ((rc = cl_rtable_read(file, path, &t, err))) break;
        double step = cl_rtable_attr(&t, "step");
        cl_rtable_free(&t);
        if (!isfinite(step) || step < 0)
            rc = cl_fail_at(err, CL_EINPUT, file, 0, 0,
                            "analysed frame %d has no step (its slices table lacks the attribute)",
                            k);
        else ix->step[ix->n++] = (long long)step;
    }
    if (rc) cl_defect_index_free(ix);
    return rc;
}

void cl_defect_index_free(cl_defect_index *ix)
{
    free(ix->step);
    memset(ix, 0, sizeof *ix);
}

int cl_defect_index_find(const cl_defect_index *ix, long long step)
{
    for (size_t a = 0; a < ix->n; a++)
        if (ix->step[a] == step) return (int)a;
    return -1;
}

void cl_frame_defects_free(cl_frame_defects *d)
{
    free(d->x);
    free(d->q);
    free(d->S);
    free(d->psi);
    free(d->p);
    free(d->kind);
    free(d->members);
    memset(d, 0, sizeof *d);
}

static int copy_rows(cl_frame_defects *d, const double *const c[11])
{
    size_t n = d->n, m = n ? n : 1;
    d->x = malloc(3 * m * sizeof *d->x);
    d->p = malloc(3 * m * sizeof *d->p);
    d->q = malloc(m * sizeof *d->q);
    d->S = malloc(m * sizeof *d->S);
    d->psi = malloc(m * sizeof *d->psi);
    d->kind = malloc(m * sizeof *d->kind);
    d->members = malloc(m * sizeof *d->members);
    if (!d->x || !d->p || !d->q || !d->S || !d->psi || !d->kind || !d->members) return -1;
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) {
            d->x[3 * i + (size_t)k] = c[k][i];
            d->p[3 * i + (size_t)k] = c[6 + k][i];
        }
        d->q[i] = c[3][i];
        d->S[i] = c[4][i];
        d->psi[i] = c[5][i];
        d->kind[i] = isfinite(c[9][i]) ? (int64_t)c[9][i] : 0;
        d->members[i] = isfinite(c[10][i]) ? (int64_t)c[10][i] : 0;
    }
    return 0;
}

int cl_frame_defects_read(const char *file, int a, cl_frame_defects *d, cl_error *err)
{
    static const char *const cols[11] = {"x",  "y",  "z",  "q",    "S",      "psi",
                                         "px", "py", "pz", "kind", "members"};
    memset(d, 0, sizeof *d);
    char path[64];
    cl_rtable t;
    cl_result_frame_table(path, sizeof path, a, "defects");
    int rc = cl_rtable_read(file, path, &t, err);
    if (rc) return rc;
    const double *c[11];
    for (int k = 0; k < 11 && !rc; k++)
        if (!(c[k] = cl_rtable_col(&t, cols[k])))
            rc = cl_fail_at(err, CL_EINPUT, file, 0, 0, "%s has no column %s", path, cols[k]);
    d->n = t.nrows;
    d->frame = a;
    if (!rc && copy_rows(d, c)) rc = cl_fail(err, CL_ENOMEM, "out of memory");
    cl_rtable_free(&t);
    if (rc) cl_frame_defects_free(d);
    return rc;
}

int cl_frame_defects_of(const cl_frames *f, const cl_defect_index *ix, size_t k,
                        cl_frame_defects *d, int *found, cl_error *err)
{
    memset(d, 0, sizeof *d);
    int a = k < f->nframes ? cl_defect_index_find(ix, f->step[k]) : -1;
    *found = a >= 0;
    return a >= 0 ? cl_frame_defects_read(f->path, a, d, err) : 0;
}
