/* The unit parser: the first byte picks the dimension, the rest is the text. */
#include "fuzz.h"
#include "input/units.h"
#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0) return 0;
    char *text = fuzz_text(data + 1, size - 1);
    double v;
    char why[256];
    if (cl_parse_quantity(text, (cl_dim)(data[0] % CL_DIM_COUNT), &v, why, sizeof why) == 0 &&
        !isfinite(v))
        abort();
    free(text);
    return 0;
}
