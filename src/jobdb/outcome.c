/* outcome.c: writing and parsing outcome files (outcome.h). The writer
 * escapes the error text and turns blanks in the host, Slurm job and
 * observable names into '_', so that every line parses back. The parser takes
 * the lines in their written order, checks each field's range and the `end`
 * checksum, and on any refusal frees the slice rows it read (the other
 * fields of o are then meaningless). */
#include "outcome.h"
#include "../core/sha256.h"
#include "../base/workfile.h"
#include "../base/fsutil.h"
#include "../base/strbuf.h"
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_LINE 4096

void cl_outcome_init(cl_outcome *o)
{
    memset(o, 0, sizeof *o);
    o->peak_memory_mib = NAN;
    o->defect_check_failed = NAN;
}

void cl_outcome_free(cl_outcome *o)
{
    free(o->slices);
    o->slices = NULL;
    o->nslices = o->capslices = 0;
}

int cl_outcome_add_slice(cl_outcome *o, const cl_outcome_slice *s, cl_error *err)
{
    if (o->nslices == o->capslices) {
        size_t cap = o->capslices ? 2 * o->capslices : 256;
        cl_outcome_slice *p = realloc(o->slices, cap * sizeof *p);
        if (!p) return cl_fail(err, CL_ENOMEM, "out of memory for slice rows");
        o->slices = p;
        o->capslices = cap;
    }
    o->slices[o->nslices++] = *s;
    return 0;
}

int cl_outcome_add_slice_row(void *o, const cl_slice_row *r, cl_error *err)
{
    cl_outcome_slice s = {.frame = r->frame,
                          .target = r->target,
                          .slice = r->slice,
                          .coord = r->coord,
                          .n = r->n,
                          .value = r->value};
    snprintf(s.observable, sizeof s.observable, "%s", r->observable);
    return cl_outcome_add_slice(o, &s, err);
}

static int is_hex64(const char *s)
{
    if (strlen(s) != 64) return 0;
    for (const char *c = s; *c; c++)
        if (!((*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'f'))) return 0;
    return 1;
}

static void escape(cl_strbuf *b, const char *s)
{
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c < 0x20 || *c == '%' || *c == 0x7f) cl_strbuf_addf(b, "%%%02X", *c);
        else {
            char ch[2] = {(char)*c, 0};
            cl_strbuf_add(b, ch);
        }
    }
}

static int unescape(const char *s, char *out, size_t size)
{
    size_t n = 0;
    for (; *s; s++) {
        int c = (unsigned char)*s;
        if (c == '%') {
            unsigned v;
            if (!s[1] || !s[2] || sscanf(s + 1, "%2X", &v) != 1) return -1;
            c = (int)v;
            s += 2;
            if (c == 0) return -1;
        }
        if (n + 1 >= size) return -1;
        out[n++] = (char)c;
    }
    out[n] = 0;
    return 0;
}

/* one token without spaces; the token is copied to a safe name */
static void word(char *out, size_t size, const char *in)
{
    snprintf(out, size, "%s", in && in[0] ? in : "-");
    for (char *c = out; *c; c++)
        if (*c <= ' ' || *c == 0x7f) *c = '_';
}

char *cl_outcome_format(cl_outcome *o, size_t *len)
{
    cl_strbuf b = {0};
    char host[128], job[64];
    word(host, sizeof host, o->host);
    word(job, sizeof job, o->slurm_job);
    cl_strbuf_addf(&b, "colony-outcome 4\nkey %s\nstatus %s\ndigest %s\nerror ", o->key, o->status,
                   o->digest[0] ? o->digest : "-");
    if (o->error[0]) escape(&b, o->error);
    else cl_strbuf_add(&b, "-");
    cl_strbuf_addf(&b, "\nprogress %llu %.17g %.17g %llu\n", (unsigned long long)o->steps,
                   o->sim_time, o->coverage, (unsigned long long)o->cells);
    cl_strbuf_addf(&b, "timing %.17g %.17g %.17g\nwhere %s %s\n", o->wall_s, o->started,
                   o->finished, host, job);
    cl_strbuf_addf(&b,
                   "summary %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %llu\n",
                   o->frames, o->k_g, o->rho_rate, o->gamma, o->density_strain, o->k_g_paper,
                   o->k_g_euler_lotka, o->stability, o->max_overlap, o->dt_min, o->dt_max,
                   (unsigned long long)o->rejected);
    cl_strbuf_addf(&b, "rates %.17g %.17g %.17g\n", o->rho_rate_bulk, o->rho_rate_paper,
                   o->rho_rate_flux);
    cl_strbuf_addf(&b, "cost %llu %.17g %.17g\n", (unsigned long long)o->cell_steps, o->attempt_s,
                   o->peak_memory_mib);
    cl_strbuf_addf(&b, "checks %.17g\n", o->defect_check_failed);
    for (size_t k = 0; k < o->nslices; k++) {
        const cl_outcome_slice *s = &o->slices[k];
        char obs[32];
        word(obs, sizeof obs, s->observable);
        cl_strbuf_addf(&b, "slice %d %.17g %ld %.17g %s %.17g %.17g\n", s->frame, s->target,
                       s->slice, s->coord, obs, s->n, s->value);
    }
    if (b.oom) {
        free(b.s);
        return NULL;
    }
    cl_sha256 h;
    unsigned char d[32];
    cl_sha256_init(&h);
    cl_sha256_update(&h, b.s, b.n);
    cl_sha256_final(&h, d);
    cl_sha256_hex(d, o->sha256);
    cl_strbuf_addf(&b, "end %s\n", o->sha256);
    if (len) *len = b.n;
    return cl_strbuf_take(&b);
}

int cl_outcome_write(const char *dir, cl_outcome *o, cl_error *err)
{
    char *path = cl_strdupf("%s/%s", dir, CL_OUTCOME_FILE);
    size_t len = 0;
    char *text = path ? cl_outcome_format(o, &len) : NULL;
    int rc = text ? cl_write_file_whole(path, text, len, 1, err)
                  : cl_fail(err, CL_ENOMEM, "out of memory formatting %s", path ? path : dir);
    free(text);
    free(path);
    return rc;
}

/* ---- parsing ---- */

typedef struct {
    const char *buf, *name;
    size_t len, pos;
    int line, version; /* version: the file's format, 2, 3 or 4 */
    char text[MAX_LINE];
    cl_error *err;
} reader;

static int bad(reader *r, const char *fmt, const char *what)
{
    return cl_fail_at(r->err, CL_EINPUT, r->name, r->line, 1, fmt, what);
}

/* the next line into r->text, without its newline; -1 at the end */
static int next_line(reader *r)
{
    if (r->pos >= r->len) return -1;
    const char *start = r->buf + r->pos;
    const char *nl = memchr(start, '\n', r->len - r->pos);
    r->line++;
    if (!nl) {
        bad(r,
            "the %s is cut short (no newline at the end of the line): not a complete colony "
            "outcome file",
            "file");
        return -2;
    }
    size_t n = (size_t)(nl - start);
    if (n >= MAX_LINE) {
        bad(r, "%s longer than 4095 bytes", "line");
        return -2;
    }
    if (memchr(start, 0, n)) {
        bad(r, "a %s byte in the line", "NUL");
        return -2;
    }
    memcpy(r->text, start, n);
    r->text[n] = 0;
    r->pos += n + 1;
    return 0;
}

/* the line must start with "tag "; returns the rest */
static const char *expect(reader *r, const char *tag)
{
    int k = next_line(r);
    if (k == -1) {
        r->line++;
        bad(r, "the file ends early: expected a '%s' line", tag);
        return NULL;
    }
    if (k < 0) return NULL;
    size_t n = strlen(tag);
    if (strncmp(r->text, tag, n) != 0 || r->text[n] != ' ') {
        bad(r, "expected a '%s' line", tag);
        return NULL;
    }
    return r->text + n + 1;
}

static int numbers(reader *r, const char *s, double *v, int n, const char *tag)
{
    char *end;
    for (int k = 0; k < n; k++) {
        while (*s == ' ') s++;
        if (!*s) return bad(r, "too few numbers on the '%s' line", tag);
        errno = 0;
        v[k] = strtod(s, &end);
        if (end == s || (*end && *end != ' '))
            return bad(r, "a number that does not read on the '%s' line", tag);
        s = end;
    }
    if (*s) return bad(r, "more fields than expected on the '%s' line", tag);
    return 0;
}

/* one number and the single space after it (none at the end); -1 if it does not read */
static int num(const char **s, double *v, int last)
{
    char *end;
    *v = strtod(*s, &end);
    if (end == *s || (last ? *end != 0 : *end != ' ')) return -1;
    *s = last ? end : end + 1;
    return 0;
}

/* "FRAME TARGET SLICE COORD OBSERVABLE N VALUE", single spaces (what cl_outcome_format writes) */
static int slice_fields(const char *s, double *f, double *tg, double *si, double *co, char *obs,
                        size_t osize, double *n, double *val)
{
    if (num(&s, f, 0) || num(&s, tg, 0) || num(&s, si, 0) || num(&s, co, 0)) return -1;
    size_t k = strcspn(s, " ");
    if (k == 0 || k >= osize || s[k] != ' ') return -1;
    memcpy(obs, s, k);
    obs[k] = 0;
    s += k + 1;
    return num(&s, n, 0) || num(&s, val, 1) ? -1 : 0;
}

/* `where HOST SLURM_JOB`: two words with one space between, each shorter
 * than its field (sscanf's %127s split a longer word in two, and a word
 * followed by a tab left no space to find). */
static int where_words(const char *s, cl_outcome *o)
{
    static const char blank[] = " \t\n\v\f\r";
    size_t h = strcspn(s, blank);
    const char *job = s + h + 1;
    size_t j = s[h] == ' ' ? strcspn(job, blank) : 0;
    if (h == 0 || j == 0 || job[j] || h >= sizeof o->host || j >= sizeof o->slurm_job) return -1;
    memcpy(o->host, s, h);
    o->host[h] = 0;
    memcpy(o->slurm_job, job, j);
    o->slurm_job[j] = 0;
    return 0;
}

static int whole(double x)
{
    return isfinite(x) && x >= 0 && x < 9.007199254740992e15 && x == floor(x);
}

/* key, status, digest, error */
static int parse_header(reader *r, cl_outcome *o)
{
    const char *s;
    if (!(s = expect(r, "key"))) return 1;
    if (!is_hex64(s)) {
        bad(r, "the %s is not 64 lowercase hex digits", "key");
        return 1;
    }
    snprintf(o->key, sizeof o->key, "%s", s);
    if (!(s = expect(r, "status"))) return 1;
    if (strcmp(s, "done") && strcmp(s, "failed") && strcmp(s, "interrupted")) {
        bad(r, "status must be done, failed or interrupted%s", "");
        return 1;
    }
    snprintf(o->status, sizeof o->status, "%s", s);
    if (!(s = expect(r, "digest"))) return 1;
    if (strcmp(s, "-") && !is_hex64(s)) {
        bad(r, "the %s is neither '-' nor 64 lowercase hex digits", "digest");
        return 1;
    }
    snprintf(o->digest, sizeof o->digest, "%s", strcmp(s, "-") ? s : "");
    if (!strcmp(o->status, "done") && !o->digest[0]) {
        bad(r, "a done job must have a %s", "digest");
        return 1;
    }
    if (!(s = expect(r, "error"))) return 1;
    if (strcmp(s, "-") && unescape(s, o->error, sizeof o->error) != 0) {
        bad(r, "a malformed %%XX escape or an over-long %s", "error");
        return 1;
    }
    return 0;
}

/* what the attempt cost (format 3 on; format 2 files leave them unknown) */
static int parse_cost(reader *r, cl_outcome *o)
{
    const char *s;
    double v[3];
    if (!(s = expect(r, "cost")) || numbers(r, s, v, 3, "cost")) return 1;
    if (!whole(v[0]) || !(v[1] >= 0) || !isfinite(v[1]) || isinf(v[2]) || v[2] <= 0) {
        bad(r, "the %s figures are out of range", "cost");
        return 1;
    }
    o->cell_steps = (uint64_t)v[0];
    o->attempt_s = v[1];
    o->peak_memory_mib = v[2];
    return 0;
}

/* the checks' counts (format 4 on; older files leave them unknown) */
static int parse_checks(reader *r, cl_outcome *o)
{
    const char *s;
    double v[1];
    if (!(s = expect(r, "checks")) || numbers(r, s, v, 1, "checks")) return 1;
    if (!isnan(v[0]) && !whole(v[0])) {
        bad(r, "the %s figures are out of range", "checks");
        return 1;
    }
    o->defect_check_failed = v[0];
    return 0;
}

/* progress, timing, where, summary, rates, cost, checks */
static int parse_figures(reader *r, cl_outcome *o)
{
    const char *s;
    double v[12];
    if (!(s = expect(r, "progress")) || numbers(r, s, v, 4, "progress")) return 1;
    if (!whole(v[0]) || !whole(v[3]) || !isfinite(v[1]) || !isfinite(v[2])) {
        bad(r, "the %s figures are out of range", "progress");
        return 1;
    }
    o->steps = (uint64_t)v[0];
    o->sim_time = v[1];
    o->coverage = v[2];
    o->cells = (uint64_t)v[3];
    if (!(s = expect(r, "timing")) || numbers(r, s, v, 3, "timing")) return 1;
    if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]) || v[0] < 0) {
        bad(r, "the %s figures are out of range", "timing");
        return 1;
    }
    o->wall_s = v[0];
    o->started = v[1];
    o->finished = v[2];
    if (!(s = expect(r, "where"))) return 1;
    if (where_words(s, o) != 0) {
        bad(r, "expected 'where HOST SLURM_JOB'%s", "");
        return 1;
    }
    if (!(s = expect(r, "summary")) || numbers(r, s, v, 12, "summary")) return 1;
    if (!whole(v[0]) || v[0] > 1e6 || !whole(v[11])) {
        bad(r, "the %s frame count or rejected steps are out of range", "summary");
        return 1;
    }
    o->frames = (int)v[0];
    o->k_g = v[1];
    o->rho_rate = v[2];
    o->gamma = v[3];
    o->density_strain = v[4];
    o->k_g_paper = v[5];
    o->k_g_euler_lotka = v[6];
    o->stability = v[7];
    o->max_overlap = v[8];
    o->dt_min = v[9];
    o->dt_max = v[10];
    o->rejected = (uint64_t)v[11];
    if (!(s = expect(r, "rates")) || numbers(r, s, v, 3, "rates")) return 1;
    if (isinf(v[0]) || isinf(v[1]) || isinf(v[2])) {
        bad(r, "the %s are infinite", "rates");
        return 1;
    }
    o->rho_rate_bulk = v[0];
    o->rho_rate_paper = v[1];
    o->rho_rate_flux = v[2];
    if (r->version >= 3 && parse_cost(r, o)) return 1;
    return r->version >= 4 ? parse_checks(r, o) : 0;
}

/* the slice rows, then the end line with the checksum of all before it */
static int parse_rows(reader *r, cl_outcome *o)
{
    for (;;) {
        size_t at = r->pos;
        int k = next_line(r);
        if (k == -1) {
            r->line++;
            bad(r, "the file ends early: expected an '%s' line (the checksum)", "end");
            return 1;
        }
        if (k < 0) return 1;
        if (!strncmp(r->text, "end ", 4)) {
            const char *sum = r->text + 4;
            if (!is_hex64(sum)) {
                bad(r, "the %s checksum is not 64 lowercase hex digits", "end");
                return 1;
            }
            if (r->pos != r->len) {
                r->line++;
                bad(r, "data after the '%s' line", "end");
                return 1;
            }
            cl_sha256 h;
            unsigned char d[32];
            cl_sha256_init(&h);
            cl_sha256_update(&h, r->buf, at);
            cl_sha256_final(&h, d);
            cl_sha256_hex(d, o->sha256);
            if (strcmp(o->sha256, sum) != 0) {
                bad(r,
                    "the checksum does not match the contents (the %s is corrupted or was edited)",
                    "file");
                return 1;
            }
            return 0;
        }
        if (strncmp(r->text, "slice ", 6) != 0) {
            bad(r, "expected a 'slice' or an '%s' line", "end");
            return 1;
        }
        cl_outcome_slice sl = {0};
        char obs[64];
        double f, tg, si, co, n, val;
        if (slice_fields(r->text + 6, &f, &tg, &si, &co, obs, sizeof obs, &n, &val) != 0) {
            bad(r, "expected 'slice FRAME TARGET SLICE COORD OBSERVABLE N VALUE'%s", "");
            return 1;
        }
        if (!whole(f) || f > 1e6 || !whole(si) || si > 1e9 || !isfinite(tg) || !isfinite(co) ||
            !isfinite(n) || !isfinite(val) || strlen(obs) >= sizeof sl.observable) {
            bad(r, "a %s row with a value out of range or not finite", "slice");
            return 1;
        }
        sl.frame = (int)f;
        sl.target = tg;
        sl.slice = (long)si;
        sl.coord = co;
        sl.n = n;
        sl.value = val;
        snprintf(sl.observable, sizeof sl.observable, "%s", obs);
        if (cl_outcome_add_slice(o, &sl, r->err) != 0) return 1;
    }
}

int cl_outcome_parse(const char *buf, size_t len, const char *name, cl_outcome *o, cl_error *err)
{
    cl_outcome_init(o);
    reader r = {.buf = buf, .name = name ? name : "(outcome)", .len = len, .err = err};
    if (next_line(&r) == 0 && !strcmp(r.text, "colony-outcome 4")) r.version = 4;
    else if (r.line == 1 && !strcmp(r.text, "colony-outcome 3")) r.version = 3;
    else if (r.line == 1 && !strcmp(r.text, "colony-outcome 2")) r.version = 2;
    else
        return cl_fail_at(err, CL_EINPUT, r.name, 1, 1,
                          "not a colony outcome file (expected the first line 'colony-outcome 4', "
                          "or 3 or 2 from an older colony)");
    if (parse_header(&r, o) == 0 && parse_figures(&r, o) == 0 && parse_rows(&r, o) == 0) return 0;
    cl_outcome_free(o);
    return err->code ? err->code : CL_EINPUT;
}

int cl_outcome_read(const char *path, cl_outcome *o, cl_error *err)
{
    cl_outcome_init(o);
    FILE *f = fopen(path, "rb");
    if (!f) return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || st.st_size > (off_t)256 << 20) {
        fclose(f);
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "too large for an outcome file (over 256 MiB) or unreadable");
    }
    size_t size = (size_t)st.st_size;
    char *buf = malloc(size ? size : 1);
    if (!buf) {
        fclose(f);
        return cl_fail(err, CL_ENOMEM, "out of memory reading %s", path);
    }
    size_t got = fread(buf, 1, size, f);
    fclose(f);
    if (got != size) {
        free(buf);
        return cl_fail_at(err, CL_EIO, path, 0, 0, "short read");
    }
    int rc = cl_outcome_parse(buf, size, path, o, err);
    free(buf);
    return rc;
}
