/* libFuzzer target: glTF mesh loading (nacre_mesh_load: tinygltf, then nacre's checks, tangents
 * and UV density). Inputs that start with the binary magic "glTF" are loaded as .glb, all others
 * as .gltf (JSON). External buffers resolve inside the harness's private directory. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_tempfile.h"
#include "nacre/mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *ext = size >= 4 && memcmp(data, "glTF", 4) == 0 ? ".glb" : ".gltf";
    const char *path = fuzz_write_temp(data, size, ext);
    if (!path) return 0;
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    if (nacre_mesh_load(path, &m, &err) == NACRE_OK) nacre_mesh_destroy(m);
    return 0;
}
