/* movie.c: a result's frames drawn in turn (one colour scale for a movie of
 * pressures: the last frame's), and their movie encoded by ffmpeg in a child
 * process started without a shell. The only process control of the view
 * layer. */
#include "movie.h"
#include "../base/fsutil.h"
#include "../base/strbuf.h"
#include <errno.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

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
static char *frame_path(const cl_render_request *r, size_t k)
{
    if (r->movie) return cl_strdupf("%s/frame-%04zu.png", r->movie, k);
    if (r->out) return cl_strdupf("%s", r->out);
    const char *slash = strrchr(r->file, '/');
    return cl_strdupf("%.*s/frame-%zu.png", slash ? (int)(slash - r->file) : 1,
                      slash ? r->file : ".", k);
}

/* draws the frames idx[0..n), each with its defects when ix has them */
static int draw(const cl_render_request *r, const cl_render_opts *o, const cl_frames *f,
                const cl_defect_index *ix, const size_t *idx, size_t n, cl_render_done *d,
                cl_error *err)
{
    int rc = 0;
    for (size_t s = 0; s < n && !rc; s++) {
        cl_frame_cells c;
        cl_frame_defects fd;
        int found = 0;
        if ((rc = cl_frames_read(f, idx[s], &c, err))) break;
        if (!o->hide_defects) rc = cl_frame_defects_of(f, ix, idx[s], &fd, &found, err);
        free(d->path);
        d->path = NULL;
        if (!rc && !(d->path = frame_path(r, idx[s])))
            rc = cl_fail(err, CL_ENOMEM, "out of memory");
        if (!rc) rc = cl_render_png(f, &c, idx[s], found ? &fd : NULL, o, d->path, &d->marked, err);
        d->analysed = found;
        d->marked_frames += (size_t)found;
        d->cells = c.n;
        d->frames++;
        if (found) cl_frame_defects_free(&fd);
        cl_frame_cells_free(&c);
    }
    return rc;
}

int cl_render_frames(const cl_render_request *r, cl_render_done *d, cl_error *err)
{
    memset(d, 0, sizeof *d);
    cl_frames f;
    int rc = cl_frames_open(r->file, &f, err);
    if (rc) return rc;
    cl_render_opts o = r->o;
    size_t *idx = NULL, n = 0;
    rc = cl_frames_select(&f, r->movie ? "all" : r->frame, &idx, &n, err);
    if (!rc && !r->movie && n != 1)
        rc = cl_fail(err, CL_EINPUT,
                     "--frame takes one frame (an index, first or last); --movie draws them all");
    if (!rc && r->movie) rc = cl_mkdir_p(r->movie, err);
    if (!rc && r->movie && !(o.hi > o.lo) && o.color == CL_COLOR_PRESSURE)
        rc = movie_scale(&f, &o, err);
    cl_defect_index ix = {0};
    if (!rc && !o.hide_defects) rc = cl_defect_index_open(r->file, &ix, err);
    d->has_defects = ix.n > 0;
    if (!rc) rc = draw(r, &o, &f, &ix, idx, n, d, err);
    cl_defect_index_free(&ix);
    if (!rc && n) {
        d->first = idx[0];
        d->t = f.time[idx[0]];
    }
    free(idx);
    cl_frames_free(&f);
    return rc;
}

void cl_render_done_free(cl_render_done *d)
{
    free(d->path);
    d->path = NULL;
}

static int spawn_ffmpeg(const char *in, const char *tmp, const char *mp4, FILE *log, int *made)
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
        fprintf(log, "colony render: ffmpeg not found: PNG frames only\n");
        return 0;
    }
    int status = 0;
    if (rc == 0)
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    if (rc != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || rename(tmp, mp4) != 0) {
        fprintf(log, "colony render: ffmpeg failed on %s: PNG frames only\n", in);
        unlink(tmp);
        return 1;
    }
    *made = 1;
    return 0;
}

int cl_movie_encode(const char *dir, FILE *log, int *made, char **mp4_out)
{
    char *in = cl_strdupf("%s/frame-%%04d.png", dir), *tmp = cl_strdupf("%s/movie.mp4.tmp", dir);
    char *mp4 = cl_strdupf("%s/movie.mp4", dir);
    int rc = 1;
    *made = 0;
    if (in && tmp && mp4) rc = spawn_ffmpeg(in, tmp, mp4, log, made);
    else fprintf(log, "colony render: out of memory\n");
    free(in);
    free(tmp);
    if (*made) *mp4_out = mp4;
    else free(mp4);
    return rc;
}
