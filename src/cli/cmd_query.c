/* colony query SQL: one statement that only reads (jobdb/jobs_query.c checks
 * it), on a read-only connection to the job database, printed as a table
 * (values made printable: base/textsafe.h), CSV (RFC 4180 quoting) or JSON
 * (RFC 8259: non-finite numbers null); the outcomes are collected first when
 * the database can be written. */
#include "commands.h"
#include "../jobdb/db.h"
#include "../jobdb/jobs.h"
#include "../base/textsafe.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void csv_field(const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, stdout);
        return;
    }
    putchar('"');
    for (; *s; s++) {
        if (*s == '"') putchar('"');
        putchar(*s);
    }
    putchar('"');
}

/* RFC 8259: the two-character escapes, \u00XX for the other controls (DEL
 * and C1 too), U+FFFD for a byte that is not well-formed UTF-8 */
static const char *json_short(unsigned char c)
{
    switch (c) {
        case '"': return "\\\"";
        case '\\': return "\\\\";
        case '\b': return "\\b";
        case '\f': return "\\f";
        case '\n': return "\\n";
        case '\r': return "\\r";
        case '\t': return "\\t";
        default: return NULL;
    }
}

static void json_string(const char *s)
{
    putchar('"');
    while (*s) {
        unsigned char c = (unsigned char)*s;
        int n = cl_utf8_len(s);
        const char *e = json_short(c);
        if (e) fputs(e, stdout);
        else if (c < 0x20 || c == 0x7f) printf("\\u%04x", c);
        else if (n == 2 && c == 0xc2 && (unsigned char)s[1] < 0xa0)
            printf("\\u%04x", (unsigned char)s[1]);
        else if (n == 0) fputs("\\ufffd", stdout);
        else fwrite(s, 1, (size_t)n, stdout);
        s += n ? n : 1;
    }
    putchar('"');
}

static const char QUERY_ABOUT[] =
    "Runs one SQL statement that only reads (SELECT, WITH, EXPLAIN, pragmas that read) on a\n"
    "read-only connection to the database (tables: sweeps, jobs, sweep_jobs, events, summaries,\n"
    "slice_stats, ensembles; schemas/db.sql). Refused before anything runs: a text of more than\n"
    "one statement, a statement that writes (VACUUM INTO too), ATTACH, DETACH, pragmas that set,\n"
    "functions that load code or touch files. Blobs are printed as hex. table shows control\n"
    "characters escaped (\\x1b, \\n); csv has a header row; json is an array of objects, Inf and\n"
    "NaN as null.";

static const char QUERY_EXAMPLE[] =
    "colony query --format csv \"SELECT key, status, digest FROM jobs WHERE id IN (SELECT job FROM "
    "sweep_jobs WHERE sweep = 'demo')\"";

typedef struct {
    int f, started, rows;
} query_out; /* f: 0 table, 1 csv, 2 json */

static int print_columns(void *ctx, int nc, const char *const *names)
{
    query_out *q = ctx;
    q->started = 1;
    if (q->f == 1)
        for (int c = 0; c < nc; c++) {
            if (c) putchar(',');
            csv_field(names[c]);
        }
    else if (q->f == 0)
        for (int c = 0; c < nc; c++) {
            cl_text_shown t = {0};
            printf(c ? " | %s" : "%s", cl_text_show(&t, names[c]));
            cl_text_shown_free(&t);
        }
    if (q->f != 2 && nc) putchar('\n');
    if (q->f == 2) putchar('[');
    return 0;
}

static int print_row(void *ctx, int nc, const char *const *names, const cl_value_kind *kinds,
                     const char *const *v)
{
    query_out *q = ctx;
    int f = q->f;
    if (f == 2) printf("%s{", q->rows ? ", " : "");
    for (int c = 0; c < nc; c++) {
        if (f == 0) {
            cl_text_shown t = {0};
            printf(c ? " | %s" : "%s", kinds[c] == CL_VALUE_NULL ? "NULL" : cl_text_show(&t, v[c]));
            cl_text_shown_free(&t);
        } else if (f == 1) {
            if (c) putchar(',');
            csv_field(v[c]);
        } else {
            printf("%s", c ? ", " : "");
            json_string(names[c]);
            printf(": ");
            if (kinds[c] == CL_VALUE_NULL) printf("null");
            else if (kinds[c] == CL_VALUE_NUMBER)
                printf("%s", isfinite(strtod(v[c], NULL)) ? v[c] : "null");
            else json_string(v[c]);
        }
    }
    if (f == 2) putchar('}');
    else putchar('\n');
    q->rows++;
    return 0;
}

int cmd_query(int argc, char **argv)
{
    const char *dbflag = NULL, *sql = NULL;
    int f = 0;
    const cli_option opts[] = {
        {"format", 0, CLI_CHOICE, NULL, "how rows are printed (default table)", .flag = &f,
         .choices = "table|csv|json"},
        CLI_DB_OPTION(&dbflag),
        {0},
    };
    const cli_spec spec = {"colony query", "SQL",        1,          1, QUERY_ABOUT,
                           QUERY_EXAMPLE,  .opts = opts, .one = &sql};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_db db;
    cl_error err;
    if (cli_open_collected(&db, dbflag, 1)) return 1;
    query_out qo = {.f = f};
    cl_query_sink sink = {.ctx = &qo, .columns = print_columns, .row = print_row};
    int rc = cl_jobs_query(&db, sql, &sink, &err);
    if (qo.started && f == 2) printf("]\n");
    if (rc) cli_report(&err);
    int bad = rc != 0;
    cl_db_close(&db);
    return bad;
}
