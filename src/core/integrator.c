/* integrator.c: the table of integrators (integrators.def) and the
 * dispatch of a step to the scene's one. Each scheme is described in its
 * own file, integrate_<name>.c; what several share is in integrator_kit.c. */
#include "integrator.h"
#include "sim.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const cl_integrator_info cl_integrators[] = {
#define CL_INTEGRATOR(ID, name, step, flags, keys, help) \
    [CL_INTEGRATOR_##ID] = {name, step, flags, keys, help},
#include "integrators.def"
#undef CL_INTEGRATOR
};

int cl_integrate(cl_sim *s, cl_error *err)
{
    return cl_integrators[s->scene->integrator.method].step(s, err);
}

/* Whether the space-separated list holds the word. */
static int lists(const char *list, const char *word)
{
    size_t l = strlen(word);
    for (const char *p = strstr(list, word); p && l; p = strstr(p + 1, word))
        if ((p == list || p[-1] == ' ') && (p[l] == ' ' || p[l] == 0)) return 1;
    return 0;
}

int cl_integrator_reads(int method, const char *key)
{
    if (!strcmp(key, "method") || !strcmp(key, "dt")) return 1;
    return lists(cl_integrators[method].keys, key);
}

void cl_integrator_readers(const char *key, char *out, size_t size)
{
    size_t len = 0;
    if (size) out[0] = 0;
    for (int m = 0; m < CL_NINTEGRATORS; m++) {
        if (!cl_integrator_reads(m, key) || len >= size) continue;
        int k = snprintf(out + len, size - len, "%s%s", len ? ", " : "", cl_integrators[m].name);
        if (k > 0) len += (size_t)k;
    }
}
