/* The sweep decoder, with an inline scene or one of the repository's scene
 * files (a relative path is taken from the current directory). The job
 * limit is 16 rather than colony's 100,000 (and a range holds at most 256
 * values): the same checks refuse a big sweep, but after 16 jobs instead of
 * after decoding up to 100,000 scenes, which made one input take seconds. */
#include "fuzz.h"
#include "input/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    cl_sweep sw;
    cl_error err = {0};
    const cl_sweep_limits lim = {.max_axis = 256, .max_jobs = 16};
    if (cl_sweep_load_string_within(&sw, text, "fuzz.yaml", lim, &err) == 0) {
        if (sw.njobs == 0 || sw.njobs > lim.max_jobs) abort();
        cl_sweep_free(&sw);
    }
    free(text);
    return 0;
}
