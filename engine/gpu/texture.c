/* Material textures: one 2D array per kind of map (base, opacity, normal), the layer as the
 * third coordinate, so a loop over 64 layers never indexes an array of samplers. A kind no
 * layer uses gets no image at all; a file several layers share is loaded once. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "nacre/scene.h"
#include "map_pyramid.h"
#include "renderer.h"

#define MAX_TEXTURE_SIDE 4096

typedef struct kind_list {
    const char *paths[NACRE_MAX_LAYERS];         /* as the material names them */
    const nacre_texture_source *src[NACRE_MAX_LAYERS]; /* where a scene object resolves them, or NULL */
    bool pyramid[NACRE_MAX_LAYERS]; /* some layer blurs it and the material reads pyramids */
    int count;
} kind_list;

static const nacre_texture_source *find_source(const nacre_texture_source *s, uint32_t n, const char *path)
{
    for (uint32_t i = 0; i < n; ++i)
        if (s[i].name && strcmp(s[i].name, path) == 0) return &s[i];
    return NULL;
}

static int image_info(const kind_list *k, int i, int *w, int *h, int *c, char *msg, size_t len)
{
    const nacre_texture_source *s = k->src[i];
    if (s && s->data) return nacre_io_image_info_mem(s->data, s->size, k->paths[i], w, h, c, msg, len);
    return nacre_io_image_info(s && s->path ? s->path : k->paths[i], w, h, c, msg, len);
}

static int image_load(const kind_list *k, int i, int w, int h, uint8_t **px, int *ow, int *oh, char *msg, size_t len)
{
    const nacre_texture_source *s = k->src[i];
    if (s && s->data) return nacre_io_image_load_rgba8_mem(s->data, s->size, k->paths[i], w, h, px, ow, oh, msg, len);
    return nacre_io_image_load_rgba8(s && s->path ? s->path : k->paths[i], w, h, px, ow, oh, msg, len);
}

static int add_path(kind_list *k, const char *path, const nacre_texture_source *src, uint32_t nsrc)
{
    for (int i = 0; i < k->count; ++i)
        if (strcmp(k->paths[i], path) == 0) return i;
    k->paths[k->count] = path;
    k->src[k->count] = find_source(src, nsrc, path);
    return k->count++;
}

static uint32_t mip_count(uint32_t w, uint32_t h)
{
    uint32_t m = 1, s = w > h ? w : h;
    while (s > 1) s >>= 1, m++;
    return m;
}

static void record_pyramid(nacre_renderer *r, const char *kind, const char *path)
{
    nacre_stats *s = &r->stats;
    char name[sizeof s->pyramids[0]];
    snprintf(name, sizeof name, "%s:%s", kind, path);
    for (uint32_t i = 0; i < s->pyramid_count; ++i)
        if (strcmp(s->pyramids[i], name) == 0) return;
    if (s->pyramid_count < NACRE_STATS_MAX_TEXTURES) snprintf(s->pyramids[s->pyramid_count++], sizeof name, "%s", name);
}

/* Levels 1.. of each map the material blurs from a pyramid (the others keep the blits' box
 * chain); NULL entries for the rest. False when out of memory. */
static bool build_pyramids(nacre_renderer *r, const kind_list *k, const char *kind, const uint8_t *all, int w, int h,
                           int channels, bool srgb, uint8_t *mips[NACRE_MAX_LAYERS])
{
    int levels = (int)mip_count((uint32_t)w, (uint32_t)h);
    size_t bytes = nacre_map_pyramid_bytes(w, h, channels, levels), layer = (size_t)w * h * channels;
    for (int i = 0; i < k->count; ++i) {
        mips[i] = NULL;
        if (!k->pyramid[i] || levels < 2) continue;
        if (!(mips[i] = malloc(bytes)) ||
            !nacre_map_pyramid_build(all + layer * (size_t)i, w, h, channels, srgb, levels, mips[i]))
            return false;
        record_pyramid(r, kind, k->paths[i]);
    }
    return true;
}

static void record_texture(nacre_renderer *r, const char *path)
{
    /* The same file on several objects is listed once. */
    for (uint32_t i = 0; i < r->stats.texture_count; ++i)
        if (strcmp(r->stats.textures[i], path) == 0) return;
    nacre_stats *s = &r->stats;
    if (s->texture_count < NACRE_STATS_MAX_TEXTURES)
        snprintf(s->textures[s->texture_count++], sizeof s->textures[0], "%s", path);
}

/* Loads one kind: all files resized to the largest among them (so they share one array). */
static nacre_result load_kind(nacre_renderer *r, nacre_object *o, const kind_list *k, const char *kind, VkFormat format,
                              bool single_channel, nacre_gpu_image *out, nacre_error *err)
{
    if (k->count == 0) return NACRE_OK;
    int w = 1, h = 1;
    for (int i = 0; i < k->count; ++i) {
        int iw, ih, ic;
        char msg[512];
        /* a map of the glTF material the object replaces: only a scene resolves it */
        if (nacre_material_path_is_gltf(k->paths[i]) && !k->src[i])
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "texture \"%s\" is a map of the glTF material this material replaces: use the material "
                             "on a glTF object in a scene (docs/scenes.md)",
                             k->paths[i]);
        if (image_info(k, i, &iw, &ih, &ic, msg, sizeof msg) != 0)
            return NACRE_ERR(err, NACRE_ERROR_IO, "cannot read texture \"%s\": %s", k->paths[i], msg);
        if (iw > w) w = iw;
        if (ih > h) h = ih;
    }
    if (w > MAX_TEXTURE_SIDE) w = MAX_TEXTURE_SIDE;
    if (h > MAX_TEXTURE_SIDE) h = MAX_TEXTURE_SIDE;
    size_t texel = single_channel ? 1 : 4, layer_bytes = (size_t)w * h * texel;
    uint8_t *all = malloc(layer_bytes * (size_t)k->count);
    if (!all) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for textures");
    for (int i = 0; i < k->count; ++i) {
        uint8_t *px = NULL;
        int ow, oh;
        char msg[512];
        if (image_load(k, i, w, h, &px, &ow, &oh, msg, sizeof msg) != 0 || ow != w || oh != h) {
            free(px);
            free(all);
            return NACRE_ERR(err, NACRE_ERROR_IO, "cannot read texture \"%s\": %s", k->paths[i], msg);
        }
        uint8_t *dst = all + layer_bytes * (size_t)i;
        if (single_channel)
            for (size_t t = 0; t < (size_t)w * h; ++t) dst[t] = px[t * 4];
        else
            memcpy(dst, px, layer_bytes);
        free(px);
        record_texture(r, k->paths[i]);
    }
    nacre_result res = nacre_image_create(r->ctx, (uint32_t)w, (uint32_t)h, (uint32_t)k->count,
                                          mip_count((uint32_t)w, (uint32_t)h), format,
                                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                              VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                          true, out, err);
    uint8_t *mips[NACRE_MAX_LAYERS] = {0};
    if (res == NACRE_OK && !build_pyramids(r, k, kind, all, w, h, (int)texel, format == VK_FORMAT_R8G8B8A8_SRGB, mips))
        res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the %s maps' pyramids", kind);
    if (res == NACRE_OK) res = nacre_image_upload_layers(r->ctx, out, all, texel, (const uint8_t *const *)mips, err);
    for (int i = 0; i < k->count; ++i) free(mips[i]);
    free(all);
    if (res == NACRE_OK) r->stats.texture_bytes += out->bytes, o->texture_bytes += out->bytes;
    return res;
}

nacre_result nacre_textures_load(nacre_renderer *r, nacre_object *o, const nacre_material *m,
                                 const nacre_texture_source *src, uint32_t nsrc, nacre_error *err)
{
    kind_list base = {0}, opacity = {0}, normal = {0};
    nacre_texture_set *t = &o->tex;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        t->base_index[k] = l->base_source == NACRE_SOURCE_MAP && l->base_path ? add_path(&base, l->base_path, src, nsrc) : -1;
        t->opacity_index[k] = l->opacity_source == NACRE_SOURCE_MAP && l->opacity_path ? add_path(&opacity, l->opacity_path, src, nsrc) : -1;
        /* Inner normal maps only bend the transmission vector, and the outer one lights;
         * in every mode all are sampled, so all are loaded. */
        t->normal_index[k] = l->normal_path ? add_path(&normal, l->normal_path, src, nsrc) : -1;
    }
    /* base_blur "pyramid": a Gaussian pyramid for each base or opacity map some layer blurs
     * (a radius that can be nonzero: blur > 0 below a nonzero depth), no other. */
    double depth = 0;
    for (int k = 0; k < m->layer_count && m->base_blur == NACRE_BASE_BLUR_PYRAMID; ++k) {
        const nacre_layer *l = &m->layers[k];
        depth += l->depth_m;
        if (!(depth > 0) || !(l->blur[0] > 0 || l->blur[1] > 0 || l->blur[2] > 0)) continue;
        if (t->base_index[k] >= 0) base.pyramid[t->base_index[k]] = true;
        if (t->opacity_index[k] >= 0) opacity.pyramid[t->opacity_index[k]] = true;
    }
    nacre_result res;
    if ((res = load_kind(r, o, &base, "base", VK_FORMAT_R8G8B8A8_SRGB, false, &t->base, err)) != NACRE_OK) return res;
    if ((res = load_kind(r, o, &opacity, "opacity", VK_FORMAT_R8_UNORM, true, &t->opacity, err)) != NACRE_OK) return res;
    if ((res = load_kind(r, o, &normal, "normal", VK_FORMAT_R8G8B8A8_UNORM, false, &t->normal, err)) != NACRE_OK)
        return res;
    return NACRE_OK;
}

void nacre_textures_destroy(nacre_renderer *r, nacre_object *o)
{
    nacre_gpu_image_destroy(r->ctx, &o->tex.base);
    nacre_gpu_image_destroy(r->ctx, &o->tex.opacity);
    nacre_gpu_image_destroy(r->ctx, &o->tex.normal);
}
