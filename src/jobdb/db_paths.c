/* db_paths.c: old absolute paths made relative to the database's folder
 * (db_paths.h). Version 6 and before stored the real path of the database's
 * folder followed by runs/<key>; a database moved with such a colony, or a
 * row pointing elsewhere, is refused rather than guessed at: which copy of
 * the run directory is the job's is for its owner to say. */
#include "db_paths.h"
#include "jobs_sql.h"
#include "../base/runpath.h"
#include "../base/strbuf.h"
#include "../base/textsafe.h"
#include <stdlib.h>
#include <string.h>

enum { NAMED_MAX = 5 }; /* rows named in a refusal; the rest counted */

/* the relative form of a stored path (heap), or NULL when it has none; *empty for NULL or "" */
static char *relative_of(const char *folder_real, const char *v, int *empty)
{
    *empty = !v || !v[0];
    if (*empty) return NULL;
    if (v[0] != '/') return cl_runpath_well_formed(v) ? strdup(v) : NULL;
    return cl_runpath_relative(folder_real, v);
}

/* one row: its new paths bound to up and stepped, or its refusal added to why */
static int migrate_row(cl_db *db, sqlite3_stmt *rows, sqlite3_stmt *up, const char *folder_real,
                       cl_strbuf *why, long *bad, cl_error *err)
{
    static const char *const cols[] = {"dir", "checkpoint", "result"};
    char *rel[3] = {0};
    int refused = -1;
    for (int k = 0; k < 3 && refused < 0; k++) {
        const char *v = (const char *)sqlite3_column_text(rows, 2 + k);
        int empty;
        rel[k] = relative_of(folder_real, v, &empty);
        if (!rel[k] && !(empty && k > 0)) refused = k;
    }
    int rc = 0;
    if (refused >= 0) {
        if (++*bad <= NAMED_MAX) {
            cl_text_shown t = {0};
            cl_strbuf_addf(why, "%sjob %lld (%.16s) %s '%s'", *bad > 1 ? "; " : "",
                           (long long)sqlite3_column_int64(rows, 0),
                           cl_text_show(&t, (const char *)sqlite3_column_text(rows, 1)),
                           cols[refused],
                           cl_text_show(&t, (const char *)sqlite3_column_text(rows, 2 + refused)));
            cl_text_shown_free(&t);
        }
    } else if (!*bad) {
        for (int k = 0; k < 3; k++)
            if (rel[k]) sqlite3_bind_text(up, 1 + k, rel[k], -1, SQLITE_TRANSIENT);
            else sqlite3_bind_null(up, 1 + k);
        sqlite3_bind_int64(up, 4, sqlite3_column_int64(rows, 0));
        rc = cl_sql_step_done(db, up, "migrate a job's paths", err);
    }
    for (int k = 0; k < 3; k++) free(rel[k]);
    return rc;
}

int cl_db_migrate_paths(cl_db *db, cl_error *err)
{
    char *folder = cl_db_folder_dup(db->path), *real = folder ? realpath(folder, NULL) : NULL;
    if (!real) {
        free(folder);
        return cl_fail_at(err, CL_EIO, db->path, 0, 0, "cannot find the database's folder");
    }
    sqlite3_stmt *rows = NULL, *up = NULL;
    int rc = cl_sql_prepare(db, "SELECT id, key, dir, checkpoint, result FROM jobs ORDER BY id",
                            &rows, "migrate the jobs' paths", err);
    if (!rc)
        rc = cl_sql_prepare(db,
                            "UPDATE jobs SET dir = ?1, checkpoint = ?2, result = ?3 WHERE id = ?4",
                            &up, "migrate the jobs' paths", err);
    cl_strbuf why = {0};
    long bad = 0;
    int r = SQLITE_DONE;
    while (!rc && (r = sqlite3_step(rows)) == SQLITE_ROW)
        rc = migrate_row(db, rows, up, real, &why, &bad, err);
    if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "migrate the jobs' paths", err);
    if (!rc && bad) {
        cl_text_shown t = {0};
        rc = cl_fail_at(err, CL_EINPUT, db->path, 0, 0,
                        "cannot migrate to schema version 7: %ld job%s name%s a path outside "
                        "%s/runs/ (%s%s); nothing was changed: use it once from the folder it "
                        "was made in, or point those rows at runs/NAME with sqlite3",
                        bad, bad == 1 ? "" : "s", bad == 1 ? "s" : "", cl_text_show(&t, real),
                        cl_strbuf_str(&why) ? cl_strbuf_str(&why) : "?",
                        bad > NAMED_MAX ? "; ..." : "");
        cl_text_shown_free(&t);
    }
    cl_strbuf_free(&why);
    sqlite3_finalize(rows);
    sqlite3_finalize(up);
    free(real);
    free(folder);
    return rc;
}
