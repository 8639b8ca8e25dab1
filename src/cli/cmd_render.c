/* colony render: options for one picture or a movie of a result; the drawing
 * and the ffmpeg call are the view layer's (view/movie.h). */
#include "commands.h"
#include "../view/movie.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char RENDER_ABOUT[] =
    "Draws one particle frame as a PNG: every cell a capsule (its spherocylinder seen from the\n"
    "view direction, orthographic), back to front, on the sphere's visible half, coloured by S\n"
    "(cos 2 alpha against the scene's basis: theta-hat on a sphere, r-hat on a free colony or in\n"
    "a wall, x-hat in a channel), the growth rate, or the in-plane virial pressure (results\n"
    "written with output.stress), with a colour bar. K: an index (default -1, the last frame;\n"
    "first, last). D: the drawn diameter in um (default the cells' own). --out defaults to\n"
    "RESULT's folder, frame-K.png. --movie DIR writes every frame as DIR/frame-NNNN.png on one\n"
    "colour scale, and DIR/movie.mp4 when ffmpeg is installed. A result whose scene's\n"
    "analysis.observables named defects has its topological defects marked on every frame whose\n"
    "state was analysed (output.analysis_frames: true makes every analysed state a frame): +1/2\n"
    "a magenta comet (a dot, its tail along the comet direction), -1/2 a cyan trefoil, +1 an\n"
    "orange ring (an aster with spokes, a vortex with a second ring); --no-defects leaves them\n"
    "out (docs/viewers.md).";

typedef struct {
    const char *file, *frame, *out, *movie, *view, *color;
    cl_render_opts o;
} render_args;

/* --diameter: a positive length in um, with or without the unit */
static int parse_diameter(const char *v, void *dest, char *why, size_t size)
{
    char *end;
    double d = strtod(v, &end);
    (void)why, (void)size;
    while (*end == ' ') end++;
    if (end == v || !(d > 0) || !isfinite(d) || (*end && strcmp(end, "um"))) return -1;
    *(double *)dest = d;
    return 0;
}

static int parse_range(const char *v, void *dest, char *why, size_t size)
{
    cl_render_opts *o = dest;
    double lo, hi;
    char tail;
    (void)why, (void)size;
    if (sscanf(v, "%lf:%lf%c", &lo, &hi, &tail) != 2 || !(hi > lo)) return -1;
    o->lo = lo;
    o->hi = hi;
    return 0;
}

static double since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* what became of the defects: how many were marked, or why none were */
static void note_defects(const render_args *a, const cl_render_done *d)
{
    if (!d->has_defects) return;
    if (a->movie)
        printf("defects marked on %zu of %zu frames (the frames whose state was analysed)\n",
               d->marked_frames, d->frames);
    else if (d->analysed) printf("defects: %zu marked (on the visible side)\n", d->marked);
    else
        printf("defects: none marked: frame %zu's state was not analysed (output.analysis_frames: "
               "true writes a frame at every analysed state)\n",
               d->first);
}

static int render(render_args *a)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    cl_error err;
    cl_error_clear(&err);
    cl_render_request r = {a->file, a->frame, a->out, a->movie, a->o};
    cl_render_done d;
    int rc = cl_render_frames(&r, &d, &err);
    double wall = since(&t0);
    if (rc) cli_report(&err);
    else if (a->movie) {
        printf("rendered %zu frames of %s into %s/frame-NNNN.png in %.3f s\n", d.frames, a->file,
               a->movie, wall);
        int made;
        char *mp4 = NULL;
        rc = cl_movie_encode(a->movie, stderr, &made, &mp4);
        if (made) printf("movie: %s\n", mp4);
        free(mp4);
    } else
        printf("rendered frame %zu of %s (t = %.4g h, %zu cells) in %.3f s: %s\n", d.first, a->file,
               d.t, d.cells, wall, d.path);
    if (!rc) note_defects(a, &d);
    cl_render_done_free(&d);
    return rc ? 1 : 0;
}

static const char RENDER_EXAMPLE[] =
    "colony render out/sphere/result.h5 --view +x --color S --out sphere.png\n"
    "colony render out/sphere/result.h5 --movie out/sphere/movie";

int cmd_render(int argc, char **argv)
{
    render_args a = {.frame = "last", .view = "+x", .color = "S", .o = {.size = 800}};
    long size = 800;
    const cli_option opts[] = {
        {"frame", 0, CLI_STRING, "K", "the frame to draw (default -1, the last)", .str = &a.frame},
        {"view", 0, CLI_STRING, "+x|-x|+y|-y|+z|-z|top", "the view direction (default +x)",
         .str = &a.view},
        {"color", 0, CLI_STRING, "S|growth|pressure", "what the colours show (default S)",
         .str = &a.color},
        {"diameter", 0, CLI_CUSTOM, "D", "the drawn diameter in um (default the cells' own)",
         .parse = parse_diameter, .dest = &a.o.diameter,
         .expects = "a positive length in um, such as 0.8 or '0.8 um'"},
        {"range", 0, CLI_CUSTOM, "LO:HI", "the colour scale's range (default the values' own)",
         .parse = parse_range, .dest = &a.o, .expects = "LO:HI with LO < HI"},
        {"size", 0, CLI_INT, "PX", "the picture's height in pixels (default 800)", .num = &size,
         .min = 100, .max = 8000},
        {"out", 0, CLI_PATH, "PNG", "the picture (default RESULT's folder, frame-K.png)",
         .str = &a.out},
        {"movie", 0, CLI_PATH, "DIR", "every frame into DIR, and DIR/movie.mp4 (not with --out)",
         .str = &a.movie},
        {"no-defects", 0, CLI_FLAG, NULL,
         "do not mark the topological defects (marked by default where the result has them)",
         .flag = &a.o.hide_defects},
        {0},
    };
    const cli_spec spec = {"colony render", "RESULT.h5",   1, 1, RENDER_ABOUT, RENDER_EXAMPLE,
                           .opts = opts,    .one = &a.file};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    a.o.size = (int)size;
    if (cl_view_parse(a.view, a.o.view)) {
        fprintf(stderr,
                "colony render: unknown view '%s' (expected +x, -x, +y, -y, +z, -z or top)\n",
                a.view);
        return 2;
    }
    if (cl_color_parse(a.color, &a.o.color)) {
        fprintf(stderr, "colony render: unknown colour '%s' (expected S, growth or pressure)\n",
                a.color);
        return 2;
    }
    if (a.movie && a.out) {
        fprintf(stderr, "colony render: --out and --movie exclude each other\n");
        return 2;
    }
    return render(&a);
}
