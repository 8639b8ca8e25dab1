/* db_fault.h: the fault layer's hook into SQLite (base/fault.h says what
 * COLONY_FAULT_IO does). */
#ifndef CL_DB_FAULT_H
#define CL_DB_FAULT_H
/* Installs the VFS shim as SQLite's default when COLONY_FAULT_IO or
 * COLONY_FAULT_IO_TRACE is set (once; before the first sqlite3_open). */
void cl_fault_sqlite_install(void);
#endif
