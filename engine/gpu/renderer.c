/* Renderer: builds exactly the GPU resources a material on a mesh needs, renders frames and
 * reads results back. What a material does not use (light maps in the optimized modes, the
 * stretch map on uniformly mapped meshes, map arrays no layer references, the G-buffer on the
 * fragment path) is never created. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "renderer.h"
#include "variant.h"

static const VkFormat COLOR_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;
static const VkFormat GBUF_FORMAT = VK_FORMAT_R32G32B32A32_SFLOAT;
/* Light-map UV (float: texel positions) and its 2x2 (half: offsets), when the mesh has its own. */
static const VkFormat GBUF_LM_UV_FORMAT = VK_FORMAT_R32G32_SFLOAT, GBUF_LM_FRAME_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;

static nacre_result get_pipeline(nacre_renderer *r, nacre_program prog, VkPipeline *out, nacre_error *err)
{
    nacre_variant_targets t = {r->lm_format, COLOR_FORMAT, GBUF_FORMAT, GBUF_LM_UV_FORMAT, GBUF_LM_FRAME_FORMAT,
                               r->use_stretch};
    nacre_variant_key key = nacre_variant_key_make(r->spec, prog, &t);
    prog = key.program; /* the light-map format's variant */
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
    r->lm_own_uv = nacre_params_own_lightmap_uv(m, mesh);
    if (r->lm_own_uv && r->path == NACRE_PATH_COMPUTE && ctx->props.limits.maxColorAttachments < 5) {
        free(r);
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "the compute path needs 5 colour attachments for mesh \"%s\"'s own light-map UV; the "
                         "device has %u: use the fragment path",
                         mesh->name ? mesh->name : "?", ctx->props.limits.maxColorAttachments);
    }
    r->lm_format = desc->lightmap_precision == NACRE_LIGHTMAP_FLOAT ? VK_FORMAT_R32G32B32A32_SFLOAT : COLOR_FORMAT;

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
    nacre_params_init(&r->params, m, mesh, r->tex.base_index, r->tex.opacity_index, r->tex.normal_index, r->lm_size);
    r->use_stretch = r->params.stretch;
    nacre_params_spec(&r->params, m, 1, r->spec); /* the default frame's one light; render() follows the frame */
    if ((res = upload_mesh(r, mesh, err))) goto fail;
    if ((res = nacre_buffer_create(ctx, sizeof(struct FrameBlock), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, &r->frame_ubo, err))) goto fail;
    if ((res = nacre_buffer_create(ctx, sizeof(struct GpuLayer) * (size_t)m->layer_count, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                   true, &r->layer_ssbo, err))) goto fail;
    memcpy(r->layer_ssbo.mapped, r->params.gpu, sizeof(struct GpuLayer) * (size_t)m->layer_count);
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

/* Light maps depend on the lights and the mean density, never on the camera. */
static bool lights_equal(const nacre_frame_params *a, const nacre_frame_params *b)
{
    return a->light_count == b->light_count &&
           memcmp(a->block.lights, b->block.lights, sizeof a->block.lights) == 0 &&
           memcmp(&a->block.density_mean, &b->block.density_mean, sizeof a->block.density_mean) == 0;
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

nacre_result nacre_renderer_render(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err)
{
    nacre_frame_desc def = {0};
    nacre_frame_params fp;
    nacre_params_frame(&r->params, frame ? frame : &def, r->width, r->height, &fp);
    nacre_result res = follow_light_count(r, fp.light_count, err);
    if (res != NACRE_OK) return res;
    bool update = r->use_lightmaps && (!r->lightmaps_valid || !lights_equal(&fp, &r->last_lit));
    memcpy(r->frame_ubo.mapped, &fp.block, sizeof fp.block);
    double t0 = nacre_now_ms();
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
    double cpu_ms = nacre_now_ms() - t0;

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
        r->last_lit = fp;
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
