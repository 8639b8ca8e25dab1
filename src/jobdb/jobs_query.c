/* jobs_query.c: colony query: one statement of a user's SQL on the
 * read-only connection, its rows handed to a sink as text. It promises that
 * the statement only reads: the text is refused before anything runs when it
 * holds more than one statement, when sqlite3_stmt_readonly says the
 * statement writes (VACUUM INTO, INSERT, ...), or when the authorizer below
 * denies a part of it (anything but SELECT, reading and calling functions;
 * ATTACH, DETACH, a pragma that sets or is not known to read; the functions
 * that load code or touch files). Blobs are handed on as hex text. */
#include "jobs_sql.h"
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int denied; /* the authorizer denied a part of the statement */
    char why[192]; /* what, when it can say more than "it is not a query that only reads" */
} query_guard;

/* pragmas that only read; those of the second list may name a table or an index */
static const char *const READ_PRAGMAS[] = {"application_id", "auto_vacuum",  "compile_options",
                                           "collation_list", "data_version", "database_list",
                                           "encoding",       "foreign_keys", "freelist_count",
                                           "function_list",  "journal_mode", "module_list",
                                           "page_count",     "page_size",    "pragma_list",
                                           "schema_version", "user_version", NULL};
static const char *const NAMED_PRAGMAS[] = {
    "foreign_key_check", "foreign_key_list", "index_info",  "index_list",
    "index_xinfo",       "integrity_check",  "quick_check", "table_info",
    "table_list",        "table_xinfo",      NULL};
/* functions that load code, read or write files, or change a tokenizer */
static const char *const DENIED_FUNCTIONS[] = {"load_extension", "writefile",      "readfile",
                                               "edit",           "fts3_tokenizer", NULL};

static int listed(const char *const *list, const char *name)
{
    for (; name && *list; list++)
        if (!sqlite3_stricmp(*list, name)) return 1;
    return 0;
}

static int allow(int action, const char *a3, const char *a4, query_guard *g)
{
    switch (action) {
        case SQLITE_SELECT:
        case SQLITE_READ:
        case SQLITE_RECURSIVE: return SQLITE_OK;
        case SQLITE_UPDATE: /* SQLite's own check when a table-valued function (pragma_table_info)
                               is set up; a real UPDATE of the schema table is refused as a write */
            return a3 && (!strcmp(a3, "sqlite_master") || !strcmp(a3, "sqlite_temp_master"))
                       ? SQLITE_OK
                       : SQLITE_DENY;
        case SQLITE_FUNCTION:
            if (!listed(DENIED_FUNCTIONS, a4)) return SQLITE_OK;
            snprintf(g->why, sizeof g->why, "it calls %s()", a4);
            return SQLITE_DENY;
        case SQLITE_PRAGMA:
            if (listed(NAMED_PRAGMAS, a3) || (!a4 && listed(READ_PRAGMAS, a3))) return SQLITE_OK;
            snprintf(g->why, sizeof g->why, "PRAGMA %s%s%.64s %s", a3 ? a3 : "?", a4 ? " = " : "",
                     a4 ? a4 : "", a4 ? "sets" : "is not one known to only read");
            return SQLITE_DENY;
        case SQLITE_ATTACH:
        case SQLITE_DETACH:
            snprintf(g->why, sizeof g->why, "it %s a database file",
                     action == SQLITE_ATTACH ? "attaches" : "detaches");
            return SQLITE_DENY;
        default: return SQLITE_DENY; /* said as "it is not a query that only reads" */
    }
}

static int authorize(void *ctx, int action, const char *a3, const char *a4, const char *dbname,
                     const char *trigger)
{
    (void)dbname, (void)trigger;
    query_guard *g = ctx;
    int r = allow(action, a3, a4, g);
    if (r != SQLITE_OK) g->denied = 1;
    return r;
}

/* The statement's first keyword (after blanks, empty statements and comments), upper case. */
static void first_word(const char *s, char *out, size_t size)
{
    for (;;) {
        while (isspace((unsigned char)*s) || *s == ';') s++;
        if (s[0] == '-' && s[1] == '-') s += strcspn(s, "\n");
        else if (s[0] == '/' && s[1] == '*') {
            const char *e = strstr(s + 2, "*/");
            s = e ? e + 2 : s + strlen(s);
        } else break;
    }
    size_t n = 0;
    for (; n + 1 < size && isalpha((unsigned char)s[n]); n++) out[n] = (char)toupper(s[n]);
    out[n] = 0;
    if (!n) snprintf(out, size, "?");
}

static int refuse(cl_error *err, int index, const char *word, const char *why)
{
    return cl_fail(err, CL_EINPUT,
                   "colony query is read-only: statement %d (%s) is refused: %s; nothing was run",
                   index, word, why);
}

/* Prepares the statement at sql (the index-th of the text) and checks that it only reads;
 * *st is NULL when only blanks and comments are left. */
static int prepare_checked(cl_db *db, query_guard *g, const char *sql, int index, sqlite3_stmt **st,
                           const char **tail, cl_error *err)
{
    char word[24];
    first_word(sql, word, sizeof word);
    g->denied = 0;
    g->why[0] = 0;
    int r = sqlite3_prepare_v2(db->h, sql, -1, st, tail);
    if (r != SQLITE_OK) {
        *st = NULL;
        if (g->denied || r == SQLITE_AUTH)
            return refuse(err, index, word,
                          g->why[0] ? g->why : "it is not a query that only reads");
        return cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "statement %d: %s", index,
                          sqlite3_errmsg(db->h));
    }
    if (*st && !sqlite3_stmt_readonly(*st)) {
        sqlite3_finalize(*st);
        *st = NULL;
        return refuse(err, index, word, "it writes");
    }
    return 0;
}

/* The whole text, checked before anything runs: exactly one statement (empty ones, blanks
 * and comments aside), which only reads. */
static int prepare_query(cl_db *db, query_guard *g, const char *sql, sqlite3_stmt **first,
                         cl_error *err)
{
    const char *at = sql, *tail = sql;
    int n = 0, rc = 0;
    *first = NULL;
    while (!rc && *at) {
        sqlite3_stmt *st = NULL;
        if ((rc = prepare_checked(db, g, at, n + 1, &st, &tail, err)) != 0) break;
        if (st && ++n == 1) *first = st;
        else if (st) {
            char word[24];
            first_word(sqlite3_sql(st), word, sizeof word);
            rc = cl_fail(err, CL_EINPUT,
                         "colony query runs one statement: statement 2 (%s, after the ';') would "
                         "not be run, so nothing was run; give each statement its own colony query",
                         word);
            sqlite3_finalize(st);
        }
        if (!tail || tail == at) break;
        at = tail;
    }
    if (!rc && !*first) rc = cl_fail(err, CL_EINPUT, "colony query: no SQL statement given");
    if (rc && *first) {
        sqlite3_finalize(*first);
        *first = NULL;
    }
    return rc;
}

/* one row's values as text ("" for NULL, blobs as hex in hex[c]), and their kinds */
static int read_row(sqlite3_stmt *st, int nc, cl_value_kind *kinds, const char **values, char **hex)
{
    for (int c = 0; c < nc; c++) {
        int t = sqlite3_column_type(st, c);
        kinds[c] = t == SQLITE_NULL                           ? CL_VALUE_NULL
                   : t == SQLITE_INTEGER || t == SQLITE_FLOAT ? CL_VALUE_NUMBER
                                                              : CL_VALUE_TEXT;
        if (t == SQLITE_BLOB) {
            const unsigned char *b = sqlite3_column_blob(st, c);
            size_t n = (size_t)sqlite3_column_bytes(st, c);
            char *h = realloc(hex[c], 2 * n + 1);
            if (!h) return -1;
            hex[c] = h;
            for (size_t k = 0; k < n; k++) snprintf(h + 2 * k, 3, "%02x", b[k]);
            h[2 * n] = 0;
            values[c] = h;
            continue;
        }
        const unsigned char *v = t == SQLITE_NULL ? NULL : sqlite3_column_text(st, c);
        values[c] = v ? (const char *)v : "";
    }
    return 0;
}

static int query_fail(cl_db *db, cl_error *err)
{
    return cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "%s", sqlite3_errmsg(db->h));
}

static int run_query(cl_db *db, sqlite3_stmt *st, const cl_query_sink *sink, cl_error *err)
{
    int nc = sqlite3_column_count(st);
    const char **names = calloc((size_t)nc + 1, sizeof *names),
               **values = calloc((size_t)nc + 1, sizeof *values);
    cl_value_kind *kinds = calloc((size_t)nc + 1, sizeof *kinds);
    char **hex = calloc((size_t)nc + 1, sizeof *hex);
    int oom = !(names && values && kinds && hex), rc = 0;
    for (int c = 0; c < nc && !oom; c++) names[c] = sqlite3_column_name(st, c);
    if (!oom) rc = sink->columns(sink->ctx, nc, names);
    int r = SQLITE_DONE;
    while (!oom && !rc && (r = sqlite3_step(st)) == SQLITE_ROW) {
        if ((oom = read_row(st, nc, kinds, values, hex)) != 0) break;
        rc = sink->row(sink->ctx, nc, names, kinds, values);
    }
    if (oom) rc = cl_fail(err, CL_ENOMEM, "out of memory reading a query's rows");
    else if (!rc && r != SQLITE_DONE) rc = query_fail(db, err);
    for (int c = 0; hex && c < nc; c++) free(hex[c]);
    free(hex);
    free(names);
    free(values);
    free(kinds);
    return rc;
}

int cl_jobs_query(cl_db *db, const char *sql, const cl_query_sink *sink, cl_error *err)
{
    query_guard g = {0, {0}};
    sqlite3_stmt *st = NULL;
    /* kept while it steps: a statement prepared again (the schema changed) is checked again */
    sqlite3_set_authorizer(db->h, authorize, &g);
    int rc = prepare_query(db, &g, sql, &st, err);
    if (!rc) rc = run_query(db, st, sink, err);
    sqlite3_finalize(st);
    sqlite3_set_authorizer(db->h, NULL, NULL);
    return rc;
}
