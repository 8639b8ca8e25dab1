/* commands.h: the subcommand table's entries (one cmd_*.c each). */
#ifndef CL_COMMANDS_H
#define CL_COMMANDS_H
#include "options.h"
#include "../jobdb/db.h"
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
int cmd_report(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_slurm(int argc, char **argv);
int cmd_slurm_status(int argc, char **argv); /* colony slurm status */
int cmd_collect(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
/* The --db option every database command takes. */
#define CLI_DB_OPTION(dest)                                                             \
    {                                                                                   \
        "db", 0, CLI_PATH, "FILE", "the database (default ./colony.db, or $COLONY_DB)", \
            .str = (dest)                                                               \
    }
/* Imports the outcomes of jobs run on Slurm first (runner/collect.h), then opens the database
 * (--db's value, or the default); 1 after reporting a failure to open it. */
int cli_open_collected(cl_db *db, const char *dbflag, int readonly);
/* Prints err as "file:line:column: error: ..." with the source line and a caret. */
struct cl_error;
void cli_report(const struct cl_error *err);
#endif
