/* Material textures: one 2D array per kind of map (base, opacity, normal), the layer as the
 * third coordinate, so a loop over 64 layers never indexes an array of samplers. A kind no
 * layer uses gets no image at all; a file several layers share is loaded once. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "renderer.h"

#define MAX_TEXTURE_SIDE 4096

typedef struct kind_list {
    const char *paths[NACRE_MAX_LAYERS];
    int count;
} kind_list;

static int add_path(kind_list *k, const char *path)
{
    for (int i = 0; i < k->count; ++i)
        if (strcmp(k->paths[i], path) == 0) return i;
    k->paths[k->count] = path;
    return k->count++;
}

static uint32_t mip_count(uint32_t w, uint32_t h)
{
    uint32_t m = 1, s = w > h ? w : h;
    while (s > 1) s >>= 1, m++;
    return m;
}

static void record_texture(nacre_renderer *r, const char *path)
{
    nacre_stats *s = &r->stats;
    if (s->texture_count < NACRE_STATS_MAX_TEXTURES)
        snprintf(s->textures[s->texture_count++], sizeof s->textures[0], "%s", path);
}

/* Loads one kind: all files resized to the largest among them (so they share one array). */
static nacre_result load_kind(nacre_renderer *r, const kind_list *k, VkFormat format, bool single_channel,
                              nacre_gpu_image *out, nacre_error *err)
{
    if (k->count == 0) return NACRE_OK;
    int w = 1, h = 1;
    for (int i = 0; i < k->count; ++i) {
        int iw, ih, ic;
        char msg[512];
        if (nacre_io_image_info(k->paths[i], &iw, &ih, &ic, msg, sizeof msg) != 0)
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
        if (nacre_io_image_load_rgba8(k->paths[i], w, h, &px, &ow, &oh, msg, sizeof msg) != 0 || ow != w || oh != h) {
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
    if (res == NACRE_OK) res = nacre_image_upload_layers(r->ctx, out, all, texel, err);
    free(all);
    if (res == NACRE_OK) r->stats.texture_bytes += out->bytes;
    return res;
}

nacre_result nacre_textures_load(nacre_renderer *r, const nacre_material *m, nacre_error *err)
{
    kind_list base = {0}, opacity = {0}, normal = {0};
    nacre_texture_set *t = &r->tex;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        t->base_index[k] = l->base_source == NACRE_SOURCE_MAP && l->base_path ? add_path(&base, l->base_path) : -1;
        t->opacity_index[k] = l->opacity_source == NACRE_SOURCE_MAP && l->opacity_path ? add_path(&opacity, l->opacity_path) : -1;
        /* Inner normal maps only bend the transmission vector, and the outer one lights;
         * in every mode all are sampled, so all are loaded. */
        t->normal_index[k] = l->normal_path ? add_path(&normal, l->normal_path) : -1;
    }
    nacre_result res;
    if ((res = load_kind(r, &base, VK_FORMAT_R8G8B8A8_SRGB, false, &t->base, err)) != NACRE_OK) return res;
    if ((res = load_kind(r, &opacity, VK_FORMAT_R8_UNORM, true, &t->opacity, err)) != NACRE_OK) return res;
    if ((res = load_kind(r, &normal, VK_FORMAT_R8G8B8A8_UNORM, false, &t->normal, err)) != NACRE_OK) return res;
    return NACRE_OK;
}

void nacre_textures_destroy(nacre_renderer *r)
{
    nacre_gpu_image_destroy(r->ctx, &r->tex.base);
    nacre_gpu_image_destroy(r->ctx, &r->tex.opacity);
    nacre_gpu_image_destroy(r->ctx, &r->tex.normal);
}
