/* runpath.h: the one rule for a path read back from the job database or a
 * Slurm task list. A job's run directory is stored relative to the
 * database's own folder, as runs/NAME, and the files in it as
 * runs/NAME/FILE; reading one back resolves it against that folder and
 * refuses it unless it stays under the folder's runs/ with no symbolic link
 * on the way. So a project moved or copied whole keeps working, and a row
 * edited to point elsewhere (an absolute path, "..", a link planted in
 * runs/) is refused before anything is read, written or removed there. */
#ifndef CL_RUNPATH_H
#define CL_RUNPATH_H
#include "../core/error.h"

/* The folder of run directories, beside the database. */
#define CL_RUNS_DIR "runs"

/* The folder of the database at db_path, as given (heap; "." for a bare
 * file name; NULL when out of memory). */
char *cl_db_folder_dup(const char *db_path);

/* Whether stored is runs/NAME or runs/NAME/FILE...: relative, components of
 * letters, digits, '-', '_' and '.', none empty or starting with '.'. */
int cl_runpath_well_formed(const char *stored);

/* Resolves stored against folder: *out = folder/stored (heap). Refused
 * (CL_EINPUT, *out NULL, nothing touched) unless it is well formed and each
 * component from folder/runs on that exists is not a symbolic link and is a
 * directory (the last one: a directory when is_dir, else a regular file); a
 * missing tail is accepted (it is made later, under the checked folders).
 * row names the row in the message ("job 3 (0123456789abcdef)"). */
int cl_runpath_resolve(const char *folder, const char *stored, int is_dir, const char *row,
                       char **out, cl_error *err);

/* For databases written before paths were relative: abs relative to
 * folder_real (the database folder's real path) when it lies under its runs/
 * and is well formed then (heap), else NULL. */
char *cl_runpath_relative(const char *folder_real, const char *abs);
#endif
