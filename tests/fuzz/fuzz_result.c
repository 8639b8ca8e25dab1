/* The result and checkpoint reader: the input is written to a file and read
 * as a result (its tables, its frame count, its slice rows, its particle
 * frames' index and first and last frame) and as a checkpoint. Most of
 * what this reaches is the HDF5 library's own parsing.
 *
 * Speed: the reader's API takes paths, so the input is still a file, but in
 * memory (/dev/shm when there is one), in a directory made once; HDF5 is
 * set up once, and its free lists keep what they free (as they do in any
 * release program), so each of the six opens an input costs does not map
 * and zero a fresh metadata cache. */
#include "fuzz.h"
#include "results/h5util.h"
#include "results/result_frames.h"
#include "results/result_h5.h"
#include "results/result_read.h"
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[200], in_path[256], res_path[256];

static void remove_dir(void)
{
    unlink(in_path);
    rmdir(dir);
}

static int count_row(void *ctx, const cl_slice_row *r, cl_error *err)
{
    (void)r;
    (void)err;
    ++*(long *)ctx;
    return 0;
}

/* The particle frames as the exporters and the renderer read them. */
static void read_frames(void)
{
    cl_error err = {0};
    cl_frames fr;
    if (cl_frames_open(in_path, &fr, &err) != 0) return;
    size_t first_last[2] = {0, fr.nframes ? fr.nframes - 1 : 0};
    for (int k = 0; k < (fr.nframes > 1 ? 2 : (int)fr.nframes); k++) {
        cl_frame_cells c;
        if (cl_frames_read(&fr, first_last[k], &c, &err) == 0) cl_frame_cells_free(&c);
    }
    cl_frames_free(&fr);
}

static void set_up_once(void)
{
    if (in_path[0]) return;
    const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    const char *base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : tmp;
    snprintf(dir, sizeof dir, "%s/colony-fuzz-%ld", base, (long)getpid());
    if (mkdir(dir, 0700) != 0 && access(dir, W_OK) != 0) abort();
    snprintf(in_path, sizeof in_path, "%s/input.h5", dir);
    snprintf(res_path, sizeof res_path, "%s/result.h5", dir);
    atexit(remove_dir);
    cl_h5_quiet();
    H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    set_up_once();
    FILE *f = fopen(in_path, "wb");
    if (!f) abort();
    if (fwrite(data, 1, size, f) != size) abort();
    fclose(f);
    cl_error err = {0};
    cl_rtable t;
    static const char *const groups[] = {"/series", "/analysis", "/analysis/frames", "/colony",
                                         NULL};
    for (const char *const *g = groups; *g; g++)
        if (cl_rtable_read(in_path, *g, &t, &err) == 0) cl_rtable_free(&t);
    int count;
    cl_result_frame_count(in_path, &count, &err);
    long rows = 0;
    cl_result_slice_rows(in_path, count_row, &rows, &err);
    read_frames();
    /* as a checkpoint: resuming reads it into a temporary copy of the result */
    cl_result *r = NULL;
    cl_ckpt_state st;
    if (cl_result_resume(&r, res_path, in_path, &st, &err) == 0) cl_result_abort(r);
    cl_ckpt_state_free(&st);
    unlink(in_path);
    return 0;
}
