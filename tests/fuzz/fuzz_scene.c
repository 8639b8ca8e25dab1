/* The scene decoder: YAML text -> tree -> scene -> canonical JSON. */
#include "fuzz.h"
#include "input/scene_yaml.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    cl_ydoc doc;
    cl_error err = {0};
    if (cl_ydoc_load_string(&doc, text, "fuzz.yaml", &err) == 0) {
        cl_scene sc;
        if (cl_scene_decode(&sc, &doc, &err) == 0) {
            free(cl_scene_to_json(&sc));
            cl_scene_free(&sc);
        } else {
            cl_ydoc_error_context(&doc, &err);
        }
        cl_ydoc_free(&doc);
    }
    free(text);
    return 0;
}
