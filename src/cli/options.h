/* options.h: a command's options as one table, which both parses argv and
 * writes the command's --help, so the two cannot drift. Accepted forms:
 * --name VALUE, --name=VALUE, -x VALUE, -xVALUE; flags take no value; "--"
 * ends the options; "-h" and "--help" print the help. Every message names the
 * command ("colony run: --jobs expects an integer from 1 to 256, got 'x'"). */
#ifndef CL_CLI_OPTIONS_H
#define CL_CLI_OPTIONS_H
#include <stddef.h>
#include <stdio.h>

typedef enum {
    CLI_FLAG, /* no value: *flag = 1 */
    CLI_STRING, /* *str (the last one given wins), or appended to *list */
    CLI_PATH, /* as STRING, and never empty */
    CLI_INT, /* *num, a whole number in [min, max] (max <= min: no upper bound) */
    CLI_DOUBLE, /* *real, a finite number */
    CLI_CHOICE, /* *flag = the index of the value in choices ("table|csv|json") */
    CLI_QUANTITY, /* *real, a quantity with a unit of dimension dim (input/units.h), internal units */
    CLI_CUSTOM, /* parse(value, dest, why, size) decides; expects says what it wants */
} cli_kind;

/* Strings from argv in the order given (repeatable options, operands). */
typedef struct {
    const char **v;
    size_t n;
} cli_list;
void cli_list_free(cli_list *l);

typedef struct {
    const char *name; /* long name, without "--" */
    char letter; /* short name (-j), or 0 */
    cli_kind kind;
    const char *meta; /* the value in usage and help ("N", "FILE"); NULL for flags and choices */
    const char *help; /* what it does; a '\n' starts another line of help */
    int *flag;
    const char **str;
    cli_list *list;
    long *num;
    long min, max;
    double *real;
    const char *choices;
    int dim; /* a cl_dim */
    int (*parse)(const char *value, void *dest, char *why, size_t size);
    void *dest;
    const char *expects;
    int optional; /* DOUBLE: --watch alone, --watch=V, or --watch V when V is a number */
} cli_option;

typedef struct {
    const char *command; /* "colony run" */
    const char
        *operands; /* how the operands read in usage ("SWEEP.yaml", "[SWEEP ...]"), or NULL */
    int need, most; /* how many operands: at least need, at most most (-1: no limit) */
    const char *about; /* what the command does: the paragraphs after usage */
    const char *example; /* example command lines, '\n' between them */
    const cli_option *opts; /* ends with a zeroed entry */
    int stop_at_operand; /* the first operand and all after it are operands (a dispatcher) */
    void (*more_help)(FILE *f); /* a section after the options (a list of subcommands) */
    const char **one; /* with most = 1: where the operand goes (cli_parse's operands NULL) */
} cli_spec;

/* What cli_parse returns when the command goes on; otherwise its exit status. */
#define CLI_GO (-1)

/* Parses argv[1..argc-1] (argv[0] is the command's own name) into the
 * table's destinations and the operands (into *s->one when operands is
 * NULL). Returns CLI_GO, or 0 after printing the help to stdout, or 2 after
 * printing what is wrong to err (NULL: stderr); on any return but CLI_GO
 * nothing needs freeing. */
int cli_parse(const cli_spec *s, int argc, char **argv, cli_list *operands, FILE *err);
/* The --help text. */
void cli_help(const cli_spec *s, FILE *f);
/* "colony slurm: unknown command 'x': did you mean 'submit'? (expected submit, status or
 * cancel)": the names (NULL-ended) when six or fewer, else "(see colony slurm --help)". */
void cli_unknown(FILE *f, const char *command, const char *what, const char *got,
                 const char *const *names);
/* The name in names (NULL-ended) nearest to got, if near enough to suggest; or NULL. */
const char *cli_nearest(const char *got, const char *const *names);
#endif
