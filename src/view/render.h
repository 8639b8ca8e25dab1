/* render.h: a picture of one particle frame (cairo, PNG): every cell drawn
 * as the orthographic projection of its spherocylinder (a segment with round
 * caps), back to front, coloured by a per-cell value with a colour bar. */
#ifndef CL_RENDER_H
#define CL_RENDER_H
#include "../results/result_frames.h"
#include "frame_defects.h"

typedef enum { CL_COLOR_S, CL_COLOR_GROWTH, CL_COLOR_PRESSURE } cl_color_by;

typedef struct {
    double view[3]; /* unit vector from the colony toward the viewer */
    cl_color_by color;
    double diameter; /* drawn diameter (um); 0: the cells' own d0 */
    int size; /* the picture's height in pixels (its width adds the colour bar) */
    double lo, hi; /* colour range; lo >= hi: the value's natural range */
    int hide_defects; /* 1: no defect glyphs even where the result has them */
} cl_render_opts;

/* "+x", "-x", "+y", "-y", "+z", "-z" or "top" (= +z); -1 otherwise. */
int cl_view_parse(const char *name, double view[3]);
/* "S", "growth" or "pressure"; -1 otherwise. */
int cl_color_parse(const char *name, cl_color_by *by);
const char *cl_color_label(cl_color_by by);

/* Nematic order of a cell against the scene's reference direction e:
 * S = cos 2 alpha = 2 (u.e)^2 / |u|^2 - 1. */
double cl_order_S(const double u[3], const double e[3]);
/* The scene's reference direction at centre x: theta-hat on a sphere
 * (x-hat at the poles, its limit along phi = 0), r-hat about centre on a
 * free colony or inside a wall, x-hat in a channel. */
void cl_reference_direction(cl_frames_geometry g, const double x[3], const double centre[3],
                            double e[3]);
/* In-plane virial pressure p = -(tr W - n.W.n) / (2 a), a = l d0 + pi d0^2 / 4,
 * n the surface normal at x (Pa). */
double cl_cell_pressure(const double W[9], const double x[3], cl_frames_geometry g, double l,
                        double d0);
/* The value each cell is coloured by (val has c->n entries). Pressure needs
 * a result written with output.stress: true. */
int cl_cell_values(const cl_frames *f, const cl_frame_cells *c, cl_color_by by, double *val,
                   cl_error *err);
/* The value's natural colour range in this result: [-1, 1] for S, the
 * scene's growth-rate range, [0, largest pressure of this frame]. */
void cl_color_range(const cl_frames *f, cl_color_by by, const double *val, size_t n, double *lo,
                    double *hi);

/* The glyphs' colours (RGB in [0, 1]): a +1/2 comet, a -1/2 trefoil, a +1
 * ring (and any other charge: positive rings, negative stars). */
extern const double cl_glyph_plus_half[3], cl_glyph_minus_half[3], cl_glyph_plus_one[3];

/* Draws frame k (its cells c) and writes a PNG at out (temp + rename). With
 * defects (NULL: none) each defect on the visible side is marked over the
 * cells, its glyph drawn in the surface's tangent plane and projected like
 * the cells: a +1/2 as a comet (a dot with a tail toward its p), a -1/2 as a
 * trefoil (three arms at 120 degrees; a -q/2 has 2 + q arms), a +1 as a ring
 * (an aster with spokes outward, a vortex with a second ring inside), other
 * positive charges as a ring labelled with the charge; every glyph's centre
 * is a dot of its colour drawn after all bodies, so the defect's position
 * always shows its own colour. *marked (may be NULL) gets how many were
 * drawn. */
int cl_render_png(const cl_frames *f, const cl_frame_cells *c, size_t k,
                  const cl_frame_defects *defects, const cl_render_opts *o, const char *out,
                  size_t *marked, cl_error *err);
#endif
