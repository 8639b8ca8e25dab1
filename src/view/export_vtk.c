/* VTK XML export: a ParaView Data collection (NAME.pvd, VTKFile type "Collection", one DataSet
 * per frame with timestep = the frame's time in h) over one PolyData file per frame,
 * NAME/frame-KKKK.vtp (K the frame index). Each holds the cells as vertices (Verts) at their
 * centres, every per-cell field as point data under the XDMF export's names (axis, length,
 * diameter, growth_rate, birth_time, id, parent, velocity, virial), and field data TIME (h),
 * STEP, FRAME, cell_diameter_um and, on a sphere, sphere_radius_um. Data are ASCII, doubles with
 * 17 significant digits: exact, and read by every VTK version and VTK XML reader. ParaView's
 * OpenDataFile picks its PVD reader for the .pvd with no reader named. */
#include "export.h"
#include "frame_defects.h"
#include "../base/strbuf.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* s with XML's five special characters escaped, as an attribute value */
static void put_escaped(FILE *o, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
            case '&': fputs("&amp;", o); break;
            case '<': fputs("&lt;", o); break;
            case '>': fputs("&gt;", o); break;
            case '"': fputs("&quot;", o); break;
            case '\'': fputs("&apos;", o); break;
            default: fputc(*s, o);
        }
    }
}

static void begin_array(FILE *o, const char *type, const char *name, int comps, size_t tuples)
{
    fprintf(o, "        <DataArray type=\"%s\"", type);
    if (name) fprintf(o, " Name=\"%s\"", name);
    fprintf(o, " NumberOfComponents=\"%d\"", comps);
    if (tuples) fprintf(o, " NumberOfTuples=\"%zu\"", tuples);
    fprintf(o, " format=\"ascii\">\n");
}

static void doubles_array(FILE *o, const char *name, const double *v, size_t n, int comps)
{
    begin_array(o, "Float64", name, comps, 0);
    for (size_t i = 0; i < n; i++) {
        fputs("         ", o);
        for (int d = 0; d < comps; d++) fprintf(o, " %.17g", v[(size_t)comps * i + (size_t)d]);
        fputc('\n', o);
    }
    fprintf(o, "        </DataArray>\n");
}

static void constant_array(FILE *o, const char *name, double value, size_t n)
{
    begin_array(o, "Float64", name, 1, 0);
    for (size_t i = 0; i < n; i++) fprintf(o, "          %.17g\n", value);
    fprintf(o, "        </DataArray>\n");
}

static void ints_array(FILE *o, const char *name, const int64_t *v, size_t n)
{
    begin_array(o, "Int64", name, 1, 0);
    for (size_t i = 0; i < n; i++) fprintf(o, "          %lld\n", (long long)v[i]);
    fprintf(o, "        </DataArray>\n");
}

/* 0, 1, ..., n-1 (from 0) or 1, 2, ..., n (from 1): the vertices' connectivity and offsets */
static void count_array(FILE *o, const char *name, size_t n, size_t from)
{
    begin_array(o, "Int64", name, 1, 0);
    for (size_t i = 0; i < n; i++) fprintf(o, "          %zu\n", i + from);
    fprintf(o, "        </DataArray>\n");
}

/* a frame's field data; analysed >= 0 adds ANALYSED_FRAME (a defects file) */
static void field_data(FILE *o, const cl_frames *f, double time, long long step, size_t k,
                       int analysed)
{
    fprintf(o, "    <FieldData>\n");
    begin_array(o, "Float64", "TIME", 1, 1);
    fprintf(o, "          %.17g\n        </DataArray>\n", time);
    begin_array(o, "Int64", "STEP", 1, 1);
    fprintf(o, "          %lld\n        </DataArray>\n", step);
    begin_array(o, "Int64", "FRAME", 1, 1);
    fprintf(o, "          %zu\n        </DataArray>\n", k);
    if (analysed >= 0) {
        begin_array(o, "Int64", "ANALYSED_FRAME", 1, 1);
        fprintf(o, "          %d\n        </DataArray>\n", analysed);
    }
    begin_array(o, "Float64", "cell_diameter_um", 1, 1);
    fprintf(o, "          %.17g\n        </DataArray>\n", f->diameter);
    if (f->geometry == CL_FRAMES_SPHERE) {
        begin_array(o, "Float64", "sphere_radius_um", 1, 1);
        fprintf(o, "          %.17g\n        </DataArray>\n", f->radius);
    }
    fprintf(o, "    </FieldData>\n");
}

static void point_data(FILE *o, const cl_frames *f, const cl_frame_cells *c)
{
    fprintf(o, "      <PointData Vectors=\"axis\"%s>\n", c->virial ? " Tensors=\"virial\"" : "");
    doubles_array(o, "axis", c->u, c->n, 3);
    doubles_array(o, "length", c->l, c->n, 1);
    constant_array(o, "diameter", f->diameter, c->n);
    doubles_array(o, "growth_rate", c->g, c->n, 1);
    doubles_array(o, "birth_time", c->birth, c->n, 1);
    ints_array(o, "id", c->id, c->n);
    ints_array(o, "parent", c->parent, c->n);
    if (c->v) doubles_array(o, "velocity", c->v, c->n, 3);
    if (c->virial) doubles_array(o, "virial", c->virial, c->n, 9);
    fprintf(o, "      </PointData>\n");
}

/* the vertices 0 .. n-1, each a cell of its own */
static void verts(FILE *o, size_t n)
{
    fprintf(o, "      <Verts>\n");
    count_array(o, "connectivity", n, 0);
    count_array(o, "offsets", n, 1);
    fprintf(o, "      </Verts>\n");
}

/* One frame's cells as a PolyData file; -1 when writing failed (errno). */
static int write_vtp(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k)
{
    fprintf(o,
            "<?xml version=\"1.0\"?>\n<!-- colony export: frame %zu, t = %.17g h (lengths um, "
            "times h) -->\n",
            k, c->time);
    fprintf(o, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    fprintf(o, "  <PolyData>\n");
    field_data(o, f, c->time, c->step, k, -1);
    fprintf(o,
            "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"0\" "
            "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
            c->n, c->n);
    point_data(o, f, c);
    fprintf(o, "      <Points>\n");
    doubles_array(o, "position", c->x, c->n, 3);
    fprintf(o, "      </Points>\n");
    verts(o, c->n);
    fprintf(o, "    </Piece>\n  </PolyData>\n</VTKFile>\n");
    return ferror(o) ? -1 : 0;
}

/* One frame's merged defects as a PolyData file: the defects as vertices with their charge,
   kind, comet direction, local order and members as point data; -1 when writing failed. */
static int write_defects_vtp(FILE *o, const cl_frames *f, const cl_frame_defects *d, size_t k)
{
    size_t n = d->n;
    fprintf(o,
            "<?xml version=\"1.0\"?>\n<!-- colony export: the topological defects of frame %zu "
            "(analysed frame %d), t = %.17g h (lengths um) -->\n",
            k, d->frame, f->time[k]);
    fprintf(o, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    fprintf(o, "  <PolyData>\n");
    field_data(o, f, f->time[k], f->step[k], k, d->frame);
    fprintf(o,
            "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"0\" "
            "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
            n, n);
    fprintf(o, "      <PointData Scalars=\"charge\" Vectors=\"orientation\">\n");
    doubles_array(o, "charge", d->q, n, 1);
    ints_array(o, "kind", d->kind, n);
    /* VTK's ASCII readers take no NaN: no direction is the zero vector */
    begin_array(o, "Float64", "orientation", 3, 0);
    for (size_t i = 0; i < n; i++) {
        const double *p = d->p + 3 * i;
        int has = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
        fprintf(o, "          %.17g %.17g %.17g\n", has ? p[0] : 0.0, has ? p[1] : 0.0,
                has ? p[2] : 0.0);
    }
    fprintf(o, "        </DataArray>\n");
    doubles_array(o, "S", d->S, n, 1);
    ints_array(o, "members", d->members, n);
    fprintf(o, "      </PointData>\n      <Points>\n");
    doubles_array(o, "position", d->x, n, 3);
    fprintf(o, "      </Points>\n");
    verts(o, n);
    fprintf(o, "    </Piece>\n  </PolyData>\n</VTKFile>\n");
    return ferror(o) ? -1 : 0;
}

static int write_collection(FILE *o, const cl_frames *f, const size_t *sel, size_t nsel,
                            const char *folder_name, const char *what)
{
    fprintf(o,
            "<?xml version=\"1.0\"?>\n<!-- colony export: %s, one PolyData file "
            "per frame (lengths um, times h) -->\n",
            what);
    fprintf(o, "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    fprintf(o, "  <Collection>\n");
    for (size_t s = 0; s < nsel; s++) {
        fprintf(o, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"",
                f->time[sel[s]]);
        put_escaped(o, folder_name);
        fprintf(o, "/frame-%04zu.vtp\"/>\n", sel[s]);
    }
    fprintf(o, "  </Collection>\n</VTKFile>\n");
    return ferror(o) ? -1 : 0;
}

/* NAME.pvd -> NAME, the folder of its frames (caller frees); NULL when pvd does not end in .pvd */
static char *frames_folder(const char *pvd)
{
    size_t n = strlen(pvd);
    if (n <= 4 || strcmp(pvd + n - 4, ".pvd") || pvd[n - 5] == '/') return NULL;
    return cl_strdupf("%.*s", (int)(n - 4), pvd);
}

/* Makes the frames' folder unless it is there; *made says whether this call made it. */
static int make_folder(const char *dir, int *made, cl_error *err)
{
    struct stat st;
    *made = 0;
    if (stat(dir, &st) == 0) {
        if (S_ISDIR(st.st_mode)) return 0;
        return cl_fail_at(
            err, CL_EINPUT, dir, 0, 0,
            "is not a folder: the vtk export puts its frames in a folder of that name");
    }
    if (mkdir(dir, 0777) != 0)
        return cl_fail_at(err, CL_EIO, dir, 0, 0, "cannot create folder: %s", strerror(errno));
    *made = 1;
    return 0;
}

static int write_frame_file(cl_export_files *b, const cl_frames *f, size_t k, const char *dir,
                            cl_error *err)
{
    char *name = cl_strdupf("%s/frame-%04zu.vtp", dir, k);
    if (!name) return cl_fail(err, CL_ENOMEM, "out of memory");
    FILE *o = cl_export_files_open(b, name, err);
    free(name);
    if (!o) return err->code;
    cl_frame_cells c;
    int rc = cl_frames_read(f, k, &c, err);
    if (!rc) {
        rc = write_vtp(o, f, &c, k) ? 1 : 0;
        cl_frame_cells_free(&c);
    }
    return cl_export_files_close(b, o, rc, err);
}

static int write_collection_file(cl_export_files *b, const cl_frames *f, const size_t *sel,
                                 size_t nsel, const char *pvd, const char *dir, const char *what,
                                 cl_error *err)
{
    FILE *o = cl_export_files_open(b, pvd, err);
    if (!o) return err->code;
    const char *slash = strrchr(dir, '/');
    int rc = write_collection(o, f, sel, nsel, slash ? slash + 1 : dir, what) ? 1 : 0;
    return cl_export_files_close(b, o, rc, err);
}

/* frame k's defects into dir/frame-KKKK.vtp when its state was analysed (*found), making dir
   first when *ready is 0 (*made: this call made it) */
static int write_defects_file(cl_export_files *b, const cl_frames *f, const cl_defect_index *ix,
                              size_t k, const char *dir, int *ready, int *made, int *found,
                              cl_error *err)
{
    cl_frame_defects d;
    int rc = cl_frame_defects_of(f, ix, k, &d, found, err);
    if (rc || !*found) return rc;
    if (!*ready && !(rc = make_folder(dir, made, err))) *ready = 1;
    char *name = rc ? NULL : cl_strdupf("%s/frame-%04zu.vtp", dir, k);
    FILE *o = name ? cl_export_files_open(b, name, err) : NULL;
    if (!rc && !name) rc = cl_fail(err, CL_ENOMEM, "out of memory");
    else if (!rc && !o) rc = err->code;
    else if (!rc) rc = cl_export_files_close(b, o, write_defects_vtp(o, f, &d, k) ? 1 : 0, err);
    free(name);
    cl_frame_defects_free(&d);
    return rc;
}

/* The defects' series beside the cells' (NAME-defects.pvd over NAME-defects/): the frames of
   sel whose state was analysed; none (and no file) when none was. *made: whether it made the
   folder. */
static int write_defects_series(cl_export_files *b, const cl_frames *f, const cl_defect_index *ix,
                                const size_t *sel, size_t nsel, const char *dpvd, const char *dir,
                                int *made, cl_export_done *done, cl_error *err)
{
    size_t *with = malloc((nsel ? nsel : 1) * sizeof *with), n = 0;
    int rc = with ? 0 : cl_fail(err, CL_ENOMEM, "out of memory"), ready = 0;
    for (size_t s = 0; s < nsel && !rc; s++) {
        int found = 0;
        rc = write_defects_file(b, f, ix, sel[s], dir, &ready, made, &found, err);
        if (!rc && found) with[n++] = sel[s];
    }
    if (!rc && n) rc = write_collection_file(b, f, with, n, dpvd, dir, "topological defects", err);
    if (!rc && n && done) {
        done->defect_frames = n;
        done->defects = strdup(dpvd);
        if (!done->defects) rc = cl_fail(err, CL_ENOMEM, "out of memory");
    }
    free(with);
    return rc;
}

int cl_export_vtk(const cl_frames *f, const size_t *sel, size_t nsel, const char *pvd,
                  const cl_defect_index *ix, cl_export_done *done, cl_error *err)
{
    char *dir = frames_folder(pvd);
    if (!dir)
        return cl_fail_at(err, CL_EINPUT, pvd, 0, 0,
                          "the vtk export writes a ParaView collection: its name ends in .pvd "
                          "(such as cells.pvd, with its frames in cells/)");
    int with_defects = ix && ix->n > 0;
    char *dpvd = with_defects ? cl_export_defects_name(pvd, CL_EXPORT_VTK) : NULL;
    char *ddir = dpvd ? frames_folder(dpvd) : NULL;
    int made = 0, dmade = 0,
        rc = with_defects && !ddir ? cl_fail(err, CL_ENOMEM, "out of memory")
                                   : make_folder(dir, &made, err);
    cl_export_files b = {0};
    for (size_t s = 0; s < nsel && !rc; s++) rc = write_frame_file(&b, f, sel[s], dir, err);
    if (!rc && with_defects)
        rc = write_defects_series(&b, f, ix, sel, nsel, dpvd, ddir, &dmade, done, err);
    if (!rc) rc = write_collection_file(&b, f, sel, nsel, pvd, dir, "particle frames", err);
    rc = cl_export_files_finish(&b, rc, err); /* the frames first, the collections last */
    if (rc && made) rmdir(dir);
    if (rc && dmade) rmdir(ddir);
    free(dir);
    free(ddir);
    free(dpvd);
    return rc;
}
