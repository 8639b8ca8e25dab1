/* movie.h: drawing a result's frames in turn, one picture each, and the
 * movie made of them (ffmpeg, when installed). */
#ifndef CL_MOVIE_H
#define CL_MOVIE_H
#include "render.h"
#include <stdio.h>

typedef struct {
    const char *file; /* the result */
    const char *frame; /* which frame, as cl_frames_select takes it; ignored with movie */
    const char *out; /* the picture; NULL: beside the result, frame-K.png */
    const char *movie; /* a folder: every frame as frame-NNNN.png on one colour scale */
    cl_render_opts o;
} cl_render_request;

typedef struct {
    size_t frames; /* pictures drawn */
    size_t first; /* the (first) frame drawn */
    double t; /* its time (h) */
    size_t cells; /* the last picture's cells */
    char *path; /* the last picture's path (caller frees: cl_render_done_free) */
    int has_defects; /* the result has defect tables (its analysis named defects) */
    int analysed; /* the last picture's state was analysed: its defects were known */
    size_t marked; /* defects marked on the last picture (0 with hide_defects) */
    size_t marked_frames; /* pictures with their defects known */
} cl_render_done;

/* Draws the frame asked for, or with r->movie every frame into that folder
 * (made if missing), each with the defects of its state when the result has
 * them (frame_defects.h) and r->o.hide_defects is 0. */
int cl_render_frames(const cl_render_request *r, cl_render_done *done, cl_error *err);
void cl_render_done_free(cl_render_done *d);

/* DIR/movie.mp4 from DIR/frame-NNNN.png with ffmpeg, run without a shell (a
 * folder name may hold quotes or spaces), written under a temporary name and
 * renamed. Without ffmpeg there is no movie, and log says so. 0 when the
 * movie was made or ffmpeg is missing (*made says which), 1 when ffmpeg
 * failed (said on log). */
int cl_movie_encode(const char *dir, FILE *log, int *made, char **mp4);
#endif
