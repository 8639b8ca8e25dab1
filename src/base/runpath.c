/* runpath.c: run directories relative to the database's folder, resolved
 * and checked (runpath.h). Each component is looked at with lstat, from
 * runs/ down, so a symbolic link anywhere on the way is seen as a link and
 * never followed; the folder above runs/ is the database's own and is
 * taken as it is. */
#include "runpath.h"
#include "names.h"
#include "strbuf.h"
#include "textsafe.h"
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

char *cl_db_folder_dup(const char *db_path)
{
    const char *slash = strrchr(db_path, '/');
    if (!slash) return strdup(".");
    if (slash == db_path) return strdup("/");
    return strndup(db_path, (size_t)(slash - db_path));
}

int cl_runpath_well_formed(const char *stored)
{
    size_t n = strlen(CL_RUNS_DIR);
    if (strncmp(stored, CL_RUNS_DIR "/", n + 1) != 0) return 0;
    const char *p = stored + n + 1;
    for (;;) { /* one component: a name (names.h) */
        size_t n = strcspn(p, "/");
        if (!cl_name_ok_n(p, n)) return 0;
        if (!p[n]) return 1;
        p += n + 1;
    }
}

/* why the existing entry at path (the component ending at its end) is refused, or NULL */
static const char *entry_refused(const char *path, int want_dir, int *missing)
{
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT) {
            *missing = 1;
            return NULL;
        }
        return "it cannot be looked at";
    }
    if (S_ISLNK(st.st_mode)) return "it is a symbolic link";
    if (want_dir && !S_ISDIR(st.st_mode)) return "it is not a directory";
    if (!want_dir && !S_ISREG(st.st_mode)) return "it is not a regular file";
    return NULL;
}

int cl_runpath_resolve(const char *folder, const char *stored, int is_dir, const char *row,
                       char **out, cl_error *err)
{
    *out = NULL;
    cl_text_shown t = {0};
    if (!cl_runpath_well_formed(stored)) {
        int rc = cl_fail(err, CL_EINPUT,
                         "%s: path '%s' is refused: expected runs/NAME[/FILE] relative to the "
                         "database's folder %s (plain names, no '..', not absolute); the job is "
                         "left as it is",
                         row, cl_text_show(&t, stored), cl_text_show(&t, folder));
        cl_text_shown_free(&t);
        return rc;
    }
    char *path = cl_strdupf("%s/%s", folder, stored);
    if (!path) return cl_fail(err, CL_ENOMEM, "out of memory resolving %s", row);
    /* each component from runs/ on: the prefix of path that ends there */
    size_t start = strlen(folder) + 1, len = strlen(path);
    const char *why = NULL;
    int missing = 0;
    for (size_t k = start; k <= len && !why && !missing; k++) {
        if (k < len && path[k] != '/') continue;
        char keep = path[k];
        path[k] = 0;
        why = entry_refused(path, k < len || is_dir, &missing);
        if (why) {
            int rc = cl_fail(err, CL_EINPUT,
                             "%s: path '%s' is refused: %s is on the way and %s (a run directory "
                             "lies under runs/ of the database's folder, with no symbolic link on "
                             "the way); the job is left as it is",
                             row, cl_text_show(&t, stored), cl_text_show(&t, path), why);
            cl_text_shown_free(&t);
            free(path);
            return rc;
        }
        path[k] = keep;
    }
    *out = path;
    return 0;
}

char *cl_runpath_relative(const char *folder_real, const char *abs)
{
    size_t n = strlen(folder_real);
    while (n > 1 && folder_real[n - 1] == '/') n--;
    if (n == 1 && folder_real[0] == '/') n = 0; /* the root: every path starts with "/" */
    if (strncmp(abs, folder_real, n) != 0 || abs[n] != '/') return NULL;
    const char *rel = abs + n + 1;
    return cl_runpath_well_formed(rel) ? strdup(rel) : NULL;
}
