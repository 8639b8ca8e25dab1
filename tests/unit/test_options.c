/* The command-line option parser (src/cli/options.c): values of every kind in
 * both spellings, the messages for each way an argument can be wrong, and
 * the --help text written from the same table. */
#include "cli/options.h"
#include "input/units.h"
#include "t.h"
#include <stdlib.h>
#include <string.h>

typedef struct {
    long jobs;
    double every;
    int quiet, fmt;
    const char *out, *db, *one;
    double length;
    cli_list sets;
} args;

static const char *const HELP_NAMES[] = {"jobs",   "quiet", "out",    "set",
                                         "format", "every", "length", NULL};

static void table(args *a, cli_option *o)
{
    const cli_option t[] = {
        {"jobs", 'j', CLI_INT, "N", "worker processes", .num = &a->jobs, .min = 1, .max = 256},
        {"quiet", 0, CLI_FLAG, NULL, "say nothing", .flag = &a->quiet},
        {"out", 0, CLI_PATH, "DIR", "where the results go", .str = &a->out},
        {"set", 0, CLI_STRING, "key=value", "an override (repeatable)", .list = &a->sets},
        {"format", 0, CLI_CHOICE, NULL, "how rows are printed", .flag = &a->fmt,
         .choices = "table|csv|json"},
        {"every", 0, CLI_DOUBLE, "SECONDS", "redraw every SECONDS\nuntil the end",
         .real = &a->every, .optional = 1},
        {"length", 0, CLI_QUANTITY, "L", "a length", .real = &a->length, .dim = CL_DIM_LENGTH},
        {0},
    };
    memcpy(o, t, sizeof t);
}

/* parses argv (NULL-ended) into a; returns cli_parse's status, and what it printed in msg */
static int run(args *a, char *msg, size_t size, const char *const *argv_in)
{
    static cli_option opts[8];
    memset(a, 0, sizeof *a);
    a->jobs = 1;
    a->every = 2;
    table(a, opts);
    const cli_spec spec = {
        "colony test", "[FILE]",      0, 1, "Tests the parser.", "colony test -j 2",
        .opts = opts,  .one = &a->one};
    char *argv[16];
    int argc = 0;
    for (; argv_in[argc]; argc++) argv[argc] = (char *)argv_in[argc];
    FILE *f = tmpfile();
    int rc = cli_parse(&spec, argc, argv, NULL, f);
    rewind(f);
    size_t n = fread(msg, 1, size - 1, f);
    msg[n] = 0;
    fclose(f);
    return rc;
}

#define ARGV(...) ((const char *const[]){"test", __VA_ARGS__, NULL})

static void values(void)
{
    args a;
    char m[512];
    int rc = run(&a, m, sizeof m,
                 ARGV("-j", "3", "--out=o", "--set", "a=1", "--set=b=2", "--quiet", "f.h5"));
    CHECK(rc == CLI_GO && a.jobs == 3 && !strcmp(a.out, "o") && a.quiet == 1, "rc %d: %s", rc, m);
    CHECK(a.sets.n == 2 && !strcmp(a.sets.v[0], "a=1") && !strcmp(a.sets.v[1], "b=2"), "sets %zu",
          a.sets.n);
    CHECK(a.one && !strcmp(a.one, "f.h5"), "operand %s", a.one ? a.one : "(none)");
    cli_list_free(&a.sets);
    rc = run(&a, m, sizeof m, ARGV("-j12", "--jobs", "7", "--format", "csv", "--length", "2 mm"));
    CHECK(rc == CLI_GO && a.jobs == 7 && a.fmt == 1 && fabs(a.length - 2000) < 1e-9, "rc %d: %s",
          rc, m);
    rc = run(&a, m, sizeof m, ARGV("--every", "5", "--", "-x"));
    CHECK(rc == CLI_GO && a.every == 5 && a.one && !strcmp(a.one, "-x"), "optional value taken: %s",
          m);
    rc = run(&a, m, sizeof m, ARGV("--every", "f.h5"));
    CHECK(rc == CLI_GO && a.every == 2 && a.one && !strcmp(a.one, "f.h5"),
          "optional value left out: %s", m);
}

static void expect(const char *const *argv, const char *want)
{
    args a;
    char m[512];
    int rc = run(&a, m, sizeof m, argv);
    CHECK(rc == 2 && strstr(m, want), "%s: rc %d, wanted '%s', got '%s'", argv[1], rc, want, m);
    CHECK(a.sets.v == NULL, "%s: nothing left to free", argv[1]);
}

static void errors(void)
{
    expect(ARGV("--jobs", "x"), "colony test: --jobs expects an integer from 1 to 256, got 'x'\n");
    expect(ARGV("-j", "0"), "colony test: -j expects an integer from 1 to 256, got '0'");
    expect(ARGV("-j", "3x"), "got '3x'");
    expect(ARGV("--jobs", "99999999999999999999"), "expects an integer");
    expect(ARGV("--set", "a=1", "--out"), "colony test: --out needs a value: --out DIR");
    expect(ARGV("--out="), "colony test: --out expects a path, got ''");
    expect(ARGV("--jbos", "2"),
           "colony test: unknown option '--jbos': did you mean --jobs? (see colony test --help)");
    expect(ARGV("--zzz"), "colony test: unknown option '--zzz' (see colony test --help)");
    expect(ARGV("-x"), "unknown option '-x'");
    expect(ARGV("--quiet=1"), "colony test: --quiet takes no value, got '--quiet=1'");
    expect(ARGV("--format", "xml"), "colony test: --format expects table, csv or json, got 'xml'");
    expect(ARGV("--every=soon"), "colony test: --every expects a number, got 'soon'");
    expect(ARGV("--length", "2"), "colony test: --length got '2': missing unit");
    expect(ARGV("a", "b"), "colony test: unexpected argument 'b' (see colony test --help)");
}

static void help(void)
{
    args a;
    cli_option opts[8];
    table(&a, opts);
    const cli_spec spec = {"colony test",       "[FILE]",           0,           1,
                           "Tests the parser.", "colony test -j 2", .opts = opts};
    char text[4096];
    FILE *f = tmpfile();
    cli_help(&spec, f);
    rewind(f);
    text[fread(text, 1, sizeof text - 1, f)] = 0;
    fclose(f);
    const char *usage =
        "usage: colony test [FILE] [-j N] [--quiet] [--out DIR] [--set key=value ...]\n"
        "                   [--format table|csv|json] [--every [SECONDS]] [--length L]\n";
    CHECK(!strncmp(text, usage, strlen(usage)), "usage lines: %.200s", text);
    for (size_t k = 0; HELP_NAMES[k]; k++) {
        char line[64];
        snprintf(line, sizeof line, "--%s", HELP_NAMES[k]);
        const char *at = strstr(strstr(text, "options:"), line);
        CHECK(at != NULL, "--help lists %s", line);
    }
    CHECK(strstr(text, "  -j, --jobs N") && strstr(text, "--format table|csv|json") &&
              strstr(text, "--every [SECONDS]"),
          "option forms in: %s", text);
    CHECK(strstr(text, "redraw every SECONDS\n") && strstr(text, "until the end\n"),
          "help lines split: %s", text);
    CHECK(strstr(text, "\nexample:\n  colony test -j 2\n") && strstr(text, "-h, --help"),
          "example: %s", text);
}

static void nearest(void)
{
    const char *const names[] = {"submit", "status", "cancel", NULL};
    CHECK(cli_nearest("sbumit", names) && !strcmp(cli_nearest("sbumit", names), "submit"),
          "a swap");
    CHECK(cli_nearest("stat", names) && !strcmp(cli_nearest("stat", names), "status"), "a prefix");
    CHECK(cli_nearest("xyz", names) == NULL, "nothing near");
}

int main(void)
{
    values();
    errors();
    help();
    nearest();
    return T_DONE();
}
