/* jobs_query.c: colony query: a user's SQL on the (read-only) connection,
 * its rows handed to a sink as text. */
#include "jobs_sql.h"
#include <stdlib.h>

/* one row's values as text ("" for NULL), and their kinds */
static void read_row(sqlite3_stmt *st, int nc, cl_value_kind *kinds, const char **values)
{
    for (int c = 0; c < nc; c++) {
        int t = sqlite3_column_type(st, c);
        kinds[c] = t == SQLITE_NULL                           ? CL_VALUE_NULL
                   : t == SQLITE_INTEGER || t == SQLITE_FLOAT ? CL_VALUE_NUMBER
                                                              : CL_VALUE_TEXT;
        const unsigned char *v = t == SQLITE_NULL ? NULL : sqlite3_column_text(st, c);
        values[c] = v ? (const char *)v : "";
    }
}

static int query_fail(cl_db *db, cl_error *err)
{
    return cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "%s", sqlite3_errmsg(db->h));
}

int cl_jobs_query(cl_db *db, const char *sql, const cl_query_sink *sink, cl_error *err)
{
    sqlite3_stmt *st;
    const char *tail;
    if (sqlite3_prepare_v2(db->h, sql, -1, &st, &tail) != SQLITE_OK) return query_fail(db, err);
    int nc = sqlite3_column_count(st);
    const char **names = calloc((size_t)nc + 1, sizeof *names),
               **values = calloc((size_t)nc + 1, sizeof *values);
    cl_value_kind *kinds = calloc((size_t)nc + 1, sizeof *kinds);
    int rc = names && values && kinds
                 ? 0
                 : cl_fail(err, CL_ENOMEM, "out of memory reading a query's rows");
    for (int c = 0; c < nc && !rc; c++) names[c] = sqlite3_column_name(st, c);
    if (!rc) rc = sink->columns(sink->ctx, nc, names);
    int r = SQLITE_DONE;
    while (!rc && (r = sqlite3_step(st)) == SQLITE_ROW) {
        read_row(st, nc, kinds, values);
        rc = sink->row(sink->ctx, nc, names, kinds, values);
    }
    if (!rc && r != SQLITE_DONE) rc = query_fail(db, err);
    sqlite3_finalize(st);
    free(names);
    free(values);
    free(kinds);
    return rc;
}
