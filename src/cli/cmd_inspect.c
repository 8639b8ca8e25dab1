/* colony inspect: what a result file holds, read through results/result_read.h:
 * its analysed frames and derived values, one frame's slice table, or a column
 * of it, as text or CSV. Reads only; never writes the file. */
#include "commands.h"
#include "../analysis/frame.h"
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
    "of theta and that scene's basis on flat scenes, then the derived quantities.\n";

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

static const char INSPECT_EXAMPLE[] =
    "colony inspect out/demo/result.h5 --frame 1.0 --format csv";

int cmd_inspect(int argc, char **argv)
{
    const char *file = NULL;
    double want = NAN;
    int index = -1;
    fmt f = FMT_TABLE;
    long index_arg = -1;
    int fi = FMT_TABLE;
    const cli_option opts[] = {
        {"frame", 0, CLI_DOUBLE, "COVERAGE",
         "the per-slice table of the frame nearest this coverage", .real = &want},
        {"index", 0, CLI_INT, "K", "the per-slice table of frame K", .num = &index_arg},
        {"format", 0, CLI_CHOICE, NULL, "how rows are printed (default table)", .flag = &fi,
         .choices = "table|csv|json"},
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
    if (isnan(want) && index < 0) {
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
        rc = show_frame(file, index, &a, f);
    }
    cl_rtable_free(&a);
    return rc;
}
