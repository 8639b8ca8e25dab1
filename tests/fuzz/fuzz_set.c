/* The --set parser: each input line is one `key.path=value` applied to a
 * valid scene, which is then decoded. */
#include "fuzz.h"
#include "input/scene_yaml.h"

static const char BASE[] = "surface: {kind: sphere, radius: 14 um}\neffects: {growth: {}, "
                           "division: {}, contact: {}, noise: {}}\n"
                           "initial: {kind: single}\nstop: {coverage: 1.0}\nanalysis: {}\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    cl_ydoc doc;
    cl_error err = {0};
    if (cl_ydoc_load_string(&doc, BASE, "base.yaml", &err) != 0) abort();
    int rc = 0;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line && !rc;
         line = strtok_r(NULL, "\n", &save)) {
        char *eq = strchr(line, '=');
        if (!eq) break;
        *eq = 0;
        rc = cl_ydoc_set(&doc, line, eq + 1, &err);
    }
    cl_scene sc;
    if (!rc && cl_scene_decode(&sc, &doc, &err) == 0) {
        free(cl_scene_to_json(&sc));
        cl_scene_free(&sc);
    }
    cl_ydoc_free(&doc);
    free(text);
    return 0;
}
