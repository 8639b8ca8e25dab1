/* error.c: filling and formatting cl_error (error.h). A NULL err is allowed
 * (the code is still returned); each failure replaces the whole record, so the
 * last one wins, and a message or file name too long for its field is cut. */
#include "error.h"
#include <stdio.h>
#include <string.h>

void cl_error_clear(cl_error *err)
{
    if (!err) return;
    memset(err, 0, sizeof *err);
}

static int vfail(cl_error *err, int code, const char *file, int line, int column, const char *fmt,
                 va_list ap)
{
    if (!err) return code;
    err->code = code;
    err->line = line;
    err->column = column;
    err->context[0] = 0;
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    return code;
}

int cl_fail(cl_error *err, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = vfail(err, code, NULL, 0, 0, fmt, ap);
    va_end(ap);
    return r;
}

int cl_fail_at(cl_error *err, int code, const char *file, int line, int column, const char *fmt,
               ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = vfail(err, code, file, line, column, fmt, ap);
    va_end(ap);
    return r;
}

void cl_error_format(const cl_error *err, char *buf, unsigned long size)
{
    if (err->file[0] && err->line > 0)
        snprintf(buf, size, "%s:%d:%d: %s", err->file, err->line, err->column, err->msg);
    else if (err->file[0]) snprintf(buf, size, "%s: %s", err->file, err->msg);
    else snprintf(buf, size, "%s", err->msg);
}
