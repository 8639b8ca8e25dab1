/* json_text.h: JSON values written from text and numbers read back from the
 * database or files. The text is data: whatever bytes it holds, what is
 * written is valid JSON and valid JavaScript (RFC 8259 strings, with U+2028
 * and U+2029 escaped, which JavaScript before ES2019 refused in a literal),
 * with '<' escaped so that it cannot close a script element, and every byte
 * that is not well-formed UTF-8 replaced by U+FFFD. Numbers that are not
 * finite are written as null. */
#ifndef CL_JSON_TEXT_H
#define CL_JSON_TEXT_H
#include "strbuf.h"

/* s as a JSON string; a NULL s is written as null. */
void cl_json_text(cl_strbuf *b, const char *s);
/* x with 7 significant digits (what a reader of a page or a plot needs; integers below
 * 1e15 exactly), or null when it is not finite. */
void cl_json_number(cl_strbuf *b, double x);
#endif
