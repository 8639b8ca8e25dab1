/* sha256.h: FIPS 180-4 SHA-256, used for the final-state digest and for
 * checksums of files the project writes. */
#ifndef CL_SHA256_H
#define CL_SHA256_H
#include <stddef.h>
#include <stdint.h>

typedef struct {
    uint32_t h[8];
    uint64_t bytes;
    unsigned char buf[64];
    size_t nbuf;
} cl_sha256;

void cl_sha256_init(cl_sha256 *s);
void cl_sha256_update(cl_sha256 *s, const void *data, size_t n);
void cl_sha256_final(cl_sha256 *s, unsigned char out[32]);
/* 64 lowercase hex digits and a NUL. */
void cl_sha256_hex(const unsigned char d[32], char out[65]);
#endif
