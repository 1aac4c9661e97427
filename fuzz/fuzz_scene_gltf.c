/* libFuzzer target: glTF bytes as a scene's object (nacre_scene_parse through scene_gltf.c and
 * gltf_scene.cpp: materials, embedded images, KHR_texture_transform, lights, cameras), twice:
 * unbound (each glTF material drawn from its own PBR values, or bound by the file's
 * NACRE_materials_layered extension) and bound to a nacre material that reads the glTF's own
 * textures (tests/data/scenes/gltf_skin.json, relative to the working directory, the source root
 * under ctest). Inputs that start with "glTF" are written as .glb, all others as .gltf. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fuzz_tempfile.h"
#include "nacre/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void load(const char *text)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    if (nacre_scene_parse(text, strlen(text), "fuzz.json", NULL, &s, &err) != NACRE_OK) return;
    char buf[8192];
    nacre_scene_summary(s, buf, sizeof buf);
    nacre_camera cam = s->frame.camera;
    nacre_scene_pick(s, &cam, 32, 32, 16.5f, 16.5f);
    nacre_scene_destroy(s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *ext = size >= 4 && memcmp(data, "glTF", 4) == 0 ? ".glb" : ".gltf";
    const char *path = fuzz_write_temp(data, size, ext);
    if (!path) return 0;
    char text[1024];
    snprintf(text, sizeof text, "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"%s\"}]}", path);
    load(text);
    snprintf(text, sizeof text,
             "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"%s\", \"material\": \"tests/data/scenes/gltf_skin.json\"}]}",
             path);
    load(text);
    return 0;
}
