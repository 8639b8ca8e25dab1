/* scene_json.c: the canonical JSON of a decoded scene, the text a job's key
 * is the SHA-256 of. Keys in the table's order, defaults filled in, keys an
 * initial kind or integrator does not read and unset optional keys left out,
 * quantities as "value unit" in internal units with the shortest decimal
 * that reads back as the same double. Its bytes must not change. */
#include "scene_yaml.h"
#include "scene_private.h"
#include "../core/integrator.h"
#include "units.h"
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_json_str(cl_strbuf *b, const char *s)
{
    cl_strbuf_add(b, "\"");
    for (; *s; s++) {
        if (*s == '"' || *s == '\\') cl_strbuf_addf(b, "\\%c", *s);
        else if ((unsigned char)*s < 0x20) cl_strbuf_addf(b, "\\u%04x", *s);
        else cl_strbuf_addf(b, "%c", *s);
    }
    cl_strbuf_add(b, "\"");
}

void cl_choice_name(const char *choices, int idx, char *out, size_t size)
{
    const char *p = choices;
    for (int i = 0; i < idx && p; i++) {
        p = strchr(p, '|');
        if (p) p++;
    }
    if (!p) {
        snprintf(out, size, "?");
        return;
    }
    const char *e = strchr(p, '|');
    snprintf(out, size, "%.*s", (int)(e ? e - p : (long)strlen(p)), p);
}

static void json_value(cl_strbuf *b, const cl_key *k, const char *base, const cl_scene *sc);

/* The shortest decimal that reads back as the same double. */
static void shortest(char *out, size_t size, double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(out, size, "%.*g", prec, v);
        if (strtod(out, NULL) == v) return;
    }
}

static const cl_key *initial_keys_table(void) { return cl_scene_key_at("initial")->sub; }
static const cl_key *integrator_keys_table(void) { return cl_scene_key_at("integrator")->sub; }

/* A key with no default holding 0 was not given (0 is out of range for
 * all of them, or means "never"). */
static int unset_optional(const cl_key *k, const char *base)
{
    if (k->dflt || k->required) return 0;
    const void *f = base + k->off;
    if (k->type == CL_K_NUMBER || k->type == CL_K_QTY) return *(const double *)f == 0.0;
    if (k->type == CL_K_INT) return k->size == 4 ? *(const int *)f == 0 : *(const long *)f == 0;
    if (k->type == CL_K_VEC) {
        const double *v = f;
        return v[0] == 0 && v[1] == 0 && v[2] == 0;
    }
    return 0;
}

static void json_map(cl_strbuf *b, const cl_key *table, const char *base, const cl_scene *sc)
{
    cl_strbuf_add(b, "{");
    int first = 1;
    for (const cl_key *k = table; k->name; k++) {
        if (k->type == CL_K_MAP && k->off >= 0 && !*(const int *)(base + k->off)) continue;
        if (table == initial_keys_table() && !cl_scene_initial_uses(sc->initial.kind, k->name)) continue;
        if (table == integrator_keys_table() && !cl_integrator_reads(sc->integrator.method, k->name))
            continue;
        if (k->type != CL_K_MAP && k->type != CL_K_CELLS && unset_optional(k, base)) continue;
        if (!first) cl_strbuf_add(b, ",");
        first = 0;
        cl_json_str(b, k->name);
        cl_strbuf_add(b, ":");
        json_value(b, k, base, sc);
    }
    cl_strbuf_add(b, "}");
}

static void json_value(cl_strbuf *b, const cl_key *k, const char *base, const cl_scene *sc)
{
    const void *f = base + k->off;
    char tmp[64];
    switch (k->type) {
        case CL_K_NUMBER:
            shortest(tmp, sizeof tmp, *(const double *)f);
            cl_strbuf_add(b, tmp);
            break;
        case CL_K_INT:
            if (k->size == 4) cl_strbuf_addf(b, "%d", *(const int *)f);
            else if (strcmp(k->name, "seed") == 0)
                cl_strbuf_addf(b, "%llu", (unsigned long long)*(const uint64_t *)f);
            else cl_strbuf_addf(b, "%ld", *(const long *)f);
            break;
        case CL_K_QTY: {
            char num[40];
            shortest(num, sizeof num, *(const double *)f);
            snprintf(tmp, sizeof tmp, "%s %s", num, cl_dim_unit(k->dim));
            cl_json_str(b, tmp);
            break;
        }
        case CL_K_ENUM:
            cl_choice_name(k->choices, *(const int *)f, tmp, sizeof tmp);
            cl_json_str(b, tmp);
            break;
        case CL_K_BOOL: cl_strbuf_add(b, *(const int *)f ? "true" : "false"); break;
        case CL_K_STRING: cl_json_str(b, (const char *)f); break;
        case CL_K_VEC: {
            const double *v = f;
            cl_strbuf_add(b, "[");
            for (int i = 0; i < 3; i++) {
                char num[40];
                shortest(num, sizeof num, v[i]);
                snprintf(tmp, sizeof tmp, "%s %s", num, cl_dim_unit(k->dim));
                if (i) cl_strbuf_add(b, ",");
                cl_json_str(b, tmp);
            }
            cl_strbuf_add(b, "]");
            break;
        }
        case CL_K_CELLS:
            cl_strbuf_add(b, "[");
            for (int i = 0; i < sc->initial.ncells; i++) {
                if (i) cl_strbuf_add(b, ",");
                json_map(b, cl_scene_cell_keys, (const char *)&sc->initial.cells[i], sc);
            }
            cl_strbuf_add(b, "]");
            break;
        case CL_K_MAP: json_map(b, k->sub, base, sc); break;
        case CL_K_NUMLIST: {
            const double *v = f;
            int cnt = *(const int *)(base + k->size);
            cl_strbuf_add(b, "[");
            for (int i = 0; i < cnt; i++) {
                char num[40];
                shortest(num, sizeof num, v[i]);
                cl_strbuf_addf(b, "%s%s", i ? "," : "", num);
            }
            cl_strbuf_add(b, "]");
            break;
        }
        case CL_K_ENUMSET: {
            unsigned mask = *(const unsigned *)f;
            cl_strbuf_add(b, "[");
            for (int i = 0, first = 1; i < 32; i++) {
                if (!(mask & (1u << i))) continue;
                cl_choice_name(k->choices, i, tmp, sizeof tmp);
                if (!first) cl_strbuf_add(b, ",");
                first = 0;
                cl_json_str(b, tmp);
            }
            cl_strbuf_add(b, "]");
            break;
        }
    }
}

char *cl_scene_path_json(const cl_scene *sc, const char *path)
{
    const cl_key *k = cl_scene_key_at(path);
    if (!k) return NULL;
    cl_strbuf b = {0};
    json_value(&b, k, (const char *)sc, sc);
    return cl_strbuf_take(&b);
}

char *cl_scene_to_json(const cl_scene *sc)
{
    cl_strbuf b = {0};
    json_map(&b, cl_scene_key_table(), (const char *)sc, sc);
    return cl_strbuf_take(&b);
}
