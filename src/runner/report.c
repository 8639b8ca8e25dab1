/* report.c: colony report's files (report.h): the page's own files, compiled
 * into the program from src/view/report/, and data.js, the data the page
 * draws, read from the database on a read-only connection. Each file is
 * created beside its final name with O_EXCL | O_NOFOLLOW (a planted link
 * is never written through), fsynced and renamed into place; data.js goes
 * last, so a page is never shown with half its data. */
#include "report_private.h"
#include "../base/workfile.h"
#include "../base/fsutil.h"
#include "../base/json_text.h"
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* the page's files (generated from src/view/report/ by the build) */
extern const char cl_report_index_html[], cl_report_report_js[], cl_report_report_css[],
    cl_report_uplot_js[], cl_report_uplot_css[], cl_report_uplot_license[];
static const struct {
    const char *name, *text;
} PAGE_FILES[] = {
    {"index.html", cl_report_index_html},          {"report.js", cl_report_report_js},
    {"report.css", cl_report_report_css},          {"vendor/uPlot.iife.min.js", cl_report_uplot_js},
    {"vendor/uPlot.min.css", cl_report_uplot_css}, {"vendor/LICENSE", cl_report_uplot_license},
};

/* dir/name, written whole (base/workfile.h) */
static int write_whole(const char *dir, const char *name, const char *data, size_t len,
                       cl_error *err)
{
    char *path = cl_strdupf("%s/%s", dir, name);
    int rc = path ? cl_write_file_whole(path, data, len, 1, err)
                  : cl_fail(err, CL_ENOMEM, "out of memory writing the report");
    free(path);
    return rc;
}

/* dir (its parent must exist), and the folders of the page's files inside it */
static int make_folders(const char *dir, cl_error *err)
{
    const char *sub[] = {"", "/vendor", "/render"};
    for (size_t k = 0; k < sizeof sub / sizeof sub[0]; k++) {
        char *p = cl_strdupf("%s%s", dir, sub[k]);
        if (!p) return cl_fail(err, CL_ENOMEM, "out of memory");
        struct stat st;
        int rc = 0;
        if (mkdir(p, 0777) != 0 && errno != EEXIST)
            rc = cl_fail_at(err, CL_EIO, p, 0, 0, "cannot create the report's folder: %s",
                            strerror(errno));
        else if (lstat(p, &st) != 0 || !S_ISDIR(st.st_mode))
            rc = cl_fail_at(err, CL_EINPUT, p, 0, 0,
                            "not a folder (a file or a link is in the way of the report)");
        free(p);
        if (rc) return rc;
    }
    return 0;
}

/* when the database last changed: the file's or its write-ahead log's time */
static double db_modified(const char *path)
{
    struct stat st;
    double t = stat(path, &st) == 0 ? (double)st.st_mtime : NAN;
    char *wal = cl_strdupf("%s-wal", path);
    if (wal && stat(wal, &st) == 0 && st.st_size > 0 && !((double)st.st_mtime <= t))
        t = (double)st.st_mtime;
    free(wal);
    return t;
}

static void write_header(cl_report *r, cl_strbuf *b)
{
    char gen[32], mod[32], abs[PATH_MAX];
    double modified = db_modified(r->o->db_path);
    cl_db_iso_time(r->now, gen);
    cl_db_iso_time(modified, mod);
    cl_strbuf_add(b, "window.COLONY_REPORT = {\"format\":1,\"colony\":");
    cl_json_text(b, r->o->version);
    cl_strbuf_add(b, ",\"generated\":");
    cl_json_text(b, gen);
    cl_strbuf_add(b, ",\"database\":{\"path\":");
    cl_json_text(b, realpath(r->o->db_path, abs) ? abs : r->o->db_path);
    cl_strbuf_add(b, ",\"modified\":");
    cl_json_text(b, mod[0] ? mod : NULL);
    cl_strbuf_add(b, ",\"age_s\":");
    cl_json_number(b, r->now - modified);
    cl_strbuf_add(b, "}");
}

static void free_report(cl_report *r)
{
    for (size_t k = 0; k < r->nsweeps; k++) {
        free(r->sweeps[k].name);
        free(r->sweeps[k].file);
        free(r->sweeps[k].created);
    }
    free(r->sweeps);
    for (size_t k = 0; k < r->nattempts; k++) free(r->attempts[k].worker);
    free(r->attempts);
    cl_report_free_groups(r);
    free(r->done);
    cl_strbuf_free(&r->jobs);
}

/* the page's data, from the open database; the folders are made (and the pictures drawn)
   only once the database has been read */
static int build_data(cl_report *r, cl_strbuf *data)
{
    int rc = cl_report_read_run(r);
    if (!rc) rc = make_folders(r->o->out_dir, r->err);
    if (!rc) rc = cl_report_render(r, r->o->out_dir);
    if (rc) return rc;
    write_header(r, data);
    cl_report_write_run(r, data);
    rc = cl_report_write_science(r, data);
    cl_strbuf_add(data, "\n};\n");
    if (!rc && data->oom) rc = cl_fail(r->err, CL_ENOMEM, "out of memory writing the report");
    return rc;
}

int cl_report_write(const cl_report_opts *o, cl_report_counts *n, cl_error *err)
{
    memset(n, 0, sizeof *n);
    struct stat st;
    if (stat(o->db_path, &st) != 0)
        return cl_fail_at(err, CL_EINPUT, o->db_path, 0, 0,
                          "no such database (colony submit makes one; or --db FILE)");
    cl_db db;
    int rc = cl_db_open(&db, o->db_path, 1, 0, err);
    if (rc) return rc;
    cl_report r = {.o = o, .db = &db, .now = cl_db_unix_now(), .err = err};
    cl_strbuf data = {0};
    rc = build_data(&r, &data);
    cl_db_close(&db);
    for (size_t k = 0; !rc && k < sizeof PAGE_FILES / sizeof PAGE_FILES[0]; k++)
        rc = write_whole(o->out_dir, PAGE_FILES[k].name, PAGE_FILES[k].text,
                         strlen(PAGE_FILES[k].text), err);
    if (!rc) rc = write_whole(o->out_dir, "data.js", data.s, data.n, err);
    *n = (cl_report_counts){r.nsweeps, r.njobs, r.ngroups, r.nprofiles, r.nrenders, data.n};
    cl_strbuf_free(&data);
    free_report(&r);
    return rc;
}
