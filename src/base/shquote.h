/* shquote.h: a value written into a generated shell script (the Slurm batch
 * script's exec line and comments) as one word that the shell takes
 * literally, whatever it holds: single quotes, each embedded ' written as
 * '\''. Inside single quotes the shell expands nothing ($, `, \, ;, spaces
 * are plain text); a newline would still end a comment line and stay a line
 * break in the script, so values with control bytes are refused before they
 * are written (cl_sh_text_ok). */
#ifndef CL_SHQUOTE_H
#define CL_SHQUOTE_H
#include "strbuf.h"

/* Whether s may be written into a script at all: not empty and no control
 * byte (below 0x20, or DEL), so no newline or carriage return. */
int cl_sh_text_ok(const char *s);
/* Appends s to b single-quoted (the caller has checked cl_sh_text_ok). */
void cl_sh_quote(cl_strbuf *b, const char *s);
/* The same as a heap string (the caller frees; NULL when out of memory). */
char *cl_sh_quote_dup(const char *s);
#endif
