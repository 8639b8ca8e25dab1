/* cmd_theory.c: `colony theory`: parses the options, takes k_g, the rates
 * and (unless given) the geometry's length from a --from run, and prints
 * the theory's profile (analysis/theory.c) as a table, CSV or JSON. */
#include "commands.h"
#include "../results/result_frames.h"
#include "../analysis/theory.h"
#include "../results/result_layout.h"
#include "../results/result_read.h"
#include "../input/units.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char THEORY_ABOUT[] =
    "Prints the strain-element theory's predictions (docs/model.md) for GEOMETRY = unconfined,\n"
    "channel, inward or sphere: the incompressible (or, with --rho-rate, density-adjusted, k_eff\n"
    "= k_g - rho_dot/rho) velocity profile, the net strain rate E in the geometry's basis, and\n"
    "the predicted order parameter <S> = 2 (E_11 / k_g + gamma) - 1, gamma = (rho_dot/2rho)/k_g;\n"
    "`valid` is 0 where a component of E is negative and the prediction does not hold.";

typedef struct {
    cl_geometry g;
    double kg, rr, R;
    long points, slices;
    int fmt;
    const char *rate_name, *from;
} theory_args;

/* --rho-rate: a value in 1/h, or the name of one of a run's estimates */
static int parse_rate(const char *v, void *dest, char *why, size_t size)
{
    theory_args *t = dest;
    char *end;
    (void)why, (void)size;
    if (!strcmp(v, "bulk") || !strcmp(v, "paper") || !strcmp(v, "flux")) {
        t->rate_name = v;
        return 0;
    }
    double x = strtod(v, &end);
    if (*end || end == v || !isfinite(x)) return -1;
    t->rr = x;
    t->rate_name = NULL;
    return 0;
}

static int parse_geometry(const char *v, cl_geometry *g)
{
    const char *names[CL_GEOM_SPHERE + 2] = {NULL};
    for (int k = 0; k <= CL_GEOM_SPHERE; k++) {
        names[k] = cl_geometry_name((cl_geometry)k);
        if (!strcmp(v, names[k])) {
            *g = (cl_geometry)k;
            return 0;
        }
    }
    cli_unknown(stderr, "colony theory", "geometry", v, names);
    return -1;
}

/* The run's geometry and lengths, from the scene stored in its result */
static int read_run_lengths(const char *file, cl_theory_run *run, cl_error *err)
{
    cl_frames fr;
    if (cl_frames_open(file, &fr, err)) return err->code;
    *run = (cl_theory_run){
        .geometry = fr.geometry == CL_FRAMES_SPHERE ? CL_GEOM_SPHERE
                    : fr.geometry == CL_FRAMES_WALL  ? CL_GEOM_INWARD
                    : fr.geometry == CL_FRAMES_CHANNEL ? CL_GEOM_CHANNEL
                                                       : CL_GEOM_UNCONFINED,
        .sphere_radius = fr.geometry == CL_FRAMES_SPHERE ? fr.radius : 0.0,
        .wall_radius = fr.geometry == CL_FRAMES_WALL ? fr.radius : 0.0,
        .outlet = fr.geometry == CL_FRAMES_CHANNEL ? fr.channel_outlet : 0.0};
    cl_frames_free(&fr);
    int frames = 0;
    if (run->geometry != CL_GEOM_UNCONFINED || cl_result_frame_count(file, &frames, err))
        return 0;
    char path[64];
    cl_rtable s;
    cl_result_frame_table(path, sizeof path, frames - 1, "slices");
    if (frames > 0 && cl_rtable_read(file, path, &s, err) == 0) {
        const double *r = cl_rtable_col(&s, "r"), *n = cl_rtable_col(&s, "n");
        if (r && n) run->colony_radius = cl_theory_colony_radius(r, n, (int)s.nrows);
        cl_rtable_free(&s);
    }
    return 0;
}

/* The length the profile spans: --radius, else the run's, else 14 um */
static int choose_length(theory_args *t)
{
    if (!isnan(t->R)) return 0;
    t->R = 14.0;
    if (!t->from) return 0;
    cl_error err;
    cl_theory_run run;
    if (read_run_lengths(t->from, &run, &err)) {
        cli_report(&err);
        return 1;
    }
    t->R = cl_theory_run_length(t->g, &run);
    if (t->R > 0) return 0;
    if (run.geometry != t->g)
        fprintf(stderr, "colony theory: %s is a run of the %s geometry, not %s: give --radius\n",
                t->from, cl_geometry_name(run.geometry), cl_geometry_name(t->g));
    else fprintf(stderr, "colony theory: %s gives no colony radius: give --radius\n", t->from);
    return 1;
}

/* k_g and the named rate from the --from run's derived quantities */
static int read_run(theory_args *t)
{
    cl_error err;
    cl_rtable a;
    if (cl_rtable_read(t->from, "/analysis", &a, &err)) {
        cli_report(&err);
        return 1;
    }
    if (isnan(t->kg)) t->kg = cl_rtable_attr(&a, "k_g");
    if (t->rate_name) {
        char key[32];
        snprintf(key, sizeof key, "rho_rate_%s", t->rate_name);
        t->rr = cl_rtable_attr(&a, key);
        if (!isfinite(t->rr)) {
            fprintf(stderr, "colony theory: %s has no %s (%s)\n", t->from, key,
                    !strcmp(t->rate_name, "flux") ? "measured on a sphere only"
                                                  : "written by an older colony");
            cl_rtable_free(&a);
            return 1;
        }
    }
    cl_rtable_free(&a);
    return 0;
}

/* the coordinate of point k of n: slice centres or evenly spaced */
static double coordinate(const theory_args *t, int k, int n)
{
    if (t->g == CL_GEOM_SPHERE)
        return t->slices > 0 ? acos(1.0 - (2.0 * k + 1.0) / (double)t->slices) : M_PI * k / (n - 1);
    if (t->g == CL_GEOM_CHANNEL) return -t->R + 2.0 * t->R * k / (n - 1);
    if (t->g == CL_GEOM_INWARD) return t->R * (k + 1) / n; /* r = 0 is singular */
    return t->R * k / (n - 1);
}

static void print_theory(const theory_args *t)
{
    cl_geometry g = t->g;
    double kg = t->kg, rr = t->rr, R = t->R;
    int fmt = t->fmt, n = (int)(t->slices > 0 ? t->slices : t->points);
    const char *cn = g == CL_GEOM_SPHERE ? "theta" : (g == CL_GEOM_CHANNEL ? "x" : "r");
    const char *vn = g == CL_GEOM_SPHERE ? "theta_dot" : (g == CL_GEOM_CHANNEL ? "v_x" : "v_r");
    const char *e1 = g == CL_GEOM_SPHERE ? "E_tt" : (g == CL_GEOM_CHANNEL ? "E_xx" : "E_rr");
    const char *e2 = g == CL_GEOM_SPHERE ? "E_pp" : (g == CL_GEOM_CHANNEL ? "E_yy" : "E_tt");
    if (fmt == 0)
        printf("# %s, k_g = %g /h, rho_dot/rho = %g /h, k_eff = %g /h, gamma = %g, radius %g um\n",
               cl_geometry_name(g), kg, rr, kg - rr, 0.5 * rr / kg, R);
    if (fmt == 2)
        printf("{\"geometry\": \"%s\", \"k_g\": %g, \"rho_rate\": %g, \"rows\": [",
               cl_geometry_name(g), kg, rr);
    else
        printf(fmt == 1 ? "%s,%s,%s,%s,%s,S_pred,valid\n" : "%10s %12s %12s %12s %12s %10s %6s\n",
               cn, vn, e1, e2, "E_sum", "S_pred", "valid");
    for (int k = 0; k < n; k++) {
        double c = coordinate(t, k, n);
        cl_theory_point p = cl_theory_at(g, c, kg, rr, R);
        if (fmt == 2)
            printf("%s{\"%s\": %.10g, \"%s\": %.10g, \"%s\": %.10g, \"%s\": %.10g, \"S_pred\": "
                   "%.10g, \"valid\": %s}",
                   k ? ", " : "", cn, c, vn, p.velocity, e1, p.e11, e2, p.e22, p.s_pred,
                   p.valid ? "true" : "false");
        else
            printf(fmt == 1 ? "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n"
                            : "%10.4f %12.5g %12.5g %12.5g %12.5g %10.4f %6d\n",
                   c, p.velocity, p.e11, p.e22, p.e11 + p.e22, p.s_pred, p.valid);
    }
    if (fmt == 2) printf("]}\n");
}

static const char THEORY_EXAMPLE[] =
    "colony theory sphere --k-g 0.59 --rho-rate 0.34 --slices 20\n"
    "colony theory sphere --from out/demo/result.h5 --rho-rate paper --slices 20";

int cmd_theory(int argc, char **argv)
{
    theory_args t = {.g = CL_GEOM_SPHERE, .kg = NAN, .rr = 0.0, .R = NAN, .points = 21};
    const char *geometry = NULL;
    const cli_option opts[] = {
        {"k-g", 0, CLI_DOUBLE, "K",
         "growth constant, 1/h (default: the --from run's measured k_g, else 0.594,\n"
         "the paper's formula for l_d = 6 um)",
         .real = &t.kg},
        {"rho-rate", 0, CLI_CUSTOM, "R",
         "rho_dot/rho: a value in 1/h (default 0: incompressible), or the name of one of\n"
         "the run's three estimates (needs --from): bulk (the bulk's compression), paper\n"
         "(the paper's top-half fit over coverages 0.2-1.0) or flux (the top half's area\n"
         "budget from the velocities)",
         .parse = parse_rate, .dest = &t, .expects = "a value in 1/h or bulk, paper or flux"},
        {"from", 0, CLI_PATH, "FILE",
         "a run's result.h5: its k_g, the estimates the names read, and its\n"
         "geometry's length",
         .str = &t.from},
        {"radius", 0, CLI_QUANTITY, "L",
         "sphere radius, wall radius (inward), outlet x_o (channel) or colony radius\n"
         "(default: the --from run's, from its scene or, unconfined, its last analysed\n"
         "frame; else 14 um)",
         .real = &t.R, .dim = CL_DIM_LENGTH},
        {"points", 0, CLI_INT, "N", "evenly spaced points (default 21)", .num = &t.points,
         .min = 2},
        {"slices", 0, CLI_INT, "N", "the centres of N equal-area slices instead (sphere)",
         .num = &t.slices},
        {"format", 0, CLI_CHOICE, NULL, "how rows are printed (default table)", .flag = &t.fmt,
         .choices = "table|csv|json"},
        {0},
    };
    const cli_spec spec = {"colony theory", "GEOMETRY",      1, 1, THEORY_ABOUT, THEORY_EXAMPLE,
                           .opts = opts,    .one = &geometry};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (parse_geometry(geometry, &t.g)) return 2;
    if (t.rate_name && !t.from) {
        fprintf(stderr,
                "colony theory: --rho-rate %s reads a run's estimate: give its result with --from "
                "RESULT.h5\n",
                t.rate_name);
        return 2;
    }
    if (t.from && read_run(&t)) return 1;
    if (choose_length(&t)) return 1;
    if (isnan(t.kg)) t.kg = 0.594;
    if (!(t.kg > 0) || !(t.R > 0)) {
        fprintf(stderr, "colony theory: need k_g > 0 and radius > 0\n");
        return 2;
    }
    print_theory(&t);
    return 0;
}
