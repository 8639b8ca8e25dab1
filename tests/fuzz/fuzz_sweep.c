/* The sweep decoder, with an inline scene or one of the repository's scene
 * files (a relative path is taken from the current directory). */
#include "fuzz.h"
#include "io/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    cl_sweep sw;
    cl_error err = {0};
    if (cl_sweep_load_string(&sw, text, "fuzz.yaml", &err) == 0) cl_sweep_free(&sw);
    free(text);
    return 0;
}
