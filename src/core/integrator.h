/* integrator.h: the move of one step, for overdamped rods
 *   dx/dt = F / (l zeta),  omega = 12 tau / (l^3 zeta),  du/dt = omega x u,
 *   dl/dt = g (growth is exact in every scheme: it is linear in t).
 *
 * Every integrator is one line of integrators.def and one file,
 * integrate_<name>.c, which says its scheme. cl_integrators[], the scene's
 * method names and the keys each method reads all come from that line.
 *
 * The step loop (sim.c) calls cl_integrate once per step, which calls the
 * scene's step function. A step function
 *   - evaluates the forces at the states it needs (stages.h:
 *     cl_sim_evaluate_forces, after cl_sim_refresh_neighbours when it moved
 *     the cells within the step), as often as its scheme needs;
 *   - moves x and u, leaving v and w at the velocities of the move and l
 *     where it found it (the GROW stage grows cells after the move);
 *   - sets s->dt to the step taken and s->dt_next to the next one, and
 *     advances s->draw once per attempt (random draws are keyed by it);
 *   - keeps its buffers in s->integrator_scratch (cl_integrator_scratch).
 * It calls the stages below it and nothing above it.
 *
 * Both explicit schemes are stable for dt * rate < 2 on a single contact
 * (the real-axis stability interval of Euler and of Heun). Each stage's
 * axis is renormalised, so |u| = 1 holds to rounding in every scheme. */
#ifndef CL_INTEGRATOR_H
#define CL_INTEGRATOR_H
#include "error.h"
#include <stddef.h>

typedef struct cl_sim cl_sim;

enum {
    CL_INTEGRATOR_VARIABLE_DT = 1u << 0, /* chooses dt as it goes (t_end; watch every step) */
    CL_INTEGRATOR_A_STABLE = 1u << 1, /* the explicit stability guard does not apply */
};

typedef struct {
    const char *name;
    int (*step)(cl_sim *s, cl_error *err);
    unsigned flags; /* CL_INTEGRATOR_* */
    const char *keys; /* integrator.* keys read besides method and dt, space separated */
    const char *help;
} cl_integrator_info;

/* One row per line of integrators.def, indexed by integrator.method. */
extern const cl_integrator_info cl_integrators[];

static inline int cl_integrator_variable(int method)
{
    return (cl_integrators[method].flags & CL_INTEGRATOR_VARIABLE_DT) != 0;
}
/* Whether the method reads the key integrator.<key> (method and dt: all). */
int cl_integrator_reads(int method, const char *key);
/* The names of the methods that read integrator.<key>, ", " between. */
void cl_integrator_readers(const char *key, char *out, size_t size);

/* The move of one step, by the scene's integrator. */
int cl_integrate(cl_sim *s, cl_error *err);

/* An integrator's buffers, which it allocates as it needs them and frees
 * through release; cl_sim holds one (s->integrator_scratch; integrator_kit.c). */
typedef struct {
    void *p;
    void (*release)(void *p);
} cl_integrator_scratch;
/* s's scratch, zeroed and of the given size on first use (NULL: out of memory). */
void *cl_integrator_scratch_get(cl_sim *s, size_t size, void (*release)(void *p));
void cl_integrator_scratch_free(cl_integrator_scratch *k);

/* ---- for the step functions (integrate_*.c); integrator_kit.c ---- */
#define CL_INTEGRATOR(ID, name, step, flags, keys, help) int step(cl_sim *s, cl_error *err);
#include "integrators.def"
#undef CL_INTEGRATOR
/* v = F/(l zeta), w = 12 tau/(l^3 zeta), from the forces just evaluated */
void cl_integrator_velocities(cl_sim *s);
/* v and w as above, then x += dt v, u += dt w x u (renormalised) */
void cl_integrator_euler_move(cl_sim *s, double dt);
/* The variable steps' dt: within [lo, hi], and not past s->t_end. */
double cl_integrator_bounded_dt(const cl_sim *s, double dt, double lo, double hi);
static inline double cl_clamp(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}
/* Heun (integrate_heun.c), for adaptive too: reserves the scratch
 * (-1: out of memory), takes one step of dt from the current state with its
 * forces evaluated and returns the embedded error estimate (um); restore
 * puts the cells back at the start of the step. */
int cl_heun_reserve(cl_sim *s);
double cl_heun_move(cl_sim *s, double dt);
void cl_heun_restore(cl_sim *s);
#endif
