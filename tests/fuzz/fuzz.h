/* fuzz.h: what every fuzz harness shares. A harness is one file,
 * fuzz_<name>.c, defining LLVMFuzzerTestOneInput; tests/meson.build builds
 * it twice: with libFuzzer (clang, -Dfuzz=true, run by tools/fuzz), and
 * with replay.c's main(), which runs the inputs kept under
 * tests/fuzz/regress/<name>/ in the sanitizer build of tools/test.
 * Adding a harness: copy one fuzz_*.c, change its body, add its name to
 * the list in tests/meson.build and to tools/fuzz (with its seeds). */
#ifndef CL_FUZZ_H
#define CL_FUZZ_H
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The input as a NUL-terminated string (bytes after a NUL are dropped,
 * as a C string API would); free() it. */
static inline char *fuzz_text(const uint8_t *data, size_t size)
{
    char *t = malloc(size + 1);
    if (!t) abort();
    memcpy(t, data, size);
    t[size] = 0;
    return t;
}
#endif
