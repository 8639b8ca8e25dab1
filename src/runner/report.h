/* report.h: colony report: a static page (DIR/index.html, its data in
 * DIR/data.js, the page's script, style and plotting library, pictures in
 * DIR/render/) that shows how a sweep ran and what it found, and opens from
 * disk with no server and no network. The database is read on a read-only
 * connection (nothing collected, a running sweep never blocked); the page
 * says how old its data is. Every file is written under a temporary name
 * and renamed into place, data.js last. */
#ifndef CL_REPORT_H
#define CL_REPORT_H
#include "../core/error.h"
#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *db_path;
    const char *out_dir; /* made when missing (its parent must exist) */
    const char *const *sweeps; /* nsweeps names; none: every sweep */
    size_t nsweeps;
    int renders; /* at most this many pictures, one per parameter group */
    const char *version; /* the program's, shown on the page */
    FILE *log; /* what could not be drawn, and why (NULL: not said) */
} cl_report_opts;

typedef struct {
    size_t sweeps, jobs, groups, profiles, renders;
    size_t data_bytes; /* data.js */
} cl_report_counts;

int cl_report_write(const cl_report_opts *o, cl_report_counts *n, cl_error *err);
#endif
