/* runs_owner.h: one database per runs/ folder. The database's id (a random
 * 128-bit number made with it) is written into runs/.colony-db the first
 * time a command writes in runs/ (colony run, slurm submit, collect); from
 * then on runs/ belongs to that database, and any other database beside it
 * is refused there. A copy of the whole project (cp -a) carries both, with
 * the same id: they still belong together. No file lock is involved (locks
 * are unreliable on network filesystems): the file is made whole, under a
 * temporary name, and linked into place, so it appears at once and only
 * once. */
#ifndef CL_RUNS_OWNER_H
#define CL_RUNS_OWNER_H
#include "../core/error.h"

/* The owner file's name in runs/. */
#define CL_RUNS_OWNER_FILE ".colony-db"

/* Claims folder/runs for the database db_path whose id is id: 0 when runs/
 * holds this id (the file made when it had none), CL_EINPUT naming both
 * databases when it holds another's. make: make runs/ when it is missing;
 * otherwise a missing runs/ sets *absent (when not NULL) and claims nothing.
 * runs/ itself must be a directory, not a symbolic link. */
int cl_runs_claim(const char *folder, const char *id, const char *db_path, int make, int *absent,
                  cl_error *err);
#endif
