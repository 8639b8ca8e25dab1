/* colony inspect: what a result file holds, read through results/result_read.h:
 * its analysed frames and derived values, one frame's slice table, or a column
 * of it, as text or CSV. Reads only; never writes the file. */
#include "commands.h"
#include "../analysis/frame.h"
#include "../base/json_text.h"
#include "../results/result_layout.h"
#include "../results/result_read.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { FMT_TABLE, FMT_CSV, FMT_JSON } fmt;

static const char INSPECT_ABOUT[] =
    "Without --frame: lists the analysed frames in the file (with each frame's top-half packing\n"
    "fraction rho_bulk and, on a sphere, the top half's rho_dot/rho from the velocities, "
    "rho_rate_flux)\n"
    "and the run's derived quantities: k_g, and rho_dot/rho three ways (docs/model.md):\n"
    "  rho_rate_bulk   slope of ln rho_bulk over the frames at coverage >= "
    "analysis.bulk_min_coverage\n"
    "                  (the bulk's compression; also printed as rho_rate)\n"
    "  rho_rate_paper  slope of ln rho_bulk over the frames at target coverages 0.2 to 1.0 (the "
    "paper's method)\n"
    "  rho_rate_flux   the top half's area budget from the velocity field, averaged over the bulk "
    "frames\n"
    "each with its gamma = (rho_dot/2rho)/k_g (gamma: the bulk one), and the density strain.\n"
    "With --frame: the per-slice table of the frame taken at that coverage (the nearest), one row\n"
    "per slice, columns\n"
    "  slice, theta, n, S, theta_dot, rho_local, pressure, G_tt, G_pp, A_tt, A_pp   (sphere)\n"
    "(per-cell means), then S_aw, theta_dot_aw, G_tt_aw, ... (area-weighted means) and, on a "
    "sphere,\n"
    "rho_rate_cap (the area budget of the cap above the slice's lower edge), with r or x in place\n"
    "of theta and that scene's basis on flat scenes, then the derived quantities.\n"
    "With --defects (a scene whose analysis.observables names defects): each frame's merged\n"
    "topological defects, or the one frame --frame or --index picks: position x, y, z (um),\n"
    "charge q, local order S, the comet direction psi of a +1/2 (rad, from e1 toward e2) and the\n"
    "kind of a +1 (aster, vortex, spiral), after the frame's checks: the total charge (+2 on a\n"
    "covered sphere), ok, the largest deviation of a charge from a multiple of 1/2, the mesh's\n"
    "nodes defined, complete, the local defects and the pairs annihilated.\n";

static void print_derived(const cl_rtable *a, fmt f)
{
    static const char *const keys[] = {"k_g",
                                       "rho_rate",
                                       "gamma",
                                       "density_strain",
                                       "k_g_paper",
                                       "k_g_euler_lotka",
                                       "rho_frames",
                                       "rho_rate_bulk",
                                       "rho_rate_paper",
                                       "rho_frames_paper",
                                       "gamma_paper",
                                       "rho_rate_flux",
                                       "rho_frames_flux",
                                       "gamma_flux"};
    if (f == FMT_JSON) {
        printf("\"derived\": {\"geometry\": \"%s\"",
               cl_rtable_sattr(a, "geometry") ? cl_rtable_sattr(a, "geometry") : "");
        for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) {
            double v = cl_rtable_attr(a, keys[k]);
            if (isfinite(v)) printf(", \"%s\": %.10g", keys[k], v);
            else
                printf(", \"%s\": null",
                       keys[k]); /* not measured here (flux: off a sphere), or an older file */
        }
        printf("}");
        return;
    }
    if (f == FMT_CSV) {
        printf("\n# derived: geometry=%s",
               cl_rtable_sattr(a, "geometry") ? cl_rtable_sattr(a, "geometry") : "");
        for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) {
            double v = cl_rtable_attr(a, keys[k]);
            if (isfinite(v)) printf(" %s=%.6g", keys[k], v); /* the flux rate only on a sphere */
        }
        printf("\n");
        return;
    }
    printf("\nderived (%s): k_g = %.4f /h (from ln N(t); paper formula %.4f, Euler-Lotka %.4f), "
           "rho_dot/rho = %.4f /h (%g frames), "
           "gamma = %.4f, D = %.4f /h\n",
           cl_rtable_sattr(a, "geometry") ? cl_rtable_sattr(a, "geometry") : "?",
           cl_rtable_attr(a, "k_g"), cl_rtable_attr(a, "k_g_paper"),
           cl_rtable_attr(a, "k_g_euler_lotka"), cl_rtable_attr(a, "rho_rate"),
           cl_rtable_attr(a, "rho_frames"), cl_rtable_attr(a, "gamma"),
           cl_rtable_attr(a, "density_strain"));
    printf("rho_dot/rho three ways (docs/model.md): bulk = %.4f /h (%g frames), paper = %.4f /h "
           "(%g frames, gamma %.4f)",
           cl_rtable_attr(a, "rho_rate_bulk"), cl_rtable_attr(a, "rho_frames"),
           cl_rtable_attr(a, "rho_rate_paper"), cl_rtable_attr(a, "rho_frames_paper"),
           cl_rtable_attr(a, "gamma_paper"));
    if (isfinite(cl_rtable_attr(a, "rho_rate_flux")))
        printf(", flux = %.4f /h (%g frames, gamma %.4f)", cl_rtable_attr(a, "rho_rate_flux"),
               cl_rtable_attr(a, "rho_frames_flux"), cl_rtable_attr(a, "gamma_flux"));
    printf("\n");
}

static int list_frames(const char *file, int count, const cl_rtable *a, fmt f)
{
    cl_error err;
    if (f == FMT_CSV) printf("index,target,step,time,coverage,cells,rho_bulk,rho_rate_flux\n");
    else if (f == FMT_JSON) printf("{\"frames\": [");
    else
        printf("%5s %10s %10s %10s %9s %7s %9s %13s\n", "index", "target", "step", "time_h",
               "coverage", "cells", "rho_bulk", "rho_rate_flux");
    for (int k = 0; k < count; k++) {
        char path[64];
        cl_rtable t;
        cl_result_frame_table(path, sizeof path, k, "slices");
        if (cl_rtable_read(file, path, &t, &err)) {
            cli_report(&err);
            return 1;
        }
        double target = cl_rtable_attr(&t, "target_coverage");
        int by_time = isnan(target);
        if (by_time) target = cl_rtable_attr(&t, "target_time");
        char tg[32];
        snprintf(tg, sizeof tg, by_time ? "t=%.4g" : "%.4g", target);
        double step = cl_rtable_attr(&t, "step"), time = cl_rtable_attr(&t, "time"),
               cov = cl_rtable_attr(&t, "coverage");
        double cells = cl_rtable_attr(&t, "cells"), rb = cl_rtable_attr(&t, "rho_bulk"),
               rf = cl_rtable_attr(&t, "rho_rate_flux");
        char rfs[32];
        if (isfinite(rf)) snprintf(rfs, sizeof rfs, "%.10g", rf);
        else snprintf(rfs, sizeof rfs, f == FMT_JSON ? "null" : (f == FMT_CSV ? "" : "-"));
        if (f == FMT_CSV)
            printf("%d,%s,%.0f,%.10g,%.10g,%.0f,%.10g,%s\n", k, tg, step, time, cov, cells, rb,
                   rfs);
        else if (f == FMT_JSON)
            printf("%s{\"index\": %d, \"target\": \"%s\", \"step\": %.0f, \"time\": %.10g, "
                   "\"coverage\": %.10g, \"cells\": %.0f, \"rho_bulk\": %.10g, "
                   "\"rho_rate_flux\": %s}",
                   k ? ", " : "", k, tg, step, time, cov, cells, rb, rfs);
        else if (isfinite(rf))
            printf("%5d %10s %10.0f %10.4f %9.4f %7.0f %9.4f %13.4f\n", k, tg, step, time, cov,
                   cells, rb, rf);
        else
            printf("%5d %10s %10.0f %10.4f %9.4f %7.0f %9.4f %13s\n", k, tg, step, time, cov, cells,
                   rb, "-");
        cl_rtable_free(&t);
    }
    if (f == FMT_JSON) {
        printf("], ");
        print_derived(a, f);
        printf("}\n");
    } else print_derived(a, f);
    return 0;
}

/* The geometry the result file names (radial names for any other). */
static cl_geometry result_geometry(const cl_rtable *a)
{
    const char *geom = cl_rtable_sattr(a, "geometry");
    if (geom && !strcmp(geom, cl_geometry_name(CL_GEOM_SPHERE))) return CL_GEOM_SPHERE;
    if (geom && !strcmp(geom, cl_geometry_name(CL_GEOM_CHANNEL))) return CL_GEOM_CHANNEL;
    return CL_GEOM_UNCONFINED;
}

static int show_frame(const char *file, int index, const cl_rtable *a, fmt f)
{
    cl_error err;
    char path[64];
    cl_rtable t;
    cl_result_frame_table(path, sizeof path, index, "slices");
    if (cl_rtable_read(file, path, &t, &err)) {
        cli_report(&err);
        return 1;
    }
    const char *want[24];
    int nwant = cl_frame_inspect_columns(result_geometry(a), want, 24);
    const double *col[24];
    const char *name[24];
    int nc = 0;
    for (int k = 0; k < nwant && k < 24; k++) {
        const double *c = cl_rtable_col(&t, want[k]);
        if (c) {
            col[nc] = c;
            name[nc++] = want[k];
        }
    }
    double target = cl_rtable_attr(&t, "target_coverage");
    if (f == FMT_JSON) {
        printf(
            "{\"frame\": {\"index\": %d, \"target_coverage\": %.10g, \"time\": %.10g, "
            "\"coverage\": %.10g, \"cells\": %.0f, \"rho_bulk\": %.10g}, \"columns\": [\"slice\"",
            index, isnan(target) ? -1.0 : target, cl_rtable_attr(&t, "time"),
            cl_rtable_attr(&t, "coverage"), cl_rtable_attr(&t, "cells"),
            cl_rtable_attr(&t, "rho_bulk"));
        for (int c = 0; c < nc; c++) printf(", \"%s\"", name[c]);
        printf("], \"rows\": [");
        for (size_t r = 0; r < t.nrows; r++) {
            printf("%s[%zu", r ? ", " : "", r);
            for (int c = 0; c < nc; c++) printf(", %.10g", col[c][r]);
            printf("]");
        }
        printf("], ");
        print_derived(a, f);
        printf("}\n");
    } else {
        if (f == FMT_TABLE)
            printf("frame %d: target coverage %g, t = %.4f h, coverage %.4f, %g cells, bulk "
                   "packing fraction %.4f\n\n",
                   index, target, cl_rtable_attr(&t, "time"), cl_rtable_attr(&t, "coverage"),
                   cl_rtable_attr(&t, "cells"), cl_rtable_attr(&t, "rho_bulk"));
        printf(f == FMT_CSV ? "slice" : "%5s", "slice");
        for (int c = 0; c < nc; c++) printf(f == FMT_CSV ? ",%s" : " %10s", name[c]);
        printf("\n");
        for (size_t r = 0; r < t.nrows; r++) {
            printf(f == FMT_CSV ? "%zu" : "%5zu", r);
            for (int c = 0; c < nc; c++) {
                if (f == FMT_CSV) printf(",%.10g", col[c][r]);
                else if (!strcmp(name[c], "n")) printf(" %10.0f", col[c][r]);
                else printf(" %10.4g", col[c][r]);
            }
            printf("\n");
        }
        print_derived(a, f);
    }
    cl_rtable_free(&t);
    return 0;
}

static const char *defect_kind(double q, double kind)
{
    static const char *const names[] = {"-", "aster", "vortex", "spiral"};
    if (q != 1.0) return "";
    return kind >= 1 && kind <= 3 ? names[(int)kind] : names[0];
}

/* A value for json: the number, or null when it is not finite. */
static void json_num(double v)
{
    if (isfinite(v)) printf("%.10g", v);
    else printf("null");
}

static void defect_checks(int index, const cl_rtable *m, const cl_rtable *l, fmt f)
{
    static const char *const keys[] = {"total", "ok",       "max_dev",      "noff",    "defined",
                                       "nodes", "complete", "nannihilated", "boundary"};
    const char *warn = cl_rtable_sattr(m, "warning");
    if (f == FMT_JSON) {
        printf("{\"index\": %d, \"local\": %zu", index, l->nrows);
        for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) {
            printf(", \"%s\": ", keys[k]);
            json_num(cl_rtable_attr(m, keys[k]));
        }
        cl_strbuf b = {0};
        cl_json_text(&b, warn);
        char *w = cl_strbuf_take(&b);
        printf(", \"warning\": %s", w ? w : "null");
        free(w);
        return;
    }
    if (f == FMT_CSV) {
        printf("# frame %d: local=%zu", index, l->nrows);
        for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
            printf(" %s=%.10g", keys[k], cl_rtable_attr(m, keys[k]));
        printf("%s%s\n", warn ? " warning=" : "", warn ? warn : "");
        return;
    }
    printf("frame %d: %zu defects (%zu local, %g pairs annihilated), total charge %.4g, %s, "
           "max deviation %.3g, %g of %g nodes defined%s\n",
           index, m->nrows, l->nrows, cl_rtable_attr(m, "nannihilated"), cl_rtable_attr(m, "total"),
           cl_rtable_attr(m, "ok") == 1 ? "ok" : "CHECK FAILED", cl_rtable_attr(m, "max_dev"),
           cl_rtable_attr(m, "defined"), cl_rtable_attr(m, "nodes"),
           cl_rtable_attr(m, "complete") == 1 ? " (complete)" : "");
    if (warn) printf("warning: %s\n", warn);
}

static void defect_rows(int index, const cl_rtable *m, fmt f)
{
    static const char *const cols[] = {"x", "y", "z", "q", "S", "psi", "kind"};
    const double *c[7];
    for (int k = 0; k < 7; k++) c[k] = cl_rtable_col(m, cols[k]);
    if (f == FMT_TABLE)
        printf("%8s %8s %8s %5s %6s %8s %7s\n", "x", "y", "z", "q", "S", "psi", "kind");
    if (f == FMT_JSON) printf(", \"defects\": [");
    for (size_t r = 0; r < m->nrows; r++) {
        double v[7];
        for (int k = 0; k < 7; k++) v[k] = c[k] ? c[k][r] : NAN;
        const char *kind = defect_kind(v[3], v[6]);
        if (f == FMT_CSV) {
            printf("%d,%.10g,%.10g,%.10g,%g,%.10g,", index, v[0], v[1], v[2], v[3], v[4]);
            if (isfinite(v[5])) printf("%.10g", v[5]);
            printf(",%s\n", kind);
        } else if (f == FMT_JSON) {
            printf("%s{\"x\": %.10g, \"y\": %.10g, \"z\": %.10g, \"q\": %g, \"S\": %.10g, "
                   "\"psi\": ",
                   r ? ", " : "", v[0], v[1], v[2], v[3], v[4]);
            json_num(v[5]);
            printf(", \"kind\": \"%s\"}", kind);
        } else {
            printf("%8.3f %8.3f %8.3f %+5.1f %6.3f ", v[0], v[1], v[2], v[3], v[4]);
            if (isfinite(v[5])) printf("%8.3f", v[5]);
            else printf("%8s", "");
            printf(" %7s\n", kind);
        }
    }
    if (f == FMT_JSON) printf("]}");
}

/* --defects: frame index's defects (index < 0: every frame's). */
static int show_defects(const char *file, int count, int index, fmt f)
{
    int from = index < 0 ? 0 : index, to = index < 0 ? count : index + 1;
    if (f == FMT_CSV) printf("frame,x,y,z,q,S,psi,kind\n");
    if (f == FMT_JSON) printf("{\"frames\": [");
    for (int k = from; k < to; k++) {
        char pm[64], pl[64];
        cl_rtable m, l;
        cl_error err;
        cl_result_frame_table(pm, sizeof pm, k, "defects");
        cl_result_frame_table(pl, sizeof pl, k, "defects_local");
        if (cl_rtable_read(file, pm, &m, &err)) {
            fprintf(stderr,
                    "colony inspect: frame %d of %s has no defects (the scene's "
                    "analysis.observables did not name defects)\n",
                    k, file);
            return 1;
        }
        if (cl_rtable_read(file, pl, &l, &err)) {
            cl_rtable_free(&m);
            cli_report(&err);
            return 1;
        }
        if (f == FMT_JSON && k > from) printf(", ");
        if (f == FMT_TABLE && k > from) printf("\n");
        defect_checks(k, &m, &l, f);
        defect_rows(k, &m, f);
        cl_rtable_free(&m);
        cl_rtable_free(&l);
    }
    if (f == FMT_JSON) printf("]}\n");
    return 0;
}

static const char INSPECT_EXAMPLE[] = "colony inspect out/demo/result.h5 --frame 1.0 --format csv";

int cmd_inspect(int argc, char **argv)
{
    const char *file = NULL;
    double want = NAN;
    int index = -1;
    fmt f = FMT_TABLE;
    long index_arg = -1;
    int fi = FMT_TABLE, defects = 0;
    const cli_option opts[] = {
        {"frame", 0, CLI_DOUBLE, "COVERAGE",
         "the per-slice table of the frame nearest this coverage", .real = &want},
        {"index", 0, CLI_INT, "K", "the per-slice table of frame K", .num = &index_arg},
        {"format", 0, CLI_CHOICE, NULL, "how rows are printed (default table)", .flag = &fi,
         .choices = "table|csv|json"},
        {"defects", 0, CLI_FLAG, NULL,
         "the topological defects and their checks (every frame, or the one picked)",
         .flag = &defects},
        {0},
    };
    const cli_spec spec = {"colony inspect", "RESULT.h5",  1,           1, INSPECT_ABOUT,
                           INSPECT_EXAMPLE,  .opts = opts, .one = &file};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    index = (int)index_arg;
    f = (fmt)fi;
    cl_error err;
    int count;
    if (cl_result_frame_count(file, &count, &err)) {
        cli_report(&err);
        return 1;
    }
    if (count == 0) {
        fprintf(stderr,
                "colony inspect: %s has no analysed frames (the scene had no analysis section)\n",
                file);
        return 1;
    }
    cl_rtable a;
    if (cl_rtable_read(file, CL_RESULT_ANALYSIS, &a, &err)) {
        cli_report(&err);
        return 1;
    }
    int rc;
    if (defects && isnan(want) && index < 0) {
        rc = show_defects(file, count, -1, f);
    } else if (isnan(want) && index < 0) {
        rc = list_frames(file, count, &a, f);
    } else {
        if (index < 0) { /* the frame whose target coverage is nearest */
            double best = INFINITY;
            for (int k = 0; k < count; k++) {
                char path[64];
                cl_rtable t;
                cl_result_frame_table(path, sizeof path, k, "slices");
                if (cl_rtable_read(file, path, &t, &err)) {
                    cli_report(&err);
                    cl_rtable_free(&a);
                    return 1;
                }
                double tg = cl_rtable_attr(&t, "target_coverage");
                if (!isnan(tg) && fabs(tg - want) < best) {
                    best = fabs(tg - want);
                    index = k;
                }
                cl_rtable_free(&t);
            }
            if (index < 0) {
                fprintf(stderr, "colony inspect: no frame was taken at a coverage (use --index)\n");
                cl_rtable_free(&a);
                return 1;
            }
        }
        if (index >= count) {
            fprintf(stderr, "colony inspect: no frame %d (the file has %d)\n", index, count);
            cl_rtable_free(&a);
            return 1;
        }
        rc = defects ? show_defects(file, count, index, f) : show_frame(file, index, &a, f);
    }
    cl_rtable_free(&a);
    return rc;
}
