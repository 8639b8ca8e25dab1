/* fault.h: injected I/O failures, for tests only; inert unless the
 * environment asks for them.
 *
 *   COLONY_FAULT_IO=N          the N-th write or sync of this process fails
 *                              (EIO): the database's writes and syncs (a
 *                              SQLite VFS shim, jobdb/db_fault.h), and the result and
 *                              checkpoint files' dataset writes, flushes,
 *                              fsyncs and renames
 *   COLONY_FAULT_IO_TRACE=FILE each of those appends one line, "N what", to FILE
 *   COLONY_FAULT_STOP_AT=POINT[:N] the process stops itself (SIGSTOP) the N-th
 *                              time (default the first) it reaches POINT, so a
 *                              test can change the files around it at a known
 *                              moment and continue it (SIGCONT): the points
 *                              are "checkpoint-written" (a checkpoint complete
 *                              under its working name, not yet published) and
 *                              "result-written" (the same for the result)
 *
 * With neither set nothing is counted and the default VFS is used. */
#ifndef CL_FAULT_H
#define CL_FAULT_H

/* Counts one write or sync named what; 1 when it is the one to fail. */
int cl_fault_io(const char *what);
/* Stops this process at point when COLONY_FAULT_STOP_AT names it. */
void cl_fault_stop(const char *point);
/* 1 when COLONY_FAULT_IO or COLONY_FAULT_IO_TRACE is set. */
int cl_fault_active(void);
#endif
