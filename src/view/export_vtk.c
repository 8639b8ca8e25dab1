/* VTK XML export: a ParaView Data collection (NAME.pvd, VTKFile type "Collection", one DataSet
 * per frame with timestep = the frame's time in h) over one PolyData file per frame,
 * NAME/frame-KKKK.vtp (K the frame index). Each holds the cells as vertices (Verts) at their
 * centres, every per-cell field as point data under the XDMF export's names (axis, length,
 * diameter, growth_rate, birth_time, id, parent, velocity, virial), and field data TIME (h),
 * STEP, FRAME, cell_diameter_um and, on a sphere, sphere_radius_um. Data are ASCII, doubles with
 * 17 significant digits: exact, and read by every VTK version and VTK XML reader. ParaView's
 * OpenDataFile picks its PVD reader for the .pvd with no reader named. */
#include "export.h"
#include "../base/strbuf.h"
#include <errno.h>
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

static void field_data(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k)
{
    fprintf(o, "    <FieldData>\n");
    begin_array(o, "Float64", "TIME", 1, 1);
    fprintf(o, "          %.17g\n        </DataArray>\n", c->time);
    begin_array(o, "Int64", "STEP", 1, 1);
    fprintf(o, "          %lld\n        </DataArray>\n", c->step);
    begin_array(o, "Int64", "FRAME", 1, 1);
    fprintf(o, "          %zu\n        </DataArray>\n", k);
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

/* One frame's cells as a PolyData file; -1 when writing failed (errno). */
static int write_vtp(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k)
{
    fprintf(o,
            "<?xml version=\"1.0\"?>\n<!-- colony export: frame %zu, t = %.17g h (lengths um, "
            "times h) -->\n",
            k, c->time);
    fprintf(o, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    fprintf(o, "  <PolyData>\n");
    field_data(o, f, c, k);
    fprintf(o,
            "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"0\" "
            "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
            c->n, c->n);
    point_data(o, f, c);
    fprintf(o, "      <Points>\n");
    doubles_array(o, "position", c->x, c->n, 3);
    fprintf(o, "      </Points>\n      <Verts>\n");
    count_array(o, "connectivity", c->n, 0);
    count_array(o, "offsets", c->n, 1);
    fprintf(o, "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    return ferror(o) ? -1 : 0;
}

static int write_collection(FILE *o, const cl_frames *f, const size_t *sel, size_t nsel,
                            const char *folder_name)
{
    fprintf(o, "<?xml version=\"1.0\"?>\n<!-- colony export: particle frames, one PolyData file "
               "per frame (lengths um, times h) -->\n");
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
                                 size_t nsel, const char *pvd, const char *dir, cl_error *err)
{
    FILE *o = cl_export_files_open(b, pvd, err);
    if (!o) return err->code;
    const char *slash = strrchr(dir, '/');
    int rc = write_collection(o, f, sel, nsel, slash ? slash + 1 : dir) ? 1 : 0;
    return cl_export_files_close(b, o, rc, err);
}

int cl_export_vtk(const cl_frames *f, const size_t *sel, size_t nsel, const char *pvd,
                  cl_error *err)
{
    char *dir = frames_folder(pvd);
    if (!dir)
        return cl_fail_at(err, CL_EINPUT, pvd, 0, 0,
                          "the vtk export writes a ParaView collection: its name ends in .pvd "
                          "(such as cells.pvd, with its frames in cells/)");
    int made = 0, rc = make_folder(dir, &made, err);
    cl_export_files b = {0};
    for (size_t s = 0; s < nsel && !rc; s++) rc = write_frame_file(&b, f, sel[s], dir, err);
    if (!rc) rc = write_collection_file(&b, f, sel, nsel, pvd, dir, err);
    rc = cl_export_files_finish(&b, rc, err); /* the frames first, the collection last */
    if (rc && made) rmdir(dir);
    free(dir);
    return rc;
}
