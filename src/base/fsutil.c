/* fsutil.c: files made durable, copied or removed (fsutil.h). A failure is
 * CL_EIO naming the path and strerror (CL_ENOMEM for memory); an injected
 * failure (fault.h, tests only) reads as EIO. The directory's fsync after a
 * rename is best effort: the file is in place once rename succeeds.
 * cl_copy_file removes a partial dst on error; cl_mkdir_p takes any existing
 * path, directory or not, as made. */
#include "fsutil.h"
#include "fault.h"
#include "strbuf.h"
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <signal.h>
#include <unistd.h>

/* tests only: an injected failure reads as EIO */
static int injected(const char *what)
{
    if (!cl_fault_io(what)) return 0;
    errno = EIO;
    return 1;
}

static int fsync_path(const char *path, int dir)
{
    int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

int cl_publish_file(const char *tmp, const char *final_path, cl_error *err)
{
    if (injected("fsync") || fsync_path(tmp, 0) != 0)
        return cl_fail_at(err, CL_EIO, tmp, 0, 0, "cannot fsync: %s", strerror(errno));
    if (injected("rename") || rename(tmp, final_path) != 0)
        return cl_fail_at(err, CL_EIO, final_path, 0, 0, "cannot rename into place: %s",
                          strerror(errno));
    char *copy = strdup(final_path);
    if (copy) {
        fsync_path(dirname(copy), 1);
        free(copy);
    }
    return 0;
}

static int make_dir(const char *path, cl_error *err)
{
    if (mkdir(path, 0777) == 0 || errno == EEXIST) return 0;
    return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot create directory: %s", strerror(errno));
}

int cl_mkdir_p(const char *dir, cl_error *err)
{
    char *buf = strdup(dir);
    if (!buf) return cl_fail(err, CL_ENOMEM, "out of memory");
    int rc = 0;
    for (char *p = buf; *p && !rc; p++) { /* each parent (not the root) first */
        if (*p != '/' || p == buf) continue;
        *p = 0;
        rc = make_dir(buf, err);
        *p = '/';
    }
    if (!rc) rc = make_dir(buf, err);
    free(buf);
    return rc;
}

int cl_copy_file(const char *src, const char *dst, int fault, cl_error *err)
{
    int in = open(src, O_RDONLY);
    if (in < 0) return cl_fail_at(err, CL_EIO, src, 0, 0, "cannot open: %s", strerror(errno));
    int out = open(dst, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0) {
        close(in);
        return cl_fail_at(err, CL_EIO, dst, 0, 0, "cannot create: %s", strerror(errno));
    }
    off_t size = lseek(in, 0, SEEK_END), done = 0;
    lseek(in, 0, SEEK_SET);
    char buf[1 << 16];
    int rc = 0;
    if (injected("copy write")) {
        close(in);
        close(out);
        return cl_fail_at(err, CL_EIO, dst, 0, 0, "cannot write: %s", strerror(errno));
    }
    for (;;) {
        if (fault && done >= size / 2) {
            if (fault == 1) {
                fsync(out);
                raise(SIGKILL);
            } /* leave the half-written file on disk */
            rc = cl_fail_at(err, CL_EIO, dst, 0, 0, "cannot write: %s", strerror(ENOSPC));
            break;
        }
        ssize_t k = read(in, buf, sizeof buf);
        if (k < 0) {
            rc = cl_fail_at(err, CL_EIO, src, 0, 0, "cannot read: %s", strerror(errno));
            break;
        }
        if (k == 0) break;
        for (ssize_t off = 0; off < k;) {
            ssize_t w = write(out, buf + off, (size_t)(k - off));
            if (w < 0) {
                rc = cl_fail_at(err, CL_EIO, dst, 0, 0, "cannot write: %s", strerror(errno));
                break;
            }
            off += w;
        }
        if (rc) break;
        done += k;
    }
    if (close(out) != 0 && !rc)
        rc = cl_fail_at(err, CL_EIO, dst, 0, 0, "cannot close: %s", strerror(errno));
    close(in);
    if (rc) unlink(dst);
    return rc;
}

int cl_remove_file(const char *path, cl_error *err)
{
    if (unlink(path) != 0 && errno != ENOENT)
        return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot remove: %s", strerror(errno));
    return 0;
}

int cl_remove_prefixed(const char *dir, const char *prefix, cl_error *err)
{
    DIR *d = opendir(dir);
    if (!d) return cl_fail_at(err, CL_EIO, dir, 0, 0, "cannot read directory: %s", strerror(errno));
    const size_t np = strlen(prefix);
    int rc = 0;
    struct dirent *e;
    while (!rc && (e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, prefix, np) != 0) continue;
        char *path = cl_strdupf("%s/%s", dir, e->d_name);
        if (!path) {
            rc = cl_fail(err, CL_ENOMEM, "out of memory");
            break;
        }
        rc = cl_remove_file(path, err);
        free(path);
    }
    closedir(d);
    return rc;
}
