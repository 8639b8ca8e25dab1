/* The forecast of a run from its scene (core/forecast.h), the cost model
 * (core/forecast_cost.h), a stored scene read without the input layer
 * (jobdb, cl_jobs_forecast_scene) and the Slurm time proposal (runner/cost.h).
 * Results only, no timings. */
#include "analysis/growth_rate.h"
#include "core/forecast_cost.h"
#include "helpers.h"
#include "jobdb/jobs.h"
#include "runner/cost.h"
#include <math.h>
#include <string.h>

static const char *BASE = "cells: {diameter: 1 um, drag: 200 Pa*h}\n"
                          "integrator: {dt: 0.072 s}\n";

static int forecast(const char *extra, cl_forecast *f)
{
    char yaml[2048];
    snprintf(yaml, sizeof yaml, "%s%s", BASE, extra);
    cl_scene sc;
    if (load_scene(&sc, yaml)) return -1;
    char why[200];
    int rc = cl_forecast_scene(&sc, f, why, sizeof why);
    if (rc) fprintf(stderr, "no forecast: %s\n", why);
    cl_scene_free(&sc);
    return rc;
}

static void growth_law(void)
{
    /* the Euler-Lotka rate, as the analysis computes it */
    CHECK_NEAR(cl_forecast_growth_rate(6, 1, 3, 0.5), cl_growth_rate_euler_lotka(6, 1, 3, 0.5),
               1e-6, "Euler-Lotka rate, l_d = 6, w = 0.5");
    CHECK_NEAR(cl_forecast_growth_rate(3, 1, 3, 0.5), cl_growth_rate_euler_lotka(3, 1, 3, 0.5),
               1e-6, "Euler-Lotka rate, l_d = 3, w = 0.5");
    CHECK_NEAR(cl_forecast_growth_rate(6, 1, 3, 0), log(2.0) * 3 / 3.5, 1e-12,
               "no spread: ln 2 / doubling time");
    /* balanced growth without spread: mean length l_b + c (1 - ln 2)/ln 2 */
    CHECK_NEAR(cl_forecast_mean_length(6, 1, 3, 0), 2.5 + 3.5 * (1 - log(2.0)) / log(2.0), 1e-9,
               "mean length in balanced growth");
}

static void single_cell(void)
{
    /* a newborn without spread: A = 1/(2 ln 2), and the cells double every (l_d + d0)/(2 g0) */
    cl_forecast f;
    if (forecast("surface: {kind: plane}\n"
                 "effects: {growth: {rate: 3 um/h, spread: 0}, division: {length: 6 um}}\n"
                 "initial: {kind: single, length: 2.5 um}\nstop: {time: 20 h}\n",
                 &f)) {
        CHECK(0, "single-cell scene");
        return;
    }
    double tau = 3.5 / 3.0;
    CHECK_NEAR(f.amplitude, 1 / (2 * log(2.0)), 1e-9, "a newborn's amplitude");
    CHECK_NEAR(cl_forecast_cells_at(&f, 10 + tau) / cl_forecast_cells_at(&f, 10), 2.0, 1e-9,
               "the doubling time");
    CHECK_NEAR(f.n0, 1, 0, "one cell to start");
    CHECK(cl_forecast_cells_at(&f, 0) == 1, "one cell at t = 0");
    /* steps = time / dt */
    CHECK_NEAR(f.steps, 1e6, 0, "20 h at 0.072 s: 1e6 steps");
    CHECK(f.stop == CL_FORECAST_STOP_TIME, "stopped by stop.time");
    CHECK(!f.dt_estimated, "a fixed step");
}

static void stops(void)
{
    cl_forecast f;
    /* coverage on the paper's sphere: the cells are coverage x area / mean cell area */
    if (!forecast("surface: {kind: sphere, radius: 14 um}\n"
                  "effects: {growth: {rate: 3 um/h, spread: 0.5}, division: {length: 6 um}}\n"
                  "initial: {kind: single}\nstop: {coverage: 1.3}\n",
                  &f)) {
        double n = 1.3 * 4 * M_PI * 14 * 14 / f.mean_area;
        CHECK_NEAR(f.peak_cells, n, 1e-6 * n, "coverage stop: cells from the area");
        CHECK(f.stop == CL_FORECAST_STOP_COVERAGE, "stopped by the coverage");
        CHECK_NEAR(f.t_stop, log(n / f.amplitude) / f.k, 1e-9, "the time to reach them");
        CHECK(f.mean_area > 4.5 && f.mean_area < 5.2, "mean cell area %g", f.mean_area);
    } else CHECK(0, "sphere scene");
    /* stop.cells, and the earliest stop wins */
    if (!forecast("surface: {kind: plane}\n"
                  "effects: {growth: {rate: 3 um/h, spread: 0.5}, division: {length: 6 um}}\n"
                  "initial: {kind: single}\nstop: {cells: 2000, time: 100 h}\n",
                  &f)) {
        CHECK_NEAR(f.peak_cells, 2000, 1e-6, "stop.cells: the peak is the stop");
        CHECK(f.stop == CL_FORECAST_STOP_CELLS, "cells before 100 h");
        CHECK_NEAR(f.steps, ceil(f.t_stop / f.dt * (1 - 1e-12)), 0, "steps to the stop");
    } else CHECK(0, "flat scene");
    if (!forecast("surface: {kind: plane}\neffects: {growth: {}, division: {}}\n"
                  "initial: {kind: single}\n"
                  "stop: {cells: 2000, steps: 1000}\n",
                  &f)) {
        CHECK(f.stop == CL_FORECAST_STOP_STEPS && f.steps == 1000, "stop.steps first");
        CHECK(f.peak_cells == 1, "no division within 1000 steps");
        CHECK_NEAR(f.cell_steps, 1000, 1e-9, "one cell for 1000 steps");
    } else CHECK(0, "steps scene");
    /* a channel holds fewer cells than its stop asks for: no stop is reached */
    char why[200];
    cl_scene sc;
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "%ssurface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, channel: "
             "{width: 20 um, outlet: 10 um}}\ninitial: {kind: single}\nstop: {cells: 100000}\n",
             BASE);
    CHECK(load_scene(&sc, yaml) == 0, "channel scene");
    CHECK(cl_forecast_scene(&sc, &f, why, sizeof why) == -1 && strstr(why, "fills its channel"),
          "no prediction past a channel's cap: %s", why);
    cl_scene_free(&sc);
}

static void cell_steps(void)
{
    /* the cell-steps against the sum of the exponential, step by step */
    cl_forecast f = {
        .k = 0.5, .amplitude = 3, .n0 = 3, .cap = INFINITY, .dt = 1e-3, .steps = 10000};
    double sum = 0;
    for (long s = 0; s < 10000; s++) sum += cl_forecast_cells_at(&f, (s + 0.5) * f.dt);
    CHECK_NEAR(cl_forecast_sum_power(&f, 1), sum, 1e-6 * sum, "cell-steps of a known exponential");
    CHECK_NEAR(cl_forecast_sum_power(&f, 1), 3 * (exp(5.0) - 1) / 0.5 / 1e-3, 1e-6 * sum,
               "cell-steps in closed form");
    /* with a cap (a channel) and a flat start */
    f.cap = 50;
    f.amplitude = 1;
    sum = 0;
    for (long s = 0; s < 10000; s++) sum += cl_forecast_cells_at(&f, (s + 0.5) * f.dt);
    CHECK_NEAR(cl_forecast_sum_power(&f, 1), sum, 1e-5 * sum, "cell-steps with a start and a cap");
}

static void cost_model(void)
{
    cl_cost_model m = {1e-6, 100e-9, 0.25, 1000, 0}, fit;
    cl_forecast f[6];
    cl_cost_obs o[6];
    for (int k = 0; k < 6; k++) {
        f[k] = (cl_forecast){.k = 0.5, .amplitude = 1, .n0 = 1, .cap = INFINITY, .dt = 2e-5};
        f[k].steps = 2e5 * (k + 3);
        double wall = cl_cost_predict_s(&m, &f[k], CL_INTEGRATOR_HEUN);
        o[k] = (cl_cost_obs){
            f[k].steps, cl_forecast_sum_power(&f[k], 1), wall, CL_INTEGRATOR_HEUN, &f[k], 0};
    }
    char why[200];
    CHECK(cl_cost_fit(o, 6, &fit, why, sizeof why) == 0, "fit: %s", why);
    CHECK_NEAR(fit.size_exponent, 0.25, 0.011, "the size exponent found");
    for (int k = 0; k < 6; k++)
        CHECK(fabs(cl_cost_predict_s(&fit, &f[k], CL_INTEGRATOR_HEUN) - o[k].wall_s) <=
                  0.02 * o[k].wall_s,
              "fitted model reproduces run %d", k);
    CHECK(cl_cost_fit(o, 1, &fit, why, sizeof why) == -1, "one run is not enough");
    cl_cost_model bad = m;
    bad.cell_step_s = NAN;
    CHECK(cl_cost_model_check(&bad, why, sizeof why) == -1, "NaN refused");
    bad = m;
    bad.size_exponent = -1;
    CHECK(cl_cost_model_check(&bad, why, sizeof why) == -1, "negative exponent refused");
    char json[256];
    cl_cost_model_json(&m, json, sizeof json);
    CHECK(!strcmp(json, "{\"cell_step_s\":1e-07,\"observations\":0,\"reference_cells\":1000,"
                        "\"size_exponent\":0.25,\"step_s\":1e-06}"),
          "canonical JSON: %s", json);
    CHECK(cl_cost_evaluations(CL_INTEGRATOR_EULER) == 1.0, "Euler: one evaluation");
}

/* a stored scene read with SQLite's JSON functions gives the decoder's forecast */
static void stored_scene(const char *file)
{
    cl_scene sc, light;
    cl_error err;
    if (load_scene(&sc, file)) {
        CHECK(0, "load %s", file);
        return;
    }
    char *json = cl_scene_to_json(&sc);
    cl_forecast a, b;
    char why[200];
    int ra = cl_forecast_scene(&sc, &a, why, sizeof why);
    int rl = cl_jobs_forecast_scene(json, &light, &err);
    CHECK(rl == 0, "%s: stored scene read: %s", file, rl ? err.msg : "");
    if (!rl) {
        int rb = cl_forecast_scene(&light, &b, why, sizeof why);
        CHECK(ra == rb && (ra || (a.steps == b.steps &&
                                  fabs(a.cell_steps - b.cell_steps) <= 1e-9 * a.cell_steps)),
              "%s: the same forecast from the stored scene (%g, %g steps)", file, a.steps, b.steps);
        cl_scene_free(&light);
    }
    CHECK(cl_jobs_forecast_scene("{\"cells\": 3}", &light, &err) != 0, "a damaged scene refused");
    free(json);
    cl_scene_free(&sc);
}

static void slurm_time(void)
{
    double t[4] = {100, 110, 120, 600};
    char out[32];
    /* 95th percentile (nearest rank) of 4 tasks: the longest, 600 s x 1.5 + 120 s = 17 min */
    CHECK(cl_cost_propose_time(t, 4, 120, out, sizeof out) == 17 * 60 && !strcmp(out, "0:17:00"),
          "proposed time %s", out);
    CHECK(cl_cost_propose_time(t, 1, 0, out, sizeof out) == 180 && !strcmp(out, "0:03:00"),
          "rounded up to whole minutes: %s", out);
    CHECK(cl_cost_slurm_seconds("1:00:00") == 3600, "H:M:S");
    CHECK(cl_cost_slurm_seconds("90") == 5400, "M");
    CHECK(cl_cost_slurm_seconds("2-1") == 2 * 86400 + 3600, "D-H");
    CHECK(cl_cost_slurm_seconds("1:x") == -1, "not a time");
}

int main(void)
{
    growth_law();
    single_cell();
    stops();
    cell_steps();
    cost_model();
    /* the shipped scenes' kinds: sphere, channel, inward, free; an adaptive method */
    const char *scenes[] = {
        "surface: {kind: sphere, radius: 14 um}\neffects: {growth: {rate: 3 um/h, spread: 0.5}, "
        "division: {length: 6 um}, contact: {stiffness: 4 MPa}, noise: {}}\n"
        "integrator: {method: euler, dt: 0.072 s}\ninitial: {kind: single}\nstop: {coverage: "
        "1.3}\n",
        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, channel: {width: "
        "30 um, outlet: 40 um}}\ninitial: {kind: random, count: 20, radius: 12 um}\n"
        "stop: {time: 12 h}\n",
        "surface: {kind: plane}\neffects: {growth: {}, division: {}, contact: {}, wall: {radius: "
        "30 "
        "um}}\ninitial: {kind: ring, count: 36, radius: 28.5 um, orientation: tangential}\n"
        "stop: {coverage: 1.0}\n",
        "surface: {kind: plane}\neffects: {growth: {spread: 0.3}, division: {length: 3 um}, "
        "contact: {}, noise: {form: white}}\nintegrator: {method: adaptive}\n"
        "initial: {kind: single, length: 2 um}\nstop: {cells: 2000, time: 30 h}\n",
    };
    for (int k = 0; k < 4; k++) stored_scene(scenes[k]);
    {
        cl_forecast f;
        cl_scene sc;
        char why[200];
        if (!load_scene(&sc, scenes[3])) {
            CHECK(cl_forecast_scene(&sc, &f, why, sizeof why) == 0 && f.dt_estimated &&
                      f.dt >= sc.integrator.dt_min && f.dt <= sc.integrator.dt_max,
                  "adaptive: an estimated dt (%g h)", f.dt);
            cl_scene_free(&sc);
        }
        if (!load_scene(&sc, scenes[1])) {
            CHECK(cl_forecast_scene(&sc, &f, why, sizeof why) == 0 &&
                      fabs(f.peak_cells - 2400 / f.mean_area) < 1e-6,
                  "a channel holds its area's worth: %g", f.peak_cells);
            cl_scene_free(&sc);
        }
    }
    slurm_time();
    return T_DONE();
}
