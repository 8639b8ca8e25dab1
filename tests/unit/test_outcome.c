/* Outcome files: what a task writes reads back exactly; anything else
 * (truncated, edited, foreign, malformed at any byte) is refused with the
 * file's name and a line, and cl_outcome_parse never reads past its buffer. */
#include "jobdb/outcome.h"
#include "core/sha256.h"
#include "t.h"
#include <stdlib.h>
#include <string.h>
#include <math.h>

static void sample(cl_outcome *o)
{
    cl_outcome_init(o);
    memset(o->key, 'a', 64);
    strcpy(o->status, "done");
    memset(o->digest, '0', 64);
    strcpy(o->error, "");
    o->steps = 453241;
    o->sim_time = 9.064823;
    o->coverage = 0.6;
    o->cells = 130;
    o->wall_s = 7.25;
    o->started = 1.7e9;
    o->finished = 1.7e9 + 7.25;
    strcpy(o->host, "node 01");
    strcpy(o->slurm_job, "12_3");
    o->frames = 3;
    o->k_g = 0.1 / 3;
    o->rho_rate = -1e-300;
    o->gamma = 1.0 / 7;
    o->dt_min = 2e-5;
    o->dt_max = 2e-5;
    o->rho_rate_bulk = 0.106;
    o->rho_rate_paper = 1.0 / 3;
    o->rho_rate_flux = NAN; /* flux: not measured (off a sphere) */
    o->cell_steps = 58912345;
    o->attempt_s = 7.0 / 3;
    o->peak_memory_mib = 41.5;
    o->defect_check_failed = 1;
    cl_error e;
    for (int k = 0; k < 5; k++) {
        cl_outcome_slice s = {.frame = k,
                              .target = 0.2 * k,
                              .slice = k,
                              .coord = 0.1 * k,
                              .n = k,
                              .value = 1.0 / (k + 3)};
        strcpy(s.observable, "S");
        cl_outcome_add_slice(o, &s, &e);
    }
}

/* text with its end line's checksum made right (text ends "end <64 hex>\n") */
static void reseal(char *text)
{
    char *end = strstr(text, "\nend ") + 1;
    cl_sha256 h;
    unsigned char d[32];
    cl_sha256_init(&h);
    cl_sha256_update(&h, text, (size_t)(end - text));
    cl_sha256_final(&h, d);
    cl_sha256_hex(d, end + 4);
    end[68] = '\n';
}

/* the text without its line starting with tag (a newline and tag, e.g. "\ncost ") */
static void drop_line(char *text, const char *tag)
{
    char *at = strstr(text, tag) + 1;
    memmove(at, strchr(at, '\n') + 1, strlen(strchr(at, '\n') + 1) + 1);
}

/* a format-3 file (no checks line) and a format-2 one (no cost line either) of an older
   colony still read, what they lack unknown; a newer format without those lines, or with an
   impossible one, does not */
static void check_older_format(const char *v4)
{
    cl_outcome r;
    cl_error e;
    char *v3 = strdup(v4);
    drop_line(v3, "\nchecks ");
    v3[15] = '3';
    reseal(v3);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(v3, strlen(v3), "v3", &r, &e) == 0 && isnan(r.defect_check_failed) &&
              r.cell_steps > 0,
          "format 3 reads, its checks unknown: %s", e.msg);
    cl_outcome_free(&r);
    v3[15] = '4';
    reseal(v3);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(v3, strlen(v3), "v4", &r, &e) != 0 && strstr(e.msg, "'checks'"),
          "format 4 without the checks line refused: %s", e.msg);
    v3[15] = '3';
    char *old = v3, *cost = strstr(old, "\ncost ") + 1;
    memmove(cost, strchr(cost, '\n') + 1, strlen(strchr(cost, '\n') + 1) + 1);
    old[15] = '2';
    reseal(old);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(old, strlen(old), "v2", &r, &e) == 0 && r.cell_steps == 0 &&
              isnan(r.peak_memory_mib),
          "format 2 reads, cost unknown: %s", e.msg);
    cl_outcome_free(&r);
    old[15] = '3';
    reseal(old);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(old, strlen(old), "v3", &r, &e) != 0 && strstr(e.msg, "'cost'"),
          "format 3 without the cost line refused: %s", e.msg);
    free(old);
    char *many = strdup(v4), *k = strstr(many, "\nchecks ") + 8;
    *k = '-'; /* a negative count */
    reseal(many);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(many, strlen(many), "neg", &r, &e) != 0 && strstr(e.msg, "checks"),
          "a check count out of range refused: %s", e.msg);
    free(many);
    char *neg = strdup(v4), *c = strstr(neg, "\ncost ") + 6;
    *c = '-'; /* a negative cell-step count */
    reseal(neg);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(neg, strlen(neg), "neg", &r, &e) != 0 && strstr(e.msg, "cost"),
          "a cost out of range refused: %s", e.msg);
    free(neg);
}

int main(void)
{
    cl_outcome o, r;
    cl_error e;
    sample(&o);
    size_t len;
    char *text = cl_outcome_format(&o, &len);
    CHECK(text && len == strlen(text), "formats");
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(text, len, "x/outcome.txt", &r, &e) == 0, "reads back: %s", e.msg);
    CHECK(!strcmp(r.key, o.key) && !strcmp(r.digest, o.digest) && !strcmp(r.status, "done"),
          "key, digest, status");
    CHECK(r.steps == o.steps && r.cells == o.cells && r.sim_time == o.sim_time && r.k_g == o.k_g &&
              r.rho_rate == o.rho_rate && r.gamma == o.gamma,
          "numbers read back exactly");
    CHECK(r.rho_rate_bulk == o.rho_rate_bulk && r.rho_rate_paper == o.rho_rate_paper &&
              isnan(r.rho_rate_flux),
          "the three rho_dot/rho read back, nan as not measured");
    CHECK(!strcmp(r.host, "node_01") && !strcmp(r.slurm_job, "12_3"),
          "host (spaces replaced) and Slurm task");
    CHECK(r.nslices == 5 && r.slices[4].value == 1.0 / 7 && !strcmp(r.slices[2].observable, "S"),
          "slice rows");
    CHECK(!strcmp(r.sha256, o.sha256), "checksum");
    CHECK(r.cell_steps == o.cell_steps && r.attempt_s == o.attempt_s &&
              r.peak_memory_mib == o.peak_memory_mib && r.defect_check_failed == 1,
          "the attempt's cost reads back");
    cl_outcome_free(&r);
    check_older_format(text);
    /* an error with newlines and percent signs survives */
    strcpy(o.status, "failed");
    o.digest[0] = 0;
    strcpy(o.error, "line 1\nline 2: 100% wrong\t!");
    free(text);
    text = cl_outcome_format(&o, &len);
    CHECK(cl_outcome_parse(text, len, "x", &r, &e) == 0 && !strcmp(r.error, o.error) &&
              !r.digest[0],
          "error text round trip: '%s'", r.error);
    cl_outcome_free(&r);
    /* every truncation is refused, naming the file */
    int refused = 0;
    for (size_t n = 0; n < len; n++) {
        char *copy = malloc(n ? n : 1); /* exactly n bytes: ASan catches a read past them */
        memcpy(copy, text, n);
        cl_error_clear(&e);
        if (cl_outcome_parse(copy, n, "cut.txt", &r, &e) != 0 && !strcmp(e.file, "cut.txt") &&
            e.line >= 1)
            refused++;
        else cl_outcome_free(&r);
        free(copy);
    }
    CHECK(refused == (int)len, "every truncation refused (%d of %zu)", refused, len);
    /* every single-byte change is refused (the checksum, or the syntax) */
    refused = 0;
    for (size_t n = 0; n < len; n++) {
        char *copy = malloc(len);
        memcpy(copy, text, len);
        copy[n] ^= (n % 3 == 0) ? 0x01 : (n % 3 == 1) ? 0x20 : 0x7f;
        cl_error_clear(&e);
        if (cl_outcome_parse(copy, len, "edit.txt", &r, &e) != 0) refused++;
        else cl_outcome_free(&r);
        free(copy);
    }
    CHECK(refused == (int)len, "every edited byte refused (%d of %zu)", refused, len);
    /* a file that is not an outcome at all */
    cl_error_clear(&e);
    CHECK(cl_outcome_parse("hello\n", 6, "other.txt", &r, &e) != 0 &&
              strstr(e.msg, "not a colony outcome file"),
          "foreign file: %s", e.msg);
    /* a done outcome without a digest is refused even with a good checksum */
    strcpy(o.status, "done");
    o.digest[0] = 0;
    o.error[0] = 0;
    free(text);
    text = cl_outcome_format(&o, &len);
    cl_error_clear(&e);
    CHECK(cl_outcome_parse(text, len, "x", &r, &e) != 0 && e.line == 4,
          "done without a digest refused at line 4: %d %s", e.line, e.msg);
    free(text);
    cl_outcome_free(&o);
    return T_DONE();
}
