#include "h5util.h"
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>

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
    return cl_fail_at(err, CL_EIO, path, 0, 0, "HDF5: cannot %s%s%s", what, msg[0] ? ": " : "",
                      msg);
}

char *cl_h5_str_attr(hid_t obj, const char *name)
{
    if (H5Aexists(obj, name) <= 0) return NULL;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0) return NULL;
    hid_t t = H5Aget_type(a);
    char *buf = NULL;
    if (t >= 0 && H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
        size_t n = H5Tget_size(t);
        buf = n < ((size_t)1 << 30) ? calloc(n + 1, 1) : NULL;
        if (buf && H5Aread(a, t, buf) < 0) {
            free(buf);
            buf = NULL;
        }
    }
    if (t >= 0) H5Tclose(t);
    H5Aclose(a);
    return buf;
}
