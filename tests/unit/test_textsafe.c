/* test_textsafe.c: text from files and the database printed so that it cannot
 * drive a terminal (base/textsafe.h): every control byte escaped, UTF-8 kept,
 * malformed bytes escaped, an escape never cut in half. */
#include "base/textsafe.h"
#include "t.h"
#include <stdlib.h>
#include <string.h>

static void check_shown(const char *in, const char *want)
{
    char out[256];
    size_t n = cl_text_printable(in, out, sizeof out);
    CHECK(!strcmp(out, want) && n == strlen(want), "'%s' shown as '%s' (want '%s')", in, out, want);
}

int main(void)
{
    check_shown("plain text, 1.5 um", "plain text, 1.5 um");
    check_shown("clear\x1b[2Jscreen", "clear\\x1b[2Jscreen");
    check_shown("title\x1b]0;pwned\x07", "title\\x1b]0;pwned\\x07");
    check_shown("over\rwrite", "over\\rwrite");
    check_shown("fake\nline\ttab", "fake\\nline\\ttab");
    check_shown("del\x7f", "del\\x7f");
    check_shown("\xc2\x9b"
                "31m",
                "\\u009b31m"); /* C1 CSI as UTF-8 */
    check_shown("caf\xc3\xa9 \xce\xb8 \xe2\x86\x92", "caf\xc3\xa9 \xce\xb8 \xe2\x86\x92");
    check_shown("bad\xff\xc0\xaf", "bad\\xff\\xc0\\xaf"); /* not UTF-8, an overlong '/' */
    check_shown("\xed\xa0\x80", "\\xed\\xa0\\x80"); /* a surrogate */
    check_shown("back\\slash", "back\\slash");
    CHECK(cl_utf8_len("\xf0\x9f\x99\x82") == 4 && cl_utf8_len("\x80") == 0 && cl_utf8_len("") == 0,
          "UTF-8 lengths");

    /* a short buffer: the whole length is returned, and no escape is cut in half */
    char small[6];
    size_t n = cl_text_printable("ab\x1b[2J", small, sizeof small);
    CHECK(n == strlen("ab\\x1b[2J"), "the whole length (%zu)", n);
    CHECK(!strcmp(small, "ab") || !strcmp(small, "ab\\x1b"), "cut between escapes: '%s'", small);
    CHECK(strchr(small, 0x1b) == NULL, "no raw ESC in a cut copy");

    char *d = cl_text_printable_dup(NULL);
    CHECK(d && !strcmp(d, ""), "NULL shown as empty");
    free(d);
    cl_text_shown t = {0};
    const char *a = cl_text_show(&t, "x\ny"), *b = cl_text_show(&t, "ok");
    CHECK(!strcmp(a, "x\\ny") && !strcmp(b, "ok"), "several values at once: '%s' '%s'", a, b);
    cl_text_shown_free(&t);
    return T_DONE();
}
