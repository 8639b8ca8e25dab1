#include "commands.h"
#include "../io/db.h"
#include <stdio.h>
#include <string.h>

static void csv_field(const char *s)
{
    if (!strpbrk(s, ",\"\n")) { fputs(s, stdout); return; }
    putchar('"');
    for (; *s; s++) { if (*s == '"') putchar('"'); putchar(*s); }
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
    const cli_spec spec = {"colony query", "SQL", 1, 1, QUERY_ABOUT, QUERY_EXAMPLE, .opts = opts,
                           .one = &sql};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_db db;
    cl_error err;
    cli_collect(cl_db_default_path(dbflag), 0); /* outcomes of jobs run on Slurm first (a failure is reported, and the command goes on) */
    if (cl_db_open(&db, cl_db_default_path(dbflag), 1, 0, &err)) { cli_report(&err); return 1; }
    sqlite3_stmt *st;
    const char *tail;
    int rc = sqlite3_prepare_v2(db.h, sql, -1, &st, &tail);
    if (rc != SQLITE_OK) { fprintf(stderr, "colony: error: %s: %s\n", db.path, sqlite3_errmsg(db.h)); cl_db_close(&db); return 1; }
    int nc = sqlite3_column_count(st);
    if (f == 1) for (int c = 0; c < nc; c++) { if (c) putchar(','); csv_field(sqlite3_column_name(st, c)); }
    else if (f == 0) for (int c = 0; c < nc; c++) printf(c ? " | %s" : "%s", sqlite3_column_name(st, c));
    if (f != 2 && nc) putchar('\n');
    if (f == 2) putchar('[');
    int rows = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        if (f == 2) printf("%s{", rows ? ", " : "");
        for (int c = 0; c < nc; c++) {
            int t = sqlite3_column_type(st, c);
            const char *v = t == SQLITE_NULL ? "" : (const char *)sqlite3_column_text(st, c);
            if (f == 0) printf(c ? " | %s" : "%s", t == SQLITE_NULL ? "NULL" : v);
            else if (f == 1) { if (c) putchar(','); csv_field(v); }
            else {
                printf("%s", c ? ", " : "");
                json_string(sqlite3_column_name(st, c));
                printf(": ");
                if (t == SQLITE_NULL) printf("null");
                else if (t == SQLITE_INTEGER || t == SQLITE_FLOAT) printf("%s", v);
                else json_string(v);
            }
        }
        if (f == 2) putchar('}'); else putchar('\n');
        rows++;
    }
    if (f == 2) printf("]\n");
    int bad = rc != SQLITE_DONE;
    if (bad) fprintf(stderr, "colony: error: %s: %s\n", db.path, sqlite3_errmsg(db.h));
    sqlite3_finalize(st);
    cl_db_close(&db);
    return bad;
}
