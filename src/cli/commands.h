/* commands.h: the subcommand table's entries (one cmd_*.c each). */
#ifndef CL_COMMANDS_H
#define CL_COMMANDS_H
#include "options.h"
int cmd_simulate(int argc, char **argv);
int cmd_schema(int argc, char **argv);
int cmd_growth(int argc, char **argv);
int cmd_inspect(int argc, char **argv);
int cmd_theory(int argc, char **argv);
int cmd_submit(int argc, char **argv);
int cmd_scene(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_status(int argc, char **argv);
int cmd_query(int argc, char **argv);
int cmd_aggregate(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_slurm(int argc, char **argv);
int cmd_collect(int argc, char **argv);
/* The --db option every database command takes. */
#define CLI_DB_OPTION(dest)                                                                        \
    {"db", 0, CLI_PATH, "FILE", "the database (default ./colony.db, or $COLONY_DB)", .str = (dest)}
/* colony collect on db_path (nothing when it does not exist): 0, 1 when a file was refused, -1 on error (reported). */
int cli_collect(const char *db_path, int verbose);
/* The runs folder beside the database at db_path (caller frees; NULL out of memory). */
char *cli_runs_dir(const char *db_path);
/* Prints err as "file:line:column: error: ..." with the source line and a caret. */
struct cl_error;
void cli_report(const struct cl_error *err);
/* SIGINT and SIGTERM call handler (a running job checkpoints and stops). */
void cli_on_stop_signals(void (*handler)(int));
#endif
