/* collect_checks.c: an outcome's slice rows against its job's scene, a done
 * outcome's result file against its digest (collect_checks.h). */
#include "collect_checks.h"
#include "../analysis/frame.h"
#include "../input/scene_yaml.h"
#include "../results/result_read.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The slices table's value columns of a frame of geometry g with observables obs: the
   analysis' own table (cl_frame_tables) of a frame holding the arrays that frame.c fills
   for them, empty, past its coordinate, area and n. */
static int slice_columns(int g, unsigned obs, const char **names, int max)
{
    static const double none[1];
    cl_frame f;
    memset(&f, 0, sizeof f);
    f.geometry = g;
    f.obs = obs;
    f.coord = f.area = f.count = f.rho_local = (double *)none;
    for (int q = 0; q < CL_NQ; q++) {
        if (!cl_obs_has(obs, q)) continue;
        f.q[q] = f.mean[q] = (double *)none;
        if (cl_q_area_weighted(q)) f.mean_aw[q] = (double *)none;
    }
    if (g == CL_GEOM_SPHERE) f.rho_rate_cap = (double *)none;
    if (obs & CL_OBS_DEFECTS) f.defects_plus = f.defects_minus = f.defects_charge = (double *)none;
    cl_table cells, slices;
    cl_frame_tables(&f, &cells, &slices);
    int n = 0;
    for (int c = 3; c < slices.ncols && n < max; c++) names[n++] = slices.col[c].name;
    return n;
}

void cl_outcome_expect_of(const cl_scene *sc, cl_outcome_expect *out)
{
    memset(out, 0, sizeof *out);
    cl_outcome_scene *s = &out->s;
    s->observables = out->observables;
    s->coverages = out->coverages;
    if (!sc->analysis.on) return;
    s->analysed = 1;
    int g = cl_scene_geometry(sc);
    s->nobservables =
        slice_columns(g, sc->analysis.observables, out->observables, CL_TABLE_MAX_COLS);
    s->slices = g == CL_GEOM_UNCONFINED ? CL_FREE_COLONY_MAX_SLICES : sc->analysis.slices;
    s->ncoverages = sc->analysis.ncoverages;
    for (int k = 0; k < s->ncoverages; k++) out->coverages[k] = sc->analysis.coverages[k];
    s->every = sc->analysis.every;
    if (s->every > 0) {
        /* the cadence's frames: at 0, every, 2 every, ... up to stop.time, one a step at most */
        s->until = sc->stop.time;
        s->time_frames = INFINITY;
        if (sc->stop.time > 0)
            s->time_frames =
                floor(sc->stop.time / s->every * (1.0 + CL_OUTCOME_TARGET_TOLERANCE)) + 1;
        if (sc->stop.steps > 0) s->time_frames = fmin(s->time_frames, (double)sc->stop.steps + 1);
    }
}

int cl_collect_rows(const char *scene_json, const cl_outcome *o, const char *file, cl_error *err)
{
    cl_ydoc doc;
    cl_scene sc;
    cl_error e;
    cl_error_clear(&e);
    int rc = cl_ydoc_load_string(&doc, scene_json, "jobs.scene", &e);
    if (!rc) {
        rc = cl_scene_decode(&sc, &doc, &e);
        cl_ydoc_free(&doc);
    }
    if (rc) {
        if (rc == CL_ENOMEM) return cl_fail(err, CL_ENOMEM, "out of memory checking %s", file);
        char why[1000];
        cl_error_format(&e, why, sizeof why);
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "refused: its slice rows cannot be checked, the job's scene does not "
                          "decode: %s",
                          why);
    }
    cl_outcome_expect an;
    cl_outcome_expect_of(&sc, &an);
    rc = cl_outcome_check_scene(o, &an.s, file, err);
    cl_scene_free(&sc);
    return rc;
}

int cl_collect_result(const char *path, const char *digest, cl_error *err)
{
    cl_rtable t;
    cl_error e;
    cl_error_clear(&e);
    int rc = cl_rtable_read(path, "/colony", &t, &e);
    if (rc) {
        if (rc == CL_ENOMEM) return cl_fail(err, CL_ENOMEM, "out of memory checking %s", path);
        char why[1000];
        cl_error_format(&e, why, sizeof why);
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "the outcome says done, but the job's result file cannot be read: %s",
                          why);
    }
    const char *has = cl_rtable_sattr(&t, "digest");
    if (!has || strcmp(has, digest) != 0)
        rc = cl_fail_at(err, CL_EINPUT, path, 0, 0,
                        "the outcome says done with digest %.16s, but the job's result file holds "
                        "%s%.16s",
                        digest, has ? "digest " : "no digest", has ? has : "");
    cl_rtable_free(&t);
    return rc;
}

const cl_collect_checks cl_collect_all_checks = {cl_collect_rows, cl_collect_result};
