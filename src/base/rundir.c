/* rundir.c: run directories opened once and held (rundir.h). */
#include "rundir.h"
#include "fsutil.h"
#include "runpath.h"
#include "strbuf.h"
#include "textsafe.h"
#include "workfile.h"
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* d holding fd, shown as shown (taken) */
static void hold(cl_rundir *d, int fd, char *shown)
{
    d->fd = fd;
    d->shown = shown;
    snprintf(d->via, sizeof d->via, "/proc/self/fd/%d", fd);
    struct stat a, b;
    if (stat(d->via, &b) != 0 || fstat(fd, &a) != 0 || a.st_ino != b.st_ino || a.st_dev != b.st_dev)
        d->via[0] = 0; /* no /proc: the checked path reaches it */
}

/* the component name (n bytes) opened under at, made first when make */
static int open_component(int at, const char *name, int make, int *missing)
{
    int fd = openat(at, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT) {
        *missing = 1;
        if (!make || (mkdirat(at, name, 0777) != 0 && errno != EEXIST)) return -1;
        fd = openat(at, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    }
    return fd;
}

int cl_rundir_open(const char *folder, const char *stored, int make, const char *row, cl_rundir *d,
                   cl_error *err)
{
    memset(d, 0, sizeof *d);
    d->fd = -1;
    cl_text_shown t = {0};
    if (!cl_runpath_well_formed(stored)) {
        int rc = cl_fail(err, CL_EINPUT,
                         "%s: path '%s' is refused: expected runs/NAME relative to the database's "
                         "folder; the job is left as it is",
                         row, cl_text_show(&t, stored));
        cl_text_shown_free(&t);
        return rc;
    }
    char *shown = cl_strdupf("%s/%s", folder, stored), *rest = strdup(stored);
    int at = open(folder, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (!shown || !rest || at < 0) {
        int rc = at < 0 ? cl_fail_at(err, CL_EIO, folder, 0, 0, "cannot open the folder: %s",
                                     strerror(errno))
                        : cl_fail(err, CL_ENOMEM, "out of memory");
        if (at >= 0) close(at);
        free(shown);
        free(rest);
        return rc;
    }
    int rc = 0;
    char *save = NULL;
    for (char *c = strtok_r(rest, "/", &save); c && !rc; c = strtok_r(NULL, "/", &save)) {
        int missing = 0, e;
        int fd = open_component(at, c, make, &missing);
        e = errno;
        close(at);
        at = fd;
        if (fd >= 0) continue;
        if (missing && !make) rc = cl_fail(err, CL_EINPUT, "%s: %s is missing", row, shown);
        else if (e == ELOOP || e == ENOTDIR)
            rc = cl_fail(err, CL_EINPUT,
                         "%s: path '%s' is refused: its component '%s' is %s (a run directory "
                         "lies under runs/ of the database's folder, with no symbolic link on the "
                         "way); the job is left as it is",
                         row, cl_text_show(&t, stored), cl_text_show(&t, c),
                         e == ELOOP ? "a symbolic link" : "not a directory");
        else rc = cl_fail_at(err, CL_EIO, shown, 0, 0, "cannot open: %s", strerror(e));
    }
    cl_text_shown_free(&t);
    free(rest);
    if (rc) {
        if (at >= 0) close(at);
        free(shown);
        return rc;
    }
    hold(d, at, shown);
    return 0;
}

int cl_rundir_open_given(const char *dir, cl_rundir *d, cl_error *err)
{
    memset(d, 0, sizeof *d);
    d->fd = -1;
    int rc = cl_mkdir_p(dir, err);
    if (rc) return rc;
    char *shown = strdup(dir);
    if (!shown) return cl_fail(err, CL_ENOMEM, "out of memory");
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        rc = cl_fail_at(err, CL_EIO, dir, 0, 0, "cannot open the directory: %s", strerror(errno));
        free(shown);
        return rc;
    }
    hold(d, fd, shown);
    return 0;
}

const char *cl_rundir_path(const cl_rundir *d) { return d->via[0] ? d->via : d->shown; }

void cl_rundir_unmask(const cl_rundir *d, cl_error *err)
{
    if (!d->via[0] || !d->shown || !err) return;
    char from[48], *to = cl_strdupf("%s/", d->shown);
    snprintf(from, sizeof from, "%s/", d->via);
    if (to) cl_error_rename_path(err, from, to); /* its files (fd 7's, not fd 71's) */
    free(to);
    if (!strcmp(err->file, d->via)) snprintf(err->file, sizeof err->file, "%s", d->shown);
}

void cl_rundir_close(cl_rundir *d)
{
    if (d->fd >= 0 && d->shown) close(d->fd); /* only what cl_rundir_open* opened */
    free(d->shown);
    memset(d, 0, sizeof *d);
    d->fd = -1;
}
