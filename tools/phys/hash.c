/* The cache key of a physical reference: a hash of every input, so a changed material, texture,
 * mesh, view, light, size, tolerance or script renders anew and nothing else does. */
#include <stdio.h>
#include <string.h>

#include "phys.h"

/* Bumped when the meaning of a cached entry changes without any input changing. */
static const char KEY_TAG[] = "nacre-phys cache 1";

uint64_t phys_hash_bytes(uint64_t h, const void *data, size_t len)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < len; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

bool phys_hash_file(uint64_t *h, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return false;
    unsigned char buf[65536];
    size_t n, total = 0;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) *h = phys_hash_bytes(*h, buf, n), total += n;
    bool ok = !ferror(f);
    fclose(f);
    /* The length closes the file's bytes, so two files never run into each other. */
    *h = phys_hash_bytes(*h, &total, sizeof total);
    return ok;
}

static bool file(uint64_t *h, const char *path, nacre_error *err)
{
    if (!path) return true;
    if (!phys_hash_file(h, path)) return phys_fail(err, NACRE_ERROR_IO, "cannot read \"%s\" for the cache key", path);
    return true;
}

bool phys_cache_key(const nacre_material *m, const char *scene_json, const char *script, const char *env, char key[17],
                    nacre_error *err)
{
    uint64_t h = phys_hash_bytes(PHYS_HASH_SEED, KEY_TAG, sizeof KEY_TAG);
    if (!file(&h, m->path, err) || !file(&h, script, err) || !file(&h, env, err)) return false;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        if (!file(&h, l->base_path, err) || !file(&h, l->opacity_path, err) || !file(&h, l->normal_path, err)) {
            return false;
        }
    }
    /* The scene holds the mesh, camera, lights, size, the material as the script sees it and the
     * convergence settings. */
    h = phys_hash_bytes(h, scene_json, strlen(scene_json));
    snprintf(key, 17, "%016llx", (unsigned long long)h);
    return true;
}
