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

int cmd_query(int argc, char **argv)
{
    const char *dbflag = NULL, *sql = NULL, *fmt = "table";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony query [--format table|csv|json] [--db FILE] SQL\n\n"
                   "Runs SQL on a read-only connection to the database (tables: sweeps, jobs, events, summaries,\n"
                   "slice_stats, ensembles; schemas/db.sql). csv has a header row.\n\n"
                   "example:\n  colony query --format csv \"SELECT key, status, digest FROM jobs WHERE sweep = 'demo'\"\n");
            return 0;
        } else if (!strcmp(argv[i], "--format") && i + 1 < argc) fmt = argv[++i];
        else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else if (argv[i][0] == '-' || sql) { fprintf(stderr, "colony query: unexpected argument '%s'\n", argv[i]); return 2; }
        else sql = argv[i];
    }
    int f = !strcmp(fmt, "table") ? 0 : !strcmp(fmt, "csv") ? 1 : !strcmp(fmt, "json") ? 2 : -1;
    if (f < 0) { fprintf(stderr, "colony query: unknown format '%s' (expected table, csv or json)\n", fmt); return 2; }
    if (!sql) { fprintf(stderr, "colony query: missing SQL (see colony query --help)\n"); return 2; }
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
