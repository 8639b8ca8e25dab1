/* db_paths.h: the migration of a database's stored paths to the layout of
 * schema version 7, relative to the database's folder (base/runpath.h).
 * Private to src/jobdb/. */
#ifndef CL_DB_PATHS_H
#define CL_DB_PATHS_H
#include "db.h"

/* Inside the caller's migration transaction: every job's dir, checkpoint and
 * result made relative (an absolute path under the database's folder's runs/
 * loses that folder; a relative one of the form runs/NAME[/FILE] stays). If
 * any row holds another path the migration is refused as a whole, naming the
 * rows (the caller rolls back: the file stays at version 6). */
int cl_db_migrate_paths(cl_db *db, cl_error *err);
#endif
