/* The neighbour list kept up to date cell by cell, checked against its own
 * invariant by brute force while colonies grow, divide and move (flat,
 * periodic channel, sphere): every pair of cells whose reference backbones
 * are within d0 + skin is listed, live, once, and in both cells' adjacency
 * lists; every tip is within skin/2 of its reference; every pair of cells
 * in contact is listed. Then the digest of a run does not depend on how the
 * list was kept: refreshed locally, rebuilt whole, or with another skin.
 * Many cells refreshed at once by two threads give the list one thread
 * gives. The skin widens while cells move fast and narrows back. Last, the
 * threads' shares of the pairs hold equal numbers of live pairs however the
 * dropped ones lie. */
#include "core/neighbour.h"
#include "core/threads.h"
#include "core/segment.h"
#include "helpers.h"
#include <string.h>

static double min_image_y(const cl_nlist *nl, double dy)
{
    return nl->periodic_y ? cl_min_image(dy, nl->period_y) : dy;
}

/* Backbone distance of two segments given by centre, axis, half length. */
static int within(const cl_nlist *nl, const double *xa, const double *ua, double ha,
                  const double *xb, const double *ub, double hb, double cut)
{
    double r[3], xb2[3];
    cl_sub(xa, xb, r);
    r[1] = min_image_y(nl, r[1]);
    cl_sub(xa, r, xb2);
    cl_closest cp;
    return cl_segment_within(xa, ua, ha, xb2, ub, hb, cut, &cp);
}

/* The live pairs as a matrix of counts (cells by index). */
static unsigned char *listed_matrix(const cl_nlist *nl, size_t n, int *bad_adjacency)
{
    unsigned char *m = calloc(n * n, 1);
    for (size_t p = 0; p < nl->npairs; p++) {
        if (nl->pair_i[p] & CL_NL_DEAD) continue;
        uint32_t i = nl->pair_i[p], j = nl->pair_j[p];
        m[i * n + j]++;
        m[j * n + i]++;
    }
    /* each live pair of cell i is in i's adjacency list exactly once */
    *bad_adjacency = 0;
    for (uint32_t i = 0; i < n; i++) {
        size_t live = 0, walked = 0;
        for (uint32_t j = 0; j < n; j++) live += m[i * n + j];
        for (uint32_t p = nl->head[i]; p != CL_NL_END;
             p = (nl->pair_i[p] & ~CL_NL_DEAD) == i ? nl->next_i[p] : nl->next_j[p])
            walked += !(nl->pair_i[p] & CL_NL_DEAD);
        if (walked != live) (*bad_adjacency)++;
    }
    return m;
}

typedef struct {
    long missing, duplicated, contacts_missing, far_tips, bad_adjacency, bad_chunks, unbalanced,
        checks;
} audit;

/* The live counts per chunk are right, and 2 or 3 threads' shares of the
 * slots are contiguous and hold equal numbers of live pairs (to one). */
static void check_shares(const cl_nlist *nl, audit *a)
{
    size_t chunks = (nl->npairs + CL_NL_CHUNK - 1) / CL_NL_CHUNK;
    for (size_t k = 0; k < chunks; k++) {
        uint32_t live = 0;
        for (size_t p = k * CL_NL_CHUNK; p < (k + 1) * CL_NL_CHUNK && p < nl->npairs; p++)
            live += !(nl->pair_i[p] & CL_NL_DEAD);
        a->bad_chunks += live != nl->chunk_live[k];
    }
    const double total = (double)(nl->npairs - nl->ndead);
    for (int nt = 2; nt <= 3; nt++)
        for (int t = 0; t < nt; t++) {
            size_t lo = cl_nlist_share_start(nl, t, nt), hi = cl_nlist_share_start(nl, t + 1, nt);
            size_t live = 0;
            for (size_t p = lo; p < hi; p++) live += !(nl->pair_i[p] & CL_NL_DEAD);
            if (lo > hi || (t == 0 && lo != 0) || (t == nt - 1 && hi != nl->npairs) ||
                fabs((double)live - total / nt) > 1.0)
                a->unbalanced++;
        }
}

static void check_list(const cl_sim *s, audit *a)
{
    const cl_nlist *nl = &s->nl;
    const cl_cells *c = &s->c;
    const size_t n = c->n;
    int bad = 0;
    unsigned char *m = listed_matrix(nl, n, &bad);
    a->bad_adjacency += bad;
    const double cut = nl->d0 + nl->skin;
    for (size_t i = 0; i < n; i++) {
        const double *tp = nl->tip0 + 6 * i, *x = c->x + 3 * i, *u = c->u + 3 * i;
        double h = 0.5 * c->l[i], d1[3], d2[3];
        for (int d = 0; d < 3; d++) {
            d1[d] = x[d] + h * u[d] - tp[d];
            d2[d] = x[d] - h * u[d] - tp[3 + d];
        }
        if (cl_norm(d1) > 0.5 * nl->skin * (1 + 1e-12) ||
            cl_norm(d2) > 0.5 * nl->skin * (1 + 1e-12))
            a->far_tips++;
        for (size_t j = i + 1; j < n; j++) {
            unsigned k = m[i * n + j];
            if (k > 1) a->duplicated++;
            if (!k && within(nl, nl->xr + 3 * i, nl->ur + 3 * i, nl->hr[i], nl->xr + 3 * j,
                             nl->ur + 3 * j, nl->hr[j], cut))
                a->missing++;
            if (!k && within(nl, x, u, h, c->x + 3 * j, c->u + 3 * j, 0.5 * c->l[j], nl->d0))
                a->contacts_missing++;
        }
    }
    check_shares(nl, a);
    a->checks++;
    free(m);
}

/* Grows a colony step by step, auditing the list every `every` steps. */
static void audit_run(const char *yaml, long steps, long every, const char *what,
                      unsigned long long *together)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) {
        CHECK(0, "%s: scene", what);
        return;
    }
    audit a = {0};
    cl_error err;
    int ok = 1;
    for (long k = 0; k < steps && ok; k++) {
        ok = cl_sim_step(&s, &err) == 0;
        if (ok && k % every == 0) check_list(&s, &a);
    }
    CHECK(ok, "%s: ran %ld steps", what, steps);
    CHECK(a.missing == 0, "%s: %ld pairs within reach of their references missing (%ld audits)",
          what, a.missing, a.checks);
    CHECK(a.contacts_missing == 0, "%s: %ld contacts missing from the list", what,
          a.contacts_missing);
    CHECK(a.duplicated == 0, "%s: %ld pairs listed twice", what, a.duplicated);
    CHECK(a.far_tips == 0, "%s: %ld tips further than skin/2 from their reference", what,
          a.far_tips);
    CHECK(a.bad_adjacency == 0, "%s: %ld adjacency lists out of step with the pairs", what,
          a.bad_adjacency);
    CHECK(a.bad_chunks == 0 && a.unbalanced == 0,
          "%s: live counts per chunk (%ld wrong) and threads' shares (%ld unbalanced)", what,
          a.bad_chunks, a.unbalanced);
    CHECK(s.nl.refreshes > 100,
          "%s: cells refreshed one by one (%llu refreshes, %llu builds, %zu cells)", what,
          (unsigned long long)s.nl.refreshes, (unsigned long long)s.nl.builds, s.c.n);
    printf("%s: %zu cells, %ld steps, %llu refreshes, %llu builds, %llu squeezes, %llu division "
           "patches, %ld audits\n",
           what, s.c.n, steps, (unsigned long long)s.nl.refreshes, (unsigned long long)s.nl.builds,
           (unsigned long long)s.nl.compactions, (unsigned long long)s.nl.patches, a.checks);
    if (together) *together = (unsigned long long)s.nl.together;
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

/* Runs a scene with the list kept locally or rebuilt whole; the digest. */
static int run_digest(const char *yaml, int local, long steps, char hex[65],
                      unsigned long long *builds)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) return -1;
    s.nl.local = local;
    int rc = run_steps(&s, steps);
    sim_digest_hex(&s, hex);
    *builds = (unsigned long long)s.nl.builds;
    cl_sim_free(&s);
    cl_scene_free(&sc);
    return rc;
}

static void same_digests(const char *base, const char *what, long steps)
{
    char yaml[2048], ref[65], hex[65];
    unsigned long long b_local, b_whole, b;
    snprintf(yaml, sizeof yaml, "%sneighbours: {skin: 0.5 um}\n", base);
    CHECK(run_digest(yaml, 1, steps, ref, &b_local) == 0, "%s: local run", what);
    CHECK(run_digest(yaml, 0, steps, hex, &b_whole) == 0, "%s: whole-rebuild run", what);
    CHECK(strcmp(ref, hex) == 0, "%s: same digest refreshed locally and rebuilt whole", what);
    CHECK(b_local < b_whole, "%s: fewer builds when refreshed locally (%llu vs %llu)", what,
          b_local, b_whole);
    const char *skins[] = {"0.2 um", "1.5 um"};
    for (int k = 0; k < 2; k++) {
        snprintf(yaml, sizeof yaml, "%sneighbours: {skin: %s}\n", base, skins[k]);
        CHECK(run_digest(yaml, 1, steps, hex, &b) == 0 && strcmp(ref, hex) == 0,
              "%s: same digest with skin %s", what, skins[k]);
    }
}

/* Ten rounds in which 5% of 2,000 cells jump by 0.3 um (more than half the
 * skin): on two threads the movers are refreshed together, and the list
 * then holds exactly the pairs that one thread refreshing them in turn
 * lists, keeping the invariant, also after its dead pairs are squeezed out. */
static void together_on_threads(void)
{
    const char *yaml =
        "seed: 8\nsurface: {kind: plane}\n"
        "effects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
        "neighbours: {skin: 0.5 um}\n"
        "initial: {kind: random, count: 2000, radius: 72 um, length: 2.5 um}\nstop: {steps: 1}\n";
    cl_scene sc1, sc2;
    cl_sim one, two;
    if (make_sim(&one, &sc1, yaml) != 0 || make_sim(&two, &sc2, yaml) != 0 ||
        run_steps(&one, 1) != 0 || run_steps(&two, 1) != 0) {
        CHECK(0, "together: scenes");
        return;
    }
    size_t min_cells = cl_threads_min_cells;
    cl_threads_min_cells = 1;
    audit a = {0};
    long differ = 0;
    int ok = 1;
    for (int round = 0; round < 10 && ok; round++) {
        for (size_t i = (size_t)round; i < one.c.n; i += 20) {
            one.c.x[3 * i] += 0.3;
            two.c.x[3 * i] += 0.3;
        }
        cl_threads_use(1);
        ok = cl_nlist_update(&one.nl, &one.c) == 0;
        cl_threads_use(2);
        ok = ok && cl_nlist_update(&two.nl, &two.c) == 0;
        check_list(&two, &a);
        int bad;
        size_t n = one.c.n;
        unsigned char *m1 = listed_matrix(&one.nl, n, &bad), *m2 = listed_matrix(&two.nl, n, &bad);
        for (size_t k = 0; k < n * n; k++) differ += m1[k] != m2[k];
        free(m1);
        free(m2);
    }
    cl_threads_use(1);
    cl_threads_min_cells = min_cells;
    CHECK(ok, "together: updates ran");
    CHECK(two.nl.together >= 10 && one.nl.together == 0,
          "together: movers refreshed together on two threads only (%llu, %llu rounds)",
          (unsigned long long)two.nl.together, (unsigned long long)one.nl.together);
    CHECK(two.nl.builds == one.nl.builds, "together: no whole builds instead (%llu vs %llu)",
          (unsigned long long)two.nl.builds, (unsigned long long)one.nl.builds);
    CHECK(two.nl.compactions > 0 && two.nl.compactions == one.nl.compactions,
          "together: dead pairs squeezed out, audited after (%llu and %llu times)",
          (unsigned long long)two.nl.compactions, (unsigned long long)one.nl.compactions);
    CHECK(differ == 0, "together: %ld entries differ from the list refreshed in turn", differ);
    CHECK(a.missing == 0 && a.duplicated == 0 && a.far_tips == 0 && a.bad_adjacency == 0 &&
              a.bad_chunks == 0 && a.unbalanced == 0,
          "together: invariant (%ld missing, %ld duplicated, %ld far tips, %ld bad adjacency, "
          "%ld bad chunks, %ld unbalanced shares)",
          a.missing, a.duplicated, a.far_tips, a.bad_adjacency, a.bad_chunks, a.unbalanced);
    cl_sim_free(&one);
    cl_sim_free(&two);
    cl_scene_free(&sc1);
    cl_scene_free(&sc2);
}

/* Cells whose tips moved just past, exactly at and just short of half the
 * skin, by both tips or by one, in every lane of the movers' scan and in its
 * tail (403 cells): the
 * update takes a new reference for exactly the cells that tip_moved's
 * formula, written out here, says moved further than skin/2, and for no
 * other, on one thread and on two. */
static void movers_at_half_skin(void)
{
    const char *yaml =
        "seed: 12\nsurface: {kind: plane}\neffects: {contact: {}}\nneighbours: {skin: 0.5 um}\n"
        "initial: {kind: random, count: 403, radius: 56 um, length: 2.5 um}\nstop: {steps: 1}\n";
    size_t min_cells = cl_threads_min_cells;
    cl_threads_min_cells = 1;
    for (int threads = 1; threads <= 2; threads++) {
        cl_scene sc;
        cl_sim s;
        if (make_sim(&s, &sc, yaml) != 0) {
            CHECK(0, "movers: scene");
            break;
        }
        const size_t n = s.c.n;
        const double shift[3] = {0.25 + 1e-9, 0.25, 0.25 - 1e-9}, lim2 = 0.25 * 0.5 * 0.5;
        unsigned char *moved = calloc(n, 1);
        double *tip0 = malloc(6 * n * sizeof *tip0);
        long expected = 0, wrong = 0;
        for (size_t i = 0; i < n; i++) {
            /* of every 51 cells, 0, 1, 2: both tips along x; 17, 18, 19:
             * only the plus tip, 34, 35, 36: only the minus tip, the cell
             * shortened by the shift (so that no reference outgrows the
             * bins); the last three alternate */
            const size_t r = i % 51, tail = i + 3 >= n, k = tail ? n - 1 - i : r % 17;
            if (k < 3 && r < 3 && !tail) {
                s.c.x[3 * i] += shift[k];
            } else if (k < 3) {
                const double side = (tail ? (n - i) % 2 : r < 34) ? -0.5 : 0.5;
                for (int e = 0; e < 3; e++) s.c.x[3 * i + e] += side * shift[k] * s.c.u[3 * i + e];
                s.c.l[i] -= shift[k];
            }
            const double *x = s.c.x + 3 * i, *u = s.c.u + 3 * i, *tp = s.nl.tip0 + 6 * i;
            double h = 0.5 * s.c.l[i], a = 0.0, b = 0.0;
            for (int d = 0; d < 3; d++) {
                double ad = x[d] + h * u[d] - tp[d], bd = x[d] - h * u[d] - tp[3 + d];
                a += ad * ad;
                b += bd * bd;
            }
            moved[i] = a > lim2 || b > lim2;
            expected += moved[i];
        }
        memcpy(tip0, s.nl.tip0, 6 * n * sizeof *tip0);
        unsigned long long builds = s.nl.builds;
        cl_threads_use(threads);
        CHECK(cl_nlist_update(&s.nl, &s.c) == 0, "movers: update on %d threads", threads);
        cl_threads_use(1);
        for (size_t i = 0; i < n; i++)
            wrong += moved[i] != (memcmp(tip0 + 6 * i, s.nl.tip0 + 6 * i, 6 * sizeof *tip0) != 0);
        CHECK(s.nl.builds == builds, "movers: refreshed, not rebuilt, on %d threads", threads);
        CHECK(expected >= 17 && wrong == 0,
              "movers: %ld of %ld cells that moved past half the skin (or not) wrongly refreshed "
              "on %d threads",
              wrong, expected, threads);
        free(moved);
        free(tip0);
        cl_sim_free(&s);
        cl_scene_free(&sc);
    }
    cl_threads_min_cells = min_cells;
}

/* 1,200 cells squeezed to overlap (their random placement scaled by 0.6)
 * fly apart, refreshing far more often than the contacts are summed: the
 * skin widens, and narrows back once they settle. The list keeps its
 * invariant through both, and the digest is that of a run that keeps the
 * scene's skin, and of one rebuilt whole. */
static int squeezed(cl_sim *s, cl_scene *sc, int levels, int local)
{
    const char *yaml = "seed: 10\nsurface: {kind: plane}\n"
                       "effects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
                       "neighbours: {skin: 0.5 um}\n"
                       "initial: {kind: random, count: 1200, radius: 60 um, length: 2.5 um}\n"
                       "stop: {steps: 1}\n";
    if (make_sim(s, sc, yaml) != 0) return -1;
    for (size_t i = 0; i < s->c.n; i++) {
        s->c.x[3 * i] *= 0.6;
        s->c.x[3 * i + 1] *= 0.6;
    }
    s->nl.skin_levels = levels;
    s->nl.local = local;
    return cl_nlist_build(&s->nl, &s->c);
}

static void skin_follows_upkeep(long steps)
{
    cl_scene sc;
    cl_sim s;
    if (squeezed(&s, &sc, 6, 1) != 0) {
        CHECK(0, "skin: scene");
        return;
    }
    audit a = {0};
    cl_error err;
    int ok = 1, top = 0;
    for (long k = 0; k < steps && ok; k++) {
        ok = cl_sim_step(&s, &err) == 0;
        if (s.nl.skin_level > top) top = s.nl.skin_level;
        if (ok && k % 97 == 0) check_list(&s, &a);
    }
    CHECK(ok, "skin: ran %ld steps", steps);
    printf("skin: %zu cells, %ld steps, widest level %d, widened %llu, narrowed %llu, final %g um, "
           "%llu refreshes, %llu builds\n",
           s.c.n, steps, top, (unsigned long long)s.nl.widened, (unsigned long long)s.nl.narrowed,
           s.nl.skin, (unsigned long long)s.nl.refreshes, (unsigned long long)s.nl.builds);
    CHECK(s.nl.widened >= 1, "skin: widened while the cells fly apart");
    CHECK(s.nl.narrowed >= s.nl.widened && s.nl.skin == s.nl.skin_min,
          "skin: back to the scene's once they settle (%g um)", s.nl.skin);
    CHECK(a.missing == 0 && a.duplicated == 0 && a.far_tips == 0 && a.bad_adjacency == 0 &&
              a.contacts_missing == 0 && a.bad_chunks == 0 && a.unbalanced == 0,
          "skin: invariant (%ld missing, %ld duplicated, %ld far tips, %ld bad adjacency, %ld "
          "contacts missing, %ld bad chunks, %ld unbalanced shares, %ld audits)",
          a.missing, a.duplicated, a.far_tips, a.bad_adjacency, a.contacts_missing, a.bad_chunks,
          a.unbalanced, a.checks);
    char ref[65], hex[65];
    sim_digest_hex(&s, ref);
    cl_sim_free(&s);
    cl_scene_free(&sc);
    for (int local = 1; local >= 0; local--) {
        if (squeezed(&s, &sc, 0, local) != 0 || run_steps(&s, steps) != 0) {
            CHECK(0, "skin: fixed-skin run");
            return;
        }
        sim_digest_hex(&s, hex);
        CHECK(strcmp(ref, hex) == 0 && s.nl.widened == 0 && s.nl.skin == s.nl.skin_min,
              "skin: same digest with the scene's skin kept (%s)", local ? "local" : "whole");
        cl_sim_free(&s);
        cl_scene_free(&sc);
    }
}

/* A skin level set from outside (a resumed run's, or a damaged
 * checkpoint's) stays within the list's levels, and sets the skin as the
 * list's own choice would. */
static void skin_level_clamped(void)
{
    cl_nlist nl;
    cl_nlist_init(&nl, 1.0, 0.5, 0, 0, 0.0);
    cl_nlist_set_skin_level(&nl, 2);
    CHECK(nl.skin_level == 2 && fabs(nl.skin - 0.5 * 1.25 * 1.25) < 1e-15,
          "skin level 2: %d, %g um", nl.skin_level, nl.skin);
    cl_nlist_set_skin_level(&nl, 1 << 30);
    CHECK(nl.skin_level == nl.skin_levels && nl.skin > 0.5 && nl.skin < 0.5 * 4.0,
          "skin level past the widest: %d of %d, %g um", nl.skin_level, nl.skin_levels, nl.skin);
    cl_nlist_set_skin_level(&nl, -5);
    CHECK(nl.skin_level == 0 && nl.skin == nl.skin_min, "skin level below the scene's: %d, %g um",
          nl.skin_level, nl.skin);
    cl_nlist_free(&nl);
}

/* The lower of pair p's two cells. */
static uint32_t lower_cell(const cl_nlist *nl, size_t p)
{
    uint32_t i = nl->pair_i[p] & ~CL_NL_DEAD, j = nl->pair_j[p] & ~CL_NL_DEAD;
    return i < j ? i : j;
}

/* 20,000 cells, the same 1,000 of them refreshed in three rounds: their new
 * pairs go to the end of the slots and die there at the next round, so
 * halving the slots would give one thread far more live pairs than the
 * other; the shares by live count stay equal. Then seven rounds more: the
 * dead pairs pass a quarter of the slots and are squeezed out, the live
 * ones sorted by their lower cell, and the shares still hold equal live
 * counts. */
static void shares_with_bunched_drops(void)
{
    const char *yaml = "seed: 11\nsurface: {kind: plane}\n"
                       "effects: {growth: {}, division: {}, contact: {}, noise: {}}\n"
                       "neighbours: {skin: 1.5 um}\n"
                       "initial: {kind: random, count: 20000, radius: 229 um, length: 2.5 um}\n"
                       "stop: {steps: 1}\n";
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) {
        CHECK(0, "shares: scene");
        return;
    }
    int ok = 1;
    uint64_t builds = s.nl.builds;
    const cl_nlist *nl = &s.nl;
    long unsorted = 0, squeezed = 0;
    for (int round = 0; round < 10 && ok; round++) {
        for (size_t i = 0; i < s.c.n; i += 20) s.c.x[3 * i] += round % 2 ? -0.8 : 0.8;
        uint64_t before = nl->compactions;
        ok = cl_nlist_update(&s.nl, &s.c) == 0;
        if (nl->compactions != before) {
            /* just squeezed: in the order of the pairs' lower cells, as a build lists them */
            squeezed++;
            for (size_t p = 1; p < nl->npairs; p++)
                unsorted += lower_cell(nl, p) < lower_cell(nl, p - 1);
        }
        if (round != 2) continue;
        size_t half = nl->npairs / 2, first = 0, live = nl->npairs - nl->ndead;
        for (size_t p = 0; p < half; p++) first += !(nl->pair_i[p] & CL_NL_DEAD);
        audit a = {0};
        check_shares(nl, &a);
        CHECK(ok && nl->compactions == 0 && nl->refreshes >= 3000,
              "shares: three rounds refreshed (%llu)", (unsigned long long)nl->refreshes);
        CHECK((double)first - 0.5 * (double)live > 4096,
              "shares: the slots' first half holds most live pairs (%zu of %zu)", first, live);
        CHECK(a.bad_chunks == 0 && a.unbalanced == 0,
              "shares: live counts per chunk (%ld wrong), shares by live count (%ld unbalanced)",
              a.bad_chunks, a.unbalanced);
    }
    audit a = {0};
    check_shares(nl, &a);
    CHECK(ok && nl->builds == builds && nl->compactions > 0 && 4 * nl->ndead <= nl->npairs,
          "shares: dead pairs squeezed out without a build (%llu times, %zu of %zu slots dead)",
          (unsigned long long)nl->compactions, nl->ndead, nl->npairs);
    CHECK(a.bad_chunks == 0 && a.unbalanced == 0,
          "shares: after squeezing, live counts per chunk (%ld wrong), shares (%ld unbalanced)",
          a.bad_chunks, a.unbalanced);
    CHECK(squeezed > 0 && unsorted == 0,
          "shares: each squeeze leaves the pairs in their lower cells' order (%ld out of order "
          "after %ld squeezes)",
          unsorted, squeezed);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

int main(void)
{
    const char *flat =
        "seed: 5\nsurface: {kind: plane}\n"
        "effects: {growth: {rate: 20 um/h}, division: {length: 4 um}, contact: {}, noise: {}}\n"
        "integrator: {dt: 0.072 s}\ninitial: {kind: random, count: 40, radius: 8 um}\nstop: "
        "{steps: 1}\n";
    const char *channel = "seed: 6\nsurface: {kind: plane}\n"
                          "effects: {growth: {rate: 20 um/h}, division: {length: 4 um}, contact: "
                          "{}, noise: {}, channel: {width: 12 um, outlet: 30 um}}\n"
                          "integrator: {dt: 0.072 s}\ninitial: {kind: random, count: 20, radius: 5 "
                          "um}\nstop: {steps: 1}\n";
    const char *sphere =
        "seed: 7\nsurface: {kind: sphere, radius: 8 um}\n"
        "effects: {growth: {rate: 20 um/h}, division: {length: 4 um}, contact: {}, noise: {}}\n"
        "integrator: {dt: 0.072 s}\ninitial: {kind: random, count: 25, radius: 6 um}\nstop: "
        "{steps: 1}\n";
    audit_run(flat, 20000, 20, "flat", NULL);
    audit_run(channel, 20000, 20, "channel", NULL);
    audit_run(sphere, 15000, 20, "sphere", NULL);
    same_digests(flat, "flat", 20000);
    same_digests(channel, "channel", 20000);
    same_digests(sphere, "sphere", 15000);
    together_on_threads();
    movers_at_half_skin();
    skin_follows_upkeep(3000);
    skin_level_clamped();
    shares_with_bunched_drops();
    return T_DONE();
}
