#include "fsutil.h"
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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
    if (fsync_path(tmp, 0) != 0) return cl_fail_at(err, CL_EIO, tmp, 0, 0, "cannot fsync: %s", strerror(errno));
    if (rename(tmp, final_path) != 0) return cl_fail_at(err, CL_EIO, final_path, 0, 0, "cannot rename into place: %s", strerror(errno));
    char *copy = strdup(final_path);
    if (copy) {
        fsync_path(dirname(copy), 1);
        free(copy);
    }
    return 0;
}

int cl_mkdir_p(const char *dir, cl_error *err)
{
    char buf[1024];
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf) return cl_fail(err, CL_EINPUT, "path too long: %s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = 0;
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) return cl_fail_at(err, CL_EIO, buf, 0, 0, "cannot create directory: %s", strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return cl_fail_at(err, CL_EIO, buf, 0, 0, "cannot create directory: %s", strerror(errno));
    return 0;
}
