/* colony query SQL: a statement on a read-only connection to the job
 * database, printed as a table, CSV or JSON; the outcomes are collected first. */
#include "commands.h"
#include "../jobdb/db.h"
#include "../jobdb/jobs.h"
#include <stdio.h>
#include <string.h>

static void csv_field(const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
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

static void json_string(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') printf("\\%c", *s);
        else if ((unsigned char)*s < 0x20) printf("\\u%04x", *s);
        else putchar(*s);
    }
    putchar('"');
}

static const char QUERY_ABOUT[] =
    "Runs SQL on a read-only connection to the database (tables: sweeps, jobs, events, summaries,\n"
    "slice_stats, ensembles; schemas/db.sql). csv has a header row.";

static const char QUERY_EXAMPLE[] =
    "colony query --format csv \"SELECT key, status, digest FROM jobs WHERE sweep = 'demo'\"";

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
        for (int c = 0; c < nc; c++) printf(c ? " | %s" : "%s", names[c]);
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
        if (f == 0) printf(c ? " | %s" : "%s", kinds[c] == CL_VALUE_NULL ? "NULL" : v[c]);
        else if (f == 1) {
            if (c) putchar(',');
            csv_field(v[c]);
        } else {
            printf("%s", c ? ", " : "");
            json_string(names[c]);
            printf(": ");
            if (kinds[c] == CL_VALUE_NULL) printf("null");
            else if (kinds[c] == CL_VALUE_NUMBER) printf("%s", v[c]);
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
