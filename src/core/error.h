/* error.h: one error type for every layer.
 * A function that can fail returns 0 or a negative cl_code and fills a
 * caller-owned cl_error with what went wrong and, for input files, where
 * (file, 1-based line and column). Nothing here aborts or prints by itself. */
#ifndef CL_ERROR_H
#define CL_ERROR_H
#include <stdarg.h>

#define CL_ERRORS(X)                        \
    X(CL_OK, 0, "ok")                       \
    X(CL_EINPUT, -1, "invalid input")       \
    X(CL_EIO, -2, "input/output error")     \
    X(CL_ENOMEM, -3, "out of memory")       \
    X(CL_ENUMERIC, -4, "numerical failure") \
    X(CL_EINTERNAL, -5, "internal error")   \
    X(CL_EINTR, -6, "interrupted")          \
    X(CL_ESTALL, -7, "no progress")

typedef enum {
#define CL_ERR_ENUM(name, value, text) name = value,
    CL_ERRORS(CL_ERR_ENUM)
#undef CL_ERR_ENUM
} cl_code;

typedef struct cl_error {
    int code; /* a cl_code */
    char file[256]; /* empty when the error has no source location */
    int line, column; /* 1-based; 0 when unknown */
    char msg[768];
    char context[256]; /* the text of that line, when the reader kept it; may be empty */
} cl_error;

void cl_error_clear(cl_error *err);
/* Records the error and returns code, so callers can write `return cl_fail(...)`. */
int cl_fail(cl_error *err, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
int cl_fail_at(cl_error *err, int code, const char *file, int line, int column, const char *fmt,
               ...) __attribute__((format(printf, 6, 7)));
/* Formats "file:line:column: message" (or just the message) into buf. */
void cl_error_format(const cl_error *err, char *buf, unsigned long size);
#endif
