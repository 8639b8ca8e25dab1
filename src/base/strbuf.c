/* strbuf.c: the growable string (strbuf.h). The buffer doubles from 256
 * bytes and is NUL-terminated after every addition; a format vsnprintf cannot
 * write counts as running out of memory (sticky: the string is lost).
 * cl_strbuf_take of a buffer never added to hands over an allocated "". */
#include "strbuf.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int reserve(cl_strbuf *b, size_t extra)
{
    if (b->oom) return -1;
    if (b->n + extra + 1 <= b->cap) return 0;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->n + extra + 1) cap *= 2;
    char *s = realloc(b->s, cap);
    if (!s) {
        b->oom = 1;
        return -1;
    }
    b->s = s;
    b->cap = cap;
    return 0;
}

void cl_strbuf_add(cl_strbuf *b, const char *s)
{
    size_t l = strlen(s);
    if (reserve(b, l)) return;
    memcpy(b->s + b->n, s, l + 1);
    b->n += l;
}

void cl_strbuf_vaddf(cl_strbuf *b, const char *fmt, va_list ap)
{
    va_list again;
    va_copy(again, ap);
    int l = vsnprintf(NULL, 0, fmt, ap);
    if (l < 0)
        b->oom = 1; /* a format that cannot be written: the string is lost, as out of memory */
    if (l >= 0 && !reserve(b, (size_t)l)) {
        vsnprintf(b->s + b->n, (size_t)l + 1, fmt, again);
        b->n += (size_t)l;
    }
    va_end(again);
}

void cl_strbuf_addf(cl_strbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cl_strbuf_vaddf(b, fmt, ap);
    va_end(ap);
}

void cl_strbuf_reset(cl_strbuf *b)
{
    b->n = 0;
    if (b->s) b->s[0] = 0;
}

const char *cl_strbuf_str(cl_strbuf *b)
{
    if (b->oom || (!b->s && reserve(b, 0))) return NULL;
    if (b->n == 0) b->s[0] = 0;
    return b->s;
}

void cl_strbuf_free(cl_strbuf *b)
{
    free(b->s);
    b->s = NULL;
    b->n = b->cap = 0;
    b->oom = 0;
}

char *cl_strbuf_take(cl_strbuf *b)
{
    if (!cl_strbuf_str(b)) {
        cl_strbuf_free(b);
        return NULL;
    }
    char *s = b->s;
    b->s = NULL;
    b->n = b->cap = 0;
    return s;
}

char *cl_strdupf(const char *fmt, ...)
{
    cl_strbuf b = {0};
    va_list ap;
    va_start(ap, fmt);
    cl_strbuf_vaddf(&b, fmt, ap);
    va_end(ap);
    return cl_strbuf_take(&b);
}
