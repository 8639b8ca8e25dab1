/* h5util.h: how colony writes and opens HDF5 files, and HDF5 error
 * reporting shared by the result writer and reader. HDF5's own printing is
 * switched off; its innermost message is copied into ours.
 *
 * Every file colony writes uses the HDF5 1.10 formats, in which every block
 * of metadata (superblock, object headers, B-trees, heaps, chunk indexes)
 * carries a lookup3 checksum that HDF5 verifies when it loads the block;
 * every dataset carries Fletcher32 (result_h5.c). Every file colony opens is
 * first checked here, without HDF5: the superblock is one colony writes and
 * its checksum holds, so that HDF5 never parses unchecked metadata. */
#ifndef CL_H5UTIL_H
#define CL_H5UTIL_H
#include "../core/error.h"
#include <hdf5.h>

/* Turns off HDF5's automatic error printing (call before any HDF5 use). */
void cl_h5_quiet(void);
/* Fills err with "HDF5: cannot <what>: <HDF5's innermost message>" at path. */
int cl_h5_fail(cl_error *err, const char *path, const char *what);
/* obj's fixed-length string attribute name, NUL-terminated (malloc'd); NULL
 * when it is absent, not such a string, unreadable, or memory runs out. */
char *cl_h5_str_attr(hid_t obj, const char *name);
/* 1 when attribute a holds exactly one value (a scalar, or a simple
 * dataspace of one point): what every reader of one value must check before
 * H5Aread, which writes as many values as the attribute holds. */
int cl_h5_attr_single(hid_t a);
/* 1 when some object in the file holds an attribute of variable length
 * (colony writes fixed-length ones only), its path and name in where; 0
 * when none does, -1 when the file cannot be walked. H5Ocopy in HDF5
 * before 1.14.4 crashes copying such an attribute from dense storage. */
int cl_h5_find_vlen_attr(hid_t file, char *where, size_t size);
/* Whether the link path (absolute, or relative to loc) exists: 1 yes, 0 no
 * (it or a parent is missing), -1 when HDF5 cannot tell (a damaged file):
 * H5Lexists itself needs every parent to exist. */
int cl_h5_link_state(hid_t loc, const char *path);

/* A new file-access property list for the HDF5 1.10 formats (superblock
 * version 3, object headers version 2, the 1.10 chunk indexes), for
 * writing and reading alike; the caller closes it. */
hid_t cl_h5_fapl(void);
/* Creates (or truncates) path in those formats; -1 with err filled. */
hid_t cl_h5_create(const char *path, cl_error *err);
/* 0 when path begins with an HDF5 superblock colony writes: version 2 or 3,
 * 8-byte addresses and lengths, its lookup3 checksum intact, no user
 * block, the file as long as the superblock says, closed by its writer, and
 * version-2 object headers (checksummed) where it points. Otherwise err
 * names path and what was expected (CL_EINPUT; CL_EIO when unreadable). */
int cl_h5_check_file(const char *path, cl_error *err);
/* cl_h5_check_file, then H5Fopen with flags (H5F_ACC_RDONLY or
 * H5F_ACC_RDWR) and cl_h5_fapl(): every HDF5 file colony opens is opened
 * here. -1 with err filled when refused or HDF5 fails. */
hid_t cl_h5_open_checked(const char *path, unsigned flags, cl_error *err);
#endif
