/* render.c: one particle frame as a PNG (render.h), drawn with cairo. Cells
 * on the far side of a sphere are skipped; the rest are drawn back to front
 * (equal depths in index order, so a frame always gives the same picture),
 * each as two round-capped strokes: a dark outline, then its colour. Defect
 * glyphs go over the cells, shaped in the surface's tangent plane at the
 * defect and projected like the cells (foreshortened toward a sphere's limb).
 * The PNG goes to a temporary name (with the pid) and is published by
 * cl_publish_file. */
#include "render.h"
#include "../base/fsutil.h"
#include "../base/strbuf.h"
#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cl_view_parse(const char *s, double v[3])
{
    static const struct {
        const char *name;
        double v[3];
    } V[] = {
        {"+x", {1, 0, 0}}, {"-x", {-1, 0, 0}}, {"+y", {0, 1, 0}},  {"-y", {0, -1, 0}},
        {"+z", {0, 0, 1}}, {"-z", {0, 0, -1}}, {"top", {0, 0, 1}}, {"x", {1, 0, 0}},
        {"y", {0, 1, 0}},  {"z", {0, 0, 1}},
    };
    for (size_t i = 0; i < sizeof V / sizeof *V; i++)
        if (!strcmp(s, V[i].name)) {
            memcpy(v, V[i].v, sizeof V[i].v);
            return 0;
        }
    return -1;
}

int cl_color_parse(const char *s, cl_color_by *by)
{
    if (!strcmp(s, "S")) *by = CL_COLOR_S;
    else if (!strcmp(s, "growth")) *by = CL_COLOR_GROWTH;
    else if (!strcmp(s, "pressure")) *by = CL_COLOR_PRESSURE;
    else return -1;
    return 0;
}

const char *cl_color_label(cl_color_by by)
{
    return by == CL_COLOR_S ? "S = cos 2a" : by == CL_COLOR_GROWTH ? "g (um/h)" : "pressure (Pa)";
}

double cl_order_S(const double u[3], const double e[3])
{
    double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2],
           ue = u[0] * e[0] + u[1] * e[1] + u[2] * e[2];
    return uu > 0 ? 2.0 * ue * ue / uu - 1.0 : 0.0;
}

void cl_reference_direction(cl_frames_geometry g, const double x[3], const double centre[3],
                            double e[3])
{
    if (g == CL_FRAMES_CHANNEL) {
        e[0] = 1;
        e[1] = 0;
        e[2] = 0;
        return;
    }
    if (g == CL_FRAMES_SPHERE) {
        double rho = hypot(x[0], x[1]), r = sqrt(rho * rho + x[2] * x[2]);
        double ct = r > 0 ? x[2] / r : 1, st = r > 0 ? rho / r : 0;
        double cp = rho > 0 ? x[0] / rho : 1, sp = rho > 0 ? x[1] / rho : 0;
        e[0] = ct * cp;
        e[1] = ct * sp;
        e[2] = -st;
        return;
    }
    double dx = x[0] - centre[0], dy = x[1] - centre[1], r = hypot(dx, dy);
    e[0] = r > 0 ? dx / r : 1;
    e[1] = r > 0 ? dy / r : 0;
    e[2] = 0;
}

double cl_cell_pressure(const double W[9], const double x[3], cl_frames_geometry g, double l,
                        double d0)
{
    double n[3] = {0, 0, 1};
    if (g == CL_FRAMES_SPHERE) {
        double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        if (r > 0)
            for (int d = 0; d < 3; d++) n[d] = x[d] / r;
    }
    double tr = W[0] + W[4] + W[8], nWn = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) nWn += n[a] * W[3 * a + b] * n[b];
    double area = l * d0 + M_PI * d0 * d0 / 4.0;
    return -(tr - nWn) / (2.0 * area);
}

int cl_cell_values(const cl_frames *f, const cl_frame_cells *c, cl_color_by by, double *val,
                   cl_error *err)
{
    if (by == CL_COLOR_PRESSURE && !c->virial)
        return cl_fail_at(err, CL_EINPUT, f->path, 0, 0,
                          "this result has no per-cell virial, so no pressure (run the scene with "
                          "output.stress: true, or an analysis with the pressure observable)");
    double centre[3] = {0, 0, 0};
    if (f->geometry == CL_FRAMES_PLANE && c->n) {
        for (size_t i = 0; i < c->n; i++)
            for (int d = 0; d < 2; d++) centre[d] += c->x[3 * i + d];
        for (int d = 0; d < 2; d++) centre[d] /= (double)c->n;
    }
    for (size_t i = 0; i < c->n; i++) {
        if (by == CL_COLOR_GROWTH) val[i] = c->g[i];
        else if (by == CL_COLOR_PRESSURE)
            val[i] = cl_cell_pressure(c->virial + 9 * i, c->x + 3 * i, f->geometry, c->l[i],
                                      f->diameter);
        else {
            double e[3];
            cl_reference_direction(f->geometry, c->x + 3 * i, centre, e);
            val[i] = cl_order_S(c->u + 3 * i, e);
        }
    }
    return 0;
}

void cl_color_range(const cl_frames *f, cl_color_by by, const double *val, size_t n, double *lo,
                    double *hi)
{
    if (by == CL_COLOR_S) {
        *lo = -1;
        *hi = 1;
        return;
    }
    if (by == CL_COLOR_GROWTH) {
        *lo = f->growth_rate * (1 - f->growth_spread);
        *hi = f->growth_rate * (1 + f->growth_spread);
        if (*hi <= *lo) {
            *lo = 0;
            *hi = 2 * f->growth_rate > 0 ? 2 * f->growth_rate : 1;
        }
        return;
    }
    *lo = 0;
    *hi = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(val[i]) && val[i] > *hi) *hi = val[i];
    if (*hi <= 0) *hi = 1;
}

/* Colour maps as piecewise-linear control points over [0, 1]. */
static void colormap(cl_color_by by, double s, double rgb[3])
{
    static const double diverging[3][3] = {
        {0.230, 0.299, 0.754}, {0.865, 0.865, 0.865}, {0.706, 0.016, 0.150}};
    static const double viridis[6][3] = {{0.267, 0.005, 0.329}, {0.254, 0.265, 0.530},
                                         {0.164, 0.471, 0.558}, {0.135, 0.659, 0.518},
                                         {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144}};
    const double(*cp)[3] = by == CL_COLOR_S ? diverging : viridis;
    int m = by == CL_COLOR_S ? 3 : 6;
    if (!isfinite(s)) {
        rgb[0] = rgb[1] = rgb[2] = 0.5;
        return;
    }
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    double pos = s * (m - 1);
    int k = (int)pos;
    if (k >= m - 1) k = m - 2;
    double t = pos - k;
    for (int d = 0; d < 3; d++) rgb[d] = cp[k][d] + t * (cp[k + 1][d] - cp[k][d]);
}

typedef struct {
    double depth;
    size_t i;
} order_key;
static int by_depth(const void *a, const void *b)
{
    double da = ((const order_key *)a)->depth, db = ((const order_key *)b)->depth;
    if (da != db) return da < db ? -1 : 1;
    size_t ia = ((const order_key *)a)->i, ib = ((const order_key *)b)->i;
    return ia < ib ? -1 : ia > ib;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void colour_bar(cairo_t *cr, cl_color_by by, double lo, double hi, double x0, double y0,
                       double w, double h)
{
    for (int k = 0; k < (int)h; k++) {
        double rgb[3];
        colormap(by, 1.0 - k / h, rgb);
        cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
        cairo_rectangle(cr, x0, y0 + k, w, 1.5);
        cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_stroke(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13);
    for (int t = 0; t <= 4; t++) {
        double v = lo + (hi - lo) * t / 4.0, y = y0 + h - h * t / 4.0;
        char s[32];
        snprintf(s, sizeof s, "%.3g", v);
        cairo_move_to(cr, x0 + w, y);
        cairo_line_to(cr, x0 + w + 5, y);
        cairo_stroke(cr);
        cairo_move_to(cr, x0 + w + 8, y + 4);
        cairo_show_text(cr, s);
    }
    cairo_move_to(cr, x0 - 10, y0 - 12);
    cairo_show_text(cr, cl_color_label(by));
}

/* how the scene maps onto the picture */
typedef struct {
    double right[3], up[3]; /* screen basis: right = up x view, up = z (y when looking along z) */
    double cx, cy, half; /* the centre and half the width drawn, um */
    double scale, ox, oy; /* pixels per um; the picture's centre */
    int sphere;
} view_frame;

static void frame_view(const cl_frames *f, const cl_frame_cells *c, const double *dv, double d0,
                       int H, view_frame *v)
{
    double up[3] = {0, 0, 1};
    if (fabs(dv[2]) > 0.5) {
        up[0] = 0;
        up[1] = dv[2] > 0 ? 1 : -1;
        up[2] = 0;
    }
    double right[3] = {up[1] * dv[2] - up[2] * dv[1], up[2] * dv[0] - up[0] * dv[2],
                       up[0] * dv[1] - up[1] * dv[0]};
    memcpy(v->up, up, sizeof up);
    memcpy(v->right, right, sizeof right);
    /* extent: the sphere, or the cells' projected tips about their centre */
    v->cx = v->cy = v->half = 0;
    v->sphere = f->geometry == CL_FRAMES_SPHERE && f->radius > 0;
    if (v->sphere) v->half = f->radius + d0;
    else {
        double mnx = INFINITY, mxx = -INFINITY, mny = INFINITY, mxy = -INFINITY;
        for (size_t i = 0; i < c->n; i++) {
            double px = dot3(c->x + 3 * i, right), py = dot3(c->x + 3 * i, up),
                   r = 0.5 * (c->l[i] + d0);
            mnx = fmin(mnx, px - r);
            mxx = fmax(mxx, px + r);
            mny = fmin(mny, py - r);
            mxy = fmax(mxy, py + r);
        }
        if (c->n) {
            v->cx = 0.5 * (mnx + mxx);
            v->cy = 0.5 * (mny + mxy);
            v->half = 0.5 * fmax(mxx - mnx, mxy - mny) + d0;
        }
        if (v->half <= 0) v->half = 10;
    }
    double margin = 0.06 * H;
    v->scale = (H - 2 * margin) / (2 * v->half);
    v->ox = H / 2.0;
    v->oy = H / 2.0 + 0.02 * H;
}

static void draw_sphere(cairo_t *cr, const cl_frames *f, const view_frame *v)
{
    double ox = v->ox, oy = v->oy, scale = v->scale;
    cairo_pattern_t *pat = cairo_pattern_create_radial(
        ox - 0.3 * f->radius * scale, oy - 0.3 * f->radius * scale, 0, ox, oy, f->radius * scale);
    cairo_pattern_add_color_stop_rgb(pat, 0, 0.93, 0.93, 0.93);
    cairo_pattern_add_color_stop_rgb(pat, 1, 0.62, 0.62, 0.62);
    cairo_arc(cr, ox, oy, f->radius * scale, 0, 2 * M_PI);
    cairo_set_source(cr, pat);
    cairo_fill(cr);
    cairo_pattern_destroy(pat);
}

/* every visible cell, back to front, coloured by val on [lo, hi] */
static void draw_cells(cairo_t *cr, const cl_frames *f, const cl_frame_cells *c,
                       const cl_render_opts *o, const view_frame *v, const double *val, double lo,
                       double hi, order_key *key, double d0)
{
    const double *dv = o->view, *right = v->right, *up = v->up;
    double ox = v->ox, oy = v->oy, scale = v->scale, cx = v->cx, cy = v->cy;
    size_t nk = 0;
    for (size_t i = 0; i < c->n; i++) {
        double depth = dot3(c->x + 3 * i, dv);
        if (v->sphere && depth < -0.5 * d0) continue; /* behind the sphere */
        key[nk].depth = depth;
        key[nk++].i = i;
    }
    qsort(key, nk, sizeof *key, by_depth);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (size_t s = 0; s < nk; s++) {
        size_t i = key[s].i;
        const double *x = c->x + 3 * i, *u = c->u + 3 * i;
        double hl = 0.5 * c->l[i];
        double ax = ox + scale * (dot3(x, right) - hl * dot3(u, right) - cx),
               ay = oy - scale * (dot3(x, up) - hl * dot3(u, up) - cy);
        double bx = ox + scale * (dot3(x, right) + hl * dot3(u, right) - cx),
               by = oy - scale * (dot3(x, up) + hl * dot3(u, up) - cy);
        double rgb[3], shade = v->sphere ? 0.55 + 0.45 * fmax(0.0, key[s].depth / f->radius) : 1.0;
        colormap(o->color, (val[i] - lo) / (hi - lo), rgb);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        cairo_set_source_rgb(cr, 0.1 * shade, 0.1 * shade, 0.1 * shade);
        cairo_set_line_width(cr, d0 * scale);
        cairo_stroke_preserve(cr);
        cairo_set_source_rgb(cr, rgb[0] * shade, rgb[1] * shade, rgb[2] * shade);
        cairo_set_line_width(cr, fmax(d0 * scale - 2.0, 0.6 * d0 * scale));
        cairo_stroke(cr);
    }
}

const double cl_glyph_plus_half[3] = {0.95, 0.10, 0.85};
const double cl_glyph_minus_half[3] = {0.00, 0.85, 0.95};
const double cl_glyph_plus_one[3] = {1.00, 0.60, 0.00};

/* a point of the picture: x (um) projected */
static void to_screen(const view_frame *v, const double x[3], double *sx, double *sy)
{
    *sx = v->ox + v->scale * (dot3(x, v->right) - v->cx);
    *sy = v->oy - v->scale * (dot3(x, v->up) - v->cy);
}

/* a glyph's frame: its centre, two unit tangents and its size L (um) */
typedef struct {
    double x[3], t1[3], t2[3], L;
    const view_frame *v;
} glyph_frame;

/* the point (a, b) L of the glyph's tangent plane, on the picture */
static void glyph_point(const glyph_frame *g, double a, double b, double *sx, double *sy)
{
    double p[3];
    for (int d = 0; d < 3; d++) p[d] = g->x[d] + g->L * (a * g->t1[d] + b * g->t2[d]);
    to_screen(g->v, p, sx, sy);
}

/* a circle of radius r (units of L) about the glyph's centre as a closed path */
static void glyph_circle(cairo_t *cr, const glyph_frame *g, double r)
{
    for (int k = 0; k < 48; k++) {
        double a = 2 * M_PI * k / 48, sx, sy;
        glyph_point(g, r * cos(a), r * sin(a), &sx, &sy);
        if (k) cairo_line_to(cr, sx, sy);
        else cairo_move_to(cr, sx, sy);
    }
    cairo_close_path(cr);
}

/* a segment from radius r0 to r1 (units of L) at angle a, as a path */
static void glyph_ray(cairo_t *cr, const glyph_frame *g, double a, double r0, double r1)
{
    double sx, sy;
    glyph_point(g, r0 * cos(a), r0 * sin(a), &sx, &sy);
    cairo_move_to(cr, sx, sy);
    glyph_point(g, r1 * cos(a), r1 * sin(a), &sx, &sy);
    cairo_line_to(cr, sx, sy);
}

/* strokes the current path twice: a black outline 2.5 pixels wider, then rgb w wide */
static void outlined_stroke(cairo_t *cr, const double rgb[3], double w)
{
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, w + 2.5);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_set_line_width(cr, w);
    cairo_stroke(cr);
}

/* fills the current path with rgb, outlined in black */
static void outlined_fill(cairo_t *cr, const double rgb[3])
{
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
}

static const double *glyph_colour(double q)
{
    return q == 0.5 ? cl_glyph_plus_half : q < 0 ? cl_glyph_minus_half : cl_glyph_plus_one;
}

/* which of the legend's three classes a charge is in: +1/2, negative, other positive */
static int glyph_class(double q) { return q == 0.5 ? 0 : q < 0 ? 1 : 2; }

/* the comet of a +1/2: a round head at the defect, tapering to its tail along t1 */
static void draw_comet(cairo_t *cr, const glyph_frame *g)
{
    double r = 0.35, tip = 1.8, beta = acos(r / tip), sx, sy;
    glyph_point(g, tip, 0, &sx, &sy);
    cairo_move_to(cr, sx, sy);
    for (int k = 0; k <= 40; k++) {
        double a = beta + (2 * M_PI - 2 * beta) * k / 40;
        glyph_point(g, r * cos(a), r * sin(a), &sx, &sy);
        cairo_line_to(cr, sx, sy);
    }
    cairo_close_path(cr);
    outlined_fill(cr, cl_glyph_plus_half);
}

/* the body of a glyph of charge q and kind (its centre dot comes later) */
static void draw_glyph_body(cairo_t *cr, const glyph_frame *g, double q, int64_t kind, double w)
{
    const double *rgb = glyph_colour(q);
    if (q == 0.5) {
        draw_comet(cr, g);
        return;
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    if (q < 0) { /* a -n/2 defect's director has n + 2 arms */
        int arms = (int)lround(2 - 2 * q);
        for (int k = 0; k < arms; k++) glyph_ray(cr, g, M_PI / 2 + 2 * M_PI * k / arms, 0, 1.0);
        outlined_stroke(cr, rgb, w);
        return;
    }
    glyph_circle(cr, g, 0.7);
    outlined_stroke(cr, rgb, w);
    if (q == 1 && kind == 1) /* aster: spokes outward */
        for (int k = 0; k < 8; k++) {
            glyph_ray(cr, g, 2 * M_PI * k / 8, 0.95, 1.35);
            outlined_stroke(cr, rgb, 0.7 * w);
        }
    if (q == 1 && kind == 2) { /* vortex: a second ring inside */
        glyph_circle(cr, g, 0.4);
        outlined_stroke(cr, rgb, 0.7 * w);
    }
    if (q != 1) {
        char label[32];
        double sx, sy;
        snprintf(label, sizeof label, "%+g", q);
        glyph_point(g, 0.9, -0.9, &sx, &sy);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_font_size(cr, 13);
        cairo_move_to(cr, sx, sy);
        cairo_show_text(cr, label);
    }
}

/* the glyph's frame at defect i: t1 its comet direction for a +1/2, else
 * the surface's first basis vector (x-hat, or theta-hat on a sphere) */
static void glyph_frame_at(const cl_frames *f, const cl_frame_defects *d, size_t i,
                           const view_frame *v, double L, glyph_frame *g)
{
    double n[3] = {0, 0, 1}, zero[3] = {0, 0, 0};
    const double *x = d->x + 3 * i, *p = d->p + 3 * i;
    memcpy(g->x, x, sizeof g->x);
    g->L = L;
    g->v = v;
    if (v->sphere) {
        double r = sqrt(dot3(x, x));
        for (int k = 0; k < 3; k++) n[k] = r > 0 ? x[k] / r : (k == 2);
    }
    if (d->q[i] == 0.5 && isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]))
        memcpy(g->t1, p, sizeof g->t1);
    else if (v->sphere) cl_reference_direction(f->geometry, x, zero, g->t1);
    else {
        g->t1[0] = 1;
        g->t1[1] = g->t1[2] = 0;
    }
    g->t2[0] = n[1] * g->t1[2] - n[2] * g->t1[1];
    g->t2[1] = n[2] * g->t1[0] - n[0] * g->t1[2];
    g->t2[2] = n[0] * g->t1[1] - n[1] * g->t1[0];
}

/* the glyphs' size L in pixels: 1.5 cell diameters, within 2-4.5% of the picture's height */
static double glyph_pixels(const view_frame *v, double d0, int H)
{
    double lo = fmax(10.0, 0.02 * H), hi = fmax(10.0, 0.045 * H);
    return fmin(fmax(1.5 * d0 * v->scale, lo), hi);
}

/* every defect on the visible side: the bodies, then the centre dots; returns how many,
   and how many of each class in count */
static size_t draw_defects(cairo_t *cr, const cl_frames *f, const cl_frame_defects *d,
                           const view_frame *v, const double *dv, double d0, int H, size_t count[3])
{
    double Lpx = glyph_pixels(v, d0, H), w = fmax(2.5, 0.16 * Lpx);
    size_t drawn = 0;
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < d->n; i++) {
            if (!isfinite(d->q[i]) || d->q[i] == 0) continue;
            if (v->sphere && dot3(d->x + 3 * i, dv) <= 0) continue; /* the far side */
            glyph_frame g;
            glyph_frame_at(f, d, i, v, Lpx / v->scale, &g);
            if (pass == 0) {
                draw_glyph_body(cr, &g, d->q[i], d->kind[i], w);
                count[glyph_class(d->q[i])]++;
                drawn++;
                continue;
            }
            double sx, sy, r = (d->q[i] == 0.5 ? 0.35 : d->q[i] < 0 ? 0.28 : 0.2) * Lpx;
            to_screen(v, d->x + 3 * i, &sx, &sy);
            cairo_new_path(cr);
            cairo_arc(cr, sx, sy, fmax(r, 3.5), 0, 2 * M_PI);
            outlined_fill(cr, glyph_colour(d->q[i]));
        }
    return drawn;
}

/* what the glyphs mean and how many of each are drawn, under the colour bar, when there is room */
static void glyph_legend(cairo_t *cr, const size_t count[3], double x0, double y0, int H)
{
    static const char *const label[3] = {"+1/2", "-1/2", "+1"};
    static const double q[3] = {0.5, -0.5, 1};
    if (H < 400) return;
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 12);
    for (int k = 0; k < 3; k++) {
        double y = y0 + 0.035 * H * k, r = 5;
        cairo_new_path(cr);
        cairo_arc(cr, x0 + r, y - 4, r, 0, 2 * M_PI);
        outlined_fill(cr, glyph_colour(q[k]));
        char s[48];
        snprintf(s, sizeof s, "%s: %zu", label[k], count[k]);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_move_to(cr, x0 + 2 * r + 6, y);
        cairo_show_text(cr, s);
    }
}

static void draw_title(cairo_t *cr, size_t k, const cl_frame_cells *c)
{
    char title[160];
    snprintf(title, sizeof title, "frame %zu   t = %.3f h   %zu cells", k, c->time, c->n);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 15);
    cairo_move_to(cr, 10, 22);
    cairo_show_text(cr, title);
}

/* the picture at out, through a temporary file */
static int write_png(cairo_surface_t *surf, const char *out, cl_error *err)
{
    char *tmp = cl_strdupf("%s.tmp.%ld.png", out, (long)getpid());
    if (!tmp) return cl_fail(err, CL_ENOMEM, "out of memory");
    cairo_status_t st = cairo_surface_write_to_png(surf, tmp);
    int rc = 0;
    if (st != CAIRO_STATUS_SUCCESS) {
        unlink(tmp);
        rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write the PNG: %s",
                        cairo_status_to_string(st));
    } else rc = cl_publish_file(tmp, out, err);
    free(tmp);
    return rc;
}

int cl_render_png(const cl_frames *f, const cl_frame_cells *c, size_t k,
                  const cl_frame_defects *defects, const cl_render_opts *o, const char *out,
                  size_t *marked, cl_error *err)
{
    if (marked) *marked = 0;
    if (o->hide_defects) defects = NULL;
    int H = o->size > 0 ? o->size : 800, bar = H / 6 > 110 ? H / 6 : 110, W = H + bar;
    double d0 = o->diameter > 0 ? o->diameter : f->diameter;
    double *val = malloc((c->n ? c->n : 1) * sizeof *val);
    order_key *key = malloc((c->n ? c->n : 1) * sizeof *key);
    if (!val || !key) {
        free(val);
        free(key);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    int rc = cl_cell_values(f, c, o->color, val, err);
    if (rc) {
        free(val);
        free(key);
        return rc;
    }
    double lo = o->lo, hi = o->hi;
    if (!(hi > lo)) cl_color_range(f, o->color, val, c->n, &lo, &hi);
    view_frame v;
    frame_view(f, c, o->view, d0, H, &v);

    cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(surf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    if (v.sphere) draw_sphere(cr, f, &v);
    draw_cells(cr, f, c, o, &v, val, lo, hi, key, d0);
    size_t count[3] = {0, 0, 0};
    size_t nmarked = defects ? draw_defects(cr, f, defects, &v, o->view, d0, H, count) : 0;
    if (marked) *marked = nmarked;
    colour_bar(cr, o->color, lo, hi, H + 0.2 * bar, 0.15 * H, 0.22 * bar, 0.7 * H);
    if (defects) glyph_legend(cr, count, H + 0.12 * bar, 0.9 * H, H);
    draw_title(cr, k, c);
    cairo_status_t drawn = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_flush(surf);
    free(val);
    free(key);
    if (drawn == CAIRO_STATUS_SUCCESS) drawn = cairo_surface_status(surf);
    if (drawn != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(surf);
        return cl_fail_at(err, drawn == CAIRO_STATUS_NO_MEMORY ? CL_ENOMEM : CL_EINTERNAL, out, 0,
                          0, "cannot draw frame %zu (%d x %d pixels): cairo: %s", k, W, H,
                          cairo_status_to_string(drawn));
    }
    rc = write_png(surf, out, err);
    cairo_surface_destroy(surf);
    return rc;
}
