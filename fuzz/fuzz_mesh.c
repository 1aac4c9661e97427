/* libFuzzer target: glTF mesh loading (nacre_mesh_load: tinygltf, then nacre's checks, tangents
 * and UV density), and its animations (nacre_anim_load, every clip posed at its start, middle
 * and end, and past both). Inputs that start with the binary magic "glTF" are loaded as .glb, all others
 * as .gltf (JSON). External buffers resolve inside the harness's private directory. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_tempfile.h"
#include "nacre/anim.h"
#include "nacre/mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *ext = size >= 4 && memcmp(data, "glTF", 4) == 0 ? ".glb" : ".gltf";
    const char *path = fuzz_write_temp(data, size, ext);
    if (!path) return 0;
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    if (nacre_mesh_load(path, &m, &err) != NACRE_OK) return 0;
    nacre_anim *a = NULL;
    if (nacre_anim_load(path, m, &a, &err) == NACRE_OK) {
        for (uint32_t c = 0; c < nacre_anim_clip_count(a); c++) {
            const double t0 = nacre_anim_clip_start(a, c), t1 = nacre_anim_clip_end(a, c);
            const double ts[5] = {t0 - 1, t0, 0.5 * (t0 + t1), t1, t1 + 1};
            for (int k = 0; k < 5; k++) (void)nacre_anim_pose(a, c, ts[k], m, &err);
        }
        nacre_anim_destroy(a);
    }
    nacre_mesh_destroy(m);
    return 0;
}
