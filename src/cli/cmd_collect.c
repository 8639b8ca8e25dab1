/* colony collect, and the collection every database command makes first
 * (the rule itself is the runner's: runner/collect.h). */
#include "commands.h"
#include "../runner/collect.h"
#include <stdio.h>
#include <sys/stat.h>

int cli_open_collected(cl_db *db, const char *dbflag, int readonly)
{
    cl_error err;
    cl_error_clear(&err);
    if (cl_open_collected(db, cl_db_default_path(dbflag), readonly, stderr, cli_report, &err) == 0)
        return 0;
    cli_report(&err);
    return 1;
}

/* every job on Slurm looked at (the implicit collections look only at the inbox): 0, 1 when a
 * file was refused, -1 on an error (reported) */
static int collect_all(const char *db_path)
{
    cl_collect_counts n;
    cl_error err;
    cl_error_clear(&err);
    if (cl_collect_outcomes(db_path, 1, stderr, &n, &err)) {
        cli_report(&err);
        return -1;
    }
    printf("collected %zu outcome%s (%zu already imported, %zu refused, %zu jobs on Slurm "
           "without one yet)\n",
           n.imported, n.imported == 1 ? "" : "s", n.unchanged, n.refused, n.pending);
    return n.refused > 0 ? 1 : 0;
}
static const char COLLECT_ABOUT[] =
    "Imports the outcome files that Slurm array tasks (colony slurm submit) left in their jobs'\n"
    "run directories: status, digest, summary and slice rows, one transaction per outcome. An\n"
    "outcome is imported once (its checksum is recorded); a done job is never changed; a\n"
    "malformed or foreign file is refused with a message naming it, and the rest are imported.\n"
    "status, query and aggregate run this first. Exits 1 when a file was refused.";

int cmd_collect(int argc, char **argv)
{
    const char *dbflag = NULL;
    const cli_option opts[] = {CLI_DB_OPTION(&dbflag), {0}};
    const cli_spec spec = {
        "colony collect", NULL, 0, 0, COLLECT_ABOUT, "colony collect --db colony.db", .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    const char *path = cl_db_default_path(dbflag);
    struct stat st;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "colony: error: %s: no such database\n", path);
        return 1;
    }
    int rc = collect_all(path);
    return rc < 0 ? 1 : rc;
}
