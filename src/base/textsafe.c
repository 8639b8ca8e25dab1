/* textsafe.c: the printable form of untrusted text (textsafe.h). Owns the
 * one definition of which bytes reach a terminal as they are: printable
 * ASCII, and well-formed UTF-8 of U+00A0 and above. It promises that the
 * printable form holds no C0 byte, no DEL, no C1 control and no byte that is
 * not well-formed UTF-8, and that text with none of those is copied
 * unchanged. */
#include "textsafe.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cl_utf8_len(const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    unsigned c = u[0];
    if (c == 0) return 0;
    if (c < 0x80) return 1;
    int n;
    unsigned lo = 0x80, hi = 0xbf; /* the bounds of the second byte */
    if (c >= 0xc2 && c <= 0xdf) n = 2;
    else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        if (c == 0xe0) lo = 0xa0; /* overlong */
        if (c == 0xed) hi = 0x9f; /* surrogates */
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        if (c == 0xf0) lo = 0x90; /* overlong */
        if (c == 0xf4) hi = 0x8f; /* beyond U+10FFFF */
    } else return 0;
    if (u[1] < lo || u[1] > hi) return 0;
    for (int k = 2; k < n; k++)
        if (u[k] < 0x80 || u[k] > 0xbf) return 0;
    return n;
}

/* The escape for the unit at s (its length in *len), or "" when it is copied as is. */
static const char *escape_of(const char *s, int *len, char buf[8])
{
    unsigned char c = (unsigned char)s[0];
    int n = cl_utf8_len(s);
    *len = n ? n : 1;
    if (c == '\n') return "\\n";
    if (c == '\r') return "\\r";
    if (c == '\t') return "\\t";
    if (n == 0 || c < 0x20 || c == 0x7f) {
        snprintf(buf, 8, "\\x%02x", c);
        return buf;
    }
    if (n == 2 && c == 0xc2 && (unsigned char)s[1] <= 0x9f) {
        snprintf(buf, 8, "\\u%04x", (unsigned)(unsigned char)s[1]);
        return buf;
    }
    return "";
}

size_t cl_text_printable(const char *s, char *out, size_t size)
{
    size_t total = 0;
    int full = size == 0;
    if (size) out[0] = 0;
    for (; s && *s;) {
        char buf[8];
        int len;
        const char *esc = escape_of(s, &len, buf);
        const char *piece = esc[0] ? esc : s;
        size_t plen = esc[0] ? strlen(esc) : (size_t)len;
        if (!full && total + plen < size) {
            memcpy(out + total, piece, plen);
            out[total + plen] = 0;
        } else full = 1;
        total += plen;
        s += len;
    }
    return total;
}

char *cl_text_printable_dup(const char *s)
{
    size_t n = cl_text_printable(s, NULL, 0);
    char *out = malloc(n + 1);
    if (out) cl_text_printable(s, out, n + 1);
    return out;
}

const char *cl_text_show(cl_text_shown *t, const char *s)
{
    if (t->n >= CL_TEXT_SHOWN_MAX) return "?";
    char *p = cl_text_printable_dup(s);
    if (!p) return "?";
    t->s[t->n++] = p;
    return p;
}

void cl_text_shown_free(cl_text_shown *t)
{
    for (int k = 0; k < t->n; k++) free(t->s[k]);
    t->n = 0;
}
