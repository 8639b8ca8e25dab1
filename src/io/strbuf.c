#include "strbuf.h"
#include <stdarg.h>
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
    if (!s) { b->oom = 1; return -1; }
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

void cl_strbuf_addf(cl_strbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int l = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (l < 0 || reserve(b, (size_t)l)) return;
    va_start(ap, fmt);
    vsnprintf(b->s + b->n, (size_t)l + 1, fmt, ap);
    va_end(ap);
    b->n += (size_t)l;
}

char *cl_strbuf_take(cl_strbuf *b)
{
    if (b->oom) { free(b->s); b->s = NULL; return NULL; }
    if (!b->s && reserve(b, 0)) return NULL;
    if (b->n == 0) b->s[0] = 0;
    char *s = b->s;
    b->s = NULL;
    b->n = b->cap = 0;
    return s;
}
