/* test_json_text.c: text from the database written as JSON that is also a
 * safe JavaScript literal (base/json_text.h): quotes, backslashes and control
 * bytes escaped, '<' '>' '&' and U+2028/U+2029 as \u escapes, UTF-8 kept,
 * malformed bytes replaced by U+FFFD, NULL and non-finite numbers as null. */
#include "base/json_text.h"
#include "t.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void check_text(const char *in, const char *want)
{
    cl_strbuf b = {0};
    cl_json_text(&b, in);
    const char *got = cl_strbuf_str(&b);
    CHECK(got && !strcmp(got, want), "'%s' written as %s (want %s)", in ? in : "(null)",
          got ? got : "(oom)", want);
    cl_strbuf_free(&b);
}

static void check_number(double x, const char *want)
{
    cl_strbuf b = {0};
    cl_json_number(&b, x);
    CHECK(!strcmp(cl_strbuf_str(&b), want), "%g written as %s (want %s)", x, cl_strbuf_str(&b),
          want);
    cl_strbuf_free(&b);
}

int main(void)
{
    check_text("plain 1.5 um", "\"plain 1.5 um\"");
    check_text(NULL, "null");
    check_text("", "\"\"");
    check_text("say \"hi\" \\o/", "\"say \\\"hi\\\" \\\\o/\"");
    check_text("</script><img src=x onerror=alert(1)>",
               "\"\\u003c/script\\u003e\\u003cimg src=x onerror=alert(1)\\u003e\"");
    check_text("a&b", "\"a\\u0026b\"");
    check_text("line\nnext\ttab\r\x1b[2J\x7f", "\"line\\nnext\\ttab\\u000d\\u001b[2J\\u007f\"");
    check_text("caf\xc3\xa9 \xce\xb8", "\"caf\xc3\xa9 \xce\xb8\"");
    check_text("sep\xe2\x80\xa8par\xe2\x80\xa9", "\"sep\\u2028par\\u2029\"");
    check_text("bad\xff\xc0\xaf", "\"bad\\ufffd\\ufffd\\ufffd\"");
    check_text("\xed\xa0\x80", "\"\\ufffd\\ufffd\\ufffd\""); /* a surrogate is not UTF-8 */
    check_text("cut \xe2\x82", "\"cut \\ufffd\\ufffd\"");
    /* a long text goes through whole */
    char *big = malloc(100001);
    memset(big, 'a', 100000);
    big[100000] = 0;
    big[50000] = '<';
    cl_strbuf b = {0};
    cl_json_text(&b, big);
    CHECK(b.n == 100000 - 1 + 6 + 2 && strstr(b.s, "\\u003c"), "100,000 bytes: %zu written", b.n);
    cl_strbuf_free(&b);
    free(big);
    check_number(3, "3");
    check_number(-0.25, "-0.25");
    check_number(1.0 / 3, "0.3333333");
    check_number(1e300, "1e+300");
    check_number(NAN, "null");
    check_number(INFINITY, "null");
    check_number(-INFINITY, "null");
    return T_DONE();
}
