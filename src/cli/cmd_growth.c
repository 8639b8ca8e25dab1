#include "commands.h"
#include "../analysis/growth_rate.h"
#include "../io/units.h"
#include <stdio.h>
#include <string.h>

int cmd_growth(int argc, char **argv)
{
    double ld = 6.0, d0 = 1.0, g0 = 3.0, w = 0.5;
    for (int i = 1; i < argc; i++) {
        char why[256];
        int bad = 0;
        if (!strcmp(argv[i], "--help")) {
            printf("usage: colony growth [--division-length L] [--diameter D] [--rate G] [--spread W]\n\n"
                   "Prints the colony's exponential growth rate k_g: the paper's 2 ln2 g0/(l_d + d0), and the\n"
                   "Euler-Lotka rate that accounts for the spread of growth rates (uniform in [g0(1-w), g0(1+w)]).\n\n"
                   "example:\n  colony growth --division-length '3 um'\n");
            return 0;
        } else if (!strcmp(argv[i], "--division-length") && i + 1 < argc) bad = cl_parse_quantity(argv[++i], CL_DIM_LENGTH, &ld, why, sizeof why);
        else if (!strcmp(argv[i], "--diameter") && i + 1 < argc) bad = cl_parse_quantity(argv[++i], CL_DIM_LENGTH, &d0, why, sizeof why);
        else if (!strcmp(argv[i], "--rate") && i + 1 < argc) bad = cl_parse_quantity(argv[++i], CL_DIM_SPEED, &g0, why, sizeof why);
        else if (!strcmp(argv[i], "--spread") && i + 1 < argc) bad = cl_parse_quantity(argv[++i], CL_DIM_NONE, &w, why, sizeof why);
        else { fprintf(stderr, "colony growth: unexpected argument '%s'\n", argv[i]); return 2; }
        if (bad) { fprintf(stderr, "colony growth: %s: %s\n", argv[i], why); return 2; }
    }
    if (!(ld > d0) || g0 <= 0 || w < 0 || w >= 1) { fprintf(stderr, "colony growth: need l_d > d0, g0 > 0, 0 <= w < 1\n"); return 2; }
    printf("l_d=%g um d0=%g um g0=%g um/h spread=%g\n", ld, d0, g0, w);
    printf("k_g paper formula 2 ln2 g0/(l_d+d0) = %.6f /h\n", cl_growth_rate_paper(ld, d0, g0));
    printf("k_g Euler-Lotka (spread of g)       = %.6f /h\n", cl_growth_rate_euler_lotka(ld, d0, g0, w));
    return 0;
}
