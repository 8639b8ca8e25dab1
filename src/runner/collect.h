/* collect.h: the rule that every database command sees the jobs run on
 * Slurm: their outcome files are imported before the database is read. */
#ifndef CL_COLLECT_H
#define CL_COLLECT_H
#include "../jobdb/jobs.h"
#include <stdio.h>

/* Imports the outcome files of db_path's jobs run on Slurm: with all, every
 * job given to Slurm is looked at; otherwise only the inbox's markers. A
 * refused file is said on log with its name, and the rest are imported. No
 * database at db_path: nothing happens (n all zero). */
int cl_collect_outcomes(const char *db_path, int all, FILE *log, cl_collect_counts *n,
                        cl_error *err);

/* The collection a database command makes first: the inbox only, the
 * counts said on log when anything was imported or refused. A database this
 * process cannot write is skipped (0), with a note on log when it has an
 * inbox. */
int cl_collect_inbox(const char *db_path, FILE *log, cl_error *err);

/* Collects (the inbox only; a failure is given to report and the command
 * goes on; counts are said on log), then opens the database. */
int cl_open_collected(cl_db *db, const char *db_path, int readonly, FILE *log,
                      void (*report)(const cl_error *), cl_error *err);
#endif
