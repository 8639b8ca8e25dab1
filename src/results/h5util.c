/* h5util.c: the HDF5 helpers and the check before every open (h5util.h). The
 * superblock, and the object headers it points at, are read with stdio, never
 * through HDF5; only when they pass does cl_h5_open_checked call H5Fopen. An
 * HDF5 error keeps the outermost and innermost messages of its stack, and
 * nothing is printed. */
#include "h5util.h"
#include "lookup3.h"
#include <errno.h>
#include <hdf5.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_h5_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

/* The error stack from where HDF5 found the error (n = 0) up to the call colony
 * made: the first message and the last are kept. */
static herr_t first_and_last(unsigned n, const H5E_error2_t *e, void *data)
{
    char(*msg)[256] = data;
    snprintf(msg[n == 0 ? 0 : 1], sizeof msg[0], "%s", e->desc ? e->desc : "");
    return 0;
}

int cl_h5_fail(cl_error *err, const char *path, const char *what)
{
    char msg[2][256] = {"", ""};
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_and_last, msg);
    const char *outer = msg[1][0] ? msg[1] : msg[0], *inner = msg[1][0] ? msg[0] : "";
    return cl_fail_at(err, CL_EIO, path, 0, 0, "HDF5: cannot %s%s%s%s%s%s", what,
                      outer[0] ? ": " : "", outer, inner[0] ? " (" : "", inner,
                      inner[0] ? ")" : "");
}

int cl_h5_attr_single(hid_t a)
{
    hid_t sp = H5Aget_space(a);
    if (sp < 0) return 0;
    hssize_t np = H5Sget_simple_extent_npoints(sp);
    H5Sclose(sp);
    return np == 1;
}

typedef struct {
    const char *object;
    char *where;
    size_t size;
} vlen_search;

static herr_t vlen_attr(hid_t obj, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    vlen_search *v = data;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    hid_t t = a < 0 ? -1 : H5Aget_type(a);
    if (t < 0) { /* unreadable: the walk fails, rather than call it variable */
        if (a >= 0) H5Aclose(a);
        return -1;
    }
    int vlen = H5Tdetect_class(t, H5T_VLEN) != 0 ||
               (H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) != 0);
    H5Tclose(t);
    H5Aclose(a);
    if (vlen) /* the root object's name is "." */
        snprintf(v->where, v->size, "/%s%s%s", strcmp(v->object, ".") ? v->object : "",
                 strcmp(v->object, ".") ? "/" : "", name);
    return vlen ? 1 : 0;
}

static herr_t object_vlen_attrs(hid_t root, const char *name, const H5O_info_t *info, void *data)
{
    vlen_search *v = data;
    if (!info->num_attrs) return 0;
    hid_t o = H5Oopen(root, name, H5P_DEFAULT);
    if (o < 0) return -1;
    v->object = name;
    herr_t r = H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, vlen_attr, v);
    H5Oclose(o);
    return r;
}

int cl_h5_find_vlen_attr(hid_t file, char *where, size_t size)
{
    vlen_search v = {".", where, size};
    herr_t r =
        H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, object_vlen_attrs, &v, H5O_INFO_NUM_ATTRS);
    return r < 0 ? -1 : r > 0 ? 1 : 0;
}

char *cl_h5_str_attr(hid_t obj, const char *name)
{
    if (H5Aexists(obj, name) <= 0) return NULL;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0) return NULL;
    hid_t t = H5Aget_type(a);
    char *buf = NULL;
    if (t >= 0 && H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t) && cl_h5_attr_single(a)) {
        size_t n = H5Tget_size(t);
        buf = n < ((size_t)1 << 30) ? calloc(n + 1, 1) : NULL;
        if (buf && H5Aread(a, t, buf) < 0) {
            free(buf);
            buf = NULL;
        }
    }
    if (t >= 0) H5Tclose(t);
    H5Aclose(a);
    return buf;
}

int cl_h5_link_state(hid_t loc, const char *path)
{
    char *buf = strdup(path);
    if (!buf) return -1;
    int state = 1;
    for (char *p = buf; state > 0 && *p; p++) { /* every parent (not the root) first */
        if (*p != '/' || p == buf) continue;
        *p = 0;
        state = H5Lexists(loc, buf, H5P_DEFAULT);
        *p = '/';
    }
    if (state > 0 && strcmp(buf, "/") != 0) state = H5Lexists(loc, buf, H5P_DEFAULT);
    free(buf);
    return state < 0 ? -1 : state > 0;
}

hid_t cl_h5_fapl(void)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl >= 0 && H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110) < 0) {
        H5Pclose(fapl);
        return -1;
    }
    return fapl;
}

hid_t cl_h5_create(const char *path, cl_error *err)
{
    hid_t fapl = cl_h5_fapl();
    hid_t f = fapl < 0 ? -1 : H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (fapl >= 0) H5Pclose(fapl);
    if (f < 0) cl_h5_fail(err, path, "create the file");
    return f;
}

/* ---- the superblock, read without HDF5 ---- */

/* The superblock of version 2 or 3 with 8-byte addresses (HDF5 file format
 * specification, "Superblock"): signature (8), version, size of offsets,
 * size of lengths, file consistency flags, then the base address, the
 * superblock extension's address, the end-of-file address and the root
 * group's object header address (8 each), then the lookup3 checksum of
 * everything before it. */
enum { SB_VERSION = 8, SB_OFFSETS = 9, SB_LENGTHS = 10, SB_FLAGS = 11, SB_BASE = 12 };
enum { SB_EXT = 20, SB_EOF = 28, SB_ROOT = 36, SB_CHECKSUM = 44, SB_SIZE = 48 };
static const unsigned char SIGNATURE[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
#define UNDEFINED_ADDR UINT64_MAX

static uint64_t le64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--) v = v << 8 | p[i];
    return v;
}

/* The superblock's version, sizes and checksum. */
static int check_superblock(const unsigned char *b, size_t n, const char *path, cl_error *err)
{
    if (n < sizeof SIGNATURE || memcmp(b, SIGNATURE, sizeof SIGNATURE) != 0)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "not an HDF5 file (it does not begin with the HDF5 signature)");
    unsigned v = n > SB_VERSION ? b[SB_VERSION] : 0;
    if (n > SB_VERSION && v < 2)
        return cl_fail_at(
            err, CL_EINPUT, path, 0, 0,
            "not a checksummed HDF5 file (superblock version %u; colony writes version 3,"
            " whose metadata HDF5 checks): it may be from an older colony;"
            " `h5repack -L -m 2 -f FLET %s NEW.h5` rewrites it so",
            v, path);
    if (n > SB_VERSION && v > 3)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "superblock version %u is not one colony reads (it writes 3)", v);
    if (n < SB_SIZE)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "truncated: %zu bytes, shorter than an HDF5 superblock", n);
    if (b[SB_OFFSETS] != 8 || b[SB_LENGTHS] != 8)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "damaged superblock: addresses of %u bytes and lengths of %u"
                          " (colony writes 8 and 8)",
                          b[SB_OFFSETS], b[SB_LENGTHS]);
    uint32_t stored = (uint32_t)b[SB_CHECKSUM] | (uint32_t)b[SB_CHECKSUM + 1] << 8 |
                      (uint32_t)b[SB_CHECKSUM + 2] << 16 | (uint32_t)b[SB_CHECKSUM + 3] << 24;
    uint32_t sum = cl_lookup3(b, SB_CHECKSUM, 0);
    if (stored != sum)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "damaged superblock: its checksum is %08x, its bytes give %08x", stored,
                          sum);
    return 0;
}

/* Whether the 4 bytes at addr in f are "OHDR", a version-2 object header. */
static int is_v2_header(FILE *f, uint64_t addr)
{
    unsigned char sig[4];
    return addr <= LONG_MAX && fseek(f, (long)addr, SEEK_SET) == 0 && fread(sig, 1, 4, f) == 4 &&
           memcmp(sig, "OHDR", 4) == 0;
}

/* What a checksummed superblock says: the file's length, its state, where
 * its root group and superblock extension are. */
static int check_layout(FILE *f, const unsigned char *b, long long size, const char *path,
                        cl_error *err)
{
    uint64_t base = le64(b + SB_BASE), ext = le64(b + SB_EXT), eof = le64(b + SB_EOF);
    uint64_t root = le64(b + SB_ROOT);
    if (base != 0)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "has a user block (base address %llu; colony writes 0)",
                          (unsigned long long)base);
    if (b[SB_FLAGS] != 0)
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "was not closed by the program writing it (file consistency flags %u):"
                          " it is still being written, or its writer stopped",
                          b[SB_FLAGS]);
    if (eof != (uint64_t)size)
        return cl_fail_at(
            err, CL_EINPUT, path, 0, 0,
            "truncated or extended: its superblock says %llu bytes, the file has %lld",
            (unsigned long long)eof, size);
    if (root >= eof || !is_v2_header(f, root))
        return cl_fail_at(err, CL_EINPUT, path, 0, 0,
                          "damaged: its root group at %llu is not a version-2 object header",
                          (unsigned long long)root);
    if (ext != UNDEFINED_ADDR && (ext >= eof || !is_v2_header(f, ext)))
        return cl_fail_at(
            err, CL_EINPUT, path, 0, 0,
            "damaged: its superblock extension at %llu is not a version-2 object header",
            (unsigned long long)ext);
    return 0;
}

int cl_h5_check_file(const char *path, cl_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
    unsigned char b[SB_SIZE];
    size_t n = fread(b, 1, sizeof b, f);
    long long size = fseek(f, 0, SEEK_END) == 0 ? (long long)ftell(f) : -1;
    int rc = ferror(f) || size < 0
                 ? cl_fail_at(err, CL_EIO, path, 0, 0, "cannot read: %s", strerror(errno))
                 : check_superblock(b, n, path, err);
    if (!rc) rc = check_layout(f, b, size, path, err);
    fclose(f);
    return rc;
}

hid_t cl_h5_open_checked(const char *path, unsigned flags, cl_error *err)
{
    if (cl_h5_check_file(path, err) != 0) return -1;
    hid_t fapl = cl_h5_fapl();
    hid_t f = fapl < 0 ? -1 : H5Fopen(path, flags, fapl);
    if (fapl >= 0) H5Pclose(fapl);
    if (f < 0) cl_h5_fail(err, path, "open the file");
    return f;
}
