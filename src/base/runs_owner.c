/* runs_owner.c: the owner file of runs/ (runs_owner.h). Its text:
 *   colony-db 1
 *   id <32 hex digits>
 *   database <the path of the database that made it, when it did>
 * Only the id counts; the path is there to name the owner in a message. */
#include "runs_owner.h"
#include "runpath.h"
#include "strbuf.h"
#include "textsafe.h"
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { OWNER_MAX = 4096 };

/* the owner file's text, read without following a link (*text heap, NUL-terminated);
   1 when there is none */
static int read_owner(const char *path, char **text, cl_error *err)
{
    *text = NULL;
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0 && errno == ENOENT) return 1;
    if (fd < 0)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0, "cannot read the owner file of runs/: %s",
                          errno == ELOOP ? "it is a symbolic link" : strerror(errno));
    struct stat st;
    char *s = malloc(OWNER_MAX + 1);
    ssize_t n = s && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) ? read(fd, s, OWNER_MAX) : -1;
    close(fd);
    if (!s) return cl_fail(err, CL_ENOMEM, "out of memory");
    if (n < 0) {
        free(s);
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "cannot read the owner file of runs/ (a regular file expected)");
    }
    s[n] = 0;
    *text = s;
    return 0;
}

/* the owner file made whole under a temporary name and linked into place; 0 also when
   another process linked its own first (then the caller reads that one) */
static int make_owner(const char *path, const char *id, const char *db_path, cl_error *err)
{
    char *real = realpath(db_path, NULL);
    char *text = cl_strdupf("colony-db 1\nid %s\ndatabase %s\n", id, real ? real : db_path),
         *tmp = cl_strdupf("%s.tmp.%ld", path, (long)getpid());
    free(real);
    int rc = 0;
    if (!text || !tmp) rc = cl_fail(err, CL_ENOMEM, "out of memory");
    int fd = rc ? -1 : open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0644);
    if (!rc && fd < 0)
        rc = cl_fail_at(err, CL_EIO, tmp, 0, 0, "cannot create: %s", strerror(errno));
    if (!rc) {
        size_t len = strlen(text);
        int bad = write(fd, text, len) != (ssize_t)len;
        bad |= fsync(fd) != 0;
        bad |= close(fd) != 0;
        if (bad) rc = cl_fail_at(err, CL_EIO, tmp, 0, 0, "cannot write: %s", strerror(errno));
        else if (link(tmp, path) != 0 && errno != EEXIST)
            rc = cl_fail_at(err, CL_EIO, path, 0, 0, "cannot create: %s", strerror(errno));
        unlink(tmp);
    }
    free(text);
    free(tmp);
    return rc;
}

int cl_runs_claim(const char *folder, const char *id, const char *db_path, int make, int *absent,
                  cl_error *err)
{
    if (absent) *absent = 0;
    char *runs = cl_strdupf("%s/" CL_RUNS_DIR, folder),
         *path = runs ? cl_strdupf("%s/" CL_RUNS_OWNER_FILE, runs) : NULL;
    if (!path) {
        free(runs);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    int rc = 0;
    struct stat st;
    if (make && mkdir(runs, 0777) != 0 && errno != EEXIST)
        rc = cl_fail_at(err, CL_EIO, runs, 0, 0, "cannot create directory: %s", strerror(errno));
    else if (lstat(runs, &st) != 0) {
        if (errno == ENOENT && absent) *absent = 1;
        else rc = cl_fail_at(err, CL_EIO, runs, 0, 0, "cannot look at: %s", strerror(errno));
    } else if (!S_ISDIR(st.st_mode))
        rc = cl_fail_at(err, CL_EINPUT, runs, 0, 0,
                        "the run directories' folder is %s, not a directory (it must be the "
                        "database's own folder runs/)",
                        S_ISLNK(st.st_mode) ? "a symbolic link" : "a file");
    char *text = NULL;
    if (!rc && !(absent && *absent)) {
        int none = read_owner(path, &text, err);
        if (none == 1 && !(rc = make_owner(path, id, db_path, err)))
            none = read_owner(path, &text, err);
        if (none)
            rc = none == 1 ? cl_fail_at(err, CL_EIO, path, 0, 0, "vanished as it was made") : none;
    }
    if (text) {
        char have[33] = "", who[PATH_MAX] = "";
        int ok = sscanf(text, "colony-db 1\nid %32[0-9a-f]\ndatabase %4095[^\n]", have, who) >= 1 &&
                 strlen(have) == 32;
        cl_text_shown t = {0};
        if (!ok)
            rc = cl_fail_at(err, CL_EINPUT, path, 1, 1,
                            "not a colony owner file (expected 'colony-db 1', 'id' and 32 hex "
                            "digits, 'database PATH'): runs/ is not this database's");
        else if (strcmp(have, id) != 0)
            rc = cl_fail_at(
                err, CL_EINPUT, path, 0, 0,
                "%s belongs to another database (%s, id %.8s...), not to %s (id %.8s...): "
                "each database needs a folder of its own (its runs/ beside it); nothing was "
                "changed",
                runs, who[0] ? cl_text_show(&t, who) : "unnamed", have, cl_text_show(&t, db_path),
                id);
        cl_text_shown_free(&t);
        free(text);
    }
    free(runs);
    free(path);
    return rc;
}
