/* colony growth: the colony's exponential growth rate from a scene's growth
 * law (the paper's formula and the Euler-Lotka rate), from analysis/growth_rate.h. */
#include "commands.h"
#include "../analysis/growth_rate.h"
#include "../input/units.h"
#include <stdio.h>
#include <string.h>

static const char GROWTH_ABOUT[] =
    "Prints the colony's exponential growth rate k_g: the paper's 2 ln2 g0/(l_d + d0), and the\n"
    "Euler-Lotka rate that accounts for the spread of growth rates (uniform in [g0(1-w),\n"
    "g0(1+w)]).";

int cmd_growth(int argc, char **argv)
{
    double ld = 6.0, d0 = 1.0, g0 = 3.0, w = 0.5;
    const cli_option opts[] = {
        {"division-length", 0, CLI_QUANTITY, "L", "length at division l_d (default 6 um)",
         .real = &ld, .dim = CL_DIM_LENGTH},
        {"diameter", 0, CLI_QUANTITY, "D", "cell diameter d0 (default 1 um)", .real = &d0,
         .dim = CL_DIM_LENGTH},
        {"rate", 0, CLI_QUANTITY, "G", "mean growth rate g0 (default 3 um/h)", .real = &g0,
         .dim = CL_DIM_SPEED},
        {"spread", 0, CLI_QUANTITY, "W", "spread w of the growth rates (default 0.5)", .real = &w,
         .dim = CL_DIM_NONE},
        {0},
    };
    const cli_spec spec = {
        "colony growth", NULL, 0, 0, GROWTH_ABOUT, "colony growth --division-length '3 um'",
        .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (!(ld > d0) || g0 <= 0 || w < 0 || w >= 1) {
        fprintf(stderr, "colony growth: need l_d > d0, g0 > 0, 0 <= w < 1\n");
        return 2;
    }
    printf("l_d=%g um d0=%g um g0=%g um/h spread=%g\n", ld, d0, g0, w);
    printf("k_g paper formula 2 ln2 g0/(l_d+d0) = %.6f /h\n", cl_growth_rate_paper(ld, d0, g0));
    printf("k_g Euler-Lotka (spread of g)       = %.6f /h\n",
           cl_growth_rate_euler_lotka(ld, d0, g0, w));
    return 0;
}
