/* The effects' registry (effects/effects.def) is the one source of their
 * scene keys: every effect's keys are the decoder's keys under
 * effects.<name>, the JSON Schema's, and nothing else is there; the stages
 * run in the registry's order; each effect's check refuses what it owns. */
#include "helpers.h"
#include "input/scene_schema.h"
#include <string.h>

static const cl_key *effects_map(void)
{
    const cl_key *k = cl_key_find(cl_scene_key_table(), "effects");
    return k ? k->sub : NULL;
}

static void keys_are_the_decoders(void)
{
    const cl_key *map = effects_map();
    CHECK(map != NULL, "the scene has an effects map");
    if (!map) return;
    int n = 0;
    for (const cl_effect_scene *const *e = cl_effect_scenes; *e; e++, n++) {
        const cl_key *k = &map[n];
        CHECK(k->name && !strcmp(k->name, (*e)->name), "effects map entry %d is %s (registry: %s)",
              n, k->name ? k->name : "(end)", (*e)->name);
        if (!k->name) return;
        CHECK(k->type == CL_K_MAP && k->sub == (*e)->keys && k->off == (*e)->on &&
                  !strcmp(k->doc, (*e)->doc),
              "effects.%s is the effect's own table, flag and help", (*e)->name);
        for (const cl_key *p = (*e)->keys; p->name; p++) {
            char path[128], hint[400];
            snprintf(path, sizeof path, "effects.%s.%s", (*e)->name, p->name);
            CHECK(cl_scene_check_path(path, hint, sizeof hint) == 0, "the decoder accepts %s (%s)",
                  path, hint);
            CHECK(p->doc && p->doc[0], "%s has help text", path);
        }
    }
    CHECK(map[n].name == NULL, "the effects map holds only the registry's effects (extra: %s)",
          map[n].name ? map[n].name : "");
    char hint[400];
    CHECK(cl_scene_check_path("effects.plane", hint, sizeof hint) != 0,
          "effects the scene implies take no keys");
}

/* "name": { ... "properties": { KEYS } } in the schema, found by text. */
static void keys_are_the_schemas(void)
{
    char *schema = cl_scene_json_schema();
    CHECK(schema != NULL, "schema generated");
    if (!schema) return;
    const char *eff = strstr(schema, "\"effects\": {");
    CHECK(eff != NULL, "schema has effects");
    for (const cl_effect_scene *const *e = cl_effect_scenes; *e && eff; e++) {
        char pat[128];
        snprintf(pat, sizeof pat, "\"%s\": {", (*e)->name);
        const char *at = strstr(eff, pat);
        CHECK(at != NULL, "schema has effects.%s", (*e)->name);
        if (!at) continue;
        for (const cl_key *p = (*e)->keys; p->name; p++) {
            snprintf(pat, sizeof pat, "\"%s\": {", p->name);
            CHECK(strstr(at, pat) != NULL, "schema has effects.%s.%s", (*e)->name, p->name);
        }
        char desc[700];
        snprintf(desc, sizeof desc, "\"description\": \"%s\"", (*e)->doc);
        CHECK(strstr(at, desc) != NULL, "schema describes effects.%s with its help", (*e)->name);
    }
    free(schema);
}

#define BASE "surface: {kind: plane}\ninitial: {kind: single}\nstop: {steps: 1}\n"

static void stages_run_in_registry_order(void)
{
    cl_scene sc;
    cl_sim s;
    const char *y = BASE "effects: {division: {}, growth: {}, wall: {radius: 20 um}, noise: {form: "
                         "white}, contact: {}}\n";
    CHECK(make_sim(&s, &sc, y) == 0, "scene with five effects compiles");
    const char *want[] = {"plane", "contact", "wall", "noise", "growth", "division"};
    CHECK(s.neffects == 6, "six effects (%d)", s.neffects);
    for (int i = 0; i < s.neffects && i < 6; i++)
        CHECK(!strcmp(s.effect[i]->name, want[i]), "effect %d is %s (want %s)", i,
              s.effect[i]->name, want[i]);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

static int refused_with(const char *yaml, const char *msg)
{
    cl_ydoc doc;
    cl_error err;
    cl_scene sc;
    cl_error_clear(&err);
    if (cl_ydoc_load_string(&doc, yaml, "t.yaml", &err)) return 0;
    int rc = cl_scene_decode(&sc, &doc, &err);
    cl_ydoc_free(&doc);
    if (!rc) {
        cl_scene_free(&sc);
        return 0;
    }
    char buf[1200];
    cl_error_format(&err, buf, sizeof buf);
    return strstr(buf, msg) != NULL;
}

static void effects_check_their_own(void)
{
    CHECK(refused_with(BASE "cells: {diameter: 2 um}\neffects: {division: {length: 2 um}}\n",
                       "t.yaml:5:22: division length 2 um must exceed the cell diameter 2 um"),
          "division refuses l_d <= d0 at its key");
    CHECK(refused_with(BASE "cells: {diameter: 7 um}\neffects: {division: {}}\n",
                       "t.yaml:5:11: division length 6 um must exceed"),
          "division refuses its default l_d <= d0 at effects.division");
    CHECK(refused_with(BASE
                       "effects: {wall: {radius: 20 um}, channel: {width: 30 um, outlet: 20 um}}\n",
                       "a circular wall cannot be combined with a channel"),
          "wall refuses a channel");
    CHECK(refused_with(BASE "effects: {channel: {width: 5 um, outlet: 20 um}}\n",
                       "channel width 5 um must exceed twice"),
          "channel refuses a width its cells span");
    cl_scene sc;
    CHECK(load_scene(&sc, BASE "effects: {contact: {stiffness: 2 MPa}, wall: {radius: 20 um}}\n") ==
              0,
          "wall scene decodes");
    CHECK(sc.wall.stiffness == sc.contact.stiffness,
          "the wall takes the contact's stiffness unless given");
    cl_scene_free(&sc);
}

int main(void)
{
    keys_are_the_decoders();
    keys_are_the_schemas();
    stages_run_in_registry_order();
    effects_check_their_own();
    return T_DONE();
}
