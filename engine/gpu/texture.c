/* Material textures: one 2D array per kind of map (base, opacity, normal), the layer as the
 * third coordinate, so a loop over 64 layers never indexes an array of samplers. A kind no
 * layer uses gets no image at all; a file several layers share is loaded once. A material that
 * replaces another (set_material) reads only the files that are new or changed on disk. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io.h"
#include "nacre/scene.h"
#include "map_pyramid.h"
#include "renderer.h"

#define MAX_TEXTURE_SIDE 4096

typedef struct kind_list {
    const char *paths[NACRE_TEX_MAX_FILES];         /* as the material names them */
    const nacre_texture_source *src[NACRE_TEX_MAX_FILES]; /* where a scene object resolves them, or NULL */
    bool pyramid[NACRE_TEX_MAX_FILES]; /* some layer blurs it and the material reads pyramids */
    int count;
} kind_list;

/* nacre_params_surface_map's kinds are these arrays, in this order. */
_Static_assert(NACRE_TEX_BASE == 0 && NACRE_TEX_OPACITY == 1 && NACRE_TEX_NORMAL == 2 &&
                   (int)NACRE_TEX_KINDS == (int)NACRE_SURFACE_MAP_KINDS,
               "the surface maps' kinds are the texture arrays'");

static const nacre_texture_source *find_source(const nacre_texture_source *s, uint32_t n, const char *path)
{
    for (uint32_t i = 0; i < n; ++i)
        if (s[i].name && strcmp(s[i].name, path) == 0) return &s[i];
    return NULL;
}

static nacre_file_stamp stamp_of(const char *path)
{
    struct stat st;
    nacre_file_stamp s = {0};
    if (stat(path, &st) != 0) return s;
    s = (nacre_file_stamp){true, (int64_t)st.st_mtim.tv_sec, (int64_t)st.st_mtim.tv_nsec, (int64_t)st.st_size,
                           (uint64_t)st.st_ino};
    return s;
}

static bool same_stamp(const nacre_file_stamp *a, const nacre_file_stamp *b)
{
    return a->exists == b->exists && a->mtime_s == b->mtime_s && a->mtime_ns == b->mtime_ns && a->size == b->size &&
           a->inode == b->inode;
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
 * chain), but those of kept layers (kept[i] >= 0); NULL entries for the rest. False when out of
 * memory. */
static bool build_pyramids(nacre_renderer *r, const kind_list *k, const int *kept, const char *kind, const uint8_t *all,
                           int w, int h, int channels, bool srgb, uint8_t *mips[NACRE_TEX_MAX_FILES])
{
    int levels = (int)mip_count((uint32_t)w, (uint32_t)h);
    size_t bytes = nacre_map_pyramid_bytes(w, h, channels, levels), layer = (size_t)w * h * channels;
    for (int i = 0; i < k->count; ++i) {
        mips[i] = NULL;
        if (!k->pyramid[i] || levels < 2 || kept[i] >= 0) continue; /* kept: copied with its levels */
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

static char *dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static void files_free(nacre_texture_files *f)
{
    for (int i = 0; i < f->count; ++i) free(f->path[i]);
    memset(f, 0, sizeof *f);
}

/* Layer j of prev's array holding what layer i of k needs, or -1: the same name, the same
 * pyramid choice and a file unchanged since prev read it. */
static int kept_layer(const kind_list *k, int i, const nacre_file_stamp *now, const nacre_texture_files *prev)
{
    for (int j = 0; prev && j < prev->count; ++j)
        if (!strcmp(prev->path[j], k->paths[i]))
            return prev->pyramid[j] == k->pyramid[i] && same_stamp(&prev->stamp[j], now) ? j : -1;
    return -1;
}

/* One kind's file list and array image, with what prev (may be NULL) can give: see
 * nacre_textures_load. */
typedef struct kind_out {
    nacre_gpu_image *img;
    nacre_texture_files *files;
    bool *borrowed;
} kind_out;

static nacre_result load_kind(nacre_renderer *r, const kind_list *k, const char *kind, VkFormat format,
                              bool single_channel, const nacre_gpu_image *prev_img, const nacre_texture_files *prev,
                              kind_out out, nacre_error *err)
{
    if (k->count == 0) return NACRE_OK;
    nacre_texture_files *f = out.files;
    int from[NACRE_TEX_MAX_FILES];
    bool all_kept = prev && prev->count == k->count;
    for (int i = 0; i < k->count; ++i) {
        /* Stamped before the read: a file written meanwhile is read again next time. */
        f->stamp[i] = k->src[i] ? (nacre_file_stamp){0} : stamp_of(k->paths[i]);
        from[i] = prev_img && prev_img->image ? kept_layer(k, i, &f->stamp[i], prev) : -1;
        if (from[i] >= 0) f->width[i] = prev->width[from[i]], f->height[i] = prev->height[from[i]];
        f->pyramid[i] = k->pyramid[i];
        if (!(f->path[i] = dup(k->paths[i]))) {
            files_free(f);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
        }
        f->count = i + 1;
        all_kept = all_kept && from[i] == i;
    }
    if (all_kept) { /* the same files in the same order: the image itself */
        *out.img = *prev_img;
        *out.borrowed = true;
        return NACRE_OK;
    }
    int w = 1, h = 1;
    for (int i = 0; i < k->count; ++i) {
        char msg[512];
        /* a map of the glTF material the object replaces: only a scene resolves it */
        if (nacre_material_path_is_gltf(k->paths[i]) && !k->src[i]) {
            files_free(f);
            return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                             "texture \"%s\" is a map of the glTF material this material replaces: use the material "
                             "on a glTF object in a scene (docs/scenes.md)",
                             k->paths[i]);
        }
        int ic;
        if (from[i] < 0 && image_info(k, i, &f->width[i], &f->height[i], &ic, msg, sizeof msg) != 0) {
            files_free(f);
            return NACRE_ERR(err, NACRE_ERROR_IO, "cannot read texture \"%s\": %s", k->paths[i], msg);
        }
        if (f->width[i] > w) w = f->width[i];
        if (f->height[i] > h) h = f->height[i];
    }
    if (w > MAX_TEXTURE_SIDE) w = MAX_TEXTURE_SIDE;
    if (h > MAX_TEXTURE_SIDE) h = MAX_TEXTURE_SIDE;
    /* Kept layers are copied only while the array keeps its size: else every file is resized anew. */
    bool copy = prev_img && prev_img->image && prev_img->width == (uint32_t)w && prev_img->height == (uint32_t)h;
    for (int i = 0; !copy && i < k->count; ++i) from[i] = -1;
    size_t texel = single_channel ? 1 : 4, layer_bytes = (size_t)w * h * texel;
    uint8_t *all = calloc((size_t)k->count, layer_bytes);
    if (!all) {
        files_free(f);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for textures");
    }
    for (int i = 0; i < k->count; ++i) {
        if (from[i] >= 0) continue;
        uint8_t *px = NULL;
        int ow, oh;
        char msg[512];
        r->stats.texture_reads++;
        if (image_load(k, i, w, h, &px, &ow, &oh, msg, sizeof msg) != 0 || ow != w || oh != h) {
            free(px);
            free(all);
            files_free(f);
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
                                          true, out.img, err);
    uint8_t *mips[NACRE_TEX_MAX_FILES] = {0};
    if (res == NACRE_OK &&
        !build_pyramids(r, k, from, kind, all, w, h, (int)texel, format == VK_FORMAT_R8G8B8A8_SRGB, mips))
        res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the %s maps' pyramids", kind);
    if (res == NACRE_OK) res = nacre_image_upload_layers(r->ctx, out.img, all, texel, (const uint8_t *const *)mips, err);
    /* The kept layers' every level (their pyramids included) over what the upload wrote there. */
    if (res == NACRE_OK && copy) res = nacre_image_copy_layers(r->ctx, out.img, prev_img, from, err);
    for (int i = 0; i < k->count; ++i) free(mips[i]);
    free(all);
    if (res != NACRE_OK) {
        nacre_gpu_image_destroy(r->ctx, out.img);
        files_free(f);
    }
    return res;
}

static void plan(const nacre_material *m, const nacre_texture_source *src, uint32_t nsrc, nacre_texture_set *t,
                 kind_list kinds[NACRE_TEX_KINDS])
{
    memset(kinds, 0, NACRE_TEX_KINDS * sizeof *kinds);
    kind_list *base = &kinds[NACRE_TEX_BASE], *opacity = &kinds[NACRE_TEX_OPACITY], *normal = &kinds[NACRE_TEX_NORMAL];
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        t->base_index[k] = l->base_source == NACRE_SOURCE_MAP && l->base_path ? add_path(base, l->base_path, src, nsrc) : -1;
        t->opacity_index[k] = l->opacity_source == NACRE_SOURCE_MAP && l->opacity_path ? add_path(opacity, l->opacity_path, src, nsrc) : -1;
        /* Inner normal maps only bend the transmission vector, and the outer one lights;
         * in every mode all are sampled, so all are loaded. */
        t->normal_index[k] = l->normal_path ? add_path(normal, l->normal_path, src, nsrc) : -1;
    }
    /* The outer surface's maps, each in the array of its kind (params.h), only where read. */
    for (int i = 0; i < NACRE_TEX_KINDS; ++i) {
        const char *p = nacre_params_surface_map(m, i);
        t->surface_index[i] = p ? add_path(&kinds[i], p, src, nsrc) : -1;
    }
    /* base_blur "pyramid": a Gaussian pyramid for each base or opacity map some layer blurs
     * (a radius that can be nonzero: blur > 0 below a nonzero depth), no other. */
    double depth = 0;
    for (int k = 0; k < m->layer_count && m->base_blur == NACRE_BASE_BLUR_PYRAMID; ++k) {
        const nacre_layer *l = &m->layers[k];
        depth += l->depth_m;
        if (!(depth > 0) || !(l->blur[0] > 0 || l->blur[1] > 0 || l->blur[2] > 0)) continue;
        if (t->base_index[k] >= 0) base->pyramid[t->base_index[k]] = true;
        if (t->opacity_index[k] >= 0) opacity->pyramid[t->opacity_index[k]] = true;
    }
}

void nacre_textures_plan(const nacre_material *m, nacre_texture_set *t)
{
    kind_list kinds[NACRE_TEX_KINDS];
    plan(m, NULL, 0, t, kinds);
}

static const nacre_gpu_image *kind_image_of(const nacre_texture_set *t, int kind)
{
    if (kind == NACRE_TEX_BASE) return &t->base;
    return kind == NACRE_TEX_OPACITY ? &t->opacity : &t->normal;
}

static nacre_gpu_image *kind_image(nacre_texture_set *t, int kind) { return (nacre_gpu_image *)kind_image_of(t, kind); }

nacre_result nacre_textures_load(nacre_renderer *r, const nacre_material *m, const nacre_texture_source *src,
                                 uint32_t nsrc, const nacre_texture_set *prev, nacre_texture_set *t, nacre_error *err)
{
    static const char *NAMES[NACRE_TEX_KINDS] = {"base", "opacity", "normal"};
    static const VkFormat FORMATS[NACRE_TEX_KINDS] = {VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_R8_UNORM,
                                                      VK_FORMAT_R8G8B8A8_UNORM};
    memset(t, 0, sizeof *t);
    kind_list kinds[NACRE_TEX_KINDS];
    plan(m, src, nsrc, t, kinds);
    for (int i = 0; i < NACRE_TEX_KINDS; ++i) {
        const nacre_gpu_image *pi = prev ? kind_image_of(prev, i) : NULL;
        kind_out out = {kind_image(t, i), &t->files[i], &t->borrowed[i]};
        nacre_result res = load_kind(r, &kinds[i], NAMES[i], FORMATS[i], i == NACRE_TEX_OPACITY, pi,
                                     prev ? &prev->files[i] : NULL, out, err);
        if (res != NACRE_OK) {
            nacre_textures_destroy(r, t);
            return res;
        }
    }
    return NACRE_OK;
}

void nacre_textures_adopt(nacre_texture_set *next, nacre_texture_set *prev)
{
    for (int i = 0; i < NACRE_TEX_KINDS; ++i) {
        if (!next->borrowed[i]) continue;
        memset(kind_image(prev, i), 0, sizeof(nacre_gpu_image));
        next->borrowed[i] = false;
    }
}

bool nacre_textures_changed(const nacre_texture_set *prev, const nacre_texture_set *next)
{
    for (int i = 0; i < NACRE_TEX_KINDS; ++i) {
        bool had = kind_image_of(prev, i)->image, has = kind_image_of(next, i)->image;
        if ((has && !next->borrowed[i]) || (had && !has)) return true;
    }
    return false;
}

uint64_t nacre_textures_bytes(const nacre_texture_set *t)
{
    return t->base.bytes + t->opacity.bytes + t->normal.bytes;
}

void nacre_textures_destroy(nacre_renderer *r, nacre_texture_set *t)
{
    for (int i = 0; i < NACRE_TEX_KINDS; ++i) {
        if (!t->borrowed[i]) nacre_gpu_image_destroy(r->ctx, kind_image(t, i));
        files_free(&t->files[i]);
    }
    memset(t, 0, sizeof *t);
}
