/* scene_gltf.c - what a scene object takes from its glTF material (scene_internal.h): the
 * one-layer material made from the PBR values when no nacre material is bound, and the images
 * behind a material's "gltf:" texture names, with KHR_texture_transform applied to UV0 or
 * refused. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

static bool same_transform(const nacre_io_gltf_texture *a, const nacre_io_gltf_texture *b)
{
    if (!a->has_transform || !b->has_transform) return a->has_transform == b->has_transform;
    return a->offset[0] == b->offset[0] && a->offset[1] == b->offset[1] && a->rotation == b->rotation &&
           a->scale[0] == b->scale[0] && a->scale[1] == b->scale[1];
}

/* Whether the fallback takes the surface map t: on UV0 with the transform of the base colour
 * texture (else of the normal texture, else none), as nacre's layers share one UV set. A map that
 * is not is left out rather than the asset refused (ambient occlusion on TEXCOORD_1 is common). */
static bool fallback_takes(const nacre_io_gltf_material *gm, const nacre_io_gltf_texture *t)
{
    const nacre_io_gltf_texture *ref = gm->base_color_texture.present ? &gm->base_color_texture
                                       : gm->normal_texture.present   ? &gm->normal_texture
                                                                      : NULL;
    return t->present && t->texcoord == 0 && (ref ? same_transform(ref, t) : !t->has_transform);
}

/* A glTF sampler as a layer's modes (its maps share them: one per layer, see docs/scenes.md). */
static void take_sampler(nacre_layer *L, const nacre_io_gltf_texture *t)
{
    const int wrap[2] = {t->wrap_s, t->wrap_t};
    nacre_wrap *out[2] = {&L->wrap_u, &L->wrap_v};
    for (int a = 0; a < 2; a++)
        *out[a] = wrap[a] == 33071 ? NACRE_WRAP_CLAMP : wrap[a] == 33648 ? NACRE_WRAP_MIRROR : NACRE_WRAP_REPEAT;
    L->filter = t->mag_filter == 9728 ? NACRE_FILTER_NEAREST : NACRE_FILTER_LINEAR;
    /* NEAREST and LINEAR minify without a mipmap; the mipmap filters (and none given) with one. */
    L->minify = t->min_filter == 9728 || t->min_filter == 9729 ? NACRE_MINIFY_BASE : NACRE_MINIFY_MIPMAPS;
}

static bool default_sampler(const nacre_layer *L)
{
    return L->wrap_u == NACRE_WRAP_REPEAT && L->wrap_v == NACRE_WRAP_REPEAT && L->filter == NACRE_FILTER_LINEAR &&
           L->minify == NACRE_MINIFY_MIPMAPS;
}

nacre_material *scene_pbr_material(const nacre_io_gltf_material *gm, const char *name)
{
    nacre_material *m = nacre_material_create_default(1);
    if (!m) return NULL;
    free(m->name);
    m->name = strdup(name);
    /* One layer has nothing below it to light: normal taps need no light maps. */
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    /* glTF: COLOR_0 multiplies the base colour (white where a mesh has none). */
    m->vertex_color = true;
    nacre_layer *L = &m->layers[0];
    bool ok = m->name != NULL;
    /* A primitive without a material keeps nacre's default layer (grey, no highlight). */
    if (gm) {
        m->specular_model = NACRE_SPECULAR_GGX; /* glTF's metallic-roughness */
        /* The factor times the texture: the constant without one, base_factor with one. */
        for (int c = 0; c < 3; c++) {
            if (gm->base_color_texture.present) L->base_factor[c] = gm->base_color[c];
            else L->base_color[c] = gm->base_color[c];
        }
        if (gm->base_color_texture.present) {
            L->base_source = NACRE_SOURCE_MAP;
            ok = ok && (L->base_path = strdup(NACRE_GLTF_BASE_COLOR));
        }
        m->specular_metallic = fminf(fmaxf(gm->metallic, 0.0f), 1.0f);
        m->specular_roughness = fminf(fmaxf(gm->roughness, 0.0f), 1.0f);
        for (int c = 0; c < 3; c++) m->emission[c] = fminf(fmaxf(gm->emissive[c], 0.0f), 10000.0f);
        m->occlusion_strength = fminf(fmaxf(gm->occlusion_strength, 0.0f), 1.0f);
        if (fallback_takes(gm, &gm->metallic_roughness_texture))
            ok = ok && (m->metallic_roughness_path = strdup(NACRE_GLTF_METALLIC_ROUGHNESS));
        if (fallback_takes(gm, &gm->occlusion_texture)) ok = ok && (m->occlusion_path = strdup(NACRE_GLTF_OCCLUSION));
        if (fallback_takes(gm, &gm->emissive_texture)) ok = ok && (m->emission_path = strdup(NACRE_GLTF_EMISSIVE));
        if (gm->normal_texture.present) {
            ok = ok && (L->normal_path = strdup(NACRE_GLTF_NORMAL));
            L->normal_strength = fminf(fmaxf(gm->normal_scale, 0.0f), 10.0f);
        }
        /* The layer's maps read with the base colour texture's sampler (else the normal one's). */
        if (gm->base_color_texture.present) take_sampler(L, &gm->base_color_texture);
        else if (gm->normal_texture.present) take_sampler(L, &gm->normal_texture);
    }
    if (!ok) {
        nacre_material_destroy(m);
        return NULL;
    }
    return m;
}

/* The glTF texture a gltf: name stands for in gm, or NULL when gm has none. */
static const nacre_io_gltf_texture *texture_of(const nacre_io_gltf_material *gm, const char *name)
{
    if (!gm) return NULL;
    const nacre_io_gltf_texture *t = !strcmp(name, NACRE_GLTF_BASE_COLOR)          ? &gm->base_color_texture
                                     : !strcmp(name, NACRE_GLTF_METALLIC_ROUGHNESS) ? &gm->metallic_roughness_texture
                                     : !strcmp(name, NACRE_GLTF_OCCLUSION)          ? &gm->occlusion_texture
                                     : !strcmp(name, NACRE_GLTF_EMISSIVE)           ? &gm->emissive_texture
                                                                                    : &gm->normal_texture;
    return t->present ? t : NULL;
}

/* KHR_texture_transform on every UV0: uv' = T * R * S * uv, as the extension defines it. */
static void apply_transform(const nacre_io_gltf_texture *t, nacre_io_mesh *mesh)
{
    const double c = cos(t->rotation), s = sin(t->rotation);
    for (uint32_t i = 0; i < mesh->vertex_count; i++) {
        float *uv = mesh->uvs + (size_t)i * 2;
        double u = t->scale[0] * (double)uv[0], v = t->scale[1] * (double)uv[1];
        uv[0] = (float)(c * u + s * v + t->offset[0]);
        uv[1] = (float)(-s * u + c * v + t->offset[1]);
    }
}

static nacre_result add_source(json_doc *d, nacre_scene_object *o, const char *name, const nacre_io_gltf_texture *t)
{
    nacre_texture_source *n = realloc(o->textures, (o->texture_count + 1) * sizeof *n);
    if (!n) return json_oom(d);
    o->textures = n;
    nacre_texture_source *src = &n[o->texture_count++];
    *src = (nacre_texture_source){.name = strdup(name)};
    if (t->path) src->path = strdup(t->path);
    else if ((src->data = malloc(t->size))) memcpy(src->data, t->data, src->size = t->size);
    if (!src->name || (t->path ? !src->path : !src->data)) return json_oom(d);
    return NACRE_OK;
}

/* The image's channel count; an unreadable image is an error at the entry. */
static nacre_result image_channels(json_doc *d, size_t off, const char *what, const char *name,
                                   const nacre_io_gltf_texture *t, int *channels)
{
    char why[600] = "", label[128];
    int w, h;
    snprintf(label, sizeof label, "image %d", t->image);
    int rc = t->path ? nacre_io_image_info(t->path, &w, &h, channels, why, sizeof why)
                     : nacre_io_image_info_mem(t->data, t->size, label, &w, &h, channels, why, sizeof why);
    if (rc != 0) return json_error(d, off, "%s: \"%s\": %s", what, name, why);
    return NACRE_OK;
}

nacre_result scene_gltf_textures(json_doc *d, size_t off, const char *what, const nacre_io_gltf_material *gm,
                                 nacre_scene_object *o, nacre_io_mesh *mesh)
{
    const nacre_material *m = o->material;
    const char *file = m->path ? m->path : m->name;
    const nacre_io_gltf_texture *used[5] = {NULL};
    const char *used_name[5] = {NULL};
    int nused = 0;
    /* The outer surface's maps, then the layers'. */
    const char *surface[] = {m->metallic_roughness_path, m->occlusion_path, m->emission_path};
    for (int k = 0; k < 3; k++) {
        if (!nacre_material_path_is_gltf(surface[k])) continue;
        const nacre_io_gltf_texture *t = texture_of(gm, surface[k]);
        if (!t) return json_error(d, off, "material \"%s\" takes \"%s\", but %s has no %s", file, surface[k], what, surface[k] + 5);
        bool seen = false;
        for (int j = 0; j < nused; j++) seen = seen || used[j] == t;
        if (!seen) used_name[nused] = surface[k], used[nused++] = t;
    }
    for (int i = 0; i < m->layer_count; i++) {
        nacre_layer *L = &o->material->layers[i];
        /* A layer left at the default modes reads its gltf: maps with the first one's sampler. */
        bool take = default_sampler(L);
        const char *paths[3] = {L->base_source == NACRE_SOURCE_MAP ? L->base_path : NULL,
                                L->opacity_source == NACRE_SOURCE_MAP ? L->opacity_path : NULL, L->normal_path};
        for (int k = 0; k < 3; k++) {
            if (!nacre_material_path_is_gltf(paths[k])) continue;
            const nacre_io_gltf_texture *t = texture_of(gm, paths[k]);
            if (!t)
                return json_error(d, off, "material \"%s\" layer %d takes \"%s\", but %s has no %s", file, i, paths[k],
                                  what, paths[k] + 5);
            if (take) take_sampler(L, t), take = false;
            bool seen = false;
            for (int j = 0; j < nused; j++) seen = seen || used[j] == t;
            if (!seen) used_name[nused] = paths[k], used[nused++] = t;
            if (k == 0 && L->opacity_source == NACRE_SOURCE_BASE_ALPHA) {
                int ch = 0;
                nacre_result r = image_channels(d, off, what, paths[k], t, &ch);
                if (r) return r;
                if (ch != 2 && ch < 4)
                    return json_error(d, off, "material \"%s\" layer %d: \"opacity\": \"base.a\", but the %s of %s has "
                                              "no alpha channel (%d channels)",
                                      file, i, paths[k] + 5, what, ch);
            }
        }
    }
    for (int j = 0; j < nused; j++) {
        int ch;
        nacre_result r = image_channels(d, off, what, used_name[j], used[j], &ch);
        if (r) return r;
        if (used[j]->texcoord != 0)
            return json_error(d, off, "%s: %s reads TEXCOORD_%d; nacre's layers read UV0 (TEXCOORD_0) only", what,
                              used_name[j] + 5, used[j]->texcoord);
        if (j > 0 && !same_transform(used[0], used[j]))
            return json_error(d, off, "%s: %s and %s have different KHR_texture_transform; nacre's layers share one "
                                      "UV set, so the transform must be the same on every texture used",
                              what, used_name[0] + 5, used_name[j] + 5);
    }
    if (nused && used[0]->has_transform) apply_transform(used[0], mesh);
    for (int j = 0; j < nused; j++) {
        nacre_result r = add_source(d, o, used_name[j], used[j]);
        if (r) return r;
    }
    return NACRE_OK;
}
