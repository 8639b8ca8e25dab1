/* shquote.c: single-quoting for generated shell scripts (shquote.h). */
#include "shquote.h"
#include <string.h>

int cl_sh_text_ok(const char *s)
{
    if (!s || !s[0]) return 0;
    for (const unsigned char *c = (const unsigned char *)s; *c; c++)
        if (*c < 0x20 || *c == 0x7f) return 0;
    return 1;
}

void cl_sh_quote(cl_strbuf *b, const char *s)
{
    cl_strbuf_add(b, "'");
    for (const char *p = s; *p;) {
        size_t run = strcspn(p, "'");
        cl_strbuf_addf(b, "%.*s", (int)run, p);
        p += run;
        if (*p == '\'') {
            cl_strbuf_add(b, "'\\''");
            p++;
        }
    }
    cl_strbuf_add(b, "'");
}

char *cl_sh_quote_dup(const char *s)
{
    cl_strbuf b = {0};
    cl_sh_quote(&b, s);
    return cl_strbuf_take(&b);
}
