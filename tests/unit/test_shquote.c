/* test_shquote.c: values written into the Slurm batch script: single-quoting
 * (base/shquote.h) read back by bash as the very same bytes, with nothing
 * run; the one name check (base/names.h); and the script itself
 * (runner/slurm.h): every path quoted, '%' doubled in --output, a hostile
 * name or path refused before anything is written. */
#include "base/names.h"
#include "base/shquote.h"
#include "runner/slurm.h"
#include "t.h"
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* bash reads the quoted word back: printf '%s' WORD prints exactly s */
static void check_round_trip(const char *s, const char *canary)
{
    char *q = cl_sh_quote_dup(s);
    cl_strbuf cmd = {0};
    cl_strbuf_add(&cmd, "cd /tmp && printf '%s' ");
    cl_strbuf_add(&cmd, q);
    char *c = cl_strbuf_take(&cmd);
    FILE *p = popen(c, "r");
    char out[512] = "";
    size_t n = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[n] = 0;
    if (p) pclose(p);
    CHECK(!strcmp(out, s), "'%s' quoted as %s reads back as '%s'", s, q, out);
    CHECK(access(canary, F_OK) != 0, "quoting '%s' ran a command (%s exists)", s, canary);
    free(q);
    free(c);
}

static void check_script(void)
{
    cl_slurm_submit_opts o = {.colony = "/opt/my colony/bin/colony's", .db_path = "/p/c.db"};
    cl_error err;
    char *s = cl_slurm_script(&o, "demo", "/p/100%/runs/slurm/demo $(x).list",
                              "/p/100%A/runs/slurm/logs", 3, &err);
    CHECK(s != NULL, "a script for paths with '%%', '$(', a space and a quote");
    if (s) {
        CHECK(strstr(s, "#SBATCH --output=/p/100%%A/runs/slurm/logs/%A_%a.out\n") != NULL,
              "'%%' doubled in --output: %s", s);
        CHECK(strstr(s, "exec '/opt/my colony/bin/colony'\\''s' slurm task --list "
                        "'/p/100%/runs/slurm/demo $(x).list' --index") != NULL,
              "the exec line quotes every path: %s", s);
    }
    free(s);
    const char *bad_names[] = {"$(touch X)", "../../..", "a b", "a\nb",
                               ".hidden",    "",         "x;y", "a%b"};
    for (size_t k = 0; k < sizeof bad_names / sizeof bad_names[0]; k++) {
        s = cl_slurm_script(&o, bad_names[k], "/p/l", "/p/logs", 1, &err);
        CHECK(s == NULL && err.code == CL_EINPUT, "sweep name '%s' refused in the script",
              bad_names[k]);
        free(s);
    }
    const char *bad_logs[] = {"/p q/logs", "/p'q", "/p\"q", "/p\\q", "/p#q", "/p\nq"};
    for (size_t k = 0; k < sizeof bad_logs / sizeof bad_logs[0]; k++) {
        s = cl_slurm_script(&o, "demo", "/p/l", bad_logs[k], 1, &err);
        CHECK(s == NULL, "log folder '%s' refused in an #SBATCH line", bad_logs[k]);
        free(s);
    }
    s = cl_slurm_script(&o, "demo", "/p/l\n#SBATCH --uid=0", "/p/logs", 1, &err);
    CHECK(s == NULL, "a newline in the task list's path is refused");
    free(s);
    cl_slurm_submit_opts nl = {.colony = "/bin/colony\ntouch X"};
    s = cl_slurm_script(&nl, "demo", "/p/l", "/p/logs", 1, &err);
    CHECK(s == NULL, "a newline in colony's path is refused");
    free(s);
}

int main(void)
{
    char canary[] = "/tmp/colony-shquote-XXXXXX";
    int fd = mkstemp(canary);
    if (fd >= 0) close(fd);
    unlink(canary);
    const char *hostile[] = {"plain",
                             "it's",
                             "''",
                             "'",
                             "a b\tc",
                             "$(touch CANARY)",
                             "`touch CANARY`",
                             "x'; touch CANARY; echo '",
                             "\\'\\",
                             "$HOME ${IFS} $$ !! * ? ~ # %A_%a",
                             "\"double\" \\\"",
                             "semi;colon&amp|pipe>redir<in",
                             "caf\xc3\xa9"};
    for (size_t k = 0; k < sizeof hostile / sizeof hostile[0]; k++) {
        cl_strbuf b = {0};
        for (const char *p = hostile[k]; *p; p++) {
            if (!strncmp(p, "CANARY", 6)) {
                cl_strbuf_add(&b, canary);
                p += 5;
            } else cl_strbuf_addf(&b, "%c", *p);
        }
        char *s = cl_strbuf_take(&b);
        check_round_trip(s, canary);
        free(s);
    }
    char *q = cl_sh_quote_dup("it's");
    CHECK(!strcmp(q, "'it'\\''s'"), "one quote becomes '\\'': %s", q);
    free(q);
    CHECK(!cl_sh_text_ok("a\nb") && !cl_sh_text_ok("a\rb") && !cl_sh_text_ok("") &&
              !cl_sh_text_ok("\x7f") && cl_sh_text_ok("a b'$"),
          "text a script may hold: no control bytes");

    CHECK(cl_name_ok("demo") && cl_name_ok("flat-1.2_x") && cl_name_ok("a..b"), "names");
    const char *not_names[] = {"",    ".",    "..",   ".x",  "a/b",         "../x",
                               "a b", "a\nb", "$(x)", "a%b", "caf\xc3\xa9", "a'b"};
    for (size_t k = 0; k < sizeof not_names / sizeof not_names[0]; k++)
        CHECK(!cl_name_ok(not_names[k]), "'%s' is not a name", not_names[k]);
    char longest[CL_NAME_MAX + 2];
    memset(longest, 'a', sizeof longest);
    longest[CL_NAME_MAX] = 0;
    CHECK(cl_name_ok(longest), "a name of %d characters", CL_NAME_MAX);
    longest[CL_NAME_MAX] = 'a';
    longest[CL_NAME_MAX + 1] = 0;
    CHECK(!cl_name_ok(longest), "a name of %d characters is too long", CL_NAME_MAX + 1);
    CHECK(cl_name_ok_n("ab/c", 2) && !cl_name_ok_n("ab/c", 3), "a name within a path");

    check_script();
    unlink(canary);
    return T_DONE();
}
