/* result_layout.h: the names of the result file's groups that other layers
 * hand to the results writer and reader (schemas/result-h5.md is the whole
 * layout). Only src/results/ spells a path of the file; everyone else asks
 * here. */
#ifndef CL_RESULT_LAYOUT_H
#define CL_RESULT_LAYOUT_H
#include <stdio.h>

#define CL_RESULT_ANALYSIS "/analysis" /* the run's derived values (k_g, rho_dot/rho, ...) */
#define CL_RESULT_FRAMES "/analysis/frames" /* the analysed frames, 000, 001, ... */
#define CL_RESULT_GUARDS "/guards" /* the run-time guards' summary */

/* The path of analysed frame k's table ("cells" or "slices") in buf. */
static inline void cl_result_frame_table(char *buf, size_t size, long k, const char *table)
{
    snprintf(buf, size, CL_RESULT_FRAMES "/%03ld/%s", k, table);
}
#endif
