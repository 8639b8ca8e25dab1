/* XDMF 2 sidecar (Version="2.0": ParaView's XDMF Reader reads its hyperslabs, Xdmf3 reads none)
 * over a result's particle frames: every DataItem is a hyperslab of a
 * /particles/cells/<element>/value dataset (frame k, rows 0..n_k), so the sidecar holds no data of
 * its own. */
#include "export.h"
#include <stdio.h>

static void slab(FILE *o, const cl_frames *f, const char *h5ref, const char *elem, size_t k,
                 size_t n, int dim, int is_int)
{
    const char *nt = is_int ? "Int" : "Float";
    if (dim > 1) {
        fprintf(
            o,
            "        <DataItem ItemType=\"HyperSlab\" Dimensions=\"%zu %d\" Type=\"HyperSlab\">\n",
            n, dim);
        fprintf(o,
                "          <DataItem Dimensions=\"3 3\" Format=\"XML\">%zu 0 0 1 1 1 1 %zu "
                "%d</DataItem>\n",
                k, n, dim);
        fprintf(o,
                "          <DataItem Dimensions=\"%zu %zu %d\" NumberType=\"%s\" Precision=\"8\" "
                "Format=\"HDF\">%s:/particles/cells/%s/value</DataItem>\n",
                f->nframes, f->nmax, dim, nt, h5ref, elem);
    } else {
        fprintf(o,
                "        <DataItem ItemType=\"HyperSlab\" Dimensions=\"%zu\" Type=\"HyperSlab\">\n",
                n);
        fprintf(
            o, "          <DataItem Dimensions=\"3 2\" Format=\"XML\">%zu 0 1 1 1 %zu</DataItem>\n",
            k, n);
        fprintf(o,
                "          <DataItem Dimensions=\"%zu %zu\" NumberType=\"%s\" Precision=\"8\" "
                "Format=\"HDF\">%s:/particles/cells/%s/value</DataItem>\n",
                f->nframes, f->nmax, nt, h5ref, elem);
    }
    fprintf(o, "        </DataItem>\n");
}

static void attribute(FILE *o, const cl_frames *f, const char *h5ref, const char *elem,
                      const char *type, size_t k, size_t n, int dim, int is_int)
{
    fprintf(o, "      <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n", elem, type);
    slab(o, f, h5ref, elem, k, n, dim, is_int);
    fprintf(o, "      </Attribute>\n");
}

int cl_write_xdmf(FILE *o, const cl_frames *f, const char *h5ref, const size_t *sel, size_t nsel)
{
    fprintf(o,
            "<?xml version=\"1.0\" ?>\n<!-- colony export: the particle frames of %s (lengths um, "
            "times h); data stay in the result file -->\n",
            h5ref);
    fprintf(o, "<Xdmf Version=\"2.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n");
    fprintf(o, "    <Information Name=\"cell_diameter_um\" Value=\"%.10g\"/>\n", f->diameter);
    if (f->geometry == CL_FRAMES_SPHERE)
        fprintf(o, "    <Information Name=\"sphere_radius_um\" Value=\"%.10g\"/>\n", f->radius);
    fprintf(o, "    <Grid Name=\"cells\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (size_t s = 0; s < nsel; s++) {
        size_t k = sel[s], n = f->count[k];
        fprintf(o, "    <Grid Name=\"frame %zu\" GridType=\"Uniform\">\n", k);
        fprintf(o, "      <Time Value=\"%.17g\"/>\n", f->time[k]);
        fprintf(o,
                "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
                "NodesPerElement=\"1\"/>\n",
                n);
        fprintf(o, "      <Geometry GeometryType=\"XYZ\">\n");
        slab(o, f, h5ref, "position", k, n, 3, 0);
        fprintf(o, "      </Geometry>\n");
        attribute(o, f, h5ref, "axis", "Vector", k, n, 3, 0);
        attribute(o, f, h5ref, "length", "Scalar", k, n, 1, 0);
        attribute(o, f, h5ref, "growth_rate", "Scalar", k, n, 1, 0);
        attribute(o, f, h5ref, "birth_time", "Scalar", k, n, 1, 0);
        attribute(o, f, h5ref, "id", "Scalar", k, n, 1, 1);
        attribute(o, f, h5ref, "parent", "Scalar", k, n, 1, 1);
        if (f->has_velocity) attribute(o, f, h5ref, "velocity", "Vector", k, n, 3, 0);
        if (f->has_virial) attribute(o, f, h5ref, "virial", "Tensor", k, n, 9, 0);
        fprintf(o, "    </Grid>\n");
    }
    fprintf(o, "    </Grid>\n  </Domain>\n</Xdmf>\n");
    return ferror(o) ? -1 : 0;
}
