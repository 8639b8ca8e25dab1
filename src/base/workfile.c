/* workfile.c: working files that a planted link cannot redirect
 * (workfile.h). A failure is CL_EIO naming the path and strerror; an
 * injected failure (fault.h, tests only) reads as EIO. */
#include "workfile.h"
#include "fault.h"
#include "strbuf.h"
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static int injected(const char *what)
{
    if (!cl_fault_io(what)) return 0;
    errno = EIO;
    return 1;
}

/* six characters no one can guess: the kernel's random bytes, else the clock and pid */
static void random_tail(char out[7])
{
    static const char A[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    unsigned char b[6];
    if (getrandom(b, sizeof b, GRND_NONBLOCK) != (ssize_t)sizeof b) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        unsigned long x = (unsigned long)ts.tv_nsec ^ ((unsigned long)getpid() << 20) ^
                          (unsigned long)ts.tv_sec * 2654435761UL;
        for (int i = 0; i < 6; i++, x = x * 6364136223846793005UL + 1442695040888963407UL)
            b[i] = (unsigned char)(x >> 33);
    }
    for (int i = 0; i < 6; i++) out[i] = A[b[i] % (sizeof A - 1)];
    out[6] = 0;
}

/* whether path (not followed) is the file open at fd */
static int names_fd(const char *path, int fd)
{
    struct stat a, b;
    return fstat(fd, &a) == 0 && lstat(path, &b) == 0 && S_ISREG(b.st_mode) &&
           a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

/* whether via (/proc/self/fd/N) opens fd's file: looked at once per process */
static int proc_reaches(int fd, const char *via)
{
    static int known = -1;
    if (known < 0) {
        struct stat a, b;
        known = stat(via, &b) == 0 && fstat(fd, &a) == 0 && a.st_ino == b.st_ino &&
                a.st_dev == b.st_dev;
    }
    return known;
}

int cl_workfile_create(cl_workfile *w, const char *final_path, cl_error *err)
{
    memset(w, 0, sizeof *w);
    w->fd = -1;
    for (int tries = 0; tries < 64; tries++) {
        char tail[7];
        random_tail(tail);
        char *name = cl_strdupf("%s" CL_WORKFILE_SUFFIX "%s", final_path, tail);
        if (!name) return cl_fail(err, CL_ENOMEM, "out of memory");
        int fd = open(name, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd >= 0) {
            w->fd = fd;
            w->name = name;
            snprintf(w->via, sizeof w->via, "/proc/self/fd/%d", fd);
            if (!proc_reaches(fd, w->via)) w->via[0] = 0; /* no /proc: the name opens it */
            return 0;
        }
        int e = errno;
        if (e != EEXIST) {
            int rc = cl_fail_at(err, CL_EIO, name, 0, 0, "cannot create: %s", strerror(e));
            free(name);
            return rc;
        }
        free(name); /* taken (or a planted link): another name */
    }
    return cl_fail_at(err, CL_EIO, final_path, 0, 0,
                      "cannot create a working file beside it: every name tried was taken");
}

const char *cl_workfile_path(const cl_workfile *w) { return w->via[0] ? w->via : w->name; }

int cl_workfile_write(cl_workfile *w, const void *data, size_t len, cl_error *err)
{
    const char *p = data;
    for (size_t off = 0; off < len;) {
        ssize_t k = injected("write") ? -1 : write(w->fd, p + off, len - off);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0)
            return cl_fail_at(err, CL_EIO, w->name, 0, 0, "cannot write: %s",
                              k < 0 ? strerror(errno) : "no progress");
        off += (size_t)k;
    }
    return 0;
}

static void fsync_folder(const char *path)
{
    char *copy = strdup(path);
    if (!copy) return;
    int fd = open(dirname(copy), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
    free(copy);
}

int cl_workfile_check(const cl_workfile *w, const char *final_path, cl_error *err)
{
    if (w->fd >= 0 && w->name && names_fd(w->name, w->fd)) return 0;
    return cl_fail_at(err, CL_EIO, w->name ? w->name : final_path, 0, 0,
                      "the working file was replaced while it was written (by a link or another "
                      "file): not published, %s left as it was",
                      final_path);
}

static int publish(cl_workfile *w, const char *final_path, int durable, cl_error *err)
{
    int rc = 0;
    if (durable && (injected("fsync") || fsync(w->fd) != 0))
        rc = cl_fail_at(err, CL_EIO, w->name, 0, 0, "cannot fsync: %s", strerror(errno));
    else if ((rc = cl_workfile_check(w, final_path, err)) != 0) {
    } else if (injected("rename") || rename(w->name, final_path) != 0)
        rc = cl_fail_at(err, CL_EIO, final_path, 0, 0, "cannot rename into place: %s",
                        strerror(errno));
    else if (!names_fd(final_path, w->fd)) {
        /* swapped between the check and the rename: what was renamed is not this file */
        unlink(final_path);
        rc = cl_fail_at(err, CL_EIO, w->name, 0, 0,
                        "the working file was replaced while it was published (by a link or "
                        "another file): %s removed, not published",
                        final_path);
    }
    if (rc) {
        cl_workfile_discard(w);
        return rc;
    }
    if (durable) fsync_folder(final_path);
    close(w->fd);
    w->fd = -1;
    free(w->name);
    w->name = NULL;
    return 0;
}

int cl_workfile_publish(cl_workfile *w, const char *final_path, cl_error *err)
{
    return publish(w, final_path, 1, err);
}

void cl_workfile_discard(cl_workfile *w)
{
    if (w->fd >= 0) {
        if (w->name && names_fd(w->name, w->fd)) unlink(w->name);
        close(w->fd);
    }
    w->fd = -1;
    free(w->name);
    w->name = NULL;
    w->via[0] = 0;
}

int cl_write_file_whole(const char *path, const void *data, size_t len, int durable, cl_error *err)
{
    cl_workfile w;
    int rc = cl_workfile_create(&w, path, err);
    if (!rc) rc = cl_workfile_write(&w, data, len, err);
    if (!rc) return publish(&w, path, durable, err);
    cl_workfile_discard(&w);
    return rc;
}

/* s with each from replaced by to, into a buffer of size n */
static void replace_in(char *s, size_t n, const char *from, const char *to)
{
    size_t lf = strlen(from);
    if (!lf || !strstr(s, from)) return;
    cl_strbuf b = {0};
    for (const char *p = s, *q; *p; p = q + lf) {
        if (!(q = strstr(p, from))) {
            cl_strbuf_add(&b, p);
            break;
        }
        /* "/proc/self/fd/4" is not the start of "/proc/self/fd/40" */
        int whole = !(q[lf] >= '0' && q[lf] <= '9');
        cl_strbuf_addf(&b, "%.*s%s", (int)(q - p), p, whole ? to : from);
        if (!q[lf]) break;
    }
    char *t = cl_strbuf_take(&b);
    if (t) snprintf(s, n, "%s", t);
    free(t);
}

void cl_error_rename_path(cl_error *err, const char *from, const char *to)
{
    if (!err || !from || !from[0]) return;
    replace_in(err->file, sizeof err->file, from, to);
    replace_in(err->msg, sizeof err->msg, from, to);
}
