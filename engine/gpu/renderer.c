/* Renderer: one or more objects (object.c) in one colour and depth target, frames, read-backs.
 * Built once for what its objects need: no G-buffer on the fragment path, no colour or depth
 * target of its own when it draws into an application's frame (nacre_renderer_record). */
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/scene.h"
#include "nacre/util.h"
#include "renderer.h"
#include "skin.h"

static const VkFormat COLOR_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT;
static const VkFormat GBUF_FORMAT = VK_FORMAT_R32G32B32A32_SFLOAT;

static nacre_result make_target(nacre_renderer *r, const char *name, uint32_t w, uint32_t h, VkFormat fmt,
                                VkImageUsageFlags usage, nacre_gpu_image *img, const char *fmt_name, nacre_error *err)
{
    nacre_result res = nacre_image_create(r->ctx, w, h, 1, 1, fmt, usage, false, img, err);
    if (res == NACRE_OK) nacre_stats_add_target(&r->stats, name, img, fmt_name);
    return res;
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
    si.magFilter = si.minFilter = VK_FILTER_NEAREST, si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST; /* integer maps */
    VK_TRY(err, vkCreateSampler(r->ctx->device, &si, NULL, &r->sampler_nearest));
    return NACRE_OK;
}

/* The stand-ins, and the colour, depth and G-buffer targets every object draws into. */
static nacre_result create_shared(nacre_renderer *r, nacre_error *err)
{
    nacre_result res;
    const VkImageUsageFlags SAMPLED = VK_IMAGE_USAGE_SAMPLED_BIT, STORAGE = VK_IMAGE_USAGE_STORAGE_BIT,
                            ATTACH = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, SRC = VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                            DST = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    uint32_t w = (uint32_t)r->width, h = (uint32_t)r->height;
    /* 1x1 stand-ins for bindings a variant never reads; not counted as render targets. */
    if ((res = nacre_image_create(r->ctx, 1, 1, 1, 1, COLOR_FORMAT, SAMPLED | STORAGE, true, &r->dummy_array, err))) return res;
    if ((res = nacre_image_create(r->ctx, 1, 1, 1, 1, COLOR_FORMAT, SAMPLED | STORAGE, false, &r->dummy_2d, err))) return res;
    if (r->lm_format != COLOR_FORMAT &&
        (res = nacre_image_create(r->ctx, 1, 1, 1, 1, r->lm_format, SAMPLED | STORAGE, false, &r->dummy_2d_f32, err))) return res;
    if ((res = nacre_image_create(r->ctx, 1, 1, 1, 1, VK_FORMAT_R32_UINT, SAMPLED, false, &r->dummy_2d_u32, err))) return res;
    if (!r->embedded && r->path == NACRE_PATH_COMPUTE) {
        /* DST: cleared each frame, as each object's composite writes only its own pixels; ATTACH:
         * a band of rows alone is cleared by a render pass (pass_rows.c). */
        if ((res = make_target(r, "color", w, h, COLOR_FORMAT, STORAGE | SRC | DST | ATTACH, &r->color, "rgba16f", err)))
            return res;
        static const char *names[3] = {"gbuffer-uv-density", "gbuffer-position", "gbuffer-frame"};
        for (int i = 0; i < 3; ++i)
            if ((res = make_target(r, names[i], w, h, GBUF_FORMAT, ATTACH | SAMPLED, &r->gbuf[i], "rgba32f", err))) return res;
        r->color_layout = VK_IMAGE_LAYOUT_GENERAL;
    } else if (!r->embedded) {
        if ((res = make_target(r, "color", w, h, COLOR_FORMAT, ATTACH | SRC, &r->color, "rgba16f", err))) return res;
        r->color_layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    if (!r->embedded && (res = make_target(r, "depth", w, h, VK_FORMAT_D32_SFLOAT,
                                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, &r->depth, "d32f", err)))
        return res;
    nacre_gpu_image *general[] = {&r->dummy_array, &r->dummy_2d, &r->dummy_2d_f32, &r->dummy_2d_u32};
    return nacre_images_to_general(r->ctx, general, NACRE_ARRAY_LEN(general), err);
}

static void sum_target_bytes(nacre_renderer *r)
{
    r->stats.target_bytes = 0;
    for (uint32_t i = 0; i < r->stats.target_count; ++i) r->stats.target_bytes += r->stats.targets[i].bytes;
}

/* What the renderer draws: the desc's material on its mesh, or the scene's objects. */
typedef struct object_src {
    const nacre_material *material;
    const nacre_mesh *mesh;
    const nacre_texture_source *textures;
    uint32_t texture_count;
    const char *name;
} object_src;

static object_src source_of(const nacre_renderer_desc *d, uint32_t i)
{
    if (!d->scene) return (object_src){d->material, d->mesh, NULL, 0, NULL};
    const nacre_scene_object *o = &d->scene->objects[i];
    return (object_src){o->material, o->mesh, o->textures, o->texture_count, o->name};
}

static void scene_bounds(nacre_renderer *r, const nacre_renderer_desc *d)
{
    for (int k = 0; k < 3; ++k) r->bounds_min[k] = 3.4e38f, r->bounds_max[k] = -3.4e38f;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        const nacre_mesh *m = source_of(d, i).mesh;
        for (int k = 0; k < 3; ++k) {
            if (m->bounds_min[k] < r->bounds_min[k]) r->bounds_min[k] = m->bounds_min[k];
            if (m->bounds_max[k] > r->bounds_max[k]) r->bounds_max[k] = m->bounds_max[k];
        }
    }
}

/* Supersampling's factor per axis for `samples` per pixel; 0 when not one nacre takes. */
static int samples_per_axis(int samples)
{
    return samples <= 1 ? (samples >= 0) : samples == 4 ? 2 : samples == 9 ? 3 : samples == 16 ? 4 : 0;
}

static nacre_result check_desc(const nacre_context *ctx, const nacre_renderer_desc *d, nacre_error *err)
{
    if (!ctx || !d) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_renderer_create needs a context and a desc");
    if (d->scene && (d->material || d->mesh))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_renderer_desc: give a scene or a material and a mesh, not both");
    if (d->scene && (d->scene->object_count == 0 || !d->scene->objects))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "the scene has no objects");
    if (!d->scene && (!d->material || !d->mesh))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "nacre_renderer_create needs a context, a material and a mesh");
    if (d->scene)
        for (uint32_t i = 0; i < d->scene->object_count; ++i)
            if (!d->scene->objects[i].material || !d->scene->objects[i].mesh)
                return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "scene object %u has no material or no mesh", i);
    if (d->frames_in_flight > NACRE_MAX_FRAMES_IN_FLIGHT)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "frames_in_flight is %u; nacre keeps at most %d",
                         d->frames_in_flight, NACRE_MAX_FRAMES_IN_FLIGHT);
    if (d->lightmap_steps > 0 && d->frames_in_flight > 0)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "lightmap_steps (light maps over several frames) is for nacre_renderer_render's own frames; "
                         "drawing into the application's frame (frames_in_flight) builds them in one");
    int w = d->width > 0 ? d->width : 512, h = d->height > 0 ? d->height : 512;
    if (w > 16384 || h > 16384)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "image size %dx%d is larger than 16384 on a side", w, h);
    int ss = samples_per_axis(d->samples);
    if (!ss)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "samples is %d; nacre supersamples 1, 4, 9 or 16 per pixel",
                         d->samples);
    if (ss > 1 && d->frames_in_flight > 0)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "samples > 1 supersamples nacre's own targets; drawing into the application's frame "
                         "(frames_in_flight) it has none: anti-alias there");
    if (w * ss > 16384 || h * ss > 16384)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "image size %dx%d at %d samples needs %dx%d targets, larger than 16384 on a side", w, h,
                         d->samples, w * ss, h * ss);
    return NACRE_OK;
}

static void init_stats(nacre_renderer *r, const nacre_renderer_desc *d)
{
    nacre_stats *s = &r->stats;
    const nacre_context *ctx = r->ctx;
    snprintf(s->device, sizeof s->device, "%s", ctx->props.deviceName);
    snprintf(s->device_type, sizeof s->device_type, "%s", nacre_context_device_type(ctx));
    snprintf(s->path, sizeof s->path, "%s", r->path == NACRE_PATH_COMPUTE ? "compute" : "fragment");
    /* A scene's totals: the first object's mode and taps unless they differ, the most layers. */
    const nacre_material *m0 = source_of(d, 0).material;
    snprintf(s->lighting, sizeof s->lighting, "%s", nacre_lighting_name(m0->lighting));
    s->taps = m0->taps;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        const nacre_material *m = source_of(d, i).material;
        if (m->lighting != m0->lighting) snprintf(s->lighting, sizeof s->lighting, "mixed");
        if (m->taps != m0->taps) s->taps = 0;
        if (m->layer_count > s->layer_count) s->layer_count = m->layer_count;
    }
    s->width = r->width / r->ss, s->height = r->height / r->ss;
    s->samples = r->ss * r->ss;
    s->object_count = r->object_count;
    s->objects = r->object_stats;
}

static nacre_result create_frame_objects(nacre_renderer *r, nacre_error *err)
{
    nacre_context *ctx = r->ctx;
    VkDevice dev = ctx->device;
    VkQueryPoolCreateInfo qi = {.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO, .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                .queryCount = 2 * NACRE_STATS_MAX_PASSES * r->slots};
    VK_TRY(err, vkCreateQueryPool(dev, &qi, NULL, &r->queries));
    if (r->embedded) return NACRE_OK; /* the application records, submits and fences */
    VkCommandPoolCreateInfo pci = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                   .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                   .queueFamilyIndex = ctx->queue_family};
    VK_TRY(err, vkCreateCommandPool(dev, &pci, NULL, &r->cmd_pool));
    VkCommandBufferAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, .commandPool = r->cmd_pool,
                                      .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 1};
    VK_TRY(err, vkAllocateCommandBuffers(dev, &ai, &r->cmd));
    VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_TRY(err, vkCreateFence(dev, &fi, NULL, &r->fence));
    return NACRE_OK;
}

nacre_result nacre_renderer_create(nacre_context *ctx, const nacre_renderer_desc *desc, nacre_renderer **out,
                                   nacre_error *err)
{
    *out = NULL;
    nacre_result res = check_desc(ctx, desc, err);
    if (res != NACRE_OK) return res;
    uint32_t count = desc->scene ? desc->scene->object_count : 1;
    nacre_renderer *r = calloc(1, sizeof *r);
    nacre_object *objects = calloc(count, sizeof *objects);
    nacre_object_stats *ostats = calloc(count, sizeof *ostats);
    nacre_pending **pending = calloc(count, sizeof *pending);
    if (!r || !objects || !ostats || !pending) {
        free(r), free(objects), free(ostats), free(pending);
        return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    }
    r->ctx = ctx;
    r->objects = objects, r->object_stats = ostats, r->object_count = count, r->pending = pending;
    r->lightmap_steps = desc->lightmap_steps;
    r->lightmap_texels = desc->lightmap_texels;
    for (uint32_t i = 0; i < count; ++i) objects[i].stats = &ostats[i];
    r->ss = samples_per_axis(desc->samples);
    r->width = (desc->width > 0 ? desc->width : 512) * r->ss, r->height = (desc->height > 0 ? desc->height : 512) * r->ss;
    r->embedded = desc->frames_in_flight > 0;
    r->slots = r->embedded ? desc->frames_in_flight : 1;
    r->path = desc->path;
    if (r->path == NACRE_PATH_AUTO)
        r->path = ctx->props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? NACRE_PATH_FRAGMENT : NACRE_PATH_COMPUTE;
    if (r->embedded) r->path = NACRE_PATH_FRAGMENT; /* the application's frame has no room for a G-buffer */
    r->lm_format = desc->lightmap_precision == NACRE_LIGHTMAP_FLOAT ? VK_FORMAT_R32G32B32A32_SFLOAT : COLOR_FORMAT;
    VkDeviceSize align = ctx->props.limits.minUniformBufferOffsetAlignment;
    if (align < 1) align = 1;
    r->ubo_stride = (sizeof(struct FrameBlock) + align - 1) / align * align;
    scene_bounds(r, desc);
    r->shadow.lands = count > 1 || nacre_mesh_can_shadow_itself(source_of(desc, 0).mesh);
    init_stats(r, desc);
    /* A scene's frames come with its lights; anything else with the default frame's one. */
    const nacre_scene *sc = desc->scene;
    r->lights = sc && sc->has_lights && sc->frame.light_count > 1
                    ? (uint32_t)(sc->frame.light_count < NACRE_MAX_LIGHTS ? sc->frame.light_count : NACRE_MAX_LIGHTS)
                    : 1;

    if (r->lm_format != COLOR_FORMAT && !nacre_format_filters_linear(ctx, r->lm_format)) {
        res = NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                        "float light maps are read with bilinear taps, and device \"%s\" cannot filter rgba32f: "
                        "use half-float light maps", ctx->props.deviceName);
        goto fail;
    }
    if ((res = create_samplers(r, err))) goto fail;
    if ((res = create_shared(r, err))) goto fail;
    for (uint32_t i = 0; i < count; ++i) {
        object_src s = source_of(desc, i);
        /* Staged, light maps start behind a normal-taps preview of the object (stage.c). */
        nacre_material *preview = NULL;
        if (r->lightmap_steps && nacre_material_uses_lightmaps(s.material)) {
            if ((res = nacre_material_clone(s.material, &preview, err))) goto fail;
            preview->lighting = NACRE_LIGHTING_NORMAL_TAPS;
        }
        res = nacre_object_create(r, &r->objects[i], preview ? preview : s.material, s.mesh, s.textures,
                                  s.texture_count, s.name, r->lights, NULL, err);
        nacre_material_destroy(preview);
        if (res == NACRE_OK && preview) res = nacre_renderer_set_material(r, i, s.material, err);
        if (res) {
            if (count > 1 && err) { /* which object of the scene */
                char msg[NACRE_ERROR_MESSAGE_MAX];
                snprintf(msg, sizeof msg, "object %u (%.60s): %.900s", i, r->object_stats[i].name, err->message);
                snprintf(err->message, sizeof err->message, "%s", msg);
            }
            goto fail;
        }
    }
    sum_target_bytes(r);
    if ((res = create_frame_objects(r, err))) goto fail;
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
    /* All of nacre's work goes to the context's queue: waiting for it (not the device) leaves an
     * embedding application's other queues alone. */
    nacre_queue_wait_idle(ctx);
    for (uint32_t i = 0; i < r->object_count; ++i) nacre_stage_drop(r, i), nacre_object_destroy(r, &r->objects[i]);
    free(r->pending);
    nacre_shadow_destroy(r);
    nacre_env_destroy(r);
    if (r->fence) vkDestroyFence(dev, r->fence, NULL);
    if (r->cmd_pool) vkDestroyCommandPool(dev, r->cmd_pool, NULL); /* and its command buffer */
    if (r->queries) vkDestroyQueryPool(dev, r->queries, NULL);
    if (r->sampler_repeat) vkDestroySampler(dev, r->sampler_repeat, NULL);
    if (r->sampler_clamp) vkDestroySampler(dev, r->sampler_clamp, NULL);
    if (r->sampler_nearest) vkDestroySampler(dev, r->sampler_nearest, NULL);
    nacre_gpu_image *imgs[] = {&r->dummy_array, &r->dummy_2d, &r->dummy_2d_f32, &r->dummy_2d_u32, &r->color, &r->depth,
                               &r->gbuf[0], &r->gbuf[1], &r->gbuf[2], &r->gbuf[3], &r->gbuf[4], &r->gbuf[5]};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(imgs); ++i) nacre_gpu_image_destroy(ctx, imgs[i]);
    free(r->objects);
    free(r->object_stats);
    free(r);
}

/* Light maps depend on the lights, the environment and the mean density, never on the camera. */
bool nacre_lights_equal(const nacre_frame_params *a, const nacre_frame_params *b)
{
    return a->light_count == b->light_count &&
           memcmp(a->block.lights, b->block.lights, sizeof a->block.lights) == 0 &&
           memcmp(a->block.env_sh, b->block.env_sh, sizeof a->block.env_sh) == 0 &&
           memcmp(a->block.shadows, b->block.shadows, sizeof a->block.shadows) == 0 &&
           memcmp(&a->block.density_mean, &b->block.density_mean, sizeof a->block.density_mean) == 0;
}

/* Each object's frame block into the slot being recorded, and which light maps recompute. */
static nacre_result prepare_frame(nacre_renderer *r, const nacre_frame_desc *frame, int w, int h, nacre_error *err)
{
    nacre_frame_desc def = {0};
    static const float none[NACRE_ENV_SH][3];
    r->stats.environment = frame && memcmp(frame->env_sh, none, sizeof none) != 0;
    nacre_result res = nacre_env_prepare(r, frame, err);
    if (res != NACRE_OK) return res;
    if (r->lightmap_steps) return nacre_stage_prepare(r, frame, w, h, err);
    for (uint32_t i = 0; i < r->object_count; ++i)
        nacre_params_frame(&r->objects[i].params, frame ? frame : &def, w, h, &r->objects[i].frame);
    res = nacre_shadow_prepare(r, frame, &r->objects[0].frame.block, err);
    if (res != NACRE_OK) return res;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *o = &r->objects[i];
        nacre_shadow_fill(r, &o->frame.block);
        res = nacre_object_follow_frame(r, o, o->frame.light_count, err);
        if (res == NACRE_OK) res = nacre_object_follow_shadows(r, o, r->shadow.mask, err);
        if (res != NACRE_OK) return res;
        /* New shadow maps (another object moved, other lights) relight every object's maps. */
        o->update = o->use_lightmaps && (!o->lightmaps_valid || o->moved || r->shadow.update ||
                                         !nacre_lights_equal(&o->frame, &o->last_lit));
        memcpy((char *)o->frame_ubo.mapped + r->slot * r->ubo_stride, &o->frame.block, sizeof o->frame.block);
    }
    return NACRE_OK;
}

/* After recording: light maps are current for the frame's lights. */
static void note_recorded(nacre_renderer *r)
{
    /* An object without light maps has no build to clear its move: the shadow maps have seen it
     * now, and a flag left set would redraw them on every later frame. */
    for (uint32_t i = 0; i < r->object_count; ++i)
        if (!r->objects[i].use_lightmaps) r->objects[i].moved = false;
    if (r->lightmap_steps) {
        nacre_stage_recorded(r);
        return;
    }
    bool any = false;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *o = &r->objects[i];
        if (!o->update) continue;
        any = true;
        o->stats->lightmap_updates++;
        o->last_lit = o->frame;
        o->lightmaps_valid = true;
        o->moved = false;
        o->update = false;
    }
    if (any) r->stats.lightmap_updates++;
}

nacre_result nacre_renderer_render(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err)
{
    if (r->embedded)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "this renderer draws into the application's frame (frames_in_flight > 0): use "
                         "nacre_renderer_record");
    r->slot = 0;
    float scale = frame ? frame->pixel_scale : 0;
    if (!(scale >= 0 && scale <= 1)) /* NaN too */
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "pixel_scale %g is outside 0..1", (double)scale);
    /* The projection stays the whole target's; the viewport shrinks: the same view, fewer pixels. */
    r->draw_w = (uint32_t)r->width, r->draw_h = (uint32_t)r->height;
    if (scale > 0 && scale < 1)
        r->draw_w = (uint32_t)ceil((double)scale * r->width), r->draw_h = (uint32_t)ceil((double)scale * r->height);
    nacre_result res = nacre_rows_set(r, frame, err);
    if (res == NACRE_OK) res = prepare_frame(r, frame, r->width, r->height, err);
    if (res != NACRE_OK) return res;
    double t0 = nacre_now_ms();
    VK_TRY(err, vkResetCommandBuffer(r->cmd, 0));
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    VK_TRY(err, vkBeginCommandBuffer(r->cmd, &bi));
    r->rec = r->cmd;
    nacre_record_frame(r, NULL);
    VK_TRY(err, vkEndCommandBuffer(r->cmd));
    note_recorded(r);
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &r->cmd};
    VK_TRY(err, vkResetFences(r->ctx->device, 1, &r->fence));
    VK_TRY(err, nacre_queue_submit(r->ctx, 1, &si, r->fence));
    VK_TRY(err, vkWaitForFences(r->ctx->device, 1, &r->fence, VK_TRUE, UINT64_MAX));
    r->slot_cpu_ms[0] = nacre_now_ms() - t0;
    r->has_frame = true;
    return nacre_stats_collect(r, 0, true, err);
}

static nacre_result check_target(const nacre_renderer *r, VkCommandBuffer cmd, const nacre_vk_target *t,
                                 nacre_error *err)
{
    if (!r->embedded)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "nacre_renderer_record needs a renderer made with frames_in_flight > 0");
    if (!cmd || !t || !t->color_view || !t->depth_view || !t->color_format || !t->depth_format)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "nacre_renderer_record needs a command buffer and a target with colour and depth views and formats");
    if (t->width == 0 || t->height == 0 || t->width > 16384 || t->height > 16384)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "target size %ux%u is outside 1..16384", t->width, t->height);
    return NACRE_OK;
}

nacre_result nacre_renderer_record(nacre_renderer *r, VkCommandBuffer cmd, const nacre_frame_desc *frame,
                                   const nacre_vk_target *target, nacre_error *err)
{
    nacre_result res = check_target(r, cmd, target, err);
    if (res != NACRE_OK) return res;
    if (frame && (frame->row_first || frame->row_count))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "a band of rows is for nacre_renderer_render only");
    double t0 = nacre_now_ms();
    /* The application waited for this slot's last frame before reusing it: its times are there. */
    if (r->slot_pending[r->slot] && (res = nacre_stats_collect(r, r->slot, false, err))) return res;
    if ((res = prepare_frame(r, frame, (int)target->width, (int)target->height, err))) return res;
    for (uint32_t i = 0; i < r->object_count; ++i)
        if ((res = nacre_object_target_pipeline(r, &r->objects[i], target->color_format, target->depth_format, err)))
            return res;
    r->rec = cmd;
    nacre_record_frame(r, target);
    note_recorded(r);
    r->slot_cpu_ms[r->slot] = nacre_now_ms() - t0; /* recording only: the GPU runs after */
    r->slot = (r->slot + 1) % r->slots;
    r->has_frame = true;
    return NACRE_OK;
}

nacre_result nacre_renderer_update_vertices(nacre_renderer *r, const nacre_vertex *vertices, uint32_t count,
                                            nacre_error *err)
{
    nacre_result res = nacre_renderer_update_object_vertices(r, 0, vertices, count, err);
    /* The viewer's pulse: light maps follow the shape when the lights next change. */
    if (res == NACRE_OK) r->objects[0].moved = false;
    return res;
}

nacre_result nacre_renderer_update_object_vertices(nacre_renderer *r, uint32_t object, const nacre_vertex *vertices,
                                                   uint32_t count, nacre_error *err)
{
    if (!r || object >= r->object_count)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "update_vertices: object %u out of range", object);
    nacre_object *o = &r->objects[object];
    size_t bytes = (size_t)count * sizeof *vertices;
    if (!vertices || bytes != (size_t)o->vertices.size)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "update_vertices: %u vertices given, the mesh has %zu", count,
                         (size_t)o->vertices.size / sizeof *vertices);
    /* Host-visible and coherent; render waited for the last frame, and an embedding application
     * has no frame of this renderer in flight when it changes shapes (nacre/nacre.h). */
    memcpy(o->vertices.mapped, vertices, bytes);
    o->moved = true;
    r->stage_dirty = true;
    if (r->pending && r->pending[object]) { /* its replacement being built has the same mesh */
        memcpy(r->pending[object]->o.vertices.mapped, vertices, bytes);
        r->pending[object]->o.moved = true;
    }
    return NACRE_OK;
}

uint32_t nacre_renderer_object_count(const nacre_renderer *r) { return r ? r->object_count : 0; }

/* The totals list every object's targets after the shared ones; rebuilt when an object is. */
static void rebuild_target_totals(nacre_renderer *r, uint32_t shared)
{
    nacre_stats *s = &r->stats;
    s->target_count = shared;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        const nacre_object_stats *os = &r->object_stats[i];
        for (uint32_t t = 0; t < os->target_count && s->target_count < NACRE_STATS_MAX_TARGETS; ++t) {
            nacre_target_stats *d = &s->targets[s->target_count++];
            *d = os->targets[t];
            if (r->object_count > 1) snprintf(d->name, sizeof d->name, "%.20s/%.26s", os->name, os->targets[t].name);
        }
    }
    sum_target_bytes(r);
}

static void sum_texture_bytes(nacre_renderer *r)
{
    r->stats.texture_bytes = 0;
    for (uint32_t i = 0; i < r->object_count; ++i) r->stats.texture_bytes += r->objects[i].texture_bytes;
}

/* The totals' mode, taps and layers after a material changed (as init_stats sets them). */
static void material_totals(nacre_renderer *r)
{
    nacre_stats *s = &r->stats;
    const nacre_object *o0 = &r->objects[0];
    snprintf(s->lighting, sizeof s->lighting, "%s", nacre_lighting_name(o0->lighting));
    s->taps = o0->taps;
    s->layer_count = 0;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        const nacre_object *o = &r->objects[i];
        if (o->lighting != o0->lighting) snprintf(s->lighting, sizeof s->lighting, "mixed");
        if (o->taps != o0->taps) s->taps = 0;
        if (o->layer_count > s->layer_count) s->layer_count = o->layer_count;
    }
}

/* The render targets the objects share (the totals list them before the objects'). */
static uint32_t shared_targets(const nacre_renderer *r)
{
    uint32_t shared = r->stats.target_count;
    for (uint32_t i = 0; i < r->object_count; ++i) shared -= r->object_stats[i].target_count;
    return shared;
}

/* `fresh` (with its stats `st`) replaces object `object`, taking the maps it borrowed. */
static void put_in_place(nacre_renderer *r, uint32_t object, nacre_object *fresh, const nacre_object_stats *st)
{
    uint32_t shared = shared_targets(r);
    nacre_object *old = &r->objects[object];
    nacre_textures_adopt(&fresh->tex, &old->tex);
    fresh->skin = old->skin, old->skin = NULL; /* the skin pass goes on, into the new vertex buffer */
    nacre_skin_rebind(r, fresh);
    nacre_object_destroy(r, old);
    *old = *fresh;
    old->stats = &r->object_stats[object];
    *old->stats = *st;
    rebuild_target_totals(r, shared);
    sum_texture_bytes(r);
    material_totals(r);
}

/* The object's mesh, read back from the GPU copy: vertices and indices are host-visible. */
static nacre_mesh object_mesh(const nacre_renderer *r, uint32_t object)
{
    const nacre_object *o = &r->objects[object];
    nacre_mesh mesh = o->mesh_info;
    mesh.name = r->object_stats[object].name;
    mesh.vertices = o->vertices.mapped;
    mesh.indices = o->indices.mapped;
    return mesh;
}

bool nacre_renderer_takes_in_place(nacre_renderer *r, uint32_t object, const nacre_material *m)
{
    if (!r || object >= r->object_count || !m) return false;
    nacre_mesh mesh = object_mesh(r, object);
    return nacre_object_fits(r, &r->objects[object], m, &mesh);
}

nacre_result nacre_renderer_set_material(nacre_renderer *r, uint32_t object, const nacre_material *m, nacre_error *err)
{
    if (!r || object >= r->object_count || !m)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "set_material: object %u out of range, or no material", object);
    nacre_object *old = &r->objects[object];
    nacre_mesh mesh = object_mesh(r, object);
    if (r->pending[object]) {
        /* A replacement still being built (stage.c) gives way to this material, once it is one
         * the object can take: it borrows the object's maps, which an update in place replaces. */
        nacre_result checked = nacre_object_check(r, m, &mesh, err);
        if (checked != NACRE_OK) return checked;
        nacre_stage_drop(r, object);
    }
    bool was_dirty = r->stage_dirty;
    r->stage_dirty = true; /* the next frame draws (stage.c) */
    bool in_place;
    nacre_result res = nacre_object_update(r, old, m, &mesh, &in_place, err);
    if (in_place || res != NACRE_OK) {
        sum_texture_bytes(r);
        if (!res) material_totals(r);
        return res;
    }

    /* Other resources: the new object is built beside the old one, taking the old one's maps
     * whose files did not change, so a failure changes nothing. */
    nacre_object_stats st = *old->stats;
    nacre_object fresh = {.stats = &st};
    nacre_queue_wait_idle(r->ctx); /* the old object's resources may be in use */
    uint32_t before_targets = r->stats.target_count, before_pipes = r->stats.pipeline_count;
    res = nacre_object_create(r, &fresh, m, &mesh, old->sources, old->source_count, st.name, old->spec[NACRE_SC_LIGHTS],
                              &old->tex, err);
    r->stats.target_count = before_targets; /* the totals are rebuilt below */
    if (res != NACRE_OK) {
        r->stats.pipeline_count = before_pipes;
        sum_texture_bytes(r);
        return res;
    }
    if (r->lightmap_steps && fresh.use_lightmaps) {
        /* Staged: drawn once its light maps are complete (stage.c); the old one until then. */
        nacre_pending *p = calloc(1, sizeof *p);
        if (!p) {
            nacre_object_destroy(r, &fresh);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
        }
        p->o = fresh, p->stats = st, p->o.stats = &p->stats;
        r->pending[object] = p;
        /* The object on screen is as it was: a still view keeps its picture (no composite)
         * until the replacement is complete, as the viewer's refine of a preview wants. */
        r->stage_dirty = was_dirty;
        return NACRE_OK;
    }
    put_in_place(r, object, &fresh, &st);
    return NACRE_OK;
}

void nacre_renderer_commit_pending(nacre_renderer *r, uint32_t object)
{
    nacre_pending *p = r->pending[object];
    r->pending[object] = NULL;
    nacre_queue_wait_idle(r->ctx); /* an application's frames may still draw the old object */
    put_in_place(r, object, &p->o, &p->stats);
    free(p);
}

nacre_result nacre_renderer_read_image(nacre_renderer *r, nacre_image *out, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    if (r->embedded)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "this renderer draws into the application's images; it has none to read");
    if (!r->has_frame) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no frame has been rendered yet");
    if (r->ss == 1) return nacre_image_readback(r->ctx, &r->color, 0, r->color_layout, out, err);
    nacre_image big = {0};
    nacre_result res = nacre_image_readback(r->ctx, &r->color, 0, r->color_layout, &big, err);
    if (res == NACRE_OK) res = nacre_image_box_resolve(&big, r->ss, out, err);
    nacre_image_free(&big);
    return res;
}

nacre_result nacre_renderer_read_object_lightmap(nacre_renderer *r, uint32_t object, int layer, nacre_image *out,
                                                 nacre_error *err)
{
    memset(out, 0, sizeof *out);
    if (object >= r->object_count)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "object %u out of range 0..%u", object, r->object_count - 1);
    nacre_object *o = &r->objects[object];
    if (!o->use_lightmaps)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "lighting mode %s has no light maps", nacre_lighting_name(o->lighting));
    if (layer < 0 || layer >= o->layer_count)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "layer %d out of range 0..%d", layer, o->layer_count - 1);
    /* Staged: the complete ones on screen, not a build under way. */
    const nacre_gpu_image *lm = r->lightmap_steps ? &o->lm_shown : &o->lm;
    if (r->lightmap_steps ? !o->has_shown : !o->lightmaps_valid)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "no frame has been rendered yet");
    /* An embedding application may still have frames in flight that write them. */
    if (r->embedded) nacre_queue_wait_idle(r->ctx);
    return nacre_image_readback(r->ctx, lm, (uint32_t)layer, VK_IMAGE_LAYOUT_GENERAL, out, err);
}

nacre_result nacre_renderer_read_lightmap(nacre_renderer *r, int layer, nacre_image *out, nacre_error *err)
{
    return nacre_renderer_read_object_lightmap(r, 0, layer, out, err);
}

const nacre_stats *nacre_renderer_stats(const nacre_renderer *r) { return &r->stats; }

nacre_vk_image_info nacre_renderer_vk_color(const nacre_renderer *r)
{
    return (nacre_vk_image_info){r->color.image, r->color.view, r->color.format, r->color_layout,
                                 r->color.width, r->color.height};
}

nacre_vk_image_info nacre_renderer_vk_object_lightmaps(const nacre_renderer *r, uint32_t object)
{
    if (object >= r->object_count) return (nacre_vk_image_info){0};
    const nacre_gpu_image *lm = r->lightmap_steps ? &r->objects[object].lm_shown : &r->objects[object].lm;
    return (nacre_vk_image_info){lm->image, lm->view, lm->format, VK_IMAGE_LAYOUT_GENERAL, lm->width, lm->height};
}

nacre_vk_image_info nacre_renderer_vk_lightmaps(const nacre_renderer *r)
{
    return nacre_renderer_vk_object_lightmaps(r, 0);
}
