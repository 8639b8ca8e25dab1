/* colony: a checkpointable batch runner for growing bacterial monolayers.
 * main dispatches to one cmd_*.c per subcommand through a table (git-style). */
#include "commands.h"
#include "../core/error.h"
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <signal.h>
#include <stdio.h>
#include <string.h>

#ifndef CL_VERSION
#define CL_VERSION "unknown"
#endif

static const struct {
    const char *name;
    int (*fn)(int, char **);
    const char *summary;
} COMMANDS[] = {
    {"simulate", cmd_simulate, "run one scene file and write its HDF5 result"},
    {"submit", cmd_submit, "validate a sweep file and record its jobs in the database"},
    {"run", cmd_run, "run the database's jobs with N workers, checkpointing, until none is left"},
    {"slurm", cmd_slurm, "run sweeps as Slurm job arrays: submit, status, cancel"},
    {"collect", cmd_collect, "import the outcomes of jobs run on Slurm into the database"},
    {"status", cmd_status, "jobs by status per sweep, running jobs' progress, last errors, ETA"},
    {"query", cmd_query, "run SQL on a read-only connection to the database"},
    {"aggregate", cmd_aggregate, "ensemble statistics over the seeds of each parameter group"},
    {"report", cmd_report, "write a page for the browser: how the sweeps ran and what they found"},
    {"inspect", cmd_inspect,
     "print a result file's analysed frames, per-slice tables and derived quantities"},
    {"theory", cmd_theory, "print the strain-element theory's predictions for a geometry"},
    {"scene", cmd_scene, "check a scene and print it decoded, as canonical JSON"},
    {"schema", cmd_schema, "print the JSON Schema of scene files"},
    {"export", cmd_export,
     "write a result's frames for ParaView (XDMF), OVITO, VMD or MDAnalysis (XYZ, LAMMPS dump)"},
    {"render", cmd_render,
     "draw a result's frame (or every frame, a movie) as a PNG picture of capsules"},
    {"growth", cmd_growth,
     "print the predicted colony growth rate for division length and growth rates"},
    {"calibrate", cmd_calibrate,
     "measure what a run costs on this machine, for the predictions of submit and run"},
};

#define NCOMMANDS (sizeof COMMANDS / sizeof *COMMANDS)

static void commands(FILE *f)
{
    fprintf(f, "\ncommands:\n");
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %-10s %s\n", COMMANDS[i].name, COMMANDS[i].summary);
    fprintf(f, "\n`colony <command> --help` describes a command.\n");
}

void cli_report(const cl_error *err)
{
    char buf[1400];
    cl_error_format(err, buf, sizeof buf);
    fprintf(stderr, "colony: error: %s\n", buf);
    /* the line as it was read (never the file again: it may be a pipe) */
    if (!err->file[0] || err->line <= 0 || !err->context[0]) return;
    fprintf(stderr, "  %5d | %s\n        | %*s^\n", err->line, err->context,
            err->column > 0 ? err->column - 1 : 0, "");
}

/* Large arrays in mappings of their own. glibc maps blocks from 128 KiB up,
 * but raises that threshold to the size of any mapped block freed (up to
 * 32 MiB): from then on a colony's per-cell arrays and pair lists come from
 * the heap, where growing one copies it and leaves its old room resident
 * (a two-thread job growing to 100,000 cells peaked 16 MB higher, a sixth).
 * With the threshold fixed they stay mapped: they grow in place, room not
 * yet used costs nothing, and what is freed goes back to the system. The
 * steps keep their arrays from one step to the next, so this costs them
 * no system calls. */
static void keep_large_arrays_mapped(void)
{
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 256 * 1024);
#endif
}

int main(int argc, char **argv)
{
    keep_large_arrays_mapped();
    int version = 0;
    const cli_option opts[] = {
        {"version", 0, CLI_FLAG, NULL, "print the version", .flag = &version}, {0}};
    const cli_spec spec = {"colony",
                           "<command> [options]",
                           0,
                           -1,
                           NULL,
                           NULL,
                           .opts = opts,
                           .stop_at_operand = 1,
                           .more_help = commands};
    if (argc == 2 && !strcmp(argv[1], "help")) argv[1] = "--help";
    cli_list rest; /* the command and its arguments */
    int done = cli_parse(&spec, argc, argv, &rest, NULL);
    if (done != CLI_GO) return done;
    if (version) {
        printf("colony %s\n", CL_VERSION);
        cli_list_free(&rest);
        return 0;
    }
    if (rest.n == 0) {
        cli_help(&spec, stderr);
        return 2;
    }
    const char *names[NCOMMANDS + 1] = {NULL};
    for (size_t i = 0; i < NCOMMANDS; i++) {
        names[i] = COMMANDS[i].name;
        if (strcmp(rest.v[0], COMMANDS[i].name)) continue;
        int rc = COMMANDS[i].fn((int)rest.n, (char **)rest.v);
        cli_list_free(&rest);
        return rc;
    }
    cli_unknown(stderr, "colony", "command", rest.v[0], names);
    cli_list_free(&rest);
    return 2;
}
