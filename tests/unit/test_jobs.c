/* The job database's operations (jobdb/jobs.h) on a fresh database: a
 * submission is all or nothing and a dry run writes nothing; a claim takes
 * the first job and logs it; writes under a lease stop once another worker
 * holds it; a finish that fails part-way leaves no row of it behind; giving
 * up, status counts and colony query's sink see what was written. */
#include "base/fsutil.h"
#include "jobdb/jobs.h"
#include "t.h"
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    int rows, cols, nulls, numbers;
    char first[256];
} sink_seen;

static int on_columns(void *ctx, int n, const char *const *names)
{
    sink_seen *s = ctx;
    s->cols = n;
    (void)names;
    return 0;
}

static int on_row(void *ctx, int n, const char *const *names, const cl_value_kind *kinds,
                  const char *const *values)
{
    sink_seen *s = ctx;
    (void)names;
    if (s->rows++ == 0 && n > 0) snprintf(s->first, sizeof s->first, "%s", values[0]);
    for (int c = 0; c < n; c++) {
        s->nulls += kinds[c] == CL_VALUE_NULL;
        s->numbers += kinds[c] == CL_VALUE_NUMBER;
    }
    return 0;
}

/* the first column of the first row of sql, as text */
static const char *q1(cl_db *db, const char *sql, sink_seen *s)
{
    memset(s, 0, sizeof *s);
    cl_error e;
    cl_query_sink sink = {.ctx = s, .columns = on_columns, .row = on_row};
    if (cl_jobs_query(db, sql, &sink, &e)) snprintf(s->first, sizeof s->first, "error: %s", e.msg);
    return s->first;
}

static int submit_as(cl_db *db, const char *name, int write, int n, cl_error *e)
{
    cl_sweep_record sw = {.name = name, .file = "t.yaml", .ckpt_steps = 10, .ckpt_seconds = 60};
    cl_jobs_submission *s;
    int rc = cl_jobs_submit_begin(db, &sw, write, &s, e);
    if (rc) return rc;
    for (int k = 0; k < n && !rc; k++) {
        char key[65];
        memset(key, 'a' + k, 64);
        key[64] = 0;
        int exists = 0, member = 0;
        rc = cl_jobs_submit_exists(s, key, &exists, &member, e);
        cl_job_record j = {.key = key,
                           .params = "{seed: 1}",
                           .grp = "{}",
                           .scene = "scene",
                           .dir = "/nowhere",
                           .seed = (uint64_t)k};
        if (!rc && !exists && write) rc = cl_jobs_submit_add(s, &j, e);
        else if (!rc && !member && write) rc = cl_jobs_submit_join(s, &j, e);
    }
    int end = cl_jobs_submit_end(s, rc == 0, e);
    return rc ? rc : end;
}

static int submit(cl_db *db, int write, int n, cl_error *e)
{
    return submit_as(db, "t", write, n, e);
}

static int count_status(void *ctx, const cl_sweep_status *s)
{
    int *v = ctx;
    v[0] = s->jobs, v[1] = s->pending, v[2] = s->running, v[3] = s->interrupted;
    return 0;
}

/* A source of slice rows that yields one row and then fails, as a result
   file damaged after its first frame would. */
static int one_row_then_fail(void *src, cl_slice_row_fn row, void *ctx, cl_error *err)
{
    (void)src;
    cl_slice_row r = {
        .frame = 0, .target = 1, .slice = 0, .coord = 0.1, .observable = "S", .n = 3, .value = 0.5};
    int rc = row(ctx, &r, err);
    return rc ? rc : cl_fail(err, CL_EIO, "/nowhere/result.h5: cannot be opened");
}

int main(void)
{
    char dir[] = "/tmp/colony-test-jobs.XXXXXX", path[128];
    CHECK(mkdtemp(dir) != NULL, "temporary directory");
    snprintf(path, sizeof path, "%s/c.db", dir);
    cl_db db;
    cl_error e;
    CHECK(cl_db_open(&db, path, 0, 1, &e) == 0, "open: %s", e.msg);
    sink_seen s;

    CHECK(submit(&db, 0, 2, &e) == 0, "dry run: %s", e.msg);
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM jobs", &s), "0"), "a dry run writes nothing (%s)",
          s.first);
    CHECK(submit(&db, 1, 2, &e) == 0, "submit: %s", e.msg);
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM jobs", &s), "2"), "two jobs (%s)", s.first);
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM events WHERE kind = 'submitted'", &s), "2"),
          "two events (%s)", s.first);
    CHECK(submit(&db, 1, 3, &e) == 0, "submit again: %s", e.msg);
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM jobs", &s), "3"),
          "existing jobs stay, one more (%s)", s.first);
    /* the same jobs under another sweep: no new job, each one of both sweeps */
    CHECK(submit_as(&db, "u", 1, 2, &e) == 0, "submit as another sweep: %s", e.msg);
    CHECK(!strcmp(q1(&db,
                     "SELECT (SELECT count(*) FROM jobs) || ' ' || group_concat(sweep || job, ',') "
                     "FROM sweep_jobs",
                     &s),
                  "3 t1,t2,t3,u1,u2"),
          "two jobs of both sweeps (%s)", s.first);
    CHECK(!strcmp(q1(&db, "SELECT message FROM events WHERE job = 2 ORDER BY id DESC", &s),
                  "also in sweep u: {seed: 1}"),
          "its event (%s)", s.first);
    size_t total = 0, done = 0;
    CHECK(cl_jobs_sweep_size(&db, "u", &total, &done, &e) == 0 && total == 2,
          "sweep u has its 2 jobs (%zu)", total);
    CHECK(submit_as(&db, "u", 1, 2, &e) == 0 &&
              !strcmp(q1(&db, "SELECT count(*) FROM sweep_jobs", &s), "5"),
          "submitted again: nothing more (%s)", s.first);

    cl_claim_opts co = {.owner = "me:1", .lease_s = 60};
    cl_claimed_job job;
    CHECK(cl_jobs_claim(&db, &co, &job, &e) == 0 && job.id == 1, "claim the first job: %s", e.msg);
    CHECK(job.attempts == 1 && !strcmp(job.scene, "scene") && !strcmp(job.dir, "/nowhere") &&
              job.ckpt[0] == 0 && job.ckpt_steps == 10,
          "the claimed job's row (attempts %d, scene %s)", job.attempts, job.scene);
    CHECK(!strcmp(q1(&db, "SELECT message FROM events WHERE kind = 'claimed'", &s),
                  "claimed by me:1 (attempt 1)"),
          "claim event: %s", s.first);

    cl_lease l = {.id = job.id, .key = job.key, .owner = "me:1", .lease_s = 60};
    cl_job_progress p = {.step = 5, .t = 0.5, .coverage = 0.1, .cells = 3, .wall_s = 1.5};
    CHECK(cl_jobs_heartbeat(&db, &l, &p, &e) == 0 && !l.lost, "heartbeat: %s", e.msg);
    CHECK(!strcmp(q1(&db, "SELECT step FROM jobs WHERE id = 1", &s), "5"), "heartbeat's step (%s)",
          s.first);
    CHECK(cl_jobs_checkpoint(&db, &l, &p, "/nowhere/checkpoint.h5", "ab", &e) == 0,
          "checkpoint: %s", e.msg);
    CHECK(!strcmp(q1(&db, "SELECT checkpoint_sha256 FROM jobs WHERE id = 1", &s), "ab"),
          "checkpoint's checksum (%s)", s.first);

    /* a finish whose slice rows fail part way (its result file unreadable) fails after its
       row, its summary and a slice row were written: none of it stays */
    cl_job_summary sum = {
        .frames = 1, .k_g = 0.5, .cells = 3, .steps = 5, .sim_time = 0.5, .wall_s = 1.5};
    cl_slice_source broken = {one_row_then_fail, NULL};
    CHECK(cl_jobs_finish(&db, &l, &p, "/nowhere/result.h5", "00", &sum, broken, &e) != 0,
          "a finish whose slice rows fail fails");
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM slice_stats", &s), "0"),
          "no slice row left behind (%s)", s.first);
    CHECK(!strcmp(q1(&db, "SELECT status FROM jobs WHERE id = 1", &s), "running"),
          "the job is still running (%s)", s.first);
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM summaries", &s), "0"),
          "no summary left behind (%s)", s.first);
    CHECK(!strcmp(q1(&db, "SELECT count(*) FROM events WHERE kind = 'done'", &s), "0"),
          "no done event (%s)", s.first);

    /* another worker's lease: this one's writes stop */
    cl_lease other = l;
    other.owner = "them:2";
    CHECK(cl_jobs_heartbeat(&db, &other, &p, &e) == CL_EINTR && other.lost,
          "a heartbeat without the lease is refused");
    CHECK(cl_jobs_give_up(&db, &l, "interrupted", "stopped by a test", &e) == 0, "give up: %s",
          e.msg);
    CHECK(!strcmp(q1(&db, "SELECT status || ':' || error FROM jobs WHERE id = 1", &s),
                  "interrupted:stopped by a test"),
          "given up: %s", s.first);
    CHECK(cl_jobs_heartbeat(&db, &l, &p, &e) == CL_EINTR && l.lost, "no heartbeat once given up");
    cl_claimed_job_free(&job);

    int v[4] = {0};
    CHECK(cl_jobs_each_sweep_status(&db, "t", count_status, v, &e) == 0, "status: %s", e.msg);
    CHECK(v[0] == 3 && v[1] == 2 && v[2] == 0 && v[3] == 1, "status counts %d %d %d %d", v[0], v[1],
          v[2], v[3]);
    CHECK(cl_jobs_each_sweep_status(&db, "u", count_status, v, &e) == 0 && v[0] == 2 && v[1] == 1 &&
              v[3] == 1,
          "sweep u counts the job it shares: %d %d %d %d", v[0], v[1], v[2], v[3]);

    q1(&db, "SELECT NULL, 1, 2.5, 'x'", &s);
    CHECK(s.cols == 4 && s.rows == 1 && s.nulls == 1 && s.numbers == 2,
          "query kinds: %d cols %d nulls %d numbers", s.cols, s.nulls, s.numbers);
    CHECK(!strncmp(q1(&db, "SELEC 1", &s), "error: ", 7) && strstr(s.first, "syntax"),
          "a bad query is refused: %s", s.first);
    /* a job's directory, made with its parents; an empty one (a damaged row) is an error */
    char nested[160], parent[160];
    snprintf(parent, sizeof parent, "%s/runs", dir);
    snprintf(nested, sizeof nested, "%s/runs/abc/", dir);
    CHECK(cl_mkdir_p(nested, &e) == 0 && access(nested, W_OK) == 0, "mkdir -p: %s", e.msg);
    CHECK(cl_mkdir_p(nested, &e) == 0, "mkdir -p again: %s", e.msg);
    cl_error_clear(&e);
    CHECK(cl_mkdir_p("", &e) != 0 && e.msg[0], "an empty directory name is refused");
    snprintf(nested, sizeof nested, "%s/runs/abc", dir);
    rmdir(nested);
    rmdir(parent);
    cl_db_close(&db);
    unlink(path);
    char wal[160];
    snprintf(wal, sizeof wal, "%s-wal", path);
    unlink(wal);
    snprintf(wal, sizeof wal, "%s-shm", path);
    unlink(wal);
    rmdir(dir);
    return T_DONE();
}
