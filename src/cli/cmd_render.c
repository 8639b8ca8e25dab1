#include "commands.h"
#include "../base/fsutil.h"
#include "../view/render.h"
#include "../base/strbuf.h"
#include <errno.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

static const char RENDER_ABOUT[] =
    "Draws one particle frame as a PNG: every cell a capsule (its spherocylinder seen from the\n"
    "view direction, orthographic), back to front, on the sphere's visible half, coloured by S\n"
    "(cos 2 alpha against the scene's basis: theta-hat on a sphere, r-hat on a free colony or in\n"
    "a wall, x-hat in a channel), the growth rate, or the in-plane virial pressure (results\n"
    "written with output.stress), with a colour bar. K: an index (default -1, the last frame;\n"
    "first, last). D: the drawn diameter in um (default the cells' own). --out defaults to\n"
    "RESULT's folder, frame-K.png. --movie DIR writes every frame as DIR/frame-NNNN.png on one\n"
    "colour scale, and DIR/movie.mp4 when ffmpeg is installed.";

static int spawn_ffmpeg(const char *in, const char *tmp, const char *mp4)
{
    char *args[] = {"ffmpeg",
                    "-nostdin",
                    "-y",
                    "-loglevel",
                    "error",
                    "-framerate",
                    "8",
                    "-i",
                    (char *)in,
                    "-vf",
                    "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                    "-pix_fmt",
                    "yuv420p",
                    "-f",
                    "mp4",
                    (char *)tmp,
                    NULL};
    pid_t pid;
    int rc = posix_spawnp(&pid, "ffmpeg", NULL, NULL, args, environ);
    if (rc == ENOENT) {
        fprintf(stderr, "colony render: ffmpeg not found: PNG frames only\n");
        return 0;
    }
    int status = 0;
    if (rc == 0)
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (rc != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || rename(tmp, mp4) != 0) {
        fprintf(stderr, "colony render: ffmpeg failed on %s: PNG frames only\n", in);
        unlink(tmp);
        return 1;
    }
    return 0;
}

/* DIR/movie.mp4 from DIR/frame-NNNN.png with ffmpeg, run without a shell (a
 * folder name may hold quotes or spaces), written under a temporary name. */
static int make_movie(const char *dir)
{
    char *in = cl_strdupf("%s/frame-%%04d.png", dir), *tmp = cl_strdupf("%s/movie.mp4.tmp", dir);
    char *mp4 = cl_strdupf("%s/movie.mp4", dir);
    int rc = 1;
    if (in && tmp && mp4) rc = spawn_ffmpeg(in, tmp, mp4);
    else fprintf(stderr, "colony render: out of memory\n");
    if (!rc && access(mp4, F_OK) == 0) printf("movie: %s\n", mp4);
    free(in);
    free(tmp);
    free(mp4);
    return rc;
}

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

/* one colour scale for a movie of pressures: the last frame's */
static int movie_scale(const cl_frames *f, cl_render_opts *o, cl_error *err)
{
    cl_frame_cells c;
    int rc = cl_frames_read(f, f->nframes - 1, &c, err);
    if (rc) return rc;
    double *v = malloc((c.n ? c.n : 1) * sizeof *v);
    if (!v) rc = cl_fail(err, CL_ENOMEM, "out of memory");
    else if (!(rc = cl_cell_values(f, &c, o->color, v, err)))
        cl_color_range(f, o->color, v, c.n, &o->lo, &o->hi);
    free(v);
    cl_frame_cells_free(&c);
    return rc;
}

/* where frame k is drawn (caller frees) */
static char *frame_path(const render_args *a, size_t k)
{
    if (a->movie) return cl_strdupf("%s/frame-%04zu.png", a->movie, k);
    if (a->out) return cl_strdupf("%s", a->out);
    const char *slash = strrchr(a->file, '/');
    return cl_strdupf("%.*s/frame-%zu.png", slash ? (int)(slash - a->file) : 1,
                      slash ? a->file : ".", k);
}

/* draws the frames idx[0..n); *path: the last picture's (caller frees) */
static int draw(const render_args *a, const cl_frames *f, const size_t *idx, size_t n,
                size_t *cells, char **path, cl_error *err)
{
    int rc = 0;
    for (size_t s = 0; s < n && !rc; s++) {
        cl_frame_cells c;
        if ((rc = cl_frames_read(f, idx[s], &c, err))) break;
        free(*path);
        if (!(*path = frame_path(a, idx[s]))) rc = cl_fail(err, CL_ENOMEM, "out of memory");
        else rc = cl_render_png(f, &c, idx[s], &a->o, *path, err);
        *cells = c.n;
        cl_frame_cells_free(&c);
    }
    return rc;
}

static double since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

static int render(render_args *a)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    cl_error err;
    cl_error_clear(&err);
    cl_frames f;
    if (cl_frames_open(a->file, &f, &err)) {
        cli_report(&err);
        return 1;
    }
    size_t *idx = NULL, n = 0, cells = 0;
    char *path = NULL;
    int rc = cl_frames_select(&f, a->movie ? "all" : a->frame, &idx, &n, &err);
    if (!rc && !a->movie && n != 1)
        rc = cl_fail(&err, CL_EINPUT,
                     "--frame takes one frame (an index, first or last); --movie draws them all");
    if (!rc && a->movie) rc = cl_mkdir_p(a->movie, &err);
    if (!rc && a->movie && !(a->o.hi > a->o.lo) && a->o.color == CL_COLOR_PRESSURE)
        rc = movie_scale(&f, &a->o, &err);
    if (!rc) rc = draw(a, &f, idx, n, &cells, &path, &err);
    double wall = since(&t0);
    if (rc) cli_report(&err);
    else if (a->movie) {
        printf("rendered %zu frames of %s into %s/frame-NNNN.png in %.3f s\n", n, a->file, a->movie,
               wall);
        rc = make_movie(a->movie);
    } else
        printf("rendered frame %zu of %s (t = %.4g h, %zu cells) in %.3f s: %s\n", idx[0], a->file,
               f.time[idx[0]], cells, wall, path);
    free(path);
    free(idx);
    cl_frames_free(&f);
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
