/* The generated layer-count family: N layers made in memory, every layer after the first
 * alike, so each added layer adds the same shader work (a blurred base map with its alpha as
 * opacity, and a light map), and the cost per layer can be read off the sweep. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

static const char *const BASES[4] = {"deep_bands.png", "jelly_specks.png", "skin_dermis.png", "alien_spots.png"};

static char *path_of(const char *dir, const char *file)
{
    size_t n = strlen(dir) + strlen(file) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, file);
    return p;
}

nacre_material *bench_family_create(int layers, const char *textures_dir)
{
    nacre_material *m = nacre_material_create_default(layers);
    if (!m) return NULL;
    char name[32];
    snprintf(name, sizeof name, "family-%d", layers);
    free(m->name);
    m->name = strdup(name);
    m->lightmap_size = 256;
    m->taps = 12;
    m->specular_strength = 0.4f;
    m->specular_power = 60;
    bool ok = m->name != NULL;
    for (int k = 0; k < layers && ok; ++k) {
        nacre_layer *l = &m->layers[k];
        bool last = k == layers - 1;
        /* 0.15 mm apart: 64 layers span 9.45 mm, like the deep32 sample. */
        l->depth_m = k > 0 ? 0.15e-3f : 0;
        l->base_source = NACRE_SOURCE_MAP;
        l->base_path = path_of(textures_dir, last ? "alien_core.png" : BASES[k % 4]);
        /* Low opacities keep 63 layers above 1/1024 transmittance, so the composite's early
         * exit does not cut the stack short; the floor is opaque. */
        l->opacity_source = last ? NACRE_SOURCE_CONSTANT : NACRE_SOURCE_BASE_ALPHA;
        l->opacity = last ? 1.0f : 0.08f;
        l->tint[0] = k % 2 ? 1.0f : 0.96f, l->tint[1] = 0.98f, l->tint[2] = k % 2 ? 0.95f : 1.0f;
        ok = l->base_path != NULL;
    }
    if (ok) {
        m->layers[0].normal_path = path_of(textures_dir, "jelly_surface_n.png");
        m->layers[0].normal_strength = 0.6f;
        ok = m->layers[0].normal_path != NULL;
    }
    if (!ok) {
        nacre_material_destroy(m);
        return NULL;
    }
    return m;
}
