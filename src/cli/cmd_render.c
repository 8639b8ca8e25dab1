#include "commands.h"
#include "../io/fsutil.h"
#include "../io/render.h"
#include <errno.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

static void help(void)
{
    printf("usage: colony render RESULT.h5 [--frame K] [--view +x|-x|+y|-y|+z|-z|top] [--color S|growth|pressure]\n"
           "                    [--diameter D] [--range LO:HI] [--size PX] [--out PNG | --movie DIR]\n\n"
           "Draws one particle frame as a PNG: every cell a capsule (its spherocylinder seen from the view\n"
           "direction, orthographic), back to front, on the sphere's visible half, coloured by S (cos 2 alpha\n"
           "against the scene's basis: theta-hat on a sphere, r-hat on a free colony or in a wall, x-hat in a\n"
           "channel), the growth rate, or the in-plane virial pressure (results written with output.stress),\n"
           "with a colour bar. K: an index (default -1, the last frame; first, last). D: the drawn diameter in um\n"
           "(default the cells' own). --out defaults to RESULT's folder, frame-K.png. --movie DIR writes every\n"
           "frame as DIR/frame-NNNN.png on one colour scale, and DIR/movie.mp4 when ffmpeg is installed.\n\n"
           "examples:\n  colony render out/sphere/result.h5 --view +x --color S --out sphere.png\n"
           "  colony render out/sphere/result.h5 --movie out/sphere/movie\n");
}

/* DIR/movie.mp4 from DIR/frame-NNNN.png with ffmpeg, run without a shell (a
 * folder name may hold quotes or spaces), written under a temporary name. */
static int make_movie(const char *dir)
{
    char in[1200], tmp[1200], mp4[1200];
    snprintf(in, sizeof in, "%s/frame-%%04d.png", dir);
    snprintf(tmp, sizeof tmp, "%s/movie.mp4.tmp", dir);
    snprintf(mp4, sizeof mp4, "%s/movie.mp4", dir);
    char *args[] = {"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", "8", "-i", in, "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                    "-pix_fmt", "yuv420p", "-f", "mp4", tmp, NULL};
    pid_t pid;
    int rc = posix_spawnp(&pid, "ffmpeg", NULL, NULL, args, environ);
    if (rc == ENOENT) { fprintf(stderr, "colony render: ffmpeg not found: PNG frames only\n"); return 0; }
    int status = 0;
    if (rc == 0) while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (rc != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || rename(tmp, mp4) != 0) {
        fprintf(stderr, "colony render: ffmpeg failed on %s: PNG frames only\n", in);
        unlink(tmp);
        return 1;
    }
    return 0;
}

int cmd_render(int argc, char **argv)
{
    const char *file = NULL, *frame = "last", *out = NULL, *movie = NULL, *view = "+x", *color = "S";
    cl_render_opts o = {.size = 800};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { help(); return 0; }
        else if (!strcmp(argv[i], "--frame") && i + 1 < argc) frame = argv[++i];
        else if (!strcmp(argv[i], "--view") && i + 1 < argc) view = argv[++i];
        else if (!strcmp(argv[i], "--color") && i + 1 < argc) color = argv[++i];
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--movie") && i + 1 < argc) movie = argv[++i];
        else if (!strcmp(argv[i], "--diameter") && i + 1 < argc) {
            char *end;
            o.diameter = strtod(argv[++i], &end);
            while (*end == ' ') end++;
            if (end == argv[i] || !(o.diameter > 0) || (*end && strcmp(end, "um"))) {
                fprintf(stderr, "colony render: --diameter takes a positive length in um, such as 0.8 or '0.8 um'\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--range") && i + 1 < argc) {
            if (sscanf(argv[++i], "%lf:%lf", &o.lo, &o.hi) != 2 || !(o.hi > o.lo)) { fprintf(stderr, "colony render: --range takes LO:HI with LO < HI\n"); return 2; }
        } else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
            o.size = atoi(argv[++i]);
            if (o.size < 100 || o.size > 8000) { fprintf(stderr, "colony render: --size takes 100 to 8000 pixels\n"); return 2; }
        } else if (argv[i][0] == '-' || file) { fprintf(stderr, "colony render: unexpected argument '%s' (see colony render --help)\n", argv[i]); return 2; }
        else file = argv[i];
    }
    if (!file) { fprintf(stderr, "colony render: missing RESULT.h5 (see colony render --help)\n"); return 2; }
    if (cl_view_parse(view, o.view)) { fprintf(stderr, "colony render: unknown view '%s' (expected +x, -x, +y, -y, +z, -z or top)\n", view); return 2; }
    if (cl_color_parse(color, &o.color)) { fprintf(stderr, "colony render: unknown colour '%s' (expected S, growth or pressure)\n", color); return 2; }
    if (movie && out) { fprintf(stderr, "colony render: --out and --movie exclude each other\n"); return 2; }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    cl_error err;
    cl_error_clear(&err);
    cl_frames f;
    if (cl_frames_open(file, &f, &err)) { cli_report(&err); return 1; }
    size_t *idx = NULL, n = 0;
    int rc = cl_frames_select(&f, movie ? "all" : frame, &idx, &n, &err);
    if (!rc && !movie && n != 1) rc = cl_fail(&err, CL_EINPUT, "--frame takes one frame (an index, first or last); --movie draws them all");
    if (!rc && movie) rc = cl_mkdir_p(movie, &err);
    if (!rc && movie && !(o.hi > o.lo) && o.color == CL_COLOR_PRESSURE) { /* one scale for the movie: the last frame's */
        cl_frame_cells c;
        if (!(rc = cl_frames_read(&f, f.nframes - 1, &c, &err))) {
            double *v = malloc((c.n ? c.n : 1) * sizeof *v);
            if (v && !(rc = cl_cell_values(&f, &c, o.color, v, &err))) cl_color_range(&f, o.color, v, c.n, &o.lo, &o.hi);
            free(v);
            cl_frame_cells_free(&c);
        }
    }
    char path[1200];
    size_t cells = 0;
    for (size_t s = 0; s < n && !rc; s++) {
        cl_frame_cells c;
        if ((rc = cl_frames_read(&f, idx[s], &c, &err))) break;
        if (movie) snprintf(path, sizeof path, "%s/frame-%04zu.png", movie, idx[s]);
        else if (out) snprintf(path, sizeof path, "%s", out);
        else {
            const char *slash = strrchr(file, '/');
            snprintf(path, sizeof path, "%.*s/frame-%zu.png", slash ? (int)(slash - file) : 1, slash ? file : ".", idx[s]);
        }
        rc = cl_render_png(&f, &c, idx[s], &o, path, &err);
        cells = c.n;
        cl_frame_cells_free(&c);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (rc) cli_report(&err);
    else if (movie) {
        printf("rendered %zu frames of %s into %s/frame-NNNN.png in %.3f s\n", n, file, movie, wall);
        rc = make_movie(movie);
        if (!rc && access(movie, F_OK) == 0) {
            char mp4[1200];
            snprintf(mp4, sizeof mp4, "%s/movie.mp4", movie);
            if (access(mp4, F_OK) == 0) printf("movie: %s\n", mp4);
        }
    } else printf("rendered frame %zu of %s (t = %.4g h, %zu cells) in %.3f s: %s\n", idx[0], file, f.time[idx[0]], cells, wall, path);
    free(idx);
    cl_frames_free(&f);
    return rc ? 1 : 0;
}
