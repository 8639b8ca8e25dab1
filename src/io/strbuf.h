/* strbuf.h: a growable string for building JSON and messages. */
#ifndef CL_STRBUF_H
#define CL_STRBUF_H
#include <stddef.h>

typedef struct { char *s; size_t n, cap; int oom; } cl_strbuf;

void cl_strbuf_add(cl_strbuf *b, const char *s);
void cl_strbuf_addf(cl_strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Returns the string (caller frees), or NULL if memory ran out on the way. */
char *cl_strbuf_take(cl_strbuf *b);
#endif
