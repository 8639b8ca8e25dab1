/* jobs_precision.c: a sweep's precision groups read with their pilot's state,
 * and settled: the seeds they take made jobs, the rest dropped, in one
 * transaction (jobs.h). */
#include "jobs_sql.h"
#include "../base/runpath.h"
#include "../base/textsafe.h"
#include "../core/sha256.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_precision_groups_free(cl_precision_groups *l)
{
    for (size_t k = 0; k < l->n; k++) {
        free(l->v[k].grp);
        free(l->v[k].target);
        free(l->v[k].reason);
        free(l->v[k].decided);
    }
    free(l->v);
    memset(l, 0, sizeof *l);
}

static int read_group(sqlite3_stmt *st, void *walk)
{
    cl_precision_groups *l = walk;
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 8;
        cl_precision_group *v = realloc(l->v, cap * sizeof *v);
        if (!v) return CL_ENOMEM;
        l->v = v;
        l->cap = cap;
    }
    cl_precision_group *g = &l->v[l->n];
    memset(g, 0, sizeof *g);
    cl_sql_text(st, 0, g->sweep, sizeof g->sweep);
    g->grp = cl_sql_dup(st, 1);
    g->target = cl_sql_dup(st, 2);
    g->first_seed = sqlite3_column_int64(st, 3);
    g->pilot = (long)sqlite3_column_int64(st, 4);
    g->max = (long)sqlite3_column_int64(st, 5);
    g->seeds = sqlite3_column_type(st, 6) == SQLITE_NULL ? -1 : (long)sqlite3_column_int64(st, 6);
    g->reason = cl_sql_dup(st, 7);
    g->decided = cl_sql_dup(st, 8);
    g->jobs = (long)sqlite3_column_int64(st, 9);
    g->done = (long)sqlite3_column_int64(st, 10);
    g->failed = (long)sqlite3_column_int64(st, 11);
    g->waiting = g->jobs - g->done - g->failed;
    g->held = (long)sqlite3_column_int64(st, 12);
    g->mean_attempt_s =
        sqlite3_column_type(st, 13) == SQLITE_NULL ? NAN : sqlite3_column_double(st, 13);
    cl_sql_text(st, 14, g->first_failed, sizeof g->first_failed);
    g->running = (long)sqlite3_column_int64(st, 15);
    l->n++;
    return g->grp && g->target && g->reason && g->decided ? 0 : CL_ENOMEM;
}

int cl_jobs_precision_groups(cl_db *db, const char *sweep, cl_precision_groups *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    const char *q =
        "SELECT p.sweep, p.grp, p.target, p.first_seed, p.pilot, p.max_seeds, p.seeds, p.reason, "
        "p.decided, (SELECT count(*) FROM sweep_jobs m WHERE m.sweep = p.sweep AND m.grp = p.grp), "
        "(SELECT count(*) FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep = p.sweep "
        "AND m.grp = p.grp AND j.status = 'done'), "
        "(SELECT count(*) FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep = p.sweep "
        "AND m.grp = p.grp AND j.status = 'failed'), "
        "(SELECT count(*) FROM precision_seeds h WHERE h.sweep = p.sweep AND h.grp = p.grp), "
        "(SELECT avg(s.attempt_s) FROM sweep_jobs m JOIN jobs j ON j.id = m.job JOIN summaries s "
        "ON s.job = j.id WHERE m.sweep = p.sweep AND m.grp = p.grp AND j.status = 'done'), "
        "(SELECT substr(j.key, 1, 16) FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep "
        "= p.sweep AND m.grp = p.grp AND j.status = 'failed' ORDER BY j.seed LIMIT 1), "
        "(SELECT count(*) FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep = p.sweep "
        "AND m.grp = p.grp AND j.status = 'running') "
        "FROM precision_groups p WHERE ?1 IS NULL OR p.sweep = ?1 ORDER BY p.sweep, p.grp";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the precision targets", err);
    if (!rc)
        rc = cl_sql_each_row(db, st, sweep, read_group, out, "read the precision targets", err);
    if (rc == CL_ENOMEM) rc = cl_fail(err, CL_ENOMEM, "out of memory reading precision targets");
    if (rc) cl_precision_groups_free(out);
    return rc;
}

int cl_jobs_group_scene(cl_db *db, const char *sweep, const char *grp, char **scene, cl_error *err)
{
    *scene = NULL;
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db,
                            "SELECT j.scene FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE "
                            "m.sweep = ? AND m.grp = ? ORDER BY j.seed, j.id LIMIT 1",
                            &st, "read a group's scene", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, grp, -1, SQLITE_STATIC);
    int r = sqlite3_step(st);
    if (r == SQLITE_ROW && !(*scene = cl_sql_dup(st, 0)))
        rc = cl_fail(err, CL_ENOMEM, "out of memory reading a scene");
    else if (r != SQLITE_ROW && r != SQLITE_DONE)
        rc = cl_db_fail(db, r, "read a group's scene", err);
    sqlite3_finalize(st);
    return rc;
}

typedef struct {
    cl_db *db;
    const char *sweep, *grp;
    long long first_seed;
    long seeds, added, pilot, max;
    char now[32];
    sqlite3_stmt *held, *ins, *id, *member, *ev;
} settling;

static void settling_free(settling *t)
{
    sqlite3_finalize(t->held);
    sqlite3_finalize(t->ins);
    sqlite3_finalize(t->id);
    sqlite3_finalize(t->member);
    sqlite3_finalize(t->ev);
}

/* whether key is the SHA-256 of scene, as every job's is */
static int key_of_scene(const char *key, const char *scene)
{
    unsigned char d[32];
    char hex[65];
    cl_sha256 h;
    cl_sha256_init(&h);
    cl_sha256_update(&h, scene, strlen(scene));
    cl_sha256_final(&h, d);
    cl_sha256_hex(d, hex);
    return !strcmp(hex, key);
}

/* whether canonical JSON text has the pair "seed":seed (followed by ',' or '}') */
static const char *seed_pair(const char *json, long long seed, size_t *len)
{
    char pair[48];
    int n = snprintf(pair, sizeof pair, "\"seed\":%lld", seed);
    for (const char *p = strstr(json, pair); p; p = strstr(p + 1, pair))
        if (p[n] == ',' || p[n] == '}') {
            *len = (size_t)n;
            return p;
        }
    return NULL;
}

/* whether params (canonical, with "seed":seed) less its seed is grp */
static int params_in_group(const char *params, long long seed, const char *grp)
{
    size_t n, plen = strlen(params);
    const char *p = seed_pair(params, seed, &n);
    if (!p) return 0;
    size_t at = (size_t)(p - params), end = at + n;
    if (params[end] == ',') end++; /* "seed":1,"x":2 -> "x":2 */
    else if (at > 1 && params[at - 1] == ',') at--; /* "x":2,"seed":1} -> "x":2} */
    size_t glen = strlen(grp);
    return glen == plen - (end - at) && !strncmp(grp, params, at) &&
           !strcmp(grp + at, params + end);
}

/* one held seed that the group takes: a new job of the sweep, or an existing one joined */
static int take_seed(settling *t, long long seed, const char *key, const char *params,
                     const char *scene, cl_error *err)
{
    char dir[64];
    snprintf(dir, sizeof dir, CL_RUNS_DIR "/%.16s", key);
    sqlite3_stmt *st = t->ins;
    sqlite3_bind_text(st, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, t->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, params, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 4, t->grp, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 5, seed);
    sqlite3_bind_text(st, 6, scene, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 7, dir, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 8, CL_VERSION, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 9, t->now, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 10, t->now, -1, SQLITE_STATIC);
    int rc = cl_sql_step_done(t->db, st, "record a job", err);
    int made = !rc && sqlite3_changes(t->db->h) == 1;
    if (rc) return rc;
    sqlite3_bind_text(t->id, 1, key, -1, SQLITE_STATIC);
    int r = sqlite3_step(t->id);
    int64_t id = r == SQLITE_ROW ? sqlite3_column_int64(t->id, 0) : 0;
    sqlite3_reset(t->id);
    if (r != SQLITE_ROW) return cl_db_fail(t->db, r, "look up a job", err);
    st = t->member;
    sqlite3_bind_text(st, 1, t->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 2, id);
    sqlite3_bind_text(st, 3, params, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 4, t->grp, -1, SQLITE_STATIC);
    if ((rc = cl_sql_step_done(t->db, st, "record the sweep's jobs", err)) != 0) return rc;
    if (sqlite3_changes(t->db->h) != 1) return 0; /* the sweep's already */
    t->added++;
    char msg[700];
    snprintf(msg, sizeof msg, "%s sweep %s by its precision target (%ld seeds): %.500s",
             made ? "submitted with" : "also in", t->sweep, t->seeds, params);
    sqlite3_bind_int64(t->ev, 1, id);
    sqlite3_bind_text(t->ev, 2, t->now, -1, SQLITE_STATIC);
    sqlite3_bind_text(t->ev, 3, msg, -1, SQLITE_STATIC);
    return cl_sql_step_done(t->db, t->ev, "log an event", err);
}

static int prepare_settling(settling *t, cl_error *err)
{
    int rc = cl_sql_prepare(t->db,
                            "SELECT seed, key, params, scene FROM precision_seeds WHERE sweep = ? "
                            "AND grp = ? ORDER BY seed",
                            &t->held, "read the held seeds", err);
    if (!rc)
        rc = cl_sql_prepare(t->db,
                            "INSERT INTO jobs(key, sweep, params, grp, seed, scene, dir, "
                            "code_version, created, updated) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, "
                            "?) ON CONFLICT(key) DO NOTHING",
                            &t->ins, "record a job", err);
    if (!rc)
        rc = cl_sql_prepare(t->db, "SELECT id FROM jobs WHERE key = ?", &t->id, "look up a job",
                            err);
    if (!rc)
        rc = cl_sql_prepare(t->db,
                            "INSERT INTO sweep_jobs(sweep, job, params, grp) VALUES (?, ?, ?, ?) "
                            "ON CONFLICT(sweep, job) DO NOTHING",
                            &t->member, "record the sweep's jobs", err);
    if (!rc)
        rc = cl_sql_prepare(
            t->db, "INSERT INTO events(job, time, kind, message) VALUES (?, ?, 'submitted', ?)",
            &t->ev, "log an event", err);
    return rc;
}

/* the held seeds below first_seed + seeds made jobs, each checked first */
static int take_held(settling *t, cl_error *err)
{
    sqlite3_bind_text(t->held, 1, t->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(t->held, 2, t->grp, -1, SQLITE_STATIC);
    int r, rc = 0;
    while (!rc && (r = sqlite3_step(t->held)) == SQLITE_ROW) {
        long long seed = sqlite3_column_int64(t->held, 0);
        const char *key = cl_sql_col_text(t->held, 1), *params = cl_sql_col_text(t->held, 2),
                   *scene = cl_sql_col_text(t->held, 3);
        size_t n;
        const char *why = !key_of_scene(key, scene) ? "its key is not the SHA-256 of its scene"
                          : seed < t->first_seed || seed - t->first_seed >= t->max
                              ? "its seed is outside the group's range"
                          : !seed_pair(scene, seed, &n) ? "its scene has another seed"
                          : !params_in_group(params, seed, t->grp)
                              ? "its parameters are not the group's with its seed"
                              : NULL;
        if (why) {
            cl_text_shown sh = {0};
            rc = cl_fail_at(err, CL_EINPUT, t->db->path, 0, 0,
                            "the held seed %lld of group %.300s in sweep %s is damaged (%s): "
                            "nothing was changed",
                            seed, cl_text_show(&sh, t->grp), t->sweep, why);
            cl_text_shown_free(&sh);
            break;
        }
        if (seed - t->first_seed < t->seeds) rc = take_seed(t, seed, key, params, scene, err);
    }
    if (!rc && r != SQLITE_DONE && r != SQLITE_ROW)
        rc = cl_db_fail(t->db, r, "read the held seeds", err);
    return rc;
}

int cl_jobs_precision_settle(cl_db *db, const char *sweep, const char *grp, long seeds,
                             const char *reason, long *added, int *settled, cl_error *err)
{
    *added = 0;
    *settled = 0;
    settling t = {.db = db, .sweep = sweep, .grp = grp, .seeds = seeds};
    cl_db_now(t.now);
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    /* settled already (by another worker meanwhile)? then nothing */
    sqlite3_stmt *st;
    /* and its pilot still done as it was read (every job of the group done, at least the
       pilot's): the decision is of those results */
    rc = cl_sql_prepare(db,
                        "SELECT p.first_seed, p.seeds IS NULL, p.pilot, p.max_seeds, (SELECT "
                        "count(*) FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep = "
                        "p.sweep AND m.grp = p.grp AND j.status != 'done'), (SELECT count(*) FROM "
                        "sweep_jobs m WHERE m.sweep = p.sweep AND m.grp = p.grp) FROM "
                        "precision_groups p WHERE p.sweep = ? AND p.grp = ?",
                        &st, "read the precision targets", err);
    int open = 0;
    if (!rc) {
        sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, grp, -1, SQLITE_STATIC);
        int r = sqlite3_step(st);
        if (r == SQLITE_ROW) {
            t.first_seed = sqlite3_column_int64(st, 0);
            t.pilot = (long)sqlite3_column_int64(st, 2);
            t.max = (long)sqlite3_column_int64(st, 3);
            open = sqlite3_column_int(st, 1) && sqlite3_column_int64(st, 4) == 0 &&
                   sqlite3_column_int64(st, 5) >= t.pilot;
        } else if (r != SQLITE_DONE) rc = cl_db_fail(db, r, "read the precision targets", err);
        sqlite3_finalize(st);
    }
    if (!rc && open) rc = prepare_settling(&t, err);
    if (!rc && open) rc = take_held(&t, err);
    if (!rc && open)
        rc = cl_sql_prepare(db, "DELETE FROM precision_seeds WHERE sweep = ? AND grp = ?", &st,
                            "drop the held seeds", err);
    if (!rc && open) {
        sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, grp, -1, SQLITE_STATIC);
        rc = cl_sql_step_done(db, st, "drop the held seeds", err);
        sqlite3_finalize(st);
    }
    if (!rc && open)
        rc = cl_sql_prepare(db,
                            "UPDATE precision_groups SET seeds = ?, decided = ?, reason = ? WHERE "
                            "sweep = ? AND grp = ?",
                            &st, "record a precision decision", err);
    if (!rc && open) {
        sqlite3_bind_int64(st, 1, seeds);
        sqlite3_bind_text(st, 2, t.now, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 3, reason, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 4, sweep, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 5, grp, -1, SQLITE_STATIC);
        rc = cl_sql_step_done(db, st, "record a precision decision", err);
        sqlite3_finalize(st);
    }
    settling_free(&t);
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) {
        cl_db_rollback(db);
        return rc;
    }
    *added = t.added;
    *settled = open;
    return 0;
}
