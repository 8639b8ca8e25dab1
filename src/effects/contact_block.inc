/* contact_block.inc: the lane loops of contact.c's pair blocks, written once
 * and included for cl_lane (CL_LANES doubles, the vector clones) and for
 * cl_lane8 (eight, the AVX-512 copy). The includer defines
 *   BK_W        the lanes' width
 *   BK_T, BK_M  the lane type and that of a comparison's result
 *   BK_L(name)  a lane helper's name (cl_lane_##name, cl_lane8_##name)
 *   BK_S(name)  a name for this width (name, name##8)
 *   BK_ATTR     the functions' target attribute
 * Both take the same operations in the same order on each pair, so every
 * lane gives the bits of a pair-by-pair loop. The file undefines them at
 * its end. */
CL_LANE_INLINE void BK_S(lanes_load3)(const double a[3][PAIR_BLOCK], size_t q, BK_T v[3])
{
    for (int k = 0; k < 3; k++) v[k] = BK_L(load)(&a[k][q]);
}
CL_LANE_INLINE void BK_S(lanes_store3)(double a[3][PAIR_BLOCK], size_t q, const BK_T v[3])
{
    for (int k = 0; k < 3; k++) BK_L(store)(&a[k][q], v[k]);
}

/* The records of cells idx[0 .. BK_W) as lanes: field[f][k] is field f of
 * cell idx[k]. */
CL_LANE_INLINE void BK_S(lanes_records)(const double *rec, const uint32_t *idx,
                                        BK_T field[CELL_REC])
{
    for (int h = 0; h < CELL_REC; h += BK_W) {
        BK_T row[BK_W];
        for (int k = 0; k < BK_W; k++) row[k] = BK_L(load)(rec + CELL_REC * (size_t)idx[k] + h);
        BK_L(transpose)(row);
        for (int k = 0; k < BK_W; k++) field[h + k] = row[k];
    }
}

/* The block's pairs (block_collect), BK_W at a time: lower id first, the
 * image of j nearest i, whether their centres are near enough to touch,
 * their closest points and their normals (along the closest points;
 * touching pairs too close for that get theirs in block_fallback_normals). */
BK_ATTR static void BK_S(block_closest)(const double *restrict rec, double d0, double period,
                                        int periodic, pair_block *restrict b)
{
    for (size_t q = 0; q < b->n; q += BK_W) {
        BK_T A[CELL_REC], B[CELL_REC];
        BK_S(lanes_records)(rec, b->i + q, A);
        BK_S(lanes_records)(rec, b->j + q, B);
        const BK_M swap = A[REC_ID] > B[REC_ID];
        BK_T xi[3], ui[3], xj[3], uj[3], r[3], N[3];
        for (int k = 0; k < 3; k++) {
            xi[k] = BK_L(sel)(swap, B[REC_X + k], A[REC_X + k]);
            xj[k] = BK_L(sel)(swap, A[REC_X + k], B[REC_X + k]);
            ui[k] = BK_L(sel)(swap, B[REC_U + k], A[REC_U + k]);
            uj[k] = BK_L(sel)(swap, A[REC_U + k], B[REC_U + k]);
            r[k] = xi[k] - xj[k];
        }
        if (periodic) r[1] = r[1] - period * BK_L(nearbyint)(r[1] / period); /* cl_min_image */
        for (int k = 0; k < 3; k++) xj[k] = xi[k] - r[k];
        const BK_T hi_ = BK_L(sel)(swap, B[REC_H], A[REC_H]),
                   hj_ = BK_L(sel)(swap, A[REC_H], B[REC_H]);
        /* hi + hj is (l_i + l_j) / 2 exactly: halving is exact */
        const BK_T lim = (hi_ + hj_) + d0;
        const BK_T r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        BK_L(store)(&b->near[q], BK_L(sel)(r2 >= lim * lim, BK_L(of)(0.0), BK_L(of)(1.0)));
        double sw[BK_W];
        BK_L(store)(sw, BK_L(sel)(swap, BK_L(of)(1.0), BK_L(of)(0.0)));
        for (int k = 0; k < BK_W; k++) {
            const uint32_t p = b->i[q + k], o = b->j[q + k];
            const int s = sw[k] != 0.0;
            b->i[q + k] = s ? o : p;
            b->j[q + k] = s ? p : o;
        }
        BK_S(lanes_store3)(b->xi, q, xi);
        BK_S(lanes_store3)(b->xj, q, xj);
        BK_S(lanes_store3)(b->ui, q, ui);
        BK_S(lanes_store3)(b->uj, q, uj);
        BK_L(store)(&b->hi[q], hi_);
        BK_L(store)(&b->hj[q], hj_);
        BK_S(cl_closest_lanes) cp;
        BK_S(cl_segment_closest_lanes)(xi, ui, hi_, xj, uj, hj_, &cp);
        BK_L(store)(&b->q[q], cp.q);
        BK_L(store)(&b->r[q], cp.r);
        BK_L(store)(&b->sc[q], cp.sc);
        BK_L(store)(&b->tc[q], cp.tc);
        BK_S(lanes_store3)(b->d, q, cp.d);
        BK_T inv = 1.0 / cp.r;
        for (int k = 0; k < 3; k++) N[k] = cp.d[k] * inv;
        BK_S(lanes_store3)(b->N, q, N);
    }
}

CL_LANE_INLINE void BK_S(lanes_cross)(const BK_T a[3], const BK_T b[3], BK_T out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}
CL_LANE_INLINE BK_T BK_S(lanes_norm2)(const BK_T a[3])
{
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
}

/* The force, lever arms and torques of every pair of the block. */
BK_ATTR static void BK_S(block_forces)(pair_block *restrict b, double d0, double kY)
{
    for (size_t q = 0; q < b->n; q += BK_W) {
        BK_T xi[3], ui[3], xj[3], uj[3], N[3], f[3], c[3], ri[3], rj[3], t[3];
        BK_S(lanes_load3)(b->xi, q, xi);
        BK_S(lanes_load3)(b->ui, q, ui);
        BK_S(lanes_load3)(b->xj, q, xj);
        BK_S(lanes_load3)(b->uj, q, uj);
        BK_S(lanes_load3)(b->N, q, N);
        BK_T h = d0 - BK_L(load)(&b->r[q]);
        BK_S(cl_hertz_force_lanes)
        (xi, ui, xj, uj, N, h, BK_L(load)(&b->sc[q]), BK_L(load)(&b->tc[q]), kY, f, c);
        for (int k = 0; k < 3; k++) {
            ri[k] = c[k] - xi[k];
            rj[k] = c[k] - xj[k];
        }
        BK_T lri = BK_S(lanes_norm2)(ri), lrj = BK_S(lanes_norm2)(rj);
        BK_L(store)(&b->lev2[q], BK_L(sel)(lri > lrj, lri, lrj));
        BK_L(store)(&b->f2[q], BK_S(lanes_norm2)(f));
        BK_S(lanes_store3)(b->f, q, f);
        BK_S(lanes_store3)(b->ri, q, ri);
        BK_S(lanes_store3)(b->rj, q, rj);
        BK_S(lanes_cross)(ri, f, t);
        BK_S(lanes_store3)(b->ti, q, t);
        BK_S(lanes_cross)(rj, f, t);
        BK_S(lanes_store3)(b->tj, q, t);
    }
}
#undef BK_W
#undef BK_T
#undef BK_M
#undef BK_L
#undef BK_S
#undef BK_ATTR
