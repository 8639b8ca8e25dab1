/* The outcome-file parser (what colony collect reads from a Slurm task's run
 * directory): any bytes are refused or read; what is read formats to a file
 * that reads back and formats to the same bytes again. */
#include "fuzz.h"
#include "jobdb/outcome.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    cl_outcome o, again;
    cl_error e;
    cl_outcome_init(&o);
    cl_outcome_init(&again);
    if (cl_outcome_parse((const char *)data, size, "fuzz", &o, &e) == 0) {
        size_t n1, n2;
        char *t1 = cl_outcome_format(&o, &n1);
        if (!t1 || cl_outcome_parse(t1, n1, "fuzz (formatted)", &again, &e) != 0) abort();
        char *t2 = cl_outcome_format(&again, &n2);
        if (!t2 || n1 != n2 || memcmp(t1, t2, n1) != 0) abort();
        free(t1);
        free(t2);
    }
    cl_outcome_free(&o);
    cl_outcome_free(&again);
    return 0;
}
