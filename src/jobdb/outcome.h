/* outcome.h: the file a job run away from the database (a Slurm array task)
 * leaves in its run directory, for `colony collect` to import.
 *
 * <job dir>/outcome.txt, written by temp + fsync + rename, is text, one
 * record per line, fields separated by single spaces:
 *
 *   colony-outcome 4        (3: without the checks line; 2: without the cost line either)
 *   key <64 hex>              the job's key (a file is imported only into its own job)
 *   status done|failed|interrupted
 *   digest <64 hex>|-
 *   error <text to the end of the line, %XX-escaped>|-
 *   progress <steps> <sim_time h> <coverage> <cells>
 *   timing <wall_s> <started unix> <finished unix>
 *   where <host> <slurm job id>|-
 *   summary <frames> <k_g> <rho_rate> <gamma> <density_strain> <k_g_paper>
 *           <k_g_euler_lotka> <stability> <max_overlap> <dt_min> <dt_max> <rejected>
 *   rates <rho_rate_bulk> <rho_rate_paper> <rho_rate_flux>   (1/h; nan where not measured)
 *   cost <cell_steps> <attempt_s> <peak_memory_mib|nan>      (the finishing attempt's)
 *   checks <defect_check_failed|nan>   (frames whose defects failed their topological check;
 *                                       nan: the scene does not analyse defects)
 *   slice <frame> <target> <slice> <coord> <observable> <n> <value>   (any number of them)
 *   end <sha256 of every byte before this line>
 *
 * Numbers are printed with 17 significant digits so they read back exactly.
 * The parser is a pure function over a buffer: it refuses anything that is not
 * exactly this (with the file name, line and what was expected). */
#ifndef CL_OUTCOME_H
#define CL_OUTCOME_H
#include "../core/error.h"
#include "../core/slice_row.h"
#include <stddef.h>
#include <stdint.h>

#define CL_OUTCOME_FILE "outcome.txt"

typedef struct {
    int frame;
    double target;
    long slice;
    double coord;
    char observable[32];
    double n, value;
} cl_outcome_slice;

typedef struct {
    char key[65];
    char status[16]; /* done, failed, interrupted */
    char digest[65]; /* empty when none */
    char error[1024]; /* empty when none */
    uint64_t steps;
    double sim_time, coverage;
    uint64_t cells;
    double wall_s, started, finished;
    char host[128], slurm_job[64];
    int frames; /* analysed frames; the derived values are meaningful only when > 0 */
    double k_g, rho_rate, gamma, density_strain, k_g_paper, k_g_euler_lotka;
    double rho_rate_bulk, rho_rate_paper,
        rho_rate_flux; /* the three estimates of rho_dot/rho; nan: not measured */
    double stability, max_overlap, dt_min, dt_max;
    uint64_t rejected;
    uint64_t cell_steps; /* the attempt's cost; unknown (0, 0, NaN) in a format-2 file */
    double attempt_s, peak_memory_mib;
    double defect_check_failed; /* NaN: not analysed, or a file of format 2 or 3 */
    cl_outcome_slice *slices;
    size_t nslices, capslices;
    char sha256[65]; /* the file's checksum (the `end` line), set by parse and write */
} cl_outcome;

void cl_outcome_init(cl_outcome *o);
void cl_outcome_free(cl_outcome *o);
int cl_outcome_add_slice(cl_outcome *o, const cl_outcome_slice *s, cl_error *err);
/* The same for a slice row as a result file gives it (cl_slice_row_fn, ctx: the outcome). */
int cl_outcome_add_slice_row(void *o, const cl_slice_row *r, cl_error *err);
/* Parses buf[0..len) (need not be NUL-terminated); name is used in messages. */
int cl_outcome_parse(const char *buf, size_t len, const char *name, cl_outcome *o, cl_error *err);
/* Reads and parses a file (at most 256 MiB). */
int cl_outcome_read(const char *path, cl_outcome *o, cl_error *err);
/* The text of o (caller frees), checksum included; o->sha256 is set. */
char *cl_outcome_format(cl_outcome *o, size_t *len);
/* Writes dir/outcome.txt durably. */
int cl_outcome_write(const char *dir, cl_outcome *o, cl_error *err);
#endif
