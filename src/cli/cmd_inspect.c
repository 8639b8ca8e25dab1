#include "commands.h"
#include "../io/result_read.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { FMT_TABLE, FMT_CSV, FMT_JSON } fmt;

static void help(void)
{
    printf("usage: colony inspect RESULT.h5 [--frame COVERAGE | --index K] [--format table|csv|json]\n\n"
           "Without --frame: lists the analysed frames in the file and the run's derived quantities\n"
           "(k_g, rho_dot/rho, gamma, density strain). With --frame: the per-slice table of the frame\n"
           "taken at that coverage (the nearest), one row per slice, columns\n"
           "  slice, theta, n, S, theta_dot, rho_local, pressure, G_tt, G_pp, A_tt, A_pp   (sphere)\n"
           "with r or x in place of theta and that scene's basis on flat scenes, then the derived quantities.\n\n"
           "example:\n  colony inspect out/sphere/result.h5 --frame 1.0 --format csv\n");
}

static void print_derived(const cl_rtable *a, fmt f)
{
    static const char *const keys[] = {"k_g", "rho_rate", "gamma", "density_strain", "k_g_paper", "k_g_euler_lotka", "rho_frames"};
    if (f == FMT_JSON) {
        printf("\"derived\": {\"geometry\": \"%s\"", cl_rtable_sattr(a, "geometry") ? cl_rtable_sattr(a, "geometry") : "");
        for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) printf(", \"%s\": %.10g", keys[k], cl_rtable_attr(a, keys[k]));
        printf("}");
        return;
    }
    if (f == FMT_CSV) {
        printf("\n# derived: geometry=%s", cl_rtable_sattr(a, "geometry") ? cl_rtable_sattr(a, "geometry") : "");
        for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) printf(" %s=%.6g", keys[k], cl_rtable_attr(a, keys[k]));
        printf("\n");
        return;
    }
    printf("\nderived (%s): k_g = %.4f /h (from ln N(t); paper formula %.4f, Euler-Lotka %.4f), rho_dot/rho = %.4f /h (%g frames), "
           "gamma = %.4f, D = %.4f /h\n",
           cl_rtable_sattr(a, "geometry") ? cl_rtable_sattr(a, "geometry") : "?", cl_rtable_attr(a, "k_g"), cl_rtable_attr(a, "k_g_paper"),
           cl_rtable_attr(a, "k_g_euler_lotka"), cl_rtable_attr(a, "rho_rate"), cl_rtable_attr(a, "rho_frames"), cl_rtable_attr(a, "gamma"),
           cl_rtable_attr(a, "density_strain"));
}

static int list_frames(const char *file, int count, const cl_rtable *a, fmt f)
{
    cl_error err;
    if (f == FMT_CSV) printf("index,target,step,time,coverage,cells,rho_bulk\n");
    else if (f == FMT_JSON) printf("{\"frames\": [");
    else printf("%5s %10s %10s %10s %9s %7s %9s\n", "index", "target", "step", "time_h", "coverage", "cells", "rho_bulk");
    for (int k = 0; k < count; k++) {
        char path[64];
        cl_rtable t;
        snprintf(path, sizeof path, "/analysis/frames/%03d/slices", k);
        if (cl_rtable_read(file, path, &t, &err)) { cli_report(&err); return 1; }
        double target = cl_rtable_attr(&t, "target_coverage");
        int by_time = isnan(target);
        if (by_time) target = cl_rtable_attr(&t, "target_time");
        char tg[32];
        snprintf(tg, sizeof tg, by_time ? "t=%.4g" : "%.4g", target);
        double step = cl_rtable_attr(&t, "step"), time = cl_rtable_attr(&t, "time"), cov = cl_rtable_attr(&t, "coverage");
        double cells = cl_rtable_attr(&t, "cells"), rb = cl_rtable_attr(&t, "rho_bulk");
        if (f == FMT_CSV) printf("%d,%s,%.0f,%.10g,%.10g,%.0f,%.10g\n", k, tg, step, time, cov, cells, rb);
        else if (f == FMT_JSON)
            printf("%s{\"index\": %d, \"target\": \"%s\", \"step\": %.0f, \"time\": %.10g, \"coverage\": %.10g, \"cells\": %.0f, \"rho_bulk\": %.10g}",
                   k ? ", " : "", k, tg, step, time, cov, cells, rb);
        else printf("%5d %10s %10.0f %10.4f %9.4f %7.0f %9.4f\n", k, tg, step, time, cov, cells, rb);
        cl_rtable_free(&t);
    }
    if (f == FMT_JSON) { printf("], "); print_derived(a, f); printf("}\n"); }
    else print_derived(a, f);
    return 0;
}

static int show_frame(const char *file, int index, const cl_rtable *a, fmt f)
{
    cl_error err;
    char path[64];
    cl_rtable t;
    snprintf(path, sizeof path, "/analysis/frames/%03d/slices", index);
    if (cl_rtable_read(file, path, &t, &err)) { cli_report(&err); return 1; }
    const char *geom = cl_rtable_sattr(a, "geometry");
    const char *const *want;
    static const char *const sphere[] = {"theta", "n", "S", "theta_dot", "rho_local", "pressure", "G_tt", "G_pp", "A_tt", "A_pp", NULL};
    static const char *const radial[] = {"r", "n", "S", "v_r", "rho_local", "pressure", "G_rr", "G_tt", "A_rr", "A_tt", NULL};
    static const char *const channel[] = {"x", "n", "S", "v_x", "rho_local", "pressure", "G_xx", "G_yy", "A_xx", "A_yy", NULL};
    want = geom && !strcmp(geom, "sphere") ? sphere : (geom && !strcmp(geom, "channel") ? channel : radial);
    const double *col[16];
    const char *name[16];
    int nc = 0;
    for (int k = 0; want[k]; k++) {
        const double *c = cl_rtable_col(&t, want[k]);
        if (c) { col[nc] = c; name[nc++] = want[k]; }
    }
    double target = cl_rtable_attr(&t, "target_coverage");
    if (f == FMT_JSON) {
        printf("{\"frame\": {\"index\": %d, \"target_coverage\": %.10g, \"time\": %.10g, \"coverage\": %.10g, \"cells\": %.0f, \"rho_bulk\": %.10g}, \"columns\": [\"slice\"",
               index, isnan(target) ? -1.0 : target, cl_rtable_attr(&t, "time"), cl_rtable_attr(&t, "coverage"), cl_rtable_attr(&t, "cells"), cl_rtable_attr(&t, "rho_bulk"));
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
            printf("frame %d: target coverage %g, t = %.4f h, coverage %.4f, %g cells, bulk packing fraction %.4f\n\n", index, target,
                   cl_rtable_attr(&t, "time"), cl_rtable_attr(&t, "coverage"), cl_rtable_attr(&t, "cells"), cl_rtable_attr(&t, "rho_bulk"));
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

int cmd_inspect(int argc, char **argv)
{
    const char *file = NULL;
    double want = NAN;
    int index = -1;
    fmt f = FMT_TABLE;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { help(); return 0; }
        else if (!strcmp(argv[i], "--frame") && i + 1 < argc) {
            char *end;
            want = strtod(argv[++i], &end);
            if (*end || end == argv[i]) { fprintf(stderr, "colony inspect: --frame takes a coverage, such as 1.0\n"); return 2; }
        } else if (!strcmp(argv[i], "--index") && i + 1 < argc) index = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--format") && i + 1 < argc) {
            const char *v = argv[++i];
            if (!strcmp(v, "table")) f = FMT_TABLE;
            else if (!strcmp(v, "csv")) f = FMT_CSV;
            else if (!strcmp(v, "json")) f = FMT_JSON;
            else { fprintf(stderr, "colony inspect: unknown format '%s' (expected table, csv or json)\n", v); return 2; }
        } else if (argv[i][0] == '-' || file) { fprintf(stderr, "colony inspect: unexpected argument '%s'\n", argv[i]); return 2; }
        else file = argv[i];
    }
    if (!file) { fprintf(stderr, "colony inspect: missing RESULT.h5 (see colony inspect --help)\n"); return 2; }
    cl_error err;
    int count;
    if (cl_result_frame_count(file, &count, &err)) { cli_report(&err); return 1; }
    if (count == 0) { fprintf(stderr, "colony inspect: %s has no analysed frames (the scene had no analysis section)\n", file); return 1; }
    cl_rtable a;
    if (cl_rtable_read(file, "/analysis", &a, &err)) { cli_report(&err); return 1; }
    int rc;
    if (isnan(want) && index < 0) {
        rc = list_frames(file, count, &a, f);
    } else {
        if (index < 0) { /* the frame whose target coverage is nearest */
            double best = INFINITY;
            for (int k = 0; k < count; k++) {
                char path[64];
                cl_rtable t;
                snprintf(path, sizeof path, "/analysis/frames/%03d/slices", k);
                if (cl_rtable_read(file, path, &t, &err)) { cli_report(&err); cl_rtable_free(&a); return 1; }
                double tg = cl_rtable_attr(&t, "target_coverage");
                if (!isnan(tg) && fabs(tg - want) < best) { best = fabs(tg - want); index = k; }
                cl_rtable_free(&t);
            }
            if (index < 0) { fprintf(stderr, "colony inspect: no frame was taken at a coverage (use --index)\n"); cl_rtable_free(&a); return 1; }
        }
        if (index >= count) { fprintf(stderr, "colony inspect: no frame %d (the file has %d)\n", index, count); cl_rtable_free(&a); return 1; }
        rc = show_frame(file, index, &a, f);
    }
    cl_rtable_free(&a);
    return rc;
}
