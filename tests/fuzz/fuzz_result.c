/* The result and checkpoint reader: the input is written to a file and read
 * as a result (its tables, its frame count) and as a checkpoint. Most of
 * what this reaches is the HDF5 library's own parsing. */
#include "fuzz.h"
#include "io/result_h5.h"
#include "io/result_read.h"
#include <stdio.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/colony-fuzz-%ld.h5", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    fwrite(data, 1, size, f);
    fclose(f);
    cl_error err = {0};
    cl_rtable t;
    static const char *const groups[] = {"/series", "/analysis", "/analysis/frames", "/colony", NULL};
    for (const char *const *g = groups; *g; g++)
        if (cl_rtable_read(path, *g, &t, &err) == 0) cl_rtable_free(&t);
    int count;
    cl_result_frame_count(path, &count, &err);
    /* as a checkpoint: resuming reads it into a temporary copy of the result */
    char res[80];
    snprintf(res, sizeof res, "/tmp/colony-fuzz-%ld-result.h5", (long)getpid());
    cl_result *r = NULL;
    cl_ckpt_state st;
    if (cl_result_resume(&r, res, path, &st, &err) == 0) cl_result_abort(r);
    cl_ckpt_state_free(&st);
    unlink(path);
    unlink(res);
    return 0;
}
