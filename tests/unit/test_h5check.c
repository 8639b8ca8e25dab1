/* The check every HDF5 file colony opens passes first (cl_h5_check_file):
 * lookup3 gives the published values; a file written with cl_h5_create (the
 * format colony writes) passes and opens; a file in HDF5's older format
 * (superblock version 0, written here with the earliest format), a file
 * that is not HDF5, a truncated or extended one, one with any single byte of
 * its superblock changed, and one whose root object header has a byte
 * changed are refused with a message naming the file and what was expected,
 * without a crash, and HDF5 is never asked to open what the check refused. */
#include "results/h5util.h"
#include "results/lookup3.h"
#include "t.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[64];

static void lookup3_values(void)
{
    /* the values Jenkins' lookup3.c prints for these keys */
    const char *s = "Four score and seven years ago";
    CHECK(cl_lookup3("", 0, 0) == 0xdeadbeefu, "empty key, 0");
    CHECK(cl_lookup3("", 0, 0xdeadbeefu) == 0xbd5b7ddeu, "empty key, deadbeef");
    CHECK(cl_lookup3(s, 30, 0) == 0x17770551u, "30 bytes, 0: %08x", cl_lookup3(s, 30, 0));
    CHECK(cl_lookup3(s, 30, 1) == 0xcd628161u, "30 bytes, 1: %08x", cl_lookup3(s, 30, 1));
}

/* A small file with a group, an attribute and a dataset, in the format of fapl. */
static int write_file(const char *path, hid_t fapl)
{
    hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    hid_t g = f >= 0 ? H5Gcreate2(f, "colony", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT) : -1;
    hsize_t n = 16;
    double v[16] = {1, 2, 3};
    hid_t sp = H5Screate_simple(1, &n, NULL);
    hid_t d = g >= 0
                  ? H5Dcreate2(g, "x", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
                  : -1;
    int bad = d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    if (g >= 0) H5Gclose(g);
    if (f >= 0) bad |= H5Fclose(f) < 0;
    return f < 0 || bad;
}

static long load(const char *path, unsigned char *buf, long cap)
{
    FILE *f = fopen(path, "rb");
    long n = f ? (long)fread(buf, 1, (size_t)cap, f) : -1;
    if (f) fclose(f);
    return n;
}

static void save(const char *path, const unsigned char *buf, long n)
{
    FILE *f = fopen(path, "wb");
    CHECK(f && fwrite(buf, 1, (size_t)n, f) == (size_t)n, "write %s", path);
    if (f) fclose(f);
}

/* path is refused: CL_EINPUT (or code), the message naming it and holding want. */
static void refused(const char *path, const char *want, int code, const char *what)
{
    cl_error err;
    cl_error_clear(&err);
    hid_t f = cl_h5_open_checked(path, H5F_ACC_RDONLY, &err);
    CHECK(f < 0 && err.code == code && strcmp(err.file, path) == 0 && strstr(err.msg, want),
          "%s: refused with '%s': code %d, %s: %s", what, want, err.code, err.file, err.msg);
    if (f >= 0) H5Fclose(f);
}

/* The root group of path (one byte of its object header changed) cannot be
 * read: HDF5 finds its checksum wrong. */
static void root_header_refused(const char *path)
{
    cl_error err;
    cl_error_clear(&err);
    hid_t f = cl_h5_open_checked(path, H5F_ACC_RDONLY, &err);
    hid_t g = f >= 0 ? H5Gopen2(f, "colony", H5P_DEFAULT) : -1;
    if (f >= 0 && g < 0) cl_h5_fail(&err, path, "open a group");
    CHECK(g < 0 && strcmp(err.file, path) == 0 && strstr(err.msg, "HDF5: cannot open"),
          "a changed byte in the root object header: %s: %s", err.file, err.msg);
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
}

static void good_file(const char *path)
{
    cl_error err;
    cl_error_clear(&err);
    hid_t f = cl_h5_create(path, &err);
    CHECK(f >= 0, "create: %s", err.msg);
    if (f >= 0) H5Fclose(f);
    hid_t fapl = cl_h5_fapl();
    CHECK(fapl >= 0 && write_file(path, fapl) == 0, "write %s", path);
    if (fapl >= 0) H5Pclose(fapl);
    f = cl_h5_open_checked(path, H5F_ACC_RDONLY, &err);
    CHECK(f >= 0, "the format colony writes passes and opens: %s", err.msg);
    if (f >= 0) {
        double v[16] = {0};
        hid_t d = H5Dopen2(f, "/colony/x", H5P_DEFAULT);
        CHECK(d >= 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0 &&
                  v[0] == 1 && v[2] == 3,
              "and reads back");
        if (d >= 0) H5Dclose(d);
        H5Fclose(f);
    }
}

static void old_format(const char *path)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_EARLIEST, H5F_LIBVER_LATEST);
    CHECK(write_file(path, fapl) == 0, "write the older format");
    H5Pclose(fapl);
    refused(path, "not a checksummed HDF5 file (superblock version 0; colony writes version 3",
            CL_EINPUT, "superblock version 0");
    refused(path, "h5repack -L -m 2 -f FLET", CL_EINPUT, "how to rewrite it");
}

/* Every single byte of the superblock changed, one at a time, is refused. */
static void superblock_bytes(const char *good, const char *bad)
{
    unsigned char buf[1 << 14];
    long n = load(good, buf, sizeof buf);
    CHECK(n > 48 && n < (long)sizeof buf, "read %s: %ld bytes", good, n);
    if (n <= 48 || n >= (long)sizeof buf) return;
    int refusals = 0;
    for (int k = 0; k < 48; k++) {
        buf[k] ^= 0x10;
        save(bad, buf, n);
        cl_error err;
        cl_error_clear(&err);
        refusals += cl_h5_check_file(bad, &err) == CL_EINPUT && strcmp(err.file, bad) == 0;
        buf[k] ^= 0x10;
    }
    CHECK(refusals == 48, "each of the 48 superblock bytes changed is refused (%d were)", refusals);
    buf[44] ^= 1; /* the checksum itself */
    save(bad, buf, n);
    refused(bad, "damaged superblock: its checksum is", CL_EINPUT, "the checksum changed");
    buf[44] ^= 1;
    buf[30] ^= 1; /* the end-of-file address */
    save(bad, buf, n);
    refused(bad, "damaged superblock: its checksum is", CL_EINPUT, "the end of file changed");
    buf[30] ^= 1;
    /* a byte in the root group's object header (at 48 in a small file):
       the check sees its signature, HDF5 its checksum when it loads it */
    buf[48 + 20] ^= 0x04;
    save(bad, buf, n);
    root_header_refused(bad);
    buf[48 + 20] ^= 0x04;
    buf[48] = 1; /* "OHDR" made a version-1 header's first byte */
    save(bad, buf, n);
    refused(bad, "is not a version-2 object header", CL_EINPUT, "root header signature");
    buf[48] = 'O';
    save(bad, buf, n - 1);
    refused(bad, "truncated or extended: its superblock says", CL_EINPUT, "one byte short");
    unsigned char more[1 << 14];
    memcpy(more, buf, (size_t)n);
    more[n] = 0;
    save(bad, more, n + 1);
    refused(bad, "truncated or extended", CL_EINPUT, "one byte more");
    save(bad, buf, 20);
    refused(bad, "truncated: 20 bytes", CL_EINPUT, "20 bytes");
}

int main(void)
{
    cl_h5_quiet();
    snprintf(dir, sizeof dir, "/tmp/colony-h5check-%ld", (long)getpid());
    char good[128], bad[128], old[128], text[128], none[128];
    snprintf(good, sizeof good, "%s-good.h5", dir);
    snprintf(bad, sizeof bad, "%s-bad.h5", dir);
    snprintf(old, sizeof old, "%s-old.h5", dir);
    snprintf(text, sizeof text, "%s-text.h5", dir);
    snprintf(none, sizeof none, "%s-none.h5", dir);
    lookup3_values();
    good_file(good);
    old_format(old);
    superblock_bytes(good, bad);
    save(text, (const unsigned char *)"not hdf5\n", 9);
    refused(text, "not an HDF5 file", CL_EINPUT, "text");
    refused(none, "cannot open: No such file", CL_EIO, "a missing file");
    unlink(good);
    unlink(bad);
    unlink(old);
    unlink(text);
    return T_DONE();
}
