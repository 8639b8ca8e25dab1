#include "h5util.h"
#include <hdf5.h>
#include <stdio.h>

void cl_h5_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

static herr_t innermost(unsigned n, const H5E_error2_t *e, void *data)
{
    (void)n;
    snprintf((char *)data, 256, "%s", e->desc ? e->desc : "");
    return 0;
}

int cl_h5_fail(cl_error *err, const char *path, const char *what)
{
    char msg[256] = "";
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, msg);
    return cl_fail_at(err, CL_EIO, path, 0, 0, "HDF5: cannot %s%s%s", what, msg[0] ? ": " : "", msg);
}
