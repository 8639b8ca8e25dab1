/* helpers.h: building simulations from inline YAML in tests. */
#ifndef HELPERS_H
#define HELPERS_H
#include "core/sha256.h"
#include "core/stages.h"
#include "core/vec3.h"
#include "effects/effects.h"
#include "input/scene_yaml.h"
#include "t.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline int load_scene(cl_scene *sc, const char *yaml)
{
    cl_ydoc doc;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_ydoc_load_string(&doc, yaml, "test.yaml", &err);
    if (!rc) {
        rc = cl_scene_decode(sc, &doc, &err);
        cl_ydoc_free(&doc);
    }
    if (rc) {
        char buf[1200];
        cl_error_format(&err, buf, sizeof buf);
        fprintf(stderr, "scene error: %s\n", buf);
    }
    return rc;
}

static inline int make_sim(cl_sim *s, cl_scene *sc, const char *yaml)
{
    if (load_scene(sc, yaml)) return -1;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_scene_compile(s, sc, &err);
    if (rc) fprintf(stderr, "compile error: %s\n", err.msg);
    return rc;
}

static inline int run_steps(cl_sim *s, long n)
{
    cl_error err;
    for (long k = 0; k < n; k++)
        if (cl_sim_step(s, &err)) {
            fprintf(stderr, "step error: %s\n", err.msg);
            return -1;
        }
    return 0;
}

/* The final-state digest of a simulation, as hex. */
/* Runs the FORCE stage only, into c->f and c->t (zeroed first). */
static inline void run_force_stage(cl_sim *s)
{
    memset(s->c.f, 0, 3 * s->c.n * sizeof *s->c.f);
    memset(s->c.t, 0, 3 * s->c.n * sizeof *s->c.t);
    cl_stages_run(s, CL_STAGE_FORCE);
}

static inline void sim_digest_hex(const cl_sim *s, char hex[65])
{
    unsigned char d[32] = {0};
    if (cl_sim_digest(s, d)) fprintf(stderr, "out of memory for the state digest\n");
    cl_sha256_hex(d, hex);
}

static unsigned t_rand_state = 2463534242u;
static inline double urand(void)
{
    t_rand_state ^= t_rand_state << 13;
    t_rand_state ^= t_rand_state >> 17;
    t_rand_state ^= t_rand_state << 5;
    return t_rand_state / 4294967296.0;
}
#endif
