/* libFuzzer target: the scene parser (nacre_scene_parse: the walk of scene_read.c, the loading of
 * scene_build.c and scene_gltf.c), then the summary of whatever it accepts and a pick through
 * its own camera. Paths resolve against tests/data/scenes (relative to the working directory,
 * the source root under ctest), so inputs can name the scene fixtures (parts.gltf, parts.glb,
 * gltf_skin.json) and, through ../../../materials/, the sample materials. */
#include <stddef.h>
#include <stdint.h>

#include "nacre/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    if (nacre_scene_parse((const char *)data, size, "fuzz.json", "tests/data/scenes", &s, &err) != NACRE_OK) return 0;
    char buf[8192];
    nacre_scene_summary(s, buf, sizeof buf);
    nacre_camera cam = s->frame.camera;
    nacre_scene_pick(s, &cam, 64, 48, 32.5f, 20.5f);
    nacre_scene_pick(s, &cam, 64, 48, 0.0f, 47.0f);
    nacre_scene_destroy(s);
    return 0;
}
