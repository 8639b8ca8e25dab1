/* A free flat colony grown to 1,000 cells grows exponentially at the
 * Euler-Lotka rate that follows from the distribution of doubling times
 * (analysis/growth_rate.h), not at the paper's 2 ln2 g0/(l_d + d0). */
#include "analysis/growth_rate.h"
#include "helpers.h"

int main(void)
{
    double kp = cl_growth_rate_paper(6, 1, 3), kel = cl_growth_rate_euler_lotka(6, 1, 3, 0.5);
    CHECK_NEAR(kp, 0.594, 0.0005, "paper formula, l_d = 6");
    CHECK_NEAR(cl_growth_rate_paper(3, 1, 3), 1.04, 0.001, "paper formula, l_d = 3");
    CHECK_NEAR(cl_growth_rate_euler_lotka(6, 1, 3, 0), kp, 1e-12, "no spread: the paper's formula");
    /* check the Euler-Lotka root directly: 2 E[exp(-k tau)] = 1 by a fine midpoint sum */
    {
        double c = 3.5, sum = 0;
        int n = 200000;
        for (int i = 0; i < n; i++) {
            double g = 1.5 + 3.0 * (i + 0.5) / n;
            sum += exp(-kel * c / g);
        }
        CHECK_NEAR(2 * sum / n, 1.0, 1e-6, "Euler-Lotka equation holds");
    }
    CHECK(kel < kp, "spread makes the colony slower (mean lifetime E[c/g] > c/g0): %g vs %g", kel,
          kp);

    double ks[3];
    for (int seed = 1; seed <= 3; seed++) {
        char yaml[512];
        snprintf(
            yaml, sizeof yaml,
            "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
            "initial: {kind: single}\nstop: {cells: 1000}\nintegrator: {dt: 0.18 s}\nseed: %d\n",
            seed);
        cl_scene sc;
        cl_sim s;
        if (make_sim(&s, &sc, yaml) != 0) {
            CHECK(0, "scene");
            return T_DONE();
        }
        double t[20000], n[20000];
        size_t m = 0;
        while (s.c.n < 1000 && m < 20000) {
            run_steps(&s, 100);
            t[m] = s.t;
            n[m] = (double)s.c.n;
            m++;
        }
        ks[seed - 1] = cl_fit_log_growth(t, n, m, 30);
        printf(
            "seed %d: k_g fitted from ln N(t), N >= 30: %.4f /h (Euler-Lotka %.4f, paper %.4f)\n",
            seed, ks[seed - 1], kel, kp);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    }
    double mean = (ks[0] + ks[1] + ks[2]) / 3;
    CHECK(fabs(mean - kel) < 0.04 * kel, "mean fitted k_g %.4f within 4%% of Euler-Lotka %.4f",
          mean, kel);
    CHECK(fabs(mean - kel) < fabs(mean - kp), "closer to Euler-Lotka than to the paper's formula");
    return T_DONE();
}
