/* units.h: quantities with units in scene files ("14 um", "0.072 s",
 * "4 MPa", "3 um/h", "200 Pa*h", "1000 pN", "90 deg").
 * Values are converted to the internal units: um, h, Pa, Pa*um^2 (= pN), rad.
 * A unit expression is a product of units joined by '*', '/' or spaces,
 * each with an optional integer power ('um^2'). */
#ifndef CL_UNITS_H
#define CL_UNITS_H
#include <stddef.h>

#include "../core/scene_key.h" /* cl_dim */

/* Returns 0 and the value in internal units, or -1 with a reason in why. */
int cl_parse_quantity(const char *text, cl_dim want, double *out, char *why, size_t whylen);
const char *cl_dim_name(cl_dim d); /* "a length" */
const char *cl_dim_example(cl_dim d); /* "14 um" */
const char *cl_dim_unit(cl_dim d); /* internal unit, "um" */
#endif
