/* units.c: quantities with units ("14 um", "3 um/h", "200 Pa*h"): parses a
 * number and a product of units, checks its dimension against the one the
 * key wants and converts it to the internal units (um, h, Pa, pN, rad);
 * a wrong or missing unit is refused with a reason and an example. */
#include "units.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { E_L, E_T, E_P, E_A, NEXP };

typedef struct {
    const char *name;
    double scale;
    signed char e[NEXP];
} unit_def;

/* scale converts one of the unit into internal units */
static const unit_def UNITS[] = {
    {"m", 1e6, {1, 0, 0, 0}},
    {"mm", 1e3, {1, 0, 0, 0}},
    {"um", 1.0, {1, 0, 0, 0}},
    {"\xc2\xb5m", 1.0, {1, 0, 0, 0}},
    {"micron", 1.0, {1, 0, 0, 0}},
    {"nm", 1e-3, {1, 0, 0, 0}},
    {"s", 1.0 / 3600.0, {0, 1, 0, 0}},
    {"min", 1.0 / 60.0, {0, 1, 0, 0}},
    {"h", 1.0, {0, 1, 0, 0}},
    {"hr", 1.0, {0, 1, 0, 0}},
    {"Pa", 1.0, {0, 0, 1, 0}},
    {"kPa", 1e3, {0, 0, 1, 0}},
    {"MPa", 1e6, {0, 0, 1, 0}},
    {"GPa", 1e9, {0, 0, 1, 0}},
    {"N", 1e12, {2, 0, 1, 0}},
    {"mN", 1e9, {2, 0, 1, 0}},
    {"uN", 1e6, {2, 0, 1, 0}},
    {"nN", 1e3, {2, 0, 1, 0}},
    {"pN", 1.0, {2, 0, 1, 0}},
    {"rad", 1.0, {0, 0, 0, 1}},
    {"deg", M_PI / 180.0, {0, 0, 0, 1}},
};

static const struct {
    signed char e[NEXP];
    const char *name, *example, *unit;
} DIMS[CL_DIM_COUNT] = {
    [CL_DIM_NONE] = {{0, 0, 0, 0}, "a plain number", "1.3", ""},
    [CL_DIM_LENGTH] = {{1, 0, 0, 0}, "a length", "14 um", "um"},
    [CL_DIM_TIME] = {{0, 1, 0, 0}, "a time", "0.072 s", "h"},
    [CL_DIM_SPEED] = {{1, -1, 0, 0}, "a growth speed", "3 um/h", "um/h"},
    [CL_DIM_PRESSURE] = {{0, 0, 1, 0}, "a pressure or modulus", "4 MPa", "Pa"},
    [CL_DIM_DRAG] = {{0, 1, 1, 0}, "a drag per length", "200 Pa*h", "Pa*h"},
    [CL_DIM_FORCE] = {{2, 0, 1, 0}, "a force", "1000 pN", "pN"},
    [CL_DIM_ANGLE] = {{0, 0, 0, 1}, "an angle", "90 deg", "rad"},
};

const char *cl_dim_name(cl_dim d) { return DIMS[d].name; }
const char *cl_dim_example(cl_dim d) { return DIMS[d].example; }
const char *cl_dim_unit(cl_dim d) { return DIMS[d].unit; }

int cl_parse_quantity(const char *text, cl_dim want, double *out, char *why, size_t whylen)
{
    char *end;
    while (isspace((unsigned char)*text)) text++;
    double v = strtod(text, &end);
    if (end == text) {
        snprintf(why, whylen, "expected %s, such as '%s'", DIMS[want].name, DIMS[want].example);
        return -1;
    }
    if (!isfinite(v)) {
        snprintf(why, whylen, "expected a finite number");
        return -1;
    }
    const char *p = end;
    while (isspace((unsigned char)*p)) p++;
    if (!*p) {
        if (want == CL_DIM_NONE) {
            *out = v;
            return 0;
        }
        snprintf(why, whylen, "missing unit: expected %s, such as '%s'", DIMS[want].name,
                 DIMS[want].example);
        return -1;
    }
    double scale = 1.0;
    int e[NEXP] = {0, 0, 0, 0};
    int sign = 1;
    while (*p) {
        char name[16];
        size_t k = 0;
        while (*p && !isspace((unsigned char)*p) && *p != '*' && *p != '/' && *p != '^' &&
               k + 1 < sizeof name)
            name[k++] = *p++;
        name[k] = 0;
        const unit_def *u = NULL;
        for (size_t q = 0; q < sizeof UNITS / sizeof *UNITS; q++)
            if (strcmp(UNITS[q].name, name) == 0) u = &UNITS[q];
        if (!u) {
            snprintf(why, whylen, "unknown unit '%s' (expected %s, such as '%s')", name,
                     DIMS[want].name, DIMS[want].example);
            return -1;
        }
        int power = 1;
        if (*p == '^') {
            p++;
            long pw = strtol(p, &end, 10);
            if (end == p || pw < -4 || pw > 4) {
                snprintf(why, whylen, "bad power after '%s^'", name);
                return -1;
            }
            power = (int)pw;
            p = end;
        }
        scale *= pow(u->scale, sign * power);
        for (int d = 0; d < NEXP; d++) e[d] += sign * power * u->e[d];
        while (isspace((unsigned char)*p)) p++;
        if (*p == '*') {
            sign = 1;
            p++;
        } else if (*p == '/') {
            sign = -1;
            p++;
        } else sign = 1;
        while (isspace((unsigned char)*p)) p++;
    }
    for (int d = 0; d < NEXP; d++)
        if (e[d] != DIMS[want].e[d]) {
            snprintf(why, whylen, "'%s' is not %s (expected a unit such as '%s')", text,
                     DIMS[want].name, DIMS[want].example);
            return -1;
        }
    /* the number was finite; its value in internal units must be too (1e300 GPa is not) */
    if (!isfinite(v * scale)) {
        snprintf(why, whylen, "'%s' is too large (beyond the range of a double in %s)", text,
                 DIMS[want].unit[0] ? DIMS[want].unit : "internal units");
        return -1;
    }
    *out = v * scale;
    return 0;
}
