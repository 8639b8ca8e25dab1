/* scene_jsonschema.c: the JSON Schema (draft 2020-12) of scene files, as
 * `colony schema scene` prints it, written from the same key table the
 * decoder reads (scene_schema.c and the effects' tables): each key's
 * description, type, range or names, and default. */
#include "scene_yaml.h"
#include "scene_private.h"
#include "units.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

static void schema_props(cl_strbuf *b, const cl_key *table, int indent);

/* ["a", "b"] from "a|b" */
static void schema_names(cl_strbuf *b, const char *choices)
{
    char name[64];
    cl_strbuf_add(b, "[");
    for (int i = 0;; i++) {
        cl_choice_name(choices, i, name, sizeof name);
        if (!strcmp(name, "?")) break;
        if (i) cl_strbuf_add(b, ", ");
        cl_json_str(b, name);
    }
    cl_strbuf_add(b, "]");
}

/* Opens the key's object with its "description": the doc, and for a
 * quantity its unit and an example */
static void schema_description(cl_strbuf *b, const cl_key *k, int ind)
{
    cl_strbuf_addf(b, "{\n%*s\"description\": ", ind + 2, "");
    char doc[600];
    if (k->type == CL_K_QTY || k->type == CL_K_VEC)
        snprintf(doc, sizeof doc, "%s; %s with its unit, such as '%s'", k->doc, cl_dim_name(k->dim),
                 cl_dim_example(k->dim));
    else snprintf(doc, sizeof doc, "%s", k->doc);
    cl_json_str(b, doc);
}

/* The key's type and its limits, list lengths or names */
static void schema_type(cl_strbuf *b, const cl_key *k, int ind)
{
    switch (k->type) {
        case CL_K_NUMBER:
        case CL_K_INT:
            cl_strbuf_addf(b, ",\n%*s\"type\": \"%s\"", ind + 2, "",
                           k->type == CL_K_INT ? "integer" : "number");
            if (!isnan(k->lo))
                cl_strbuf_addf(b, ",\n%*s\"%s\": %.17g", ind + 2, "",
                               k->lo_open ? "exclusiveMinimum" : "minimum", k->lo);
            if (!isnan(k->hi))
                cl_strbuf_addf(b, ",\n%*s\"%s\": %.17g", ind + 2, "",
                               k->hi_open ? "exclusiveMaximum" : "maximum", k->hi);
            break;
        case CL_K_QTY:
            cl_strbuf_addf(b,
                           ",\n%*s\"type\": \"string\",\n%*s\"pattern\": "
                           "\"^\\\\s*[-+]?[0-9.]+([eE][-+]?[0-9]+)?\\\\s*\\\\S+\"",
                           ind + 2, "", ind + 2, "");
            break;
        case CL_K_ENUM:
            cl_strbuf_addf(b, ",\n%*s\"enum\": ", ind + 2, "");
            schema_names(b, k->choices);
            break;
        case CL_K_BOOL: cl_strbuf_addf(b, ",\n%*s\"type\": \"boolean\"", ind + 2, ""); break;
        case CL_K_STRING: cl_strbuf_addf(b, ",\n%*s\"type\": \"string\"", ind + 2, ""); break;
        case CL_K_VEC:
            cl_strbuf_addf(b,
                           ",\n%*s\"type\": \"array\",\n%*s\"minItems\": 2,\n%*s\"maxItems\": "
                           "3,\n%*s\"items\": {\"type\": \"string\"}",
                           ind + 2, "", ind + 2, "", ind + 2, "", ind + 2, "");
            break;
        case CL_K_CELLS:
            cl_strbuf_addf(b, ",\n%*s\"type\": \"array\",\n%*s\"minItems\": 1,\n%*s\"items\": ",
                           ind + 2, "", ind + 2, "", ind + 2, "");
            schema_props(b, cl_scene_cell_keys, ind + 2);
            break;
        case CL_K_NUMLIST:
            cl_strbuf_addf(b,
                           ",\n%*s\"type\": \"array\",\n%*s\"maxItems\": 16,\n%*s\"items\": "
                           "{\"type\": \"number\", \"exclusiveMinimum\": 0}",
                           ind + 2, "", ind + 2, "", ind + 2, "");
            break;
        case CL_K_ENUMSET:
            cl_strbuf_addf(b, ",\n%*s\"type\": \"array\",\n%*s\"items\": {\"enum\": ", ind + 2, "",
                           ind + 2, "");
            schema_names(b, k->choices);
            cl_strbuf_add(b, "}");
            break;
        case CL_K_MAP:
            cl_strbuf_add(b, ",\n");
            cl_strbuf_addf(b, "%*s\"anyOf\": [{\"type\": \"null\"}, ", ind + 2, "");
            schema_props(b, k->sub, ind + 2);
            cl_strbuf_add(b, "]");
            break;
    }
}

/* ["a", "b"] from a list default written "[a, b]" */
static void schema_default_names(cl_strbuf *b, const char *dflt)
{
    cl_strbuf_add(b, "[");
    char buf[256];
    snprintf(buf, sizeof buf, "%s", dflt + 1);
    buf[strcspn(buf, "]")] = 0;
    char *save = NULL;
    int first = 1;
    for (char *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
        if (!first) cl_strbuf_add(b, ", ");
        first = 0;
        cl_json_str(b, tok);
    }
    cl_strbuf_add(b, "]");
}

/* "default": numbers, booleans and number lists as written, names as strings */
static void schema_default(cl_strbuf *b, const cl_key *k, int ind)
{
    cl_strbuf_addf(b, ",\n%*s\"default\": ", ind + 2, "");
    if (k->type == CL_K_NUMBER || k->type == CL_K_INT || k->type == CL_K_BOOL)
        cl_strbuf_add(b, k->dflt);
    else if (k->type == CL_K_ENUMSET) schema_default_names(b, k->dflt);
    else if (k->type == CL_K_NUMLIST) cl_strbuf_add(b, k->dflt);
    else cl_json_str(b, k->dflt);
}

static void schema_key(cl_strbuf *b, const cl_key *k, int ind)
{
    schema_description(b, k, ind);
    schema_type(b, k, ind);
    if (k->dflt) schema_default(b, k, ind);
    cl_strbuf_addf(b, "\n%*s}", ind, "");
}

static void schema_props(cl_strbuf *b, const cl_key *table, int ind)
{
    cl_strbuf_addf(
        b, "{\n%*s\"type\": \"object\",\n%*s\"additionalProperties\": false,\n%*s\"properties\": {",
        ind + 2, "", ind + 2, "", ind + 2, "");
    int first = 1;
    for (const cl_key *k = table; k->name; k++) {
        cl_strbuf_addf(b, "%s\n%*s", first ? "" : ",", ind + 4, "");
        first = 0;
        cl_json_str(b, k->name);
        cl_strbuf_add(b, ": ");
        schema_key(b, k, ind + 4);
    }
    cl_strbuf_addf(b, "\n%*s}", ind + 2, "");
    int nreq = 0;
    for (const cl_key *k = table; k->name; k++) {
        if (!k->required) continue;
        cl_strbuf_addf(b, nreq++ ? ", " : ",\n%*s\"required\": [", ind + 2, "");
        cl_json_str(b, k->name);
    }
    if (nreq) cl_strbuf_add(b, "]");
    cl_strbuf_addf(b, "\n%*s}", ind, "");
}

char *cl_scene_json_schema(void)
{
    cl_strbuf b = {0};
    cl_strbuf_add(&b,
                  "{\n  \"$schema\": \"https://json-schema.org/draft/2020-12/schema\",\n  "
                  "\"title\": \"colony scene\",\n"
                  "  \"description\": \"A scene for `colony simulate`. Generated by `colony schema "
                  "scene` from src/input/scene_schema.c and the effects' files "
                  "(src/effects/effects.def).\",\n  \"allOf\": [");
    schema_props(&b, cl_scene_key_table(), 2);
    cl_strbuf_add(&b, "]\n}\n");
    return cl_strbuf_take(&b);
}
