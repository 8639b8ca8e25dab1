#include "commands.h"
#include "../analysis/theory.h"
#include "../io/result_read.h"
#include "../io/units.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void)
{
    printf("usage: colony theory GEOMETRY [--k-g K] [--rho-rate R | bulk | paper | flux] [--from RESULT.h5] [--radius L]\n"
           "                      [--points N | --slices N] [--format table|csv|json]\n\n"
           "Prints the strain-element theory's predictions (docs/model.md) for GEOMETRY = unconfined, channel,\n"
           "inward or sphere: the incompressible (or, with --rho-rate, density-adjusted, k_eff = k_g - rho_dot/rho)\n"
           "velocity profile, the net strain rate E in the geometry's basis, and the predicted order parameter\n"
           "<S> = 2 (E_11 / k_g + gamma) - 1, gamma = (rho_dot/2rho)/k_g; `valid` is 0 where a component of E\n"
           "is negative and the prediction does not hold.\n\n"
           "  --k-g K        growth constant, 1/h (default: the --from run's measured k_g, else 0.594, the\n"
           "                 paper's formula for l_d = 6 um)\n"
           "  --rho-rate R   rho_dot/rho: a value in 1/h (default 0: incompressible), or the name of one of\n"
           "                 the run's three estimates (needs --from): bulk (the bulk's compression), paper\n"
           "                 (the paper's top-half fit over coverages 0.2-1.0) or flux (the top half's area\n"
           "                 budget from the velocities)\n"
           "  --from FILE    a run's result.h5, whose derived quantities the names read\n"
           "  --radius L     sphere radius, wall radius (inward), outlet x_o (channel) or colony radius (default 14 um)\n"
           "  --points N     evenly spaced points (default 21)\n"
           "  --slices N     the centres of N equal-area slices instead (sphere)\n\n"
           "examples:\n  colony theory sphere --k-g 0.59 --rho-rate 0.34 --slices 20\n"
           "  colony theory sphere --from out/sphere/result.h5 --rho-rate paper --slices 20\n");
}

int cmd_theory(int argc, char **argv)
{
    double kg = NAN, rr = 0.0, R = 14.0;
    int points = 21, slices = 0, fmt = 0;
    const char *rate_name = NULL, *from = NULL;
    cl_geometry g = (cl_geometry)-1;
    for (int i = 1; i < argc; i++) {
        char why[256];
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { help(); return 0; }
        else if (!strcmp(argv[i], "--k-g") && i + 1 < argc) kg = atof(argv[++i]);
        else if (!strcmp(argv[i], "--rho-rate") && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            if (!strcmp(v, "bulk") || !strcmp(v, "paper") || !strcmp(v, "flux")) rate_name = v;
            else if ((rr = strtod(v, &end)), *end || end == v) {
                fprintf(stderr, "colony theory: --rho-rate takes a value in 1/h or bulk, paper or flux, not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(argv[i], "--from") && i + 1 < argc) from = argv[++i];
        else if (!strcmp(argv[i], "--radius") && i + 1 < argc) {
            if (cl_parse_quantity(argv[++i], CL_DIM_LENGTH, &R, why, sizeof why)) { fprintf(stderr, "colony theory: --radius: %s\n", why); return 2; }
        } else if (!strcmp(argv[i], "--points") && i + 1 < argc) points = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--slices") && i + 1 < argc) slices = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--format") && i + 1 < argc) {
            const char *v = argv[++i];
            fmt = !strcmp(v, "csv") ? 1 : !strcmp(v, "json") ? 2 : !strcmp(v, "table") ? 0 : -1;
            if (fmt < 0) { fprintf(stderr, "colony theory: unknown format '%s'\n", v); return 2; }
        } else if (argv[i][0] != '-' && (int)g < 0) {
            for (int k = 0; k <= CL_GEOM_SPHERE; k++)
                if (!strcmp(argv[i], cl_geometry_name((cl_geometry)k))) g = (cl_geometry)k;
            if ((int)g < 0) { fprintf(stderr, "colony theory: unknown geometry '%s' (expected unconfined, channel, inward or sphere)\n", argv[i]); return 2; }
        } else { fprintf(stderr, "colony theory: unexpected argument '%s'\n", argv[i]); return 2; }
    }
    if ((int)g < 0) { help(); return 2; }
    if (rate_name && !from) { fprintf(stderr, "colony theory: --rho-rate %s reads a run's estimate: give its result with --from RESULT.h5\n", rate_name); return 2; }
    if (from) {
        cl_error err;
        cl_rtable a;
        if (cl_rtable_read(from, "/analysis", &a, &err)) { cli_report(&err); return 1; }
        if (isnan(kg)) kg = cl_rtable_attr(&a, "k_g");
        if (rate_name) {
            char key[32];
            snprintf(key, sizeof key, "rho_rate_%s", rate_name);
            rr = cl_rtable_attr(&a, key);
            if (!isfinite(rr)) {
                fprintf(stderr, "colony theory: %s has no %s (%s)\n", from, key,
                        !strcmp(rate_name, "flux") ? "measured on a sphere only" : "written by an older colony");
                cl_rtable_free(&a);
                return 1;
            }
        }
        cl_rtable_free(&a);
    }
    if (isnan(kg)) kg = 0.594;
    if (!(kg > 0) || !(R > 0) || points < 2 || slices < 0) { fprintf(stderr, "colony theory: need k_g > 0, radius > 0, points >= 2\n"); return 2; }
    int n = slices > 0 ? slices : points;
    const char *cn = g == CL_GEOM_SPHERE ? "theta" : (g == CL_GEOM_CHANNEL ? "x" : "r");
    const char *vn = g == CL_GEOM_SPHERE ? "theta_dot" : (g == CL_GEOM_CHANNEL ? "v_x" : "v_r");
    const char *e1 = g == CL_GEOM_SPHERE ? "E_tt" : (g == CL_GEOM_CHANNEL ? "E_xx" : "E_rr");
    const char *e2 = g == CL_GEOM_SPHERE ? "E_pp" : (g == CL_GEOM_CHANNEL ? "E_yy" : "E_tt");
    if (fmt == 0)
        printf("# %s, k_g = %g /h, rho_dot/rho = %g /h, k_eff = %g /h, gamma = %g, radius %g um\n", cl_geometry_name(g), kg, rr, kg - rr, 0.5 * rr / kg, R);
    if (fmt == 2) printf("{\"geometry\": \"%s\", \"k_g\": %g, \"rho_rate\": %g, \"rows\": [", cl_geometry_name(g), kg, rr);
    else printf(fmt == 1 ? "%s,%s,%s,%s,%s,S_pred,valid\n" : "%10s %12s %12s %12s %12s %10s %6s\n", cn, vn, e1, e2, "E_sum", "S_pred", "valid");
    for (int k = 0; k < n; k++) {
        double c;
        if (g == CL_GEOM_SPHERE) c = slices > 0 ? acos(1.0 - (2.0 * k + 1.0) / slices) : M_PI * k / (n - 1);
        else if (g == CL_GEOM_CHANNEL) c = -R + 2.0 * R * k / (n - 1);
        else if (g == CL_GEOM_INWARD) c = R * (k + 1) / n; /* r = 0 is singular */
        else c = R * k / (n - 1);
        cl_theory_point p = cl_theory_at(g, c, kg, rr, R);
        if (fmt == 2)
            printf("%s{\"%s\": %.10g, \"%s\": %.10g, \"%s\": %.10g, \"%s\": %.10g, \"S_pred\": %.10g, \"valid\": %s}", k ? ", " : "", cn, c, vn, p.velocity, e1,
                   p.e11, e2, p.e22, p.s_pred, p.valid ? "true" : "false");
        else
            printf(fmt == 1 ? "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n" : "%10.4f %12.5g %12.5g %12.5g %12.5g %10.4f %6d\n", c, p.velocity, p.e11, p.e22,
                   p.e11 + p.e22, p.s_pred, p.valid);
    }
    if (fmt == 2) printf("]}\n");
    return 0;
}
