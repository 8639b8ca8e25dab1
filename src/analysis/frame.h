/* frame.h: one analysed frame of a colony (docs/model.md, "Observables").
 *
 * Per cell, in the local basis (e1, e2) of its geometry -- (theta-hat,
 * phi-hat) on the sphere, (r-hat, theta-hat) about the colony centre for free
 * and inward growth, (x-hat, y-hat) in a channel:
 *   alpha (angle of u from e1 toward e2), S = cos 2 alpha, the velocity
 *   component along e1 (theta_dot = v.theta-hat / R on the sphere, v_r or
 *   v_x on flat scenes) and along e2, the growth and rotation strain
 *   elements G = g/(l + d0) diag(cos^2 a, sin^2 a) and
 *   A = alpha_dot sin a cos a diag(1, -1) with alpha_dot = omega.n, and the
 *   virial stress sigma = -W/a (compression positive) with p = (s11 + s22)/2.
 *   Velocities and omega are running averages over analysis.velocity_window
 *   (effects/velocity_average.c), or the last step's when that is 0.
 * Where the basis is undefined (a cell exactly at a pole or at the colony
 * centre) it is the limit along phi = 0: e1 = x-hat (theta-hat = -x-hat at
 * the south pole), e2 = y-hat.
 *
 * Per slice: the cell count, the mean of every per-cell observable (0 where a
 * slice is empty: read n), for S, the e1 velocity and the strain elements
 * also the area-weighted mean (column NAME_aw: each cell weighted by its area
 * a_i, the average a continuum field would have), the local packing fraction (sum of cell areas
 * over the slice's area) and the slice's centre coordinate. Slices: equal-area (equal-height)
 * slices on the sphere, slice k holding z in [R - (k+1) 2R/K, R - k 2R/K), its centre at theta =
 * acos(1 - (2k+1)/K); rings of equal width over [0, R_w] inside a wall; rings of width bin_width
 * about the colony's centroid for a free colony; bins in x over [-x_o, x_o] in
 * a channel.
 *
 * The bulk packing fraction (for rho_dot/rho) is measured where the paper
 * does on the sphere, the top half (z > 0); inside a wall on the outer
 * quarter of the radius (r > 3 R_w/4); in a channel over |x| < x_o/2; for a
 * free colony inside half the radius of its farthest cell. */
#ifndef CL_FRAME_H
#define CL_FRAME_H
#include "../core/sim.h"
#include "../core/table.h"
#include "defects.h"
#include "theory.h"
#include <stddef.h>
#include <stdint.h>

/* Per-cell and per-slice quantities, one line each in quantities.def (their
 * names, units, observable, reductions, value); a frame fills those its
 * observables need. */
enum {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) CL_Q_##id,
#include "quantities.def"
#undef CL_QUANTITY
    CL_NQ
};

typedef struct cl_frame {
    double target; /* the coverage (or time) that triggered it */
    int by_time; /* 1 when taken on the `every` cadence */
    double time, coverage, rho_bulk;
    double rho_rate_flux; /* sphere: the top half's area budget (density_rate.h), 1/h; else NaN */
    uint64_t step;
    size_t n;
    int geometry; /* cl_geometry */
    unsigned obs; /* CL_OBS_* */
    double centre[3]; /* origin of the radial basis */
    /* per cell */
    int64_t *id, *slice;
    double *q[CL_NQ]; /* NULL when not computed */
    /* per slice */
    int nslices;
    double *coord, *area, *count, *rho_local;
    double *mean[CL_NQ]; /* per-cell means: sum q_i / n */
    double *mean_aw[CL_NQ]; /* area-weighted means, sum a_i q_i / sum a_i (the quantities
                               cl_q_area_weighted names) */
    double *rho_rate_cap; /* sphere: the area budget of the cap above the slice's lower edge, 1/h */
    /* the defects observable (CL_OBS_DEFECTS): the director's defects and
     * the parameters they were found with (empty below CL_FRAME_DEFECTS_MIN
     * cells), and per slice the local defects of charge +1/2 and -1/2 and
     * their net charge, each per unit of the slice's area (1/um^2) */
    cl_defects defects;
    cl_defect_params defect_params;
    double *defects_plus, *defects_minus, *defects_charge;
    double defects_failed; /* 1: the topological check failed, 0: it passed, NaN: not run */
} cl_frame;

/* Fewer cells than this give a frame empty defect tables (nothing to check). */
#define CL_FRAME_DEFECTS_MIN 2

/* Whether a quantity also gets an area-weighted slice mean (S, the velocity
 * along e1 and the strain elements). */
int cl_q_area_weighted(int q);

/* Geometry of a scene: sphere, inward (wall), channel or unconfined. */
cl_geometry cl_scene_geometry(const cl_scene *sc);
/* Which quantities a set of observables computes. */
int cl_obs_has(unsigned obs, int q);
int cl_frame_compute(cl_frame *f, const cl_sim *s, double target, int by_time);
void cl_frame_free(cl_frame *f);
/* Frees the per-cell and per-slice arrays, keeping the frame's scalars. */
void cl_frame_release_arrays(cl_frame *f);
/* The frame as two tables pointing into it: "cells" (one row per cell:
 * id, slice and the per-cell quantities) and "slices" (one row per slice:
 * coordinate, area, n, rho_local and the means), with the frame's scalars
 * as attributes of both. */
void cl_frame_tables(const cl_frame *f, cl_table *cells, cl_table *slices);
/* The frame's defects as the tables "defects_local" and "defects"
 * (cl_defects_tables, with the mesh's nodes and those defined as the
 * attributes `nodes` and `defined`); 0 when the frame has no defects
 * observable. */
int cl_frame_defect_tables(const cl_frame *f, cl_table *local, cl_table *merged);
/* Column names for a geometry: the coordinate ("theta", "r", "x") and each
 * quantity ("theta_dot", "G_tt", ...). */
const char *cl_frame_coord_name(int geometry);
const char *cl_frame_q_name(int geometry, int q);
const char *cl_frame_q_unit(int geometry, int q);
/* The area-weighted column's name ("theta_dot_aw", ...). */
const char *cl_frame_q_name_aw(int geometry, int q);
/* What a quantity is, in words. */
const char *cl_frame_q_doc(int q);
/* The slices table's columns `colony inspect` shows for a geometry, in its
 * order (quantities.def): the coordinate, n, the per-cell means, the
 * area-weighted means, and on a sphere rho_rate_cap. Fills up to max names
 * and returns how many there are. */
int cl_frame_inspect_columns(int geometry, const char **names, int max);
#endif
