#include "submit.h"
#include <libgen.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_runs_dir(const char *db_path, char *out, size_t size)
{
    char buf[PATH_MAX], real[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", db_path);
    const char *dir = dirname(buf);
    if (realpath(dir, real)) dir = real;
    snprintf(out, size, "%s/runs", dir);
}

static int key_exists(cl_db *db, const char *key, int *exists, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h, "SELECT 1 FROM jobs WHERE key = ?", -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "look up a job", err);
    sqlite3_bind_text(st, 1, key, -1, SQLITE_STATIC);
    rc = sqlite3_step(st);
    *exists = rc == SQLITE_ROW;
    sqlite3_finalize(st);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? 0 : cl_db_fail(db, rc, "look up a job", err);
}

int cl_submit(cl_db *db, const cl_sweep *sw, const char *runs_dir, int dry_run, int verbose, cl_submit_counts *counts, cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    char now[32];
    cl_db_now(now);
    int rc = dry_run ? 0 : cl_db_begin(db, err);
    if (rc) return rc;
    sqlite3_stmt *ins = NULL, *swp = NULL;
    if (!dry_run) {
        rc = sqlite3_prepare_v2(db->h,
                                "INSERT INTO sweeps(name, file, ckpt_every_steps, ckpt_every_seconds, created) VALUES (?, ?, ?, ?, ?) "
                                "ON CONFLICT(name) DO UPDATE SET file = excluded.file, ckpt_every_steps = excluded.ckpt_every_steps, "
                                "ckpt_every_seconds = excluded.ckpt_every_seconds",
                                -1, &swp, NULL);
        if (rc == SQLITE_OK) {
            sqlite3_bind_text(swp, 1, sw->name, -1, SQLITE_STATIC);
            sqlite3_bind_text(swp, 2, sw->file, -1, SQLITE_STATIC);
            sqlite3_bind_int64(swp, 3, sw->ckpt_steps);
            sqlite3_bind_double(swp, 4, sw->ckpt_seconds);
            sqlite3_bind_text(swp, 5, now, -1, SQLITE_STATIC);
            rc = sqlite3_step(swp) == SQLITE_DONE ? SQLITE_OK : sqlite3_errcode(db->h);
        }
        if (rc == SQLITE_OK)
            rc = sqlite3_prepare_v2(db->h,
                                    "INSERT INTO jobs(key, sweep, params, grp, seed, scene, dir, code_version, created, updated) "
                                    "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(key) DO NOTHING",
                                    -1, &ins, NULL);
        if (rc != SQLITE_OK) { rc = cl_db_fail(db, rc, "record the sweep", err); goto out; }
    }
    for (size_t k = 0; k < sw->njobs && !rc; k++) {
        const cl_job_spec *j = &sw->jobs[k];
        int exists = 0;
        if ((rc = key_exists(db, j->key, &exists, err)) != 0) break;
        if (exists) {
            counts->existing++;
        } else {
            counts->added++;
            if (!dry_run) {
                char dir[2048];
                snprintf(dir, sizeof dir, "%s/%.16s", runs_dir, j->key);
                sqlite3_reset(ins);
                sqlite3_bind_text(ins, 1, j->key, -1, SQLITE_STATIC);
                sqlite3_bind_text(ins, 2, sw->name, -1, SQLITE_STATIC);
                sqlite3_bind_text(ins, 3, j->params, -1, SQLITE_STATIC);
                sqlite3_bind_text(ins, 4, j->grp, -1, SQLITE_STATIC);
                sqlite3_bind_int64(ins, 5, (sqlite3_int64)j->seed);
                sqlite3_bind_text(ins, 6, j->scene, -1, SQLITE_STATIC);
                sqlite3_bind_text(ins, 7, dir, -1, SQLITE_TRANSIENT);
                sqlite3_bind_text(ins, 8, CL_VERSION, -1, SQLITE_STATIC);
                sqlite3_bind_text(ins, 9, now, -1, SQLITE_STATIC);
                sqlite3_bind_text(ins, 10, now, -1, SQLITE_STATIC);
                if (sqlite3_step(ins) != SQLITE_DONE) { rc = cl_db_fail(db, sqlite3_errcode(db->h), "record a job", err); break; }
                char msg[600];
                snprintf(msg, sizeof msg, "submitted with sweep %s: %s", sw->name, j->params);
                rc = cl_db_event(db, sqlite3_last_insert_rowid(db->h), "submitted", msg, err);
            }
        }
        if (verbose) printf("  %s %.16s %s\n", exists ? "exists" : (dry_run ? "would add" : "added "), j->key, j->params);
    }
out:
    if (ins) sqlite3_finalize(ins);
    if (swp) sqlite3_finalize(swp);
    if (!dry_run) {
        if (!rc) rc = cl_db_commit(db, err);
        if (rc) cl_db_rollback(db);
    }
    if (rc) memset(counts, 0, sizeof *counts);
    return rc;
}
