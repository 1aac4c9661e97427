/* Renderer: builds exactly the GPU resources a material on a mesh needs, renders frames and
 * reads results back. What a material does not use (light maps in the optimized modes, the
 * stretch map on uniformly mapped meshes, map arrays no layer references, the G-buffer on the
 * fragment path) is never created. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "renderer.h"

static const VkFormat COLOR_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;
static const VkFormat GBUF_FORMAT = VK_FORMAT_R32G32B32A32_SFLOAT;
/* Light-map UV (float: texel positions) and its 2x2 (half: offsets), when the mesh has its own. */
static const VkFormat GBUF_LM_UV_FORMAT = VK_FORMAT_R32G32_SFLOAT, GBUF_LM_FRAME_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;

static void set_bit(uint32_t *lo, uint32_t *hi, int k)
{
    if (k < 32) *lo |= 1u << k;
    else *hi |= 1u << (k - 32);
}

/* Per-layer GPU parameters, following docs/technique.md. */
static void fill_layers(nacre_renderer *r, const nacre_material *m)
{
    double total = nacre_material_total_depth(m);
    double ref = m->view_falloff_m > 0 ? m->view_falloff_m : total;
    if (ref < 1e-6) ref = 1e-6; /* 1 micrometre: keeps e_k continuous as depths go to zero */
    double cum = 0, cum_light2 = 0;
    uint32_t *s = r->spec;
    bool blur_base = false;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        struct GpuLayer *g = &r->layers[k];
        double d = k > 0 ? l->depth_m : 0.0;
        cum += d;
        double rl = k > 0 ? m->blur_per_depth * l->blur * d : 0.0;
        cum_light2 += rl * rl;
        double next = k + 1 < m->layer_count ? m->layers[k + 1].depth_m : 0.0;
        bool base_map = r->tex.base_index[k] >= 0;
        bool op_map = l->opacity_source != NACRE_SOURCE_CONSTANT;
        g->base = (nacre_gpu_vec4){l->base_color[0], l->base_color[1], l->base_color[2], (float)r->tex.base_index[k]};
        g->opacity = (nacre_gpu_vec4){l->opacity, (float)r->tex.opacity_index[k],
                                      l->opacity_source == NACRE_SOURCE_BASE_ALPHA ? 1.0f : 0.0f,
                                      (float)r->tex.normal_index[k]};
        g->tint = (nacre_gpu_vec4){l->tint[0], l->tint[1], l->tint[2], l->blur};
        g->depth = (nacre_gpu_vec4){(float)d, (float)cum, (float)(next / ref), l->normal_strength};
        g->light = (nacre_gpu_vec4){(float)rl, (float)sqrt(cum_light2), 0, 0};
        if (base_map) set_bit(&s[NACRE_SC_BASE_LO], &s[NACRE_SC_BASE_HI], k);
        if (op_map) set_bit(&s[NACRE_SC_OPMAP_LO], &s[NACRE_SC_OPMAP_HI], k);
        if (r->tex.normal_index[k] >= 0) set_bit(&s[NACRE_SC_NORMAL_LO], &s[NACRE_SC_NORMAL_HI], k);
        if (base_map && l->blur > 0 && cum > 0) blur_base = true;
    }
    s[NACRE_SC_LAYERS] = (uint32_t)m->layer_count;
    s[NACRE_SC_TAPS] = (uint32_t)m->taps;
    s[NACRE_SC_LIGHTING] = (uint32_t)m->lighting;
    s[NACRE_SC_SPECULAR] = m->specular_strength > 0;
    s[NACRE_SC_STRETCH] = r->use_stretch;
    s[NACRE_SC_SHADOWING] = m->interlayer_shadowing;
    s[NACRE_SC_BLUR_BASE] = blur_base;
    s[NACRE_SC_LIGHTS] = 1; /* the default frame's one light; render() follows the frame */
    s[NACRE_SC_LM_UV] = r->lm_own_uv;
}

/* A variant key holds only the constants its program reads, so materials that differ in
 * other ways share pipelines through the context cache. */
static nacre_variant_key make_key(const nacre_renderer *r, nacre_program prog)
{
    nacre_variant_key k;
    memset(&k, 0, sizeof k);
    k.program = prog;
    const uint32_t *s = r->spec;
    switch (prog) {
    case NACRE_PROG_LIGHTMAP:
        k.spec[NACRE_SC_NORMAL_LO] = s[NACRE_SC_NORMAL_LO] & 1u;
        k.spec[NACRE_SC_LIGHTS] = s[NACRE_SC_LIGHTS];
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LM_UV] = s[NACRE_SC_LM_UV];
        k.color_count = r->use_stretch ? 2 : 1;
        k.color_formats[0] = k.color_formats[1] = r->lm_format;
        break;
    case NACRE_PROG_DILATE:
    case NACRE_PROG_DILATE_F32:
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_LM_UV] = s[NACRE_SC_LM_UV];
        break;
    case NACRE_PROG_PROPAGATE:
    case NACRE_PROG_PROPAGATE_F32:
        k.spec[NACRE_SC_TAPS] = s[NACRE_SC_TAPS];
        k.spec[NACRE_SC_BASE_LO] = s[NACRE_SC_BASE_LO];
        k.spec[NACRE_SC_BASE_HI] = s[NACRE_SC_BASE_HI];
        k.spec[NACRE_SC_OPMAP_LO] = s[NACRE_SC_OPMAP_LO];
        k.spec[NACRE_SC_OPMAP_HI] = s[NACRE_SC_OPMAP_HI];
        k.spec[NACRE_SC_STRETCH] = s[NACRE_SC_STRETCH];
        k.spec[NACRE_SC_SHADOWING] = s[NACRE_SC_SHADOWING];
        k.spec[NACRE_SC_LM_UV] = s[NACRE_SC_LM_UV];
        break;
    case NACRE_PROG_GBUFFER:
        k.color_count = 3;
        k.color_formats[0] = k.color_formats[1] = k.color_formats[2] = GBUF_FORMAT;
        if (s[NACRE_SC_LM_UV]) {
            k.spec[NACRE_SC_LM_UV] = 1;
            k.color_count = 5;
            k.color_formats[3] = GBUF_LM_UV_FORMAT, k.color_formats[4] = GBUF_LM_FRAME_FORMAT;
        }
        break;
    case NACRE_PROG_COMPOSITE_FRAG:
        k.color_count = 1;
        k.color_formats[0] = COLOR_FORMAT;
        /* fall through */
    default:
        memcpy(k.spec, s, sizeof k.spec);
        k.spec[NACRE_SC_STRETCH] = 0; /* the composite reads density per pixel */
        if (s[NACRE_SC_LIGHTING] == NACRE_LIGHTING_LIGHTMAP) k.spec[NACRE_SC_SHADOWING] = 0; /* in the light maps */
        break;
    }
    return k;
}

static nacre_result get_pipeline(nacre_renderer *r, nacre_program prog, VkPipeline *out, nacre_error *err)
{
    bool f32 = r->lm_format == VK_FORMAT_R32G32B32A32_SFLOAT;
    if (f32 && prog == NACRE_PROG_DILATE) prog = NACRE_PROG_DILATE_F32;
    if (f32 && prog == NACRE_PROG_PROPAGATE) prog = NACRE_PROG_PROPAGATE_F32;
    nacre_variant_key key = make_key(r, prog);
    bool built;
    nacre_result res = nacre_pipeline_get(r->ctx, &key, out, &built, err);
    if (res != NACRE_OK) return res;
    nacre_stats *s = &r->stats;
    if (s->pipeline_count < NACRE_STATS_MAX_PIPELINES) {
        const uint32_t *k = key.spec;
        snprintf(s->pipelines[s->pipeline_count++], sizeof s->pipelines[0],
                 "%s layers=%u taps=%u lighting=%u maps=%x/%x/%x spec=%u stretch=%u lights=%u%s%s",
                 nacre_program_name(prog), k[NACRE_SC_LAYERS], k[NACRE_SC_TAPS], k[NACRE_SC_LIGHTING],
                 k[NACRE_SC_BASE_LO], k[NACRE_SC_OPMAP_LO], k[NACRE_SC_NORMAL_LO], k[NACRE_SC_SPECULAR],
                 k[NACRE_SC_STRETCH], k[NACRE_SC_LIGHTS], k[NACRE_SC_LM_UV] ? " lm_uv=own" : "",
                 built ? "" : " (cached)");
    }
    return NACRE_OK;
}

static nacre_result make_target(nacre_renderer *r, const char *name, uint32_t w, uint32_t h, uint32_t layers,
                                VkFormat fmt, VkImageUsageFlags usage, bool array, nacre_gpu_image *img,
                                const char *fmt_name, nacre_error *err)
{
    nacre_result res = nacre_image_create(r->ctx, w, h, layers, 1, fmt, usage, array, img, err);
    if (res == NACRE_OK) nacre_stats_add_target(&r->stats, name, img, fmt_name);
    return res;
}

static nacre_result upload_mesh(nacre_renderer *r, const nacre_mesh *mesh, nacre_error *err)
{
    size_t vb = (size_t)mesh->vertex_count * sizeof(nacre_vertex), ib = (size_t)mesh->index_count * 4;
    nacre_result res;
    /* Host-visible vertex data: the meshes are small, and lavapipe has one memory anyway. */
    if ((res = nacre_buffer_create(r->ctx, vb, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true, &r->vertices, err))) return res;
    if ((res = nacre_buffer_create(r->ctx, ib, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true, &r->indices, err))) return res;
    memcpy(r->vertices.mapped, mesh->vertices, vb);
    memcpy(r->indices.mapped, mesh->indices, ib);
    r->index_count = mesh->index_count;
    return NACRE_OK;
}

static void write_image(VkWriteDescriptorSet *w, VkDescriptorImageInfo *info, VkDescriptorSet set, uint32_t binding,
                        VkSampler sampler, VkImageView view, VkImageLayout layout, bool storage)
{
    *info = (VkDescriptorImageInfo){storage ? VK_NULL_HANDLE : sampler, view, layout};
    *w = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set, .dstBinding = binding,
                                .descriptorCount = 1,
                                .descriptorType = storage ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE
                                                          : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                .pImageInfo = info};
}

static void write_set(nacre_renderer *r, VkDescriptorSet set, VkImageView lm_prev)
{
    VkWriteDescriptorSet w[NACRE_B_COUNT];
    VkDescriptorImageInfo img[NACRE_B_COUNT];
    VkDescriptorBufferInfo ubo = {r->frame_ubo.buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorBufferInfo ssbo = {r->layer_ssbo.buffer, 0, VK_WHOLE_SIZE};
    w[0] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set,
                                  .dstBinding = NACRE_B_FRAME, .descriptorCount = 1,
                                  .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, .pBufferInfo = &ubo};
    w[1] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set,
                                  .dstBinding = NACRE_B_LAYERS, .descriptorCount = 1,
                                  .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, .pBufferInfo = &ssbo};
    const VkImageLayout RO = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, GEN = VK_IMAGE_LAYOUT_GENERAL;
    VkImageView da = r->dummy_array.view, d2 = r->dummy_2d.view;
    VkSampler rep = r->sampler_repeat, clamp = r->sampler_clamp;
    uint32_t n = 2;
#define IMG(binding, sampler, view, layout, storage) \
    write_image(&w[n], &img[n], set, binding, sampler, view, layout, storage), n++
    IMG(NACRE_B_BASE, rep, r->tex.base.view ? r->tex.base.view : da, r->tex.base.view ? RO : GEN, false);
    IMG(NACRE_B_OPACITY, rep, r->tex.opacity.view ? r->tex.opacity.view : da, r->tex.opacity.view ? RO : GEN, false);
    IMG(NACRE_B_NORMAL, rep, r->tex.normal.view ? r->tex.normal.view : da, r->tex.normal.view ? RO : GEN, false);
    IMG(NACRE_B_LIGHTMAPS, clamp, r->use_lightmaps ? r->lm.view : da, GEN, false);
    IMG(NACRE_B_STRETCH, clamp, r->use_stretch ? r->stretch.view : d2, GEN, false);
    IMG(NACRE_B_LM_PREV, clamp, lm_prev ? lm_prev : d2, GEN, false);
    IMG(NACRE_B_LM_OUT, clamp, r->use_lightmaps ? r->lm.view : da, GEN, true);
    IMG(NACRE_B_RAW_LIGHT, clamp, r->use_lightmaps ? r->lm_raw.view : d2, r->use_lightmaps ? RO : GEN, false);
    IMG(NACRE_B_RAW_STRETCH, clamp, r->use_stretch ? r->stretch_raw.view : d2, r->use_stretch ? RO : GEN, false);
    VkImageView d2_lm = r->dummy_2d_f32.view ? r->dummy_2d_f32.view : d2;
    IMG(NACRE_B_STRETCH_OUT, clamp, r->use_stretch ? r->stretch.view : d2_lm, GEN, true);
    bool comp = r->path == NACRE_PATH_COMPUTE;
    for (int i = 0; i < 3; ++i)
        IMG(NACRE_B_GBUF0 + i, clamp, comp ? r->gbuf[i].view : d2, comp ? RO : GEN, false);
    IMG(NACRE_B_OUTPUT, clamp, comp ? r->color.view : d2, GEN, true);
    bool lm = comp && r->lm_own_uv;
    IMG(NACRE_B_GBUF3, clamp, lm ? r->gbuf[3].view : d2, lm ? RO : GEN, false);
    IMG(NACRE_B_GBUF4, clamp, lm ? r->gbuf[4].view : d2, lm ? RO : GEN, false);
#undef IMG
    vkUpdateDescriptorSets(r->ctx->device, n, w, 0, NULL);
}

static nacre_result create_samplers(nacre_renderer *r, nacre_error *err)
{
    VkSamplerCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO, .magFilter = VK_FILTER_LINEAR,
                              .minFilter = VK_FILTER_LINEAR, .mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR,
                              .addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT, .addressModeV = VK_SAMPLER_ADDRESS_MODE_REPEAT,
                              .addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT, .maxLod = VK_LOD_CLAMP_NONE};
    VK_TRY(err, vkCreateSampler(r->ctx->device, &si, NULL, &r->sampler_repeat));
    si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VK_TRY(err, vkCreateSampler(r->ctx->device, &si, NULL, &r->sampler_clamp));
    return NACRE_OK;
}

static nacre_result create_targets(nacre_renderer *r, nacre_error *err)
{
    nacre_result res;
    const VkImageUsageFlags SAMPLED = VK_IMAGE_USAGE_SAMPLED_BIT, STORAGE = VK_IMAGE_USAGE_STORAGE_BIT,
                            ATTACH = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, SRC = VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    uint32_t w = (uint32_t)r->width, h = (uint32_t)r->height, lm = (uint32_t)r->lm_size;
    /* 1x1 stand-ins for bindings a variant never reads; not counted as render targets. */
    if ((res = nacre_image_create(r->ctx, 1, 1, 1, 1, COLOR_FORMAT, SAMPLED | STORAGE, true, &r->dummy_array, err))) return res;
    if ((res = nacre_image_create(r->ctx, 1, 1, 1, 1, COLOR_FORMAT, SAMPLED | STORAGE, false, &r->dummy_2d, err))) return res;
    if (r->lm_format != COLOR_FORMAT &&
        (res = nacre_image_create(r->ctx, 1, 1, 1, 1, r->lm_format, SAMPLED | STORAGE, false, &r->dummy_2d_f32, err))) return res;
    if (r->use_lightmaps) {
        VkFormat lf = r->lm_format;
        const char *lfn = lf == COLOR_FORMAT ? "rgba16f" : "rgba32f";
        if ((res = make_target(r, "lightmap-raster", lm, lm, 1, lf, ATTACH | SAMPLED, false, &r->lm_raw, lfn, err))) return res;
        if ((res = make_target(r, "lightmaps", lm, lm, (uint32_t)r->layer_count, lf, SAMPLED | STORAGE | SRC,
                               true, &r->lm, lfn, err))) return res;
        for (int k = 0; k < r->layer_count; ++k)
            if ((res = nacre_image_view_create(r->ctx, &r->lm, VK_IMAGE_VIEW_TYPE_2D, (uint32_t)k, 1, &r->lm_layer_views[k], err)))
                return res;
        if (r->use_stretch) {
            if ((res = make_target(r, "stretch-raster", lm, lm, 1, lf, ATTACH | SAMPLED, false, &r->stretch_raw, lfn, err))) return res;
            if ((res = make_target(r, "stretch", lm, lm, 1, lf, SAMPLED | STORAGE, false, &r->stretch, lfn, err))) return res;
        }
    }
    if (r->path == NACRE_PATH_COMPUTE) {
        if ((res = make_target(r, "color", w, h, 1, COLOR_FORMAT, STORAGE | SRC, false, &r->color, "rgba16f", err))) return res;
        static const char *names[3] = {"gbuffer-uv-density", "gbuffer-position", "gbuffer-frame"};
        for (int i = 0; i < 3; ++i)
            if ((res = make_target(r, names[i], w, h, 1, GBUF_FORMAT, ATTACH | SAMPLED, false, &r->gbuf[i], "rgba32f", err))) return res;
        if (r->lm_own_uv &&
            ((res = make_target(r, "gbuffer-lightmap-uv", w, h, 1, GBUF_LM_UV_FORMAT, ATTACH | SAMPLED, false, &r->gbuf[3],
                                "rg32f", err)) ||
             (res = make_target(r, "gbuffer-lightmap-frame", w, h, 1, GBUF_LM_FRAME_FORMAT, ATTACH | SAMPLED, false,
                                &r->gbuf[4], "rgba16f", err))))
            return res;
        r->color_layout = VK_IMAGE_LAYOUT_GENERAL;
    } else {
        if ((res = make_target(r, "color", w, h, 1, COLOR_FORMAT, ATTACH | SRC, false, &r->color, "rgba16f", err))) return res;
        r->color_layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    if ((res = make_target(r, "depth", w, h, 1, VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, false,
                           &r->depth, "d32f", err))) return res;
    for (uint32_t i = 0; i < r->stats.target_count; ++i) r->stats.target_bytes += r->stats.targets[i].bytes;

    /* Images that live in GENERAL get there once. */
    VkCommandBuffer cmd;
    if ((res = nacre_cmd_begin(r->ctx, &cmd, err))) return res;
    nacre_gpu_image *general[] = {&r->dummy_array, &r->dummy_2d, &r->dummy_2d_f32, &r->lm, &r->stretch};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(general); ++i)
        if (general[i]->image)
            nacre_barrier_image(cmd, general[i]->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, 0,
                                VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                                VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT, 0, 1);
    return nacre_cmd_submit_wait(r->ctx, cmd, err);
}

static nacre_result create_descriptors(nacre_renderer *r, nacre_error *err)
{
    uint32_t sets = (uint32_t)r->layer_count + 1;
    VkDescriptorPoolSize sizes[4] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sets},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, sets},
                                     {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sets * 14},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, sets * 3}};
    VkDescriptorPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, .maxSets = sets,
                                     .poolSizeCount = 4, .pPoolSizes = sizes};
    VK_TRY(err, vkCreateDescriptorPool(r->ctx->device, &pi, NULL, &r->pool));
    VkDescriptorSetLayout layouts[NACRE_MAX_LAYERS + 1];
    for (uint32_t i = 0; i < sets; ++i) layouts[i] = r->ctx->set_layout;
    VkDescriptorSet all[NACRE_MAX_LAYERS + 1];
    VkDescriptorSetAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, .descriptorPool = r->pool,
                                      .descriptorSetCount = sets, .pSetLayouts = layouts};
    VK_TRY(err, vkAllocateDescriptorSets(r->ctx->device, &ai, all));
    r->set_main = all[0];
    write_set(r, r->set_main, VK_NULL_HANDLE);
    /* One set per propagation step, whose LM_PREV is the layer above's light map alone. */
    for (int k = 1; k < r->layer_count; ++k) {
        r->set_prop[k] = all[k];
        write_set(r, all[k], r->use_lightmaps ? r->lm_layer_views[k - 1] : VK_NULL_HANDLE);
    }
    return NACRE_OK;
}

/* A material must hold what the file format allows (docs/materials.md) before any of it reaches
 * the shaders: materials built or edited in memory get the checks parsed ones had, since a NaN,
 * an infinity or a negative depth turns whole images into NaN and a light-map size of 0 crashes
 * the driver. The light-map size alone is wider than in files: 1 to the device's image limit. */
static bool in_range(double v, double lo, double hi) { return v >= lo && v <= hi; } /* false for NaN */

static nacre_result bad_field(nacre_error *err, int layer, const char *field, double v, double lo, double hi)
{
    char where[24] = "";
    if (layer >= 0) snprintf(where, sizeof where, "layer %d ", layer);
    return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: %s%s is %g, outside [%g, %g]", where, field, v, lo,
                     hi);
}

#define NACRE_FIELD(v, lo, hi, layer, name) \
    do { if (!in_range((v), (lo), (hi))) return bad_field(err, (layer), (name), (v), (lo), (hi)); } while (0)

static nacre_result check_material(const nacre_context *ctx, const nacre_material *m, nacre_error *err)
{
    if ((unsigned)m->lighting >= NACRE_LIGHTING_COUNT)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: lighting mode %d is not one of 0..%d",
                         (int)m->lighting, NACRE_LIGHTING_COUNT - 1);
    static const int taps[] = {1, 4, 8, 12, 16, 32, 64};
    bool taps_ok = false;
    for (size_t i = 0; i < NACRE_ARRAY_LEN(taps); ++i) taps_ok = taps_ok || m->taps == taps[i];
    if (!taps_ok)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: taps is %d; it must be 1, 4, 8, 12, 16, 32 or 64",
                         m->taps);
    NACRE_FIELD(m->lightmap_size, 1, ctx->props.limits.maxImageDimension2D, -1, "lightmap_size");
    NACRE_FIELD(m->specular_strength, 0, 1000, -1, "specular strength");
    NACRE_FIELD(m->specular_power, 1, 10000, -1, "specular power");
    NACRE_FIELD(m->view_falloff_m, 0, 1e6, -1, "view_falloff_m");
    NACRE_FIELD(m->blur_per_depth, 0, 1000, -1, "blur_per_depth");
    for (int c = 0; c < 3; ++c) NACRE_FIELD(m->ambient[c], 0, 1000, -1, "ambient");
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        for (int c = 0; c < 3; ++c) {
            NACRE_FIELD(l->base_color[c], 0, 1, k, "base_color");
            NACRE_FIELD(l->tint[c], 0, 1, k, "tint");
        }
        NACRE_FIELD(l->opacity, 0, 1, k, "opacity");
        NACRE_FIELD(l->normal_strength, 0, 10, k, "normal_strength");
        NACRE_FIELD(l->depth_m, 0, 1e6, k, "depth_m");
        NACRE_FIELD(l->blur, 0, 1000, k, "blur");
    }
    return NACRE_OK;
}
#undef NACRE_FIELD

nacre_result nacre_renderer_create(nacre_context *ctx, const nacre_renderer_desc *desc, nacre_renderer **out,
                                   nacre_error *err)
{
    *out = NULL;
    if (!ctx || !desc || !desc->material || !desc->mesh)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_renderer_create needs a context, a material and a mesh");
    const nacre_material *m = desc->material;
    const nacre_mesh *mesh = desc->mesh;
    if (m->layer_count < 1 || m->layer_count > NACRE_MAX_LAYERS)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material has %d layers (1..%d)", m->layer_count, NACRE_MAX_LAYERS);
    nacre_result checked = check_material(ctx, m, err);
    if (checked != NACRE_OK) return checked;
    if (mesh->index_count < 3 || mesh->vertex_count < 3)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "mesh \"%s\" has no triangles", mesh->name ? mesh->name : "?");
    if (m->lighting == NACRE_LIGHTING_LIGHTMAP && mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE)
        return NACRE_ERR(err, NACRE_ERROR_MESH,
                         "mesh \"%s\" cannot have unique light maps, which lighting \"lightmap\" needs: %s (give it a "
                         "unique TEXCOORD_1, or use lighting \"normal-taps\" or \"blurred-normal\")",
                         mesh->name ? mesh->name : "?", mesh->lightmap_problem);
    int w = desc->width > 0 ? desc->width : 512, h = desc->height > 0 ? desc->height : 512;
    if (w > 16384 || h > 16384)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "image size %dx%d is larger than 16384 on a side", w, h);
    nacre_renderer *r = calloc(1, sizeof *r);
    if (!r) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    r->ctx = ctx;
    r->width = w, r->height = h;
    r->path = desc->path;
    if (r->path == NACRE_PATH_AUTO)
        r->path = ctx->props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? NACRE_PATH_FRAGMENT : NACRE_PATH_COMPUTE;
    r->layer_count = m->layer_count;
    r->taps = m->taps;
    r->lm_size = m->lightmap_size;
    r->lighting = m->lighting;
    r->use_lightmaps = m->lighting == NACRE_LIGHTING_LIGHTMAP;
    /* A light-map UV of its own needs the stretch map: it holds UV0 for the layer maps, and the
     * light-map density changes from island to island. */
    r->lm_own_uv = r->use_lightmaps && mesh->lightmap_uv != NACRE_LIGHTMAP_UV_UV0;
    r->use_stretch = r->use_lightmaps && (!mesh->uv_density_uniform || r->lm_own_uv);
    if (r->lm_own_uv && r->path == NACRE_PATH_COMPUTE && ctx->props.limits.maxColorAttachments < 5) {
        free(r);
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "the compute path needs 5 colour attachments for mesh \"%s\"'s own light-map UV; the "
                         "device has %u: use the fragment path",
                         mesh->name ? mesh->name : "?", ctx->props.limits.maxColorAttachments);
    }
    r->lm_format = desc->lightmap_precision == NACRE_LIGHTMAP_FLOAT ? VK_FORMAT_R32G32B32A32_SFLOAT : COLOR_FORMAT;
    memcpy(r->bounds_min, mesh->bounds_min, sizeof r->bounds_min);
    memcpy(r->bounds_max, mesh->bounds_max, sizeof r->bounds_max);
    memcpy(r->density_mean, mesh->uv_density_mean, sizeof r->density_mean);
    memcpy(r->ambient, m->ambient, sizeof r->ambient);
    r->spec_strength = m->specular_strength;
    r->spec_power = m->specular_power;
    r->blur_per_depth = m->blur_per_depth;

    nacre_stats *s = &r->stats;
    snprintf(s->device, sizeof s->device, "%s", ctx->props.deviceName);
    snprintf(s->device_type, sizeof s->device_type, "%s", nacre_context_device_type(ctx));
    snprintf(s->path, sizeof s->path, "%s", r->path == NACRE_PATH_COMPUTE ? "compute" : "fragment");
    snprintf(s->lighting, sizeof s->lighting, "%s", nacre_lighting_name(m->lighting));
    s->layer_count = m->layer_count;
    s->taps = m->taps;
    s->width = w, s->height = h;

    nacre_result res;
    VkDevice dev = ctx->device;
    if ((res = nacre_textures_load(r, m, err))) goto fail;
    fill_layers(r, m);
    if ((res = upload_mesh(r, mesh, err))) goto fail;
    if ((res = nacre_buffer_create(ctx, sizeof(struct FrameBlock), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, &r->frame_ubo, err))) goto fail;
    if ((res = nacre_buffer_create(ctx, sizeof(struct GpuLayer) * (size_t)m->layer_count, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                   true, &r->layer_ssbo, err))) goto fail;
    memcpy(r->layer_ssbo.mapped, r->layers, sizeof(struct GpuLayer) * (size_t)m->layer_count);
    if ((res = create_samplers(r, err))) goto fail;
    if ((res = create_targets(r, err))) goto fail;
    if ((res = create_descriptors(r, err))) goto fail;
    if (r->use_lightmaps) {
        if ((res = get_pipeline(r, NACRE_PROG_LIGHTMAP, &r->p_lightmap, err))) goto fail;
        if ((res = get_pipeline(r, NACRE_PROG_DILATE, &r->p_dilate, err))) goto fail;
        if (r->layer_count > 1 && (res = get_pipeline(r, NACRE_PROG_PROPAGATE, &r->p_propagate, err))) goto fail;
    }
    if (r->path == NACRE_PATH_COMPUTE) {
        if ((res = get_pipeline(r, NACRE_PROG_GBUFFER, &r->p_gbuffer, err))) goto fail;
        if ((res = get_pipeline(r, NACRE_PROG_COMPOSITE_COMP, &r->p_composite, err))) goto fail;
    } else {
        if ((res = get_pipeline(r, NACRE_PROG_COMPOSITE_FRAG, &r->p_composite, err))) goto fail;
    }
    VkQueryPoolCreateInfo qi = {.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO, .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                .queryCount = 2 * NACRE_STATS_MAX_PASSES};
    if (vkCreateQueryPool(dev, &qi, NULL, &r->queries) != VK_SUCCESS) { res = NACRE_ERR(err, NACRE_ERROR_VULKAN, "vkCreateQueryPool failed"); goto fail; }
    VkCommandBufferAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, .commandPool = ctx->cmd_pool,
                                      .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 1};
    if (vkAllocateCommandBuffers(dev, &ai, &r->cmd) != VK_SUCCESS) { res = NACRE_ERR(err, NACRE_ERROR_VULKAN, "vkAllocateCommandBuffers failed"); goto fail; }
    VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    if (vkCreateFence(dev, &fi, NULL, &r->fence) != VK_SUCCESS) { res = NACRE_ERR(err, NACRE_ERROR_VULKAN, "vkCreateFence failed"); goto fail; }
    *out = r;
    return NACRE_OK;
fail:
    nacre_renderer_destroy(r);
    return res;
}

void nacre_renderer_destroy(nacre_renderer *r)
{
    if (!r) return;
    nacre_context *ctx = r->ctx;
    VkDevice dev = ctx->device;
    vkDeviceWaitIdle(dev);
    if (r->fence) vkDestroyFence(dev, r->fence, NULL);
    if (r->cmd) vkFreeCommandBuffers(dev, ctx->cmd_pool, 1, &r->cmd);
    if (r->queries) vkDestroyQueryPool(dev, r->queries, NULL);
    if (r->pool) vkDestroyDescriptorPool(dev, r->pool, NULL);
    if (r->sampler_repeat) vkDestroySampler(dev, r->sampler_repeat, NULL);
    if (r->sampler_clamp) vkDestroySampler(dev, r->sampler_clamp, NULL);
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k)
        if (r->lm_layer_views[k]) vkDestroyImageView(dev, r->lm_layer_views[k], NULL);
    nacre_gpu_image *imgs[] = {&r->dummy_array, &r->dummy_2d, &r->dummy_2d_f32, &r->lm, &r->lm_raw, &r->stretch_raw, &r->stretch,
                               &r->color, &r->depth, &r->gbuf[0], &r->gbuf[1], &r->gbuf[2], &r->gbuf[3], &r->gbuf[4]};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(imgs); ++i) nacre_gpu_image_destroy(ctx, imgs[i]);
    nacre_textures_destroy(r);
    nacre_buffer *bufs[] = {&r->vertices, &r->indices, &r->frame_ubo, &r->layer_ssbo};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(bufs); ++i) nacre_buffer_destroy(ctx, bufs[i]);
    free(r);
}

static void fill_frame(const nacre_renderer *r, const nacre_frame_desc *f, struct FrameBlock *fb)
{
    memset(fb, 0, sizeof *fb);
    float eye[3];
    nacre_camera_eval(&f->camera, r->bounds_min, r->bounds_max, r->width, r->height, fb->view_proj.m, eye);
    fb->eye = (nacre_gpu_vec4){eye[0], eye[1], eye[2], 1};
    int n = f->light_count;
    if (n > NACRE_MAX_LIGHTS) n = NACRE_MAX_LIGHTS;
    nacre_light def = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1};
    if (n <= 0) {
        nacre_light_direction(35, 40, def.direction);
        n = 1;
    }
    for (int i = 0; i < n; ++i) {
        const nacre_light *l = f->light_count > 0 ? &f->lights[i] : &def;
        float c[3] = {l->color[0], l->color[1], l->color[2]};
        if (c[0] == 0 && c[1] == 0 && c[2] == 0) c[0] = c[1] = c[2] = 1;
        float in = l->intensity != 0 ? l->intensity : 1;
        if (!isfinite(in)) in = 0;
        if (l->type == NACRE_LIGHT_POINT) {
            fb->light_pos[i] = (nacre_gpu_vec4){l->position[0], l->position[1], l->position[2], 1};
        } else {
            float d[3] = {l->direction[0], l->direction[1], l->direction[2]};
            float len = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (!(len > 1e-12f) || !isfinite(len)) d[0] = d[2] = 0, d[1] = 1, len = 1;
            fb->light_pos[i] = (nacre_gpu_vec4){d[0] / len, d[1] / len, d[2] / len, 0};
        }
        fb->light_color[i] = (nacre_gpu_vec4){c[0] * in, c[1] * in, c[2] * in, 0};
    }
    fb->ambient = (nacre_gpu_vec4){r->ambient[0], r->ambient[1], r->ambient[2], 0};
    fb->density = (nacre_gpu_vec4){r->density_mean[0], r->density_mean[1], (float)r->lm_size, (float)n};
    fb->spec = (nacre_gpu_vec4){r->spec_strength, r->spec_power, 0, 0};
    fb->misc = (nacre_gpu_vec4){r->blur_per_depth, (float)r->width, (float)r->height, 0};
}

static bool lights_equal(const struct FrameBlock *a, const struct FrameBlock *b)
{
    return memcmp(a->light_pos, b->light_pos, sizeof a->light_pos) == 0 &&
           memcmp(a->light_color, b->light_color, sizeof a->light_color) == 0 &&
           memcmp(&a->density, &b->density, sizeof a->density) == 0;
}

/* The light loops are unrolled to the frame's light count (NACRE_SC_LIGHTS), so a frame with
 * another count switches to the pipelines built for it (from the context cache after the first
 * time: only a new count compiles). */
static nacre_result follow_light_count(nacre_renderer *r, uint32_t lights, nacre_error *err)
{
    uint32_t before = r->spec[NACRE_SC_LIGHTS];
    if (lights == before) return NACRE_OK;
    r->spec[NACRE_SC_LIGHTS] = lights;
    VkPipeline lm = r->p_lightmap, comp = r->p_composite;
    nacre_result res = NACRE_OK;
    if (r->use_lightmaps) res = get_pipeline(r, NACRE_PROG_LIGHTMAP, &lm, err);
    if (res == NACRE_OK)
        res = get_pipeline(r, r->path == NACRE_PATH_COMPUTE ? NACRE_PROG_COMPOSITE_COMP : NACRE_PROG_COMPOSITE_FRAG,
                           &comp, err);
    /* Both or neither: a failed build leaves the renderer as it was, to try again next frame. */
    if (res != NACRE_OK) r->spec[NACRE_SC_LIGHTS] = before;
    else r->p_lightmap = lm, r->p_composite = comp;
    return res;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

nacre_result nacre_renderer_render(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err)
{
    nacre_frame_desc def = {0};
    struct FrameBlock fb;
    fill_frame(r, frame ? frame : &def, &fb);
    nacre_result res = follow_light_count(r, (uint32_t)fb.density.w, err);
    if (res != NACRE_OK) return res;
    bool update = r->use_lightmaps && (!r->lightmaps_valid || !lights_equal(&fb, &r->last_lit));
    memcpy(r->frame_ubo.mapped, &fb, sizeof fb);
    double t0 = now_ms();
    VK_TRY(err, vkResetCommandBuffer(r->cmd, 0));
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    VK_TRY(err, vkBeginCommandBuffer(r->cmd, &bi));
    nacre_record_frame(r, update);
    VK_TRY(err, vkEndCommandBuffer(r->cmd));
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &r->cmd};
    VK_TRY(err, vkResetFences(r->ctx->device, 1, &r->fence));
    VK_TRY(err, vkQueueSubmit(r->ctx->queue, 1, &si, r->fence));
    VK_TRY(err, vkWaitForFences(r->ctx->device, 1, &r->fence, VK_TRUE, UINT64_MAX));
    double cpu_ms = now_ms() - t0;

    uint64_t ts[2 * NACRE_STATS_MAX_PASSES];
    uint32_t q = 2 * r->frame_pass_count;
    VK_TRY(err, vkGetQueryPoolResults(r->ctx->device, r->queries, 0, q, sizeof ts, ts, sizeof ts[0],
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    nacre_stats *s = &r->stats;
    double frame_ms = 0, period = r->ctx->timestamp_period_ns;
    for (uint32_t i = 0; i < r->frame_pass_count; ++i) {
        double ms = (double)(ts[2 * i + 1] - ts[2 * i]) * period * 1e-6;
        nacre_pass_stats *p = &s->passes[r->frame_pass_stat[i]];
        p->runs++;
        p->last_ms = ms;
        p->total_ms += ms;
        frame_ms += ms;
    }
    if (s->frames < NACRE_STATS_MAX_FRAMES) {
        s->frame_ms[s->frames] = frame_ms;
        s->cpu_frame_ms[s->frames] = cpu_ms;
    }
    s->frames++;
    if (update) {
        s->lightmap_updates++;
        r->last_lit = fb;
        r->lightmaps_valid = true;
    }
    r->has_frame = true;
    s->validation_errors = r->ctx->validation_errors;
    return NACRE_OK;
}

nacre_result nacre_renderer_update_vertices(nacre_renderer *r, const nacre_vertex *vertices, uint32_t count,
                                            nacre_error *err)
{
    size_t bytes = (size_t)count * sizeof *vertices;
    if (!r || !vertices || bytes != (size_t)r->vertices.size)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "update_vertices: %u vertices given, the mesh has %zu",
                         count, r ? (size_t)r->vertices.size / sizeof *vertices : 0);
    /* Host-visible and coherent; render waited for the last frame, so the GPU is not reading it. */
    memcpy(r->vertices.mapped, vertices, bytes);
    return NACRE_OK;
}

const nacre_stats *nacre_renderer_stats(const nacre_renderer *r) { return &r->stats; }

nacre_result nacre_renderer_read_image(nacre_renderer *r, nacre_image *out, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    if (!r->has_frame) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no frame has been rendered yet");
    return nacre_image_readback(r->ctx, &r->color, 0, r->color_layout, out, err);
}

nacre_result nacre_renderer_read_lightmap(nacre_renderer *r, int layer, nacre_image *out, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    if (!r->use_lightmaps)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "lighting mode %s has no light maps", nacre_lighting_name(r->lighting));
    if (layer < 0 || layer >= r->layer_count)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "layer %d out of range 0..%d", layer, r->layer_count - 1);
    if (!r->lightmaps_valid) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no frame has been rendered yet");
    return nacre_image_readback(r->ctx, &r->lm, (uint32_t)layer, VK_IMAGE_LAYOUT_GENERAL, out, err);
}

nacre_vk_image_info nacre_renderer_vk_color(const nacre_renderer *r)
{
    return (nacre_vk_image_info){r->color.image, r->color.view, r->color.format, r->color_layout,
                                 r->color.width, r->color.height};
}

nacre_vk_image_info nacre_renderer_vk_lightmaps(const nacre_renderer *r)
{
    return (nacre_vk_image_info){r->lm.image, r->lm.view, r->lm.format, VK_IMAGE_LAYOUT_GENERAL, r->lm.width,
                                 r->lm.height};
}
