/* textsafe.h: text read from files and the database made safe to print on a
 * terminal. Outcome files, job errors, event messages and names are data, not
 * instructions to the terminal: a control byte in them (ESC starting a
 * sequence that clears the screen or sets the title, CR overwriting a line,
 * a newline faking one) is shown escaped instead of sent. */
#ifndef CL_TEXTSAFE_H
#define CL_TEXTSAFE_H
#include <stddef.h>

/* Length (1 to 4) of the well-formed UTF-8 sequence at s, or 0 when the byte
 * at s does not start one (a stray continuation byte, an overlong form, a
 * surrogate, beyond U+10FFFF, cut short) or s is at its end. */
int cl_utf8_len(const char *s);

/* Writes s into out (size bytes, always NUL-terminated when size > 0) with
 * every byte that could drive a terminal escaped visibly: \n \r \t for those
 * three, \xHH for the other C0 bytes and DEL, \u0080 .. \u009f for the C1
 * controls written as UTF-8, \xHH for each byte that is not well-formed
 * UTF-8. Everything else (backslash included) is copied as is. An escape is
 * never cut in half. Returns the length of the whole escaped text, as
 * snprintf does: out was big enough when the result is below size. */
size_t cl_text_printable(const char *s, char *out, size_t size);
/* The same as a heap copy (the caller frees); NULL when out of memory. A
 * NULL s gives "". */
char *cl_text_printable_dup(const char *s);

/* Several printable copies for one printf: start from `cl_text_shown t = {0};`,
 * pass cl_text_show(&t, value) for each value, then cl_text_shown_free(&t).
 * When memory runs out (or more than CL_TEXT_SHOWN_MAX values are shown at
 * once) the value shown is "?". */
#define CL_TEXT_SHOWN_MAX 16
typedef struct {
    char *s[CL_TEXT_SHOWN_MAX];
    int n;
} cl_text_shown;
const char *cl_text_show(cl_text_shown *t, const char *s);
void cl_text_shown_free(cl_text_shown *t);
#endif
