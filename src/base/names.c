/* names.c: the one check of a name (names.h), in ASCII whatever the locale. */
#include "names.h"
#include <string.h>

static int name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
}

int cl_name_ok_n(const char *s, size_t n)
{
    if (n == 0 || n > CL_NAME_MAX || s[0] == '.') return 0;
    for (size_t k = 0; k < n; k++)
        if (!name_char(s[k])) return 0;
    return 1;
}

int cl_name_ok(const char *s) { return s && cl_name_ok_n(s, strnlen(s, CL_NAME_MAX + 1)); }
