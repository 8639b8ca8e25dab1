/* A real colony on a small sphere (R = 10 um, the paper's other parameters),
 * four seeds, analysed at coverage 1: the qualitative facts the paper
 * reports (docs/model.md, last section) hold in the ensemble means. */
#include "analysis/derived.h"
#include "analysis/frame.h"
#include "analysis/welford.h"
#include "helpers.h"

#define K 20
#define SEEDS 4

int main(void)
{
    cl_welford S[K] = {{0}}, td[K] = {{0}}, rho[K] = {{0}}, G11[K] = {{0}}, A11[K] = {{0}};
    for (int seed = 1; seed <= SEEDS; seed++) {
        char yaml[1024];
        snprintf(yaml, sizeof yaml,
                 "surface: {kind: sphere, radius: 10 um}\neffects: {growth: {}, division: {}, "
                 "contact: {}, noise: {}}\n"
                 "initial: {kind: single}\nstop: {coverage: 1.0}\nanalysis: {coverages: "
                 "[1.0]}\nseed: %d\n",
                 seed);
        cl_scene sc;
        cl_sim s;
        if (make_sim(&s, &sc, yaml) != 0) {
            CHECK(0, "scene");
            return T_DONE();
        }
        while (cl_sim_coverage(&s) < 1.0) run_steps(&s, 1);
        cl_frame f;
        cl_frame_compute(&f, &s, 1.0, 0);
        for (int k = 0; k < K; k++) {
            if (f.count[k] == 0) continue;
            cl_welford_add(&S[k], f.mean[CL_Q_S][k]);
            cl_welford_add(&td[k], f.mean[CL_Q_VEL1][k]);
            cl_welford_add(&G11[k], f.mean[CL_Q_G11][k]);
            cl_welford_add(&A11[k], f.mean[CL_Q_A11][k]);
            cl_welford_add(&rho[k], f.rho_local[k]);
            for (int q = 0; q < CL_NQ; q++)
                if (f.mean[q]) CHECK(isfinite(f.mean[q][k]), "finite slice means");
        }
        printf("seed %d: %zu cells at t = %.3f h, bulk packing fraction %.3f\n", seed, s.c.n, s.t,
               f.rho_bulk);
        CHECK(f.rho_bulk > 0.9 && f.rho_bulk < 1.15,
              "seed %d: packing fraction of the top half near 1: %g", seed, f.rho_bulk);
        cl_frame_free(&f);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    }
    printf("slice  theta     S(sd)            theta_dot(sd)      rho_local   G_tt     A_tt\n");
    for (int k = 0; k < K; k++)
        printf("%5d %6.3f  %7.3f (%5.3f)  %7.3f (%5.3f)  %7.3f  %7.3f  %7.3f\n", k,
               acos(1.0 - (2.0 * k + 1.0) / K), S[k].mean, cl_welford_std(&S[k]), td[k].mean,
               cl_welford_std(&td[k]), rho[k].mean, G11[k].mean, A11[k].mean);
    double s_pole = (S[0].mean + S[1].mean) / 2,
           s_bulk = (S[6].mean + S[7].mean + S[8].mean + S[9].mean) / 4;
    double td_in = (td[1].mean + td[2].mean + td[3].mean) / 3,
           td_out = (td[7].mean + td[8].mean + td[9].mean) / 3;
    CHECK(fabs(s_pole) < 0.25, "S_theta near 0 around the north pole: %g", s_pole);
    CHECK(s_bulk > s_pole + 0.1, "S_theta rises with theta in the bulk: %g -> %g", s_pole, s_bulk);
    for (int k = 1; k < 10; k++)
        CHECK(td[k].mean > 0, "theta_dot > 0 in slice %d: %g", k, td[k].mean);
    CHECK(td_out > td_in, "theta_dot rises with theta: %g -> %g", td_in, td_out);
    /* slices hold ~13 cells each here, counted by their centres, so one slice
     * swings by +-0.2; their average over the upper bulk is near 1 */
    double rho_up = 0;
    for (int k = 1; k < 10; k++) rho_up += rho[k].mean / 9;
    CHECK(rho_up > 0.9 && rho_up < 1.15, "packing fraction near 1 in the bulk (slices 1-9): %g",
          rho_up);
    double g_up = 0, a_up = 0;
    for (int k = 0; k < 10; k++) {
        g_up += fabs(G11[k].mean) / 10;
        a_up += fabs(A11[k].mean) / 10;
    }
    CHECK(g_up > 3 * a_up, "G dominates A in the upper half: |G_tt| %g, |A_tt| %g", g_up, a_up);
    return T_DONE();
}
