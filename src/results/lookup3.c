/* Bob Jenkins' lookup3 "hashlittle", written from its description: three
 * 32-bit words a, b, c start at 0xdeadbeef + length + initval; each whole
 * block of 12 bytes (but the last) is added to them as three little-endian
 * words and stirred by `mix`; the last 1..12 bytes are added the same way
 * (missing high bytes count as zero) and stirred by `final`; c is the hash.
 * An empty key hashes to the starting value, untouched. */
#include "lookup3.h"

static uint32_t rot(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

/* Up to four bytes from p as a little-endian word, missing ones zero. */
static uint32_t word(const unsigned char *p, size_t n)
{
    uint32_t w = 0;
    for (size_t i = 0; i < n && i < 4; i++) w |= (uint32_t)p[i] << (8 * i);
    return w;
}

/* Stirs the three words: six rounds of x -= z, x ^= rot(z, r), z += y, with
 * (x, y, z) = (a, b, c), (b, c, a), (c, a, b), ... and r = 4, 6, 8, 16, 19, 4. */
static void mix(uint32_t v[3])
{
    static const int r[6] = {4, 6, 8, 16, 19, 4};
    for (int i = 0; i < 6; i++) {
        uint32_t *x = &v[i % 3], *y = &v[(i + 1) % 3], *z = &v[(i + 2) % 3];
        *x -= *z;
        *x ^= rot(*z, r[i]);
        *z += *y;
    }
}

/* The last stir: seven rounds of x ^= y, x -= rot(y, r), with (x, y) =
 * (c, b), (a, c), (b, a), ... and r = 14, 11, 25, 16, 4, 14, 24. */
static void final(uint32_t v[3])
{
    static const int r[7] = {14, 11, 25, 16, 4, 14, 24};
    for (int i = 0; i < 7; i++) {
        uint32_t *x = &v[(i + 2) % 3], *y = &v[(i + 1) % 3];
        *x ^= *y;
        *x -= rot(*y, r[i]);
    }
}

uint32_t cl_lookup3(const void *p, size_t n, uint32_t initval)
{
    const unsigned char *k = p;
    uint32_t v[3]; /* a, b, c */
    v[0] = v[1] = v[2] = 0xdeadbeefu + (uint32_t)n + initval;
    if (n == 0) return v[2];
    for (; n > 12; n -= 12, k += 12) {
        for (int j = 0; j < 3; j++) v[j] += word(k + 4 * j, 4);
        mix(v);
    }
    for (int j = 0; j < 3; j++) v[j] += n > 4 * (size_t)j ? word(k + 4 * j, n - 4 * (size_t)j) : 0;
    final(v);
    return v[2];
}
