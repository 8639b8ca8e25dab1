/* names.h: the one rule for a name colony makes a file, a folder or a word of
 * a batch script from: a sweep's name, a scene's name, a component of a run
 * directory's path. Checked where a name is read (a sweep or scene file, with
 * line and column; a database row; a Slurm task list) and again where it is
 * written into a script, so a name can neither climb out of runs/ ("..", "/")
 * nor carry shell or sbatch syntax (quotes, "$(", ";", "%", spaces, newlines). */
#ifndef CL_NAMES_H
#define CL_NAMES_H
#include <stddef.h>

/* The longest name, in bytes. */
#define CL_NAME_MAX 127

/* Whether s[0..n) is a name: 1 to CL_NAME_MAX ASCII letters, digits, '-', '_'
 * and '.', not starting with '.'. */
int cl_name_ok_n(const char *s, size_t n);
/* The same for a NUL-terminated s. */
int cl_name_ok(const char *s);
/* The characters a name may hold, for messages. */
#define CL_NAME_RULE "1 to 127 letters, digits, '-', '_' and '.', not starting with '.'"
#endif
