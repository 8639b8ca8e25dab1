/* lookup3.h: Bob Jenkins' lookup3 hash (hashlittle, 2006, public domain),
 * the checksum HDF5's newer metadata formats carry: the superblock of
 * version 2 and 3, object headers of version 2, B-trees of version 2, fractal
 * heaps and the chunk indexes of HDF5 1.10. */
#ifndef CL_LOOKUP3_H
#define CL_LOOKUP3_H
#include <stddef.h>
#include <stdint.h>

/* The 32-bit lookup3 hash of n bytes at p, begun from initval (HDF5: 0),
 * the bytes read as little-endian words whatever the machine. */
uint32_t cl_lookup3(const void *p, size_t n, uint32_t initval);
#endif
