/* strbuf.h: a growable string, for JSON, messages and paths of any length.
 * Start from `cl_strbuf b = {0};`. Running out of memory is sticky: later
 * additions do nothing, and cl_strbuf_take / cl_strbuf_str return NULL. */
#ifndef CL_STRBUF_H
#define CL_STRBUF_H
#include <stdarg.h>
#include <stddef.h>

typedef struct {
    char *s;
    size_t n, cap;
    int oom;
} cl_strbuf;

void cl_strbuf_add(cl_strbuf *b, const char *s);
void cl_strbuf_addf(cl_strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void cl_strbuf_vaddf(cl_strbuf *b, const char *fmt, va_list ap);
/* Empties the string and keeps its memory (and a past out-of-memory). */
void cl_strbuf_reset(cl_strbuf *b);
/* The string so far ("" when empty), or NULL if memory ran out; valid until the next call. */
const char *cl_strbuf_str(cl_strbuf *b);
void cl_strbuf_free(cl_strbuf *b);
/* Returns the string (caller frees), or NULL if memory ran out on the way. */
char *cl_strbuf_take(cl_strbuf *b);
/* A new formatted string (caller frees): cl_strdupf("%s/result.h5", dir); NULL out of memory. */
char *cl_strdupf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
#endif
