/* json_text.c: JSON strings and numbers from untrusted text (json_text.h). */
#include "json_text.h"
#include "textsafe.h"
#include <math.h>
#include <string.h>

/* the code point of the well-formed n-byte UTF-8 sequence at s */
static unsigned code_point(const unsigned char *s, int n)
{
    if (n == 1) return s[0];
    unsigned c = s[0] & (0x7f >> n);
    for (int k = 1; k < n; k++) c = (c << 6) | (s[k] & 0x3f);
    return c;
}

void cl_json_text(cl_strbuf *b, const char *s)
{
    if (!s) {
        cl_strbuf_add(b, "null");
        return;
    }
    cl_strbuf_add(b, "\"");
    while (*s) {
        size_t plain = strcspn(s, "\"\\<>&\x7f");
        size_t k = 0; /* a run of printable ASCII goes in at once */
        while (k < plain && (unsigned char)s[k] >= 0x20 && (unsigned char)s[k] < 0x80) k++;
        if (k) {
            cl_strbuf_addf(b, "%.*s", (int)k, s);
            s += k;
            continue;
        }
        const unsigned char c = (unsigned char)*s;
        int n = cl_utf8_len(s);
        if (n == 0) { /* not UTF-8: one byte replaced */
            cl_strbuf_add(b, "\\ufffd");
            s++;
            continue;
        }
        unsigned cp = code_point((const unsigned char *)s, n);
        if (c == '"' || c == '\\') cl_strbuf_addf(b, "\\%c", c);
        else if (c == '\n') cl_strbuf_add(b, "\\n");
        else if (c == '\t') cl_strbuf_add(b, "\\t");
        else if (cp < 0x20 || cp == 0x7f || cp == '<' || cp == '>' || cp == '&' || cp == 0x2028 ||
                 cp == 0x2029)
            cl_strbuf_addf(b, "\\u%04x", cp);
        else cl_strbuf_addf(b, "%.*s", n, s);
        s += n;
    }
    cl_strbuf_add(b, "\"");
}

void cl_json_number(cl_strbuf *b, double x)
{
    if (!isfinite(x)) cl_strbuf_add(b, "null");
    else if (x == floor(x) && fabs(x) < 1e15) cl_strbuf_addf(b, "%.0f", x);
    else cl_strbuf_addf(b, "%.7g", x);
}
