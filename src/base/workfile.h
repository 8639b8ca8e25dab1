/* workfile.h: a file written under a working name and published over its
 * final name, so that a reader never sees it half-written (GROMACS-style:
 * fsync the file, rename it into place, fsync the directory), and so that a
 * link planted in the folder cannot redirect the writes.
 *
 * The working name is FINAL.tmp.XXXXXX with six random characters, created
 * with O_CREAT | O_EXCL | O_NOFOLLOW: it cannot be guessed in advance, and a
 * symbolic link already at it is refused (the creation retries another name)
 * rather than followed. The descriptor stays open while the file is written;
 * whatever opens the file again (HDF5 opens files by name) goes through
 * /proc/self/fd/N, which is the same file whatever has since happened to its
 * name. Publishing renames it over FINAL, which replaces a link found there
 * instead of writing through it, and only after checking that the working
 * name still is this file (a name swapped for a link is refused).
 *
 * Without /proc (rare on Linux), `via` is the working name itself. */
#ifndef CL_WORKFILE_H
#define CL_WORKFILE_H
#include "../core/error.h"
#include <stddef.h>

typedef struct {
    int fd; /* -1 once published or discarded */
    char *name; /* the working file's path, for messages and the rename */
    char via[40]; /* the path that opens this very file: /proc/self/fd/N */
} cl_workfile;

/* The suffix working names carry after the final name (".tmp."), so that the
 * working files of a killed writer can be found by prefix. */
#define CL_WORKFILE_SUFFIX ".tmp."

/* Creates the working file of final_path (mode 0644 less the umask). */
int cl_workfile_create(cl_workfile *w, const char *final_path, cl_error *err);
/* 0 when its working name still names it, else CL_EIO saying so. */
int cl_workfile_check(const cl_workfile *w, const char *final_path, cl_error *err);
/* fsyncs it, checks its name still names it, renames it over final_path,
 * fsyncs the folder; closes it either way (discarding it on failure). */
int cl_workfile_publish(cl_workfile *w, const char *final_path, cl_error *err);
/* Removes the working file (if its name still names it) and closes it. */
void cl_workfile_discard(cl_workfile *w);
/* The path that opens this very file (via, or the name without /proc). */
const char *cl_workfile_path(const cl_workfile *w);
/* Writes all of data to it; 0 or CL_EIO naming it. */
int cl_workfile_write(cl_workfile *w, const void *data, size_t len, cl_error *err);

/* The whole of data published at path through a working file: a reader sees
 * the old file or the new one, never a part, and never a planted link's
 * target. durable: fsync the file and its folder (0: the caller syncs many
 * files at once, e.g. with syncfs). */
int cl_write_file_whole(const char *path, const void *data, size_t len, int durable, cl_error *err);

/* In err's file and message, every occurrence of from replaced by to (a
 * /proc/self/fd path by the name a user knows). */
void cl_error_rename_path(cl_error *err, const char *from, const char *to);
#endif
