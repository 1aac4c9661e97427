/* One object of a renderer: exactly the GPU resources its material needs on its mesh. What a
 * material does not use (light maps in the optimized modes, the stretch map on uniformly mapped
 * meshes, map arrays no layer references) is never created. Objects whose variants are equal
 * share pipelines through the context's cache. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/pyramid.h"
#include "nacre/scene.h"
#include "renderer.h"
#include "skin.h"
#include "uv_seams.h"
#include "variant.h"

static const VkFormat COLOR_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;
static const VkFormat GBUF_FORMAT = VK_FORMAT_R32G32B32A32_SFLOAT;
/* Light-map UV (float: texel positions) and its 2x2 (half: offsets), when the mesh has its own. */
static const VkFormat GBUF_LM_UV_FORMAT = VK_FORMAT_R32G32_SFLOAT, GBUF_LM_FRAME_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;
/* The vertex colour (NACRE_SURFACE_VERTEX_COLOR): half floats hold [0, 1] to 1/2048. */
static const VkFormat GBUF_COLOR_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;

static void note_pipeline(nacre_renderer *r, nacre_object *o, const nacre_variant_key *key, bool built)
{
    char line[128];
    const uint32_t *k = key->spec;
    char shadows[24] = "";
    if (k[NACRE_SC_SHADOWS]) snprintf(shadows, sizeof shadows, " shadows=%x", k[NACRE_SC_SHADOWS]);
    snprintf(line, sizeof line, "%s layers=%u taps=%u lighting=%u maps=%x/%x/%x spec=%u stretch=%u lights=%u%s%s%s",
             nacre_program_name(key->program), k[NACRE_SC_LAYERS], k[NACRE_SC_TAPS], k[NACRE_SC_LIGHTING],
             k[NACRE_SC_BASE_LO], k[NACRE_SC_OPMAP_LO], k[NACRE_SC_NORMAL_LO], k[NACRE_SC_SPECULAR],
             k[NACRE_SC_STRETCH], k[NACRE_SC_LIGHTS], k[NACRE_SC_LM_UV] ? " lm_uv=own" : "", shadows,
             built ? "" : " (cached)");
    nacre_stats *s = &r->stats;
    if (s->pipeline_count < NACRE_STATS_MAX_PIPELINES) snprintf(s->pipelines[s->pipeline_count++], sizeof line, "%s", line);
    nacre_object_stats *os = o->stats;
    if (os && os->pipeline_count < NACRE_STATS_MAX_PIPELINES)
        snprintf(os->pipelines[os->pipeline_count++], sizeof line, "%s", line);
}

static nacre_result get_pipeline_for(nacre_renderer *r, nacre_object *o, nacre_program prog, VkFormat color,
                                     VkFormat depth, VkPipeline *out, nacre_error *err)
{
    nacre_variant_targets t = {r->lm_format, color, GBUF_FORMAT, GBUF_LM_UV_FORMAT, GBUF_LM_FRAME_FORMAT, o->use_stretch,
                               depth, GBUF_COLOR_FORMAT, r->ctx->conservative.draws};
    nacre_variant_key key = nacre_variant_key_make(o->spec, prog, &t);
    bool built;
    nacre_result res = nacre_pipeline_get(r->ctx, &key, out, &built, err);
    if (res == NACRE_OK) note_pipeline(r, o, &key, built);
    return res;
}

static nacre_result get_pipeline(nacre_renderer *r, nacre_object *o, nacre_program prog, VkPipeline *out,
                                 nacre_error *err)
{
    return get_pipeline_for(r, o, prog, COLOR_FORMAT, VK_FORMAT_D32_SFLOAT, out, err);
}

static nacre_result make_target_mips(nacre_renderer *r, nacre_object *o, const char *name, uint32_t w, uint32_t h,
                                     uint32_t layers, uint32_t mips, VkFormat fmt, VkImageUsageFlags usage, bool array,
                                     nacre_gpu_image *img, const char *fmt_name, nacre_error *err)
{
    nacre_result res = nacre_image_create(r->ctx, w, h, layers, mips, fmt, usage, array, img, err);
    if (res != NACRE_OK) return res;
    /* The totals name each object's targets after it once a scene has several. */
    char full[48];
    if (r->object_count > 1) snprintf(full, sizeof full, "%.20s/%s", o->stats->name, name);
    else snprintf(full, sizeof full, "%s", name);
    nacre_stats_add_target(&r->stats, full, img, fmt_name);
    nacre_object_stats_add_target(o->stats, name, img, fmt_name);
    o->target_bytes += img->bytes;
    return NACRE_OK;
}

/* The two G-buffer targets of own light-map UVs on the compute path, shared by the renderer's
 * objects: made by the first object that needs them (here, below renderer.c, which never calls
 * back into object.c's callers). */
static nacre_result gbuffer_extra(nacre_renderer *r, int first, int count, const char *const *names,
                                  const char *const *formats, const VkFormat *fmt, nacre_error *err)
{
    if (r->gbuf[first].image) return NACRE_OK;
    for (int i = 0; i < count; ++i) {
        nacre_gpu_image *img = &r->gbuf[first + i];
        const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
        nacre_result res =
            nacre_image_create(r->ctx, (uint32_t)r->width, (uint32_t)r->height, 1, 1, fmt[i], usage, false, img, err);
        if (res != NACRE_OK) return res;
        nacre_stats_add_target(&r->stats, names[i], img, formats[i]);
    }
    return NACRE_OK;
}

static nacre_result gbuffer_lm(nacre_renderer *r, nacre_error *err)
{
    static const char *names[2] = {"gbuffer-lightmap-uv", "gbuffer-lightmap-frame"}, *formats[2] = {"rg32f", "rgba16f"};
    const VkFormat fmt[2] = {GBUF_LM_UV_FORMAT, GBUF_LM_FRAME_FORMAT};
    return gbuffer_extra(r, 3, 2, names, formats, fmt, err);
}

/* The vertex colour's target (gbuf 5), likewise made by the first object whose composite reads it. */
static nacre_result gbuffer_color(nacre_renderer *r, nacre_error *err)
{
    static const char *names[1] = {"gbuffer-vertex-color"}, *formats[1] = {"rgba16f"};
    const VkFormat fmt[1] = {GBUF_COLOR_FORMAT};
    return gbuffer_extra(r, 5, 1, names, formats, fmt, err);
}

static nacre_result make_target(nacre_renderer *r, nacre_object *o, const char *name, uint32_t w, uint32_t h,
                                uint32_t layers, VkFormat fmt, VkImageUsageFlags usage, bool array, nacre_gpu_image *img,
                                const char *fmt_name, nacre_error *err)
{
    return make_target_mips(r, o, name, w, h, layers, 1, fmt, usage, array, img, fmt_name, err);
}

static nacre_result upload_mesh(nacre_renderer *r, nacre_object *o, const nacre_mesh *mesh, nacre_error *err)
{
    const uint32_t lm_count = mesh->lm_index_count > mesh->index_count ? mesh->lm_index_count : mesh->index_count;
    size_t vb = (size_t)mesh->vertex_count * sizeof(nacre_vertex), ib = (size_t)lm_count * 4;
    nacre_result res;
    /* Host-visible vertex data: the meshes are small, and lavapipe has one memory anyway. */
    if ((res = nacre_buffer_create(r->ctx, vb, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true,
                                   &o->vertices, err))) return res;
    if ((res = nacre_buffer_create(r->ctx, ib, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true, &o->indices, err))) return res;
    memcpy(o->vertices.mapped, mesh->vertices, vb);
    memcpy(o->indices.mapped, mesh->indices, ib);
    o->index_count = mesh->index_count;
    o->skirt_index_count = lm_count - mesh->index_count;
    o->mesh_info = *mesh;
    o->mesh_info.name = NULL, o->mesh_info.vertices = NULL, o->mesh_info.indices = NULL;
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

/* lm_prev: the light map a step propagates (NULL: none); tmp_in, tmp_out: the propagation
 * temporary's sampled and storage views (NULL: the whole temporary, or a stand-in); lm_read:
 * the light maps the composite reads (NULL: o->lm). */
static void write_set(nacre_renderer *r, nacre_object *o, VkDescriptorSet set, VkImageView lm_prev, VkImageView tmp_in,
                      VkImageView tmp_out, VkImageView lm_read)
{
    VkWriteDescriptorSet w[NACRE_B_COUNT];
    VkDescriptorImageInfo img[NACRE_B_COUNT];
    /* Dynamic: each frame slot's block at its own offset. */
    VkDescriptorBufferInfo ubo = {o->frame_ubo.buffer, 0, sizeof(struct FrameBlock)};
    VkDescriptorBufferInfo ssbo = {o->layer_ssbo.buffer, 0, VK_WHOLE_SIZE};
    w[0] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set,
                                  .dstBinding = NACRE_B_FRAME, .descriptorCount = 1,
                                  .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, .pBufferInfo = &ubo};
    w[1] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set,
                                  .dstBinding = NACRE_B_LAYERS, .descriptorCount = 1,
                                  .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, .pBufferInfo = &ssbo};
    const VkImageLayout RO = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, GEN = VK_IMAGE_LAYOUT_GENERAL;
    VkImageView da = r->dummy_array.view, d2 = r->dummy_2d.view;
    VkSampler rep = r->sampler_repeat, clamp = r->sampler_clamp;
    uint32_t n = 2;
#define IMG(binding, sampler, view, layout, storage) \
    write_image(&w[n], &img[n], set, binding, sampler, view, layout, storage), n++
    IMG(NACRE_B_BASE, rep, o->tex.base.view ? o->tex.base.view : da, o->tex.base.view ? RO : GEN, false);
    IMG(NACRE_B_OPACITY, rep, o->tex.opacity.view ? o->tex.opacity.view : da, o->tex.opacity.view ? RO : GEN, false);
    IMG(NACRE_B_NORMAL, rep, o->tex.normal.view ? o->tex.normal.view : da, o->tex.normal.view ? RO : GEN, false);
    IMG(NACRE_B_LIGHTMAPS, clamp, o->use_lightmaps ? (lm_read ? lm_read : o->lm.view) : da, GEN, false);
    IMG(NACRE_B_STRETCH, clamp, o->use_stretch ? o->stretch.view : d2, GEN, false);
    IMG(NACRE_B_LM_PREV, clamp, lm_prev ? lm_prev : d2, GEN, false);
    IMG(NACRE_B_LM_OUT, clamp, o->use_lightmaps ? o->lm.view : da, GEN, true);
    IMG(NACRE_B_RAW_LIGHT, clamp, o->use_lightmaps ? o->lm_raw.view : d2, o->use_lightmaps ? RO : GEN, false);
    IMG(NACRE_B_RAW_STRETCH, clamp, o->use_stretch ? o->stretch_raw.view : d2, o->use_stretch ? RO : GEN, false);
    VkImageView d2_lm = r->dummy_2d_f32.view ? r->dummy_2d_f32.view : d2;
    IMG(NACRE_B_STRETCH_OUT, clamp, o->use_stretch ? o->stretch.view : d2_lm, GEN, true);
    bool comp = r->path == NACRE_PATH_COMPUTE && !r->embedded;
    for (int i = 0; i < 3; ++i)
        IMG(NACRE_B_GBUF0 + i, clamp, comp ? r->gbuf[i].view : d2, comp ? RO : GEN, false);
    IMG(NACRE_B_OUTPUT, clamp, comp ? r->color.view : d2, GEN, true);
    bool lm = comp && o->lm_own_uv;
    IMG(NACRE_B_GBUF3, clamp, lm ? r->gbuf[3].view : d2, lm ? RO : GEN, false);
    IMG(NACRE_B_GBUF4, clamp, lm ? r->gbuf[4].view : d2, lm ? RO : GEN, false);
    bool vc = comp && o->params.vertex_color;
    IMG(NACRE_B_GBUF5, clamp, vc ? r->gbuf[5].view : d2, vc ? RO : GEN, false);
    VkImageView tmp = o->prop_tmp.view ? o->prop_tmp.view : da;
    IMG(NACRE_B_PROP_TMP, clamp, tmp_in ? tmp_in : tmp, GEN, false);
    IMG(NACRE_B_PROP_TMP_OUT, clamp, tmp_out ? tmp_out : tmp, GEN, true);
    bool sh = r->shadow.map.view != VK_NULL_HANDLE;
    IMG(NACRE_B_SHADOW, sh ? r->shadow.sampler : clamp, sh ? r->shadow.map.view : da, sh ? RO : GEN, false);
    bool env = r->env_radiance.view != VK_NULL_HANDLE;
    IMG(NACRE_B_ENV_RADIANCE, env ? r->env_sampler : rep, env ? r->env_radiance.view : d2, env ? RO : GEN, false);
    IMG(NACRE_B_ENV_DFG, clamp, env ? r->env_dfg.view : d2, env ? RO : GEN, false);
    IMG(NACRE_B_CHART, r->sampler_nearest, o->charts.view ? o->charts.view : r->dummy_2d_u32.view, o->charts.view ? RO : GEN,
        false);
#undef IMG
    vkUpdateDescriptorSets(r->ctx->device, n, w, 0, NULL);
}

/* The top level each propagation step reads (propagation "pyramid"): its largest radius as a
 * sigma (r/2) in texels at the smallest metres per UV the stretch map can hold (the vertices'
 * light-map density: the map interpolates between them), 1% over for its half-float rounding. */
static void pyramid_tops(nacre_object *o, const nacre_mesh *mesh)
{
    double dmin = fmin(o->params.density_mean[0], o->params.density_mean[1]);
    for (uint32_t i = 0; o->use_stretch && i < mesh->vertex_count; ++i)
        for (int a = 0; a < 2; ++a)
            if (mesh->vertices[i].lm_density[a] > 1e-9f) dmin = fmin(dmin, mesh->vertices[i].lm_density[a]);
    dmin = fmax(dmin, 1e-9);
    o->pyr_top_max = 0;
    for (int k = 1; k < o->layer_count; ++k) {
        const struct PassPush *pk = &o->params.propagate[k];
        double rmax = fmax(pk->radius_m.x, fmax(pk->radius_m.y, pk->radius_m.z));
        int top = (pk->flags & 1) ? 0 : nacre_pyramid_top(o->lm_size, 1.01 * 0.5 * rmax * o->lm_size / dmin);
        o->pyr_top[k] = top < NACRE_PYR_MAX_LEVELS ? top : NACRE_PYR_MAX_LEVELS - 1;
        if (o->pyr_top[k] > o->pyr_top_max) o->pyr_top_max = o->pyr_top[k];
    }
}

static nacre_result mip_view(nacre_renderer *r, const nacre_gpu_image *img, uint32_t base, uint32_t count,
                             VkImageView *out, nacre_error *err)
{
    VkImageViewCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = img->image,
                                .viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY, .format = img->format,
                                .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, base, count, 0, img->layers}};
    VK_TRY(err, vkCreateImageView(r->ctx->device, &vi, NULL, out));
    return NACRE_OK;
}

/* The pyramid (rgba32f: it is read with bilinear and trilinear taps), views of each level and
 * of levels 0..t (a step reads no level it did not build), every mip in GENERAL. */
static nacre_result create_pyramid(nacre_renderer *r, nacre_object *o, nacre_error *err)
{
    if (!nacre_format_filters_linear(r->ctx, VK_FORMAT_R32G32B32A32_SFLOAT))
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "propagation \"pyramid\" reads its rgba32f levels with trilinear taps, and device \"%s\" "
                         "cannot filter rgba32f: use \"propagation\": \"disc\"",
                         r->ctx->props.deviceName);
    uint32_t lm = (uint32_t)o->lm_size, mips = (uint32_t)o->pyr_top_max + 1;
    nacre_result res = make_target_mips(r, o, "propagation-pyramid", lm, lm, 1, mips, VK_FORMAT_R32G32B32A32_SFLOAT,
                                        VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT, true, &o->prop_tmp,
                                        "rgba32f", err);
    for (uint32_t l = 0; res == NACRE_OK && l < mips; ++l)
        if ((res = mip_view(r, &o->prop_tmp, l, 1, &o->pyr_level[l], err)) == NACRE_OK)
            res = mip_view(r, &o->prop_tmp, 0, l + 1, &o->pyr_upto[l], err);
    if (res != NACRE_OK) return res;
    VkCommandBuffer cmd;
    if ((res = nacre_cmd_begin(r->ctx, &cmd, err))) return res;
    nacre_barrier_image(cmd, o->prop_tmp.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT, 0, mips);
    return nacre_cmd_submit_wait(r->ctx, cmd, err);
}

/* The chart map of the light-map UV at the object's light-map size, reaching as far as
 * dilate.comp's gutter. */
static nacre_result create_chart_map(nacre_renderer *r, nacre_object *o, const nacre_mesh *mesh, nacre_error *err)
{
    const size_t n = (size_t)o->lm_size * (size_t)o->lm_size;
    uint32_t *map = malloc(sizeof *map * n);
    if (!map) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for a %dx%d chart map", o->lm_size, o->lm_size);
    uint32_t charts = 0;
    nacre_result res = nacre_lm_chart_map(mesh, o->lm_size, NACRE_DILATE_GUTTER, map, &charts, err);
    o->spec[NACRE_SC_SEAMS] = charts > 1; /* before the pipelines: one chart compiles no seam code */
    uint32_t lm = (uint32_t)o->lm_size;
    if (res == NACRE_OK)
        res = make_target(r, o, "lightmap-charts", lm, lm, 1, VK_FORMAT_R32_UINT,
                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, false, &o->charts, "r32ui", err);
    if (res == NACRE_OK) res = nacre_image_upload_layers(r->ctx, &o->charts, (const uint8_t *)map, 4, NULL, err);
    free(map);
    return res;
}

static nacre_result create_lightmap_targets(nacre_renderer *r, nacre_object *o, nacre_error *err)
{
    nacre_result res;
    const VkImageUsageFlags SAMPLED = VK_IMAGE_USAGE_SAMPLED_BIT, STORAGE = VK_IMAGE_USAGE_STORAGE_BIT,
                            ATTACH = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, SRC = VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    uint32_t lm = (uint32_t)o->lm_size;
    VkFormat lf = r->lm_format;
    const char *lfn = lf == COLOR_FORMAT ? "rgba16f" : "rgba32f";
    if ((res = make_target(r, o, "lightmap-raster", lm, lm, 1, lf, ATTACH | SAMPLED, false, &o->lm_raw, lfn, err))) return res;
    if (r->ctx->conservative.draws && (res = make_target(r, o, "lightmap-depth", lm, lm, 1, NACRE_LM_DEPTH_FORMAT,
                                                         VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, false,
                                                         &o->lm_depth, "d16", err)))
        return res;
    if ((res = make_target(r, o, "lightmaps", lm, lm, (uint32_t)o->layer_count, lf, SAMPLED | STORAGE | SRC, true, &o->lm,
                           lfn, err)))
        return res;
    for (int k = 0; k < o->layer_count; ++k)
        if ((res = nacre_image_view_create(r->ctx, &o->lm, VK_IMAGE_VIEW_TYPE_2D, (uint32_t)k, 1, &o->lm_layer_views[k], err)))
            return res;
    if (o->use_stretch) {
        if ((res = make_target(r, o, "stretch-raster", lm, lm, 1, lf, ATTACH | SAMPLED, false, &o->stretch_raw, lfn, err)))
            return res;
        if ((res = make_target(r, o, "stretch", lm, lm, 1, lf, SAMPLED | STORAGE, false, &o->stretch, lfn, err))) return res;
    }
    /* float: the row means of premultiplied light and coverage keep their precision until the
     * v pass divides them; the rounding to the light maps' format happens once, there. */
    if (o->gaussian && !nacre_format_filters_linear(r->ctx, VK_FORMAT_R32G32B32A32_SFLOAT))
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "propagation \"gaussian\" reads its rgba32f temporary with bilinear taps, and device \"%s\" "
                         "cannot filter rgba32f: use \"propagation\": \"disc\"",
                         r->ctx->props.deviceName);
    if (o->gaussian &&
        (res = make_target(r, o, "propagation-temp", lm, lm, o->spec[NACRE_SC_LIGHT_CHANNELS] ? 2 : 1,
                           VK_FORMAT_R32G32B32A32_SFLOAT, SAMPLED | STORAGE, true, &o->prop_tmp, "rgba32f", err)))
        return res;
    if (o->pyramid && (res = create_pyramid(r, o, err))) return res;
    /* Staged builds (stage.c): the complete light maps the composite reads meanwhile. */
    if (r->lightmap_steps &&
        (res = make_target(r, o, "lightmaps-shown", lm, lm, (uint32_t)o->layer_count, lf,
                           SAMPLED | SRC | VK_IMAGE_USAGE_TRANSFER_DST_BIT, true, &o->lm_shown, lfn, err)))
        return res;
    /* Images that live in GENERAL get there once. */
    nacre_gpu_image *general[] = {&o->lm, &o->stretch, o->gaussian ? &o->prop_tmp : NULL, &o->lm_shown};
    return nacre_images_to_general(r->ctx, general, NACRE_ARRAY_LEN(general), err);
}

static nacre_result create_descriptors(nacre_renderer *r, nacre_object *o, nacre_error *err)
{
    uint32_t levels = o->pyramid ? (uint32_t)o->pyr_top_max : 0; /* a set per built level >= 1 */
    bool draw = o->lm_shown.image != VK_NULL_HANDLE; /* the composite's own set (staged) */
    uint32_t sets = (uint32_t)o->layer_count + 1 + levels + draw;
    VkDescriptorPoolSize sizes[4] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, sets},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, sets},
                                     {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sets * NACRE_B_COUNT},
                                     {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, sets * 4}};
    VkDescriptorPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, .maxSets = sets,
                                     .poolSizeCount = 4, .pPoolSizes = sizes};
    VK_TRY(err, vkCreateDescriptorPool(r->ctx->device, &pi, NULL, &o->pool));
    VkDescriptorSetLayout layouts[NACRE_MAX_LAYERS + NACRE_PYR_MAX_LEVELS + 1];
    VkDescriptorSet all[NACRE_MAX_LAYERS + NACRE_PYR_MAX_LEVELS + 1];
    for (uint32_t i = 0; i < sets; ++i) layouts[i] = r->ctx->set_layout;
    VkDescriptorSetAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, .descriptorPool = o->pool,
                                      .descriptorSetCount = sets, .pSetLayouts = layouts};
    VK_TRY(err, vkAllocateDescriptorSets(r->ctx->device, &ai, all));
    o->set_main = all[0];
    for (int k = 1; k < o->layer_count; ++k) o->set_prop[k] = all[k];
    for (uint32_t l = 1; l <= levels; ++l) o->set_pyr[l] = all[(uint32_t)o->layer_count + l];
    o->set_draw = draw ? all[sets - 1] : o->set_main;
    nacre_object_write_sets(r, o);
    return NACRE_OK;
}

void nacre_object_write_sets(nacre_renderer *r, nacre_object *o)
{
    write_set(r, o, o->set_main, VK_NULL_HANDLE, VK_NULL_HANDLE, VK_NULL_HANDLE, VK_NULL_HANDLE);
    if (o->set_draw != o->set_main)
        write_set(r, o, o->set_draw, VK_NULL_HANDLE, VK_NULL_HANDLE, VK_NULL_HANDLE, o->lm_shown.view);
    /* One set per propagation step, whose LM_PREV is the layer above's light map alone; with the
     * pyramid it writes level 0 and reads levels 0..its top. */
    for (int k = 1; k < o->layer_count; ++k) {
        VkImageView in = o->pyramid ? o->pyr_upto[o->pyr_top[k]] : VK_NULL_HANDLE;
        VkImageView out = o->pyramid ? o->pyr_level[0] : VK_NULL_HANDLE;
        write_set(r, o, o->set_prop[k], o->use_lightmaps ? o->lm_layer_views[k - 1] : VK_NULL_HANDLE, in, out,
                  VK_NULL_HANDLE);
    }
    for (int l = 1; o->pyramid && l <= o->pyr_top_max; ++l)
        write_set(r, o, o->set_pyr[l], VK_NULL_HANDLE, o->pyr_level[l - 1], o->pyr_level[l], VK_NULL_HANDLE);
}

/* A material must hold what the file format allows (nacre_material_validate) before any of it
 * reaches the shaders: materials built or edited in memory get the checks parsed ones had, since a
 * NaN, an infinity or a negative depth turns whole images into NaN and a light-map size of 0
 * crashes the driver. The light-map size alone may go past the file's limit, up to what this
 * device can make: a device capability, not a material range. */
static nacre_result check_material(const nacre_context *ctx, const nacre_material *m, nacre_error *err)
{
    nacre_result r = nacre_material_validate(m, err);
    if (r != NACRE_OK) return r;
    uint32_t limit = ctx->props.limits.maxImageDimension2D;
    if ((uint32_t)m->lightmap_size > limit)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material: lightmap_size is %d, more than this device's limit of %u",
                         m->lightmap_size, limit);
    return NACRE_OK;
}

nacre_result nacre_object_check(nacre_renderer *r, const nacre_material *m, const nacre_mesh *mesh, nacre_error *err)
{
    nacre_context *ctx = r->ctx;
    const char *mn = mesh->name ? mesh->name : "?";
    if (m->layer_count < 1 || m->layer_count > NACRE_MAX_LAYERS)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "material has %d layers (1..%d)", m->layer_count, NACRE_MAX_LAYERS);
    nacre_result checked = check_material(ctx, m, err);
    if (checked != NACRE_OK) return checked;
    if (mesh->index_count < 3 || mesh->vertex_count < 3)
        return NACRE_ERR(err, NACRE_ERROR_MESH, "mesh \"%s\" has no triangles", mn);
    if (nacre_material_uses_lightmaps(m) && mesh->lightmap_uv == NACRE_LIGHTMAP_UV_NONE)
        return NACRE_ERR(err, NACRE_ERROR_MESH,
                         "mesh \"%s\" cannot have unique light maps, which lighting \"lightmap\" needs: %s (give it a "
                         "unique TEXCOORD_1, or use lighting \"normal-taps\" or \"blurred-normal\")",
                         mn, mesh->lightmap_problem);
    if (nacre_params_own_lightmap_uv(m, mesh) && r->path == NACRE_PATH_COMPUTE && !r->embedded &&
        ctx->props.limits.maxColorAttachments < 5)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "the compute path needs 5 colour attachments for mesh \"%s\"'s own light-map UV; the "
                         "device has %u: use the fragment path",
                         mn, ctx->props.limits.maxColorAttachments);
    return NACRE_OK;
}

static void free_sources(nacre_texture_source *s, uint32_t n)
{
    for (uint32_t i = 0; s && i < n; ++i) free(s[i].name), free(s[i].path), free(s[i].data);
    free(s);
}

static char *dup(const char *s)
{
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static nacre_result copy_sources(nacre_object *o, const nacre_texture_source *src, uint32_t n, nacre_error *err)
{
    if (n == 0) return NACRE_OK;
    o->sources = calloc(n, sizeof *o->sources);
    if (!o->sources) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    o->source_count = n;
    for (uint32_t i = 0; i < n; ++i) {
        nacre_texture_source *d = &o->sources[i];
        d->name = dup(src[i].name), d->path = dup(src[i].path);
        if (src[i].data && src[i].size) {
            d->data = malloc(src[i].size);
            if (d->data) memcpy(d->data, src[i].data, src[i].size), d->size = src[i].size;
        }
        if ((src[i].name && !d->name) || (src[i].path && !d->path) || (src[i].data && src[i].size && !d->data))
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    }
    return NACRE_OK;
}

static void init_stats(nacre_object *o, const nacre_material *m, const nacre_mesh *mesh, const char *name)
{
    nacre_object_stats *s = o->stats;
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", name ? name : mesh->name ? mesh->name : "object");
    snprintf(s->material, sizeof s->material, "%s", m->name ? m->name : "material");
    s->layer_count = m->layer_count;
    snprintf(s->lighting, sizeof s->lighting, "%s", nacre_lighting_name(m->lighting));
    if (o->use_lightmaps) {
        s->lightmap_size = m->lightmap_size;
        snprintf(s->lightmap_uv, sizeof s->lightmap_uv, "%s", nacre_lightmap_uv_name(mesh->lightmap_uv));
        snprintf(s->lightmap_coverage, sizeof s->lightmap_coverage, "%s", nacre_context_lightmap_coverage(o->r->ctx));
    }
}

void nacre_object_describe(nacre_object *o, const nacre_material *m, const nacre_mesh *mesh)
{
    /* The outer layer is lit per pixel (layers.glsl): one layer reads no light map, so none is
     * made, dilated or propagated for it (a glTF's PBR fallback is such a material). */
    o->use_lightmaps = nacre_material_uses_lightmaps(m);
    o->gaussian = o->use_lightmaps && m->propagation == NACRE_PROPAGATION_GAUSSIAN && m->layer_count > 1;
    o->pyramid = o->use_lightmaps && m->propagation == NACRE_PROPAGATION_PYRAMID && m->layer_count > 1;
    o->layer_count = m->layer_count;
    o->taps = m->taps;
    o->lm_size = m->lightmap_size;
    o->lighting = m->lighting;
    /* A light-map UV of its own needs the stretch map: it holds UV0 for the layer maps, and the
     * light-map density changes from island to island. */
    o->lm_own_uv = nacre_params_own_lightmap_uv(m, mesh);
}

void nacre_object_derive(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                         uint32_t lights)
{
    nacre_params_init(&o->params, m, mesh, o->tex.base_index, o->tex.opacity_index, o->tex.normal_index,
                      o->tex.surface_index, o->lm_size);
    memcpy(o->params.bounds_min, r->bounds_min, sizeof r->bounds_min);
    memcpy(o->params.bounds_max, r->bounds_max, sizeof r->bounds_max);
    o->use_stretch = o->params.stretch && o->use_lightmaps; /* the stretch map is the light maps' */
    if (o->pyramid) pyramid_tops(o, mesh);
    nacre_params_spec(&o->params, m, lights, o->spec); /* the expected light count; frames follow their own */
    o->spec[NACRE_SC_SHADOWS] = r->shadow.mask;        /* the renderer's, for the frames before (pass_shadow.c) */
}

nacre_result nacre_object_pipelines(nacre_renderer *r, nacre_object *o, nacre_error *err)
{
    nacre_result res;
    if (o->use_lightmaps) {
        if ((res = get_pipeline(r, o, NACRE_PROG_LIGHTMAP, &o->p_lightmap, err))) return res;
        if (r->ctx->conservative.draws && (res = get_pipeline(r, o, NACRE_PROG_LIGHTMAP_CONS, &o->p_lightmap_cons, err)))
            return res;
        if ((res = get_pipeline(r, o, NACRE_PROG_DILATE, &o->p_dilate, err))) return res;
        if (o->gaussian) {
            if ((res = get_pipeline(r, o, NACRE_PROG_GAUSS_U, &o->p_gauss_u, err))) return res;
            if ((res = get_pipeline(r, o, NACRE_PROG_GAUSS_V, &o->p_gauss_v, err))) return res;
        } else if (o->pyramid) { /* no level pipeline when no step needs a level */
            if ((res = get_pipeline(r, o, NACRE_PROG_PYR_SHADOW, &o->p_pyr_shadow, err))) return res;
            if (o->pyr_top_max > 0 && (res = get_pipeline(r, o, NACRE_PROG_PYR_DOWN, &o->p_pyr_down, err))) return res;
            if ((res = get_pipeline(r, o, NACRE_PROG_PYR_READ, &o->p_pyr_read, err))) return res;
        } else if (o->layer_count > 1 && (res = get_pipeline(r, o, NACRE_PROG_PROPAGATE, &o->p_propagate, err))) {
            return res;
        }
    }
    if (r->embedded) return NACRE_OK; /* its composite is built for the application's formats */
    if (r->path == NACRE_PATH_COMPUTE) {
        if ((res = get_pipeline(r, o, NACRE_PROG_GBUFFER, &o->p_gbuffer, err))) return res;
        if ((res = get_pipeline(r, o, NACRE_PROG_COMPOSITE_COMP, &o->p_composite, err))) return res;
    } else {
        if ((res = get_pipeline(r, o, NACRE_PROG_COMPOSITE_FRAG, &o->p_composite, err))) return res;
    }
    return NACRE_OK;
}

static nacre_result build(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                          const nacre_texture_source *textures, uint32_t texture_count, uint32_t lights,
                          const nacre_texture_set *prev, nacre_error *err)
{
    nacre_context *ctx = r->ctx;
    nacre_result res;
    if ((res = copy_sources(o, textures, texture_count, err))) return res;
    if ((res = nacre_textures_load(r, m, o->sources, o->source_count, prev, &o->tex, err))) return res;
    o->texture_bytes = nacre_textures_bytes(&o->tex);
    r->stats.texture_bytes += o->texture_bytes;
    nacre_object_derive(r, o, m, mesh, lights);
    if ((res = upload_mesh(r, o, mesh, err))) return res;
    /* Staged: a second block per slot, the build's lights (stage.c). */
    uint32_t blocks = r->slots * (r->lightmap_steps ? 2 : 1);
    if ((res = nacre_buffer_create(ctx, r->ubo_stride * blocks, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, &o->frame_ubo,
                                   err)))
        return res;
    if ((res = nacre_buffer_create(ctx, sizeof(struct GpuLayer) * (size_t)m->layer_count,
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, &o->layer_ssbo, err)))
        return res;
    memcpy(o->layer_ssbo.mapped, o->params.gpu, sizeof(struct GpuLayer) * (size_t)m->layer_count);
    if (o->use_lightmaps && (res = create_lightmap_targets(r, o, err))) return res;
    if (o->use_lightmaps && (res = create_chart_map(r, o, mesh, err))) return res;
    if (r->path == NACRE_PATH_COMPUTE && !r->embedded && o->lm_own_uv && (res = gbuffer_lm(r, err)))
        return res;
    if (r->path == NACRE_PATH_COMPUTE && !r->embedded && o->params.vertex_color && (res = gbuffer_color(r, err)))
        return res;
    if ((res = create_descriptors(r, o, err))) return res;
    return nacre_object_pipelines(r, o, err);
}

nacre_result nacre_object_create(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                                 const nacre_texture_source *textures, uint32_t texture_count, const char *name,
                                 uint32_t lights, const nacre_texture_set *prev, nacre_error *err)
{
    nacre_object_stats *stats = o->stats;
    memset(o, 0, sizeof *o);
    o->r = r;
    o->stats = stats;
    if (!m || !mesh) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "an object needs a material and a mesh");
    nacre_object_describe(o, m, mesh);
    init_stats(o, m, mesh, name);
    nacre_result res = nacre_object_check(r, m, mesh, err);
    if (res != NACRE_OK) return res;
    res = build(r, o, m, mesh, textures, texture_count, lights, prev, err);
    if (res != NACRE_OK) nacre_object_destroy(r, o);
    return res;
}

void nacre_object_destroy(nacre_renderer *r, nacre_object *o)
{
    nacre_context *ctx = r->ctx;
    VkDevice dev = ctx->device;
    nacre_skin_destroy(r, o->skin); /* the skin pass writes the vertices: skin.c */
    o->skin = NULL;
    if (o->pool) vkDestroyDescriptorPool(dev, o->pool, NULL);
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k)
        if (o->lm_layer_views[k]) vkDestroyImageView(dev, o->lm_layer_views[k], NULL);
    for (int l = 0; l < NACRE_PYR_MAX_LEVELS; ++l) {
        if (o->pyr_level[l]) vkDestroyImageView(dev, o->pyr_level[l], NULL);
        if (o->pyr_upto[l]) vkDestroyImageView(dev, o->pyr_upto[l], NULL);
    }
    nacre_gpu_image *imgs[] = {&o->lm, &o->lm_raw, &o->lm_depth, &o->stretch_raw, &o->stretch, &o->prop_tmp, &o->lm_shown, &o->charts};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(imgs); ++i) nacre_gpu_image_destroy(ctx, imgs[i]);
    nacre_textures_destroy(r, &o->tex);
    free_sources(o->sources, o->source_count);
    nacre_buffer *bufs[] = {&o->vertices, &o->indices, &o->frame_ubo, &o->layer_ssbo};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(bufs); ++i) nacre_buffer_destroy(ctx, bufs[i]);
    nacre_object_stats *stats = o->stats;
    memset(o, 0, sizeof *o);
    o->stats = stats;
}

/* The light loops are unrolled to the frame's light count (NACRE_SC_LIGHTS), so a frame with
 * another count switches to the pipelines built for it (from the context cache after the first
 * time: only a new count compiles). */
static nacre_result follow_specs(nacre_renderer *r, nacre_object *o, int n, const int *ids, const uint32_t *values,
                                 nacre_error *err)
{
    uint32_t before[2];
    bool same = true;
    for (int i = 0; i < n; ++i) before[i] = o->spec[ids[i]], same = same && values[i] == before[i];
    if (same) return NACRE_OK;
    for (int i = 0; i < n; ++i) o->spec[ids[i]] = values[i];
    VkPipeline lm = o->p_lightmap, lmc = o->p_lightmap_cons, comp = o->p_composite;
    nacre_result res = NACRE_OK;
    if (o->use_lightmaps) res = get_pipeline(r, o, NACRE_PROG_LIGHTMAP, &lm, err);
    if (res == NACRE_OK && lmc) res = get_pipeline(r, o, NACRE_PROG_LIGHTMAP_CONS, &lmc, err);
    if (res == NACRE_OK && !r->embedded)
        res = get_pipeline(r, o, r->path == NACRE_PATH_COMPUTE ? NACRE_PROG_COMPOSITE_COMP : NACRE_PROG_COMPOSITE_FRAG,
                           &comp, err);
    /* Both or neither: a failed build leaves the object as it was, to try again next frame. */
    if (res != NACRE_OK) {
        for (int i = 0; i < n; ++i) o->spec[ids[i]] = before[i];
        return res;
    }
    o->p_lightmap = lm, o->p_lightmap_cons = lmc, o->p_composite = comp;
    o->p_target = VK_NULL_HANDLE; /* rebuilt for the new count on the next record */
    return NACRE_OK;
}

nacre_result nacre_object_follow_frame(nacre_renderer *r, nacre_object *o, uint32_t lights, nacre_error *err)
{
    uint32_t surface = o->spec[NACRE_SC_SURFACE];
    /* The environment's specular is read only by a material with a highlight. */
    uint32_t env = r->env_on && o->spec[NACRE_SC_SPECULAR] != NACRE_HL_OFF ? NACRE_SURFACE_ENV_SPECULAR : 0u;
    const int ids[2] = {NACRE_SC_LIGHTS, NACRE_SC_SURFACE};
    const uint32_t values[2] = {lights, (surface & ~(uint32_t)NACRE_SURFACE_ENV_SPECULAR) | env};
    return follow_specs(r, o, 2, ids, values, err);
}

nacre_result nacre_object_follow_shadows(nacre_renderer *r, nacre_object *o, uint32_t mask, nacre_error *err)
{
    const int id = NACRE_SC_SHADOWS;
    return follow_specs(r, o, 1, &id, &mask, err);
}

nacre_result nacre_object_target_pipeline(nacre_renderer *r, nacre_object *o, VkFormat color, VkFormat depth,
                                          nacre_error *err)
{
    if (o->p_target && o->p_target_formats[0] == (uint32_t)color && o->p_target_formats[1] == (uint32_t)depth)
        return NACRE_OK;
    VkPipeline p;
    nacre_result res = get_pipeline_for(r, o, NACRE_PROG_COMPOSITE_FRAG, color, depth, &p, err);
    if (res != NACRE_OK) return res;
    o->p_target = p;
    o->p_target_formats[0] = (uint32_t)color, o->p_target_formats[1] = (uint32_t)depth;
    return NACRE_OK;
}
