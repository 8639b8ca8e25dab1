/* rundir.h: a run directory opened once and held while a job works in it.
 *
 * A path checked and then used by name can change in between: a colleague
 * (or a script) who can write to runs/ may swap the job's directory for a
 * link to somewhere else while the job runs. So the directory is opened once,
 * component by component with O_NOFOLLOW | O_DIRECTORY from runs/ down (a
 * link on the way is refused, not followed), and every file of the job is
 * then reached through /proc/self/fd/N/NAME: the directory that was checked,
 * whatever has happened to its name since. Messages show the directory's
 * own name (cl_rundir_unmask), not the /proc path.
 *
 * Without /proc (rare on Linux) the checked path itself is used. */
#ifndef CL_RUNDIR_H
#define CL_RUNDIR_H
#include "../core/error.h"

typedef struct {
    int fd; /* -1 when closed */
    char via[40]; /* /proc/self/fd/N, or "" without /proc */
    char *shown; /* the directory's path as a user knows it */
} cl_rundir;

/* Opens folder/stored (stored: runs/NAME..., well formed as runpath.h
 * says), each component from runs/ on with O_NOFOLLOW, making missing ones
 * when make; refused (CL_EINPUT naming row, nothing made) when one is a link
 * or not a directory. */
int cl_rundir_open(const char *folder, const char *stored, int make, const char *row, cl_rundir *d,
                   cl_error *err);
/* A directory a user named (colony simulate --out): made when missing (mkdir
 * -p) and held; links on its way are the user's own and are followed. */
int cl_rundir_open_given(const char *dir, cl_rundir *d, cl_error *err);
/* The path that reaches the held directory (via, or shown without /proc). */
const char *cl_rundir_path(const cl_rundir *d);
/* err's file and message with the /proc path replaced by the directory's name. */
void cl_rundir_unmask(const cl_rundir *d, cl_error *err);
void cl_rundir_close(cl_rundir *d);
#endif
