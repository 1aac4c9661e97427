/* Shadow maps: a depth-only pass over every object of the renderer before the light maps, one
 * 2D-array layer per directional light (orthographic, fitted to the objects' bounds) and six per
 * point light (a cube's faces, perspective). shaders/shadow.glsl reads them in the light-map
 * texels (so the shadows soften down the layers as the light does) and per pixel for the outer
 * layer. Nothing exists until a frame has a shadow-casting light and a shadow can land on
 * something: a lone convex mesh (the sphere, the cube, the plane) shadows nothing, so it gets no
 * image, pipeline or pass. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "renderer.h"
#include "variant.h"

/* ---- light-space matrices (column-major, Vulkan clip space: depth 0..1) ---------------- */

static void look(const double eye[3], const double fwd[3], const double up_hint[3], double m[16])
{
    double f[3] = {fwd[0], fwd[1], fwd[2]}, s[3], u[3];
    s[0] = f[1] * up_hint[2] - f[2] * up_hint[1], s[1] = f[2] * up_hint[0] - f[0] * up_hint[2],
    s[2] = f[0] * up_hint[1] - f[1] * up_hint[0];
    double sl = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int k = 0; k < 3; ++k) s[k] /= sl;
    u[0] = s[1] * f[2] - s[2] * f[1], u[1] = s[2] * f[0] - s[0] * f[2], u[2] = s[0] * f[1] - s[1] * f[0];
    /* Rows s, u, -f; the view looks down -z. */
    double r[3][3] = {{s[0], s[1], s[2]}, {u[0], u[1], u[2]}, {-f[0], -f[1], -f[2]}};
    memset(m, 0, 16 * sizeof *m);
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) m[k * 4 + i] = r[i][k];
        m[12 + i] = -(r[i][0] * eye[0] + r[i][1] * eye[1] + r[i][2] * eye[2]);
    }
    m[15] = 1;
}

static void mul(const double a[16], const double b[16], nacre_gpu_mat4 *out)
{
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
            out->m[c * 4 + r] = (float)s;
        }
}

/* Orthographic: x, y in -h..h to -1..1, view depth near..far to 0..1. */
static void ortho(double h, double n, double f, double p[16])
{
    memset(p, 0, 16 * sizeof *p);
    p[0] = 1 / h, p[5] = 1 / h, p[10] = -1 / (f - n), p[14] = -n / (f - n), p[15] = 1;
}

/* Perspective of half-angle tangent t: depth f (d - n) / ((f - n) d), shadow.glsl's inverse. */
static void perspective(double t, double n, double f, double p[16])
{
    memset(p, 0, 16 * sizeof *p);
    p[0] = 1 / t, p[5] = 1 / t, p[10] = f / (n - f), p[11] = -1, p[14] = n * f / (n - f);
}

static uint32_t cast_mask(const nacre_renderer *r, const nacre_frame_desc *frame)
{
    if (!r->shadow.lands) return 0;
    if (frame->light_count <= 0) return 1; /* the default light, which casts */
    uint32_t mask = 0;
    for (int i = 0; i < frame->light_count && i < NACRE_MAX_LIGHTS; ++i)
        if (frame->lights[i].shadows != NACRE_SHADOWS_OFF) mask |= 1u << i;
    return mask;
}

/* Every casting light's maps: layers, matrices, texel sizes and depth ranges. */
static void fit_lights(nacre_renderer *r, const struct FrameBlock *block)
{
    nacre_shadow_state *s = &r->shadow;
    memset(s->gpu, 0, sizeof s->gpu);
    memset(s->vp, 0, sizeof s->vp);
    double c[3], rad = 0;
    for (int k = 0; k < 3; ++k) {
        c[k] = 0.5 * ((double)r->bounds_min[k] + r->bounds_max[k]);
        double h = 0.5 * ((double)r->bounds_max[k] - r->bounds_min[k]);
        rad += h * h;
    }
    rad = fmax(sqrt(rad), 1e-4) * 1.01;
    uint32_t layer = 0;
    for (int i = 0; i < NACRE_MAX_LIGHTS; ++i) {
        if (!(s->mask >> i & 1u)) continue;
        const GpuLight *l = &block->lights[i];
        struct GpuShadow *g = &s->gpu[i];
        g->layer = (int32_t)layer;
        double view[16], proj[16];
        if (!l->is_point) {
            double L[3] = {l->pos_dir.x, l->pos_dir.y, l->pos_dir.z};
            double eye[3] = {c[0] + L[0] * 2 * rad, c[1] + L[1] * 2 * rad, c[2] + L[2] * 2 * rad};
            double fwd[3] = {-L[0], -L[1], -L[2]};
            double up[3] = {0, 1, 0};
            if (fabs(L[1]) > 0.99) up[1] = 0, up[2] = 1;
            look(eye, fwd, up, view);
            g->near_m = (float)(0.5 * rad), g->far_m = (float)(3.5 * rad);
            g->texel_m = (float)(2 * rad / NACRE_SHADOW_SIZE);
            ortho(rad, g->near_m, g->far_m, proj);
            mul(proj, view, &s->vp[layer++]);
            continue;
        }
        double P[3] = {l->pos_dir.x, l->pos_dir.y, l->pos_dir.z}, far = 0;
        for (int k = 0; k < 8; ++k) { /* the farthest corner of the bounds */
            double d2 = 0;
            for (int a = 0; a < 3; ++a) {
                double q = (k >> a & 1) ? r->bounds_max[a] : r->bounds_min[a];
                d2 += (q - P[a]) * (q - P[a]);
            }
            far = fmax(far, sqrt(d2));
        }
        far = fmax(far * 1.01, 1e-3);
        g->far_m = (float)far, g->near_m = (float)fmax(far * 1e-4, 1e-4);
        g->texel_m = (float)(2 * NACRE_SHADOW_CUBE_SPAN / NACRE_SHADOW_SIZE);
        perspective(NACRE_SHADOW_CUBE_SPAN, g->near_m, g->far_m, proj);
        static const double F[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        static const double U[6][3] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
        for (int f = 0; f < 6; ++f) {
            look(P, F[f], U[f], view);
            mul(proj, view, &s->vp[layer++]);
        }
    }
    s->layers = layer;
}

static void destroy_map(nacre_renderer *r)
{
    for (uint32_t i = 0; i < 6 * NACRE_MAX_LIGHTS; ++i)
        if (r->shadow.layer_views[i]) vkDestroyImageView(r->ctx->device, r->shadow.layer_views[i], NULL);
    memset(r->shadow.layer_views, 0, sizeof r->shadow.layer_views);
    nacre_gpu_image_destroy(r->ctx, &r->shadow.map);
}

/* The stats' entry for the maps: added once, its size following the image. */
static void note_target(nacre_renderer *r)
{
    nacre_stats *st = &r->stats;
    for (uint32_t i = 0; i < st->target_count; ++i)
        if (!strcmp(st->targets[i].name, "shadow-maps")) {
            st->target_bytes -= st->targets[i].bytes;
            st->targets[i].layers = r->shadow.map.layers, st->targets[i].bytes = r->shadow.map.bytes;
            st->target_bytes += r->shadow.map.bytes;
            return;
        }
    nacre_stats_add_target(st, "shadow-maps", &r->shadow.map, "d32f");
    st->target_bytes += r->shadow.map.bytes;
}

static nacre_result make_resources(nacre_renderer *r, nacre_error *err)
{
    nacre_shadow_state *s = &r->shadow;
    nacre_context *ctx = r->ctx;
    nacre_result res;
    if (!s->sampler) {
        VkSamplerCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO, .magFilter = VK_FILTER_NEAREST,
                                  .minFilter = VK_FILTER_NEAREST, .mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                  .addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                  .addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
                                  .addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                  .borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE};
        VK_TRY(err, vkCreateSampler(ctx->device, &si, NULL, &s->sampler));
    }
    if (!s->pipeline) {
        uint32_t spec[NACRE_SPEC_COUNT] = {0};
        nacre_variant_targets t = {.lm_format = r->lm_format};
        nacre_variant_key key = nacre_variant_key_make(spec, NACRE_PROG_SHADOW, &t);
        bool built;
        if ((res = nacre_pipeline_get(ctx, &key, &s->pipeline, &built, err))) return res;
        nacre_stats *st = &r->stats;
        if (st->pipeline_count < NACRE_STATS_MAX_PIPELINES)
            snprintf(st->pipelines[st->pipeline_count++], sizeof st->pipelines[0], "shadow d32f%s",
                     built ? "" : " (cached)");
    }
    if (s->map.image && s->map.layers == s->layers) return NACRE_OK;
    /* A frame in flight may still read the old maps or the descriptor sets rewritten below. */
    if (r->has_frame) nacre_queue_wait_idle(ctx);
    destroy_map(r);
    if ((res = nacre_image_create(ctx, NACRE_SHADOW_SIZE, NACRE_SHADOW_SIZE, s->layers, 1, VK_FORMAT_D32_SFLOAT,
                                  VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, true,
                                  &s->map, err)))
        return res;
    for (uint32_t i = 0; i < s->layers; ++i)
        if ((res = nacre_image_view_create(ctx, &s->map, VK_IMAGE_VIEW_TYPE_2D, i, 1, &s->layer_views[i], err)))
            return res;
    note_target(r);
    /* The descriptors name the new image (read only once the first pass has written it). */
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object_write_sets(r, &r->objects[i]);
        /* and a replacement a staged build is making beside the object (stage.c) */
        if (r->pending && r->pending[i]) nacre_object_write_sets(r, &r->pending[i]->o);
    }
    return NACRE_OK;
}

nacre_result nacre_shadow_prepare(nacre_renderer *r, const nacre_frame_desc *frame, const struct FrameBlock *block,
                                  nacre_error *err)
{
    nacre_shadow_state *s = &r->shadow;
    nacre_frame_desc def = {0};
    s->mask = cast_mask(r, frame ? frame : &def);
    s->update = false;
    if (!s->mask) {
        memset(s->gpu, 0, sizeof s->gpu);
        memset(s->vp, 0, sizeof s->vp);
        return NACRE_OK;
    }
    fit_lights(r, block);
    nacre_result res = make_resources(r, err);
    if (res != NACRE_OK) {
        s->mask = 0; /* nothing reads a map this frame: the objects keep their pipelines */
        return res;
    }
    bool moved = false;
    for (uint32_t i = 0; i < r->object_count; ++i) moved |= r->objects[i].moved;
    s->update = !s->valid || moved || memcmp(s->gpu, s->last_gpu, sizeof s->gpu) != 0 ||
                memcmp(s->vp, s->last_vp, sizeof s->vp) != 0;
    if (s->update) {
        memcpy(s->last_gpu, s->gpu, sizeof s->gpu);
        memcpy(s->last_vp, s->vp, sizeof s->vp);
        s->valid = true;
    }
    return NACRE_OK;
}

void nacre_shadow_fill(const nacre_renderer *r, struct FrameBlock *block)
{
    memcpy(block->shadows, r->shadow.gpu, sizeof block->shadows);
    memcpy(block->shadow_vp, r->shadow.vp, sizeof block->shadow_vp);
}

void nacre_shadow_record(nacre_renderer *r)
{
    nacre_shadow_state *s = &r->shadow;
    if (!s->update) return;
    VkCommandBuffer cmd = r->rec;
    const VkPipelineStageFlags2 TESTS =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    nacre_barrier_image(cmd, s->map.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_MEMORY_READ_BIT, TESTS,
                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                        0, 1);
    uint32_t n = NACRE_SHADOW_SIZE, offset = (uint32_t)(r->slot * r->ubo_stride);
    VkViewport vp = {0, 0, (float)n, (float)n, 0, 1};
    VkRect2D sc = {{0, 0}, {n, n}};
    for (uint32_t layer = 0; layer < s->layers; ++layer) {
        VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                           .imageView = s->layer_views[layer],
                                           .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                           .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR, .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
                                           .clearValue = {.depthStencil = {1.0f, 0}}};
        VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = sc, .layerCount = 1,
                              .pDepthAttachment = &depth};
        vkCmdBeginRendering(cmd, &ri);
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &sc);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, s->pipeline);
        for (uint32_t i = 0; i < r->object_count; ++i) {
            nacre_object *o = &r->objects[i];
            VkDeviceSize voff = 0;
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r->ctx->pipeline_layout, 0, 1, &o->set_main,
                                    1, &offset);
            vkCmdBindVertexBuffers(cmd, 0, 1, &o->vertices.buffer, &voff);
            vkCmdBindIndexBuffer(cmd, o->indices.buffer, 0, VK_INDEX_TYPE_UINT32);
            vkCmdDrawIndexed(cmd, o->index_count, 1, 0, 0, layer); /* the instance names the layer */
        }
        vkCmdEndRendering(cmd);
    }
    nacre_barrier_image(cmd, s->map.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, TESTS,
                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, 0, 1);
}

void nacre_shadow_destroy(nacre_renderer *r)
{
    destroy_map(r);
    if (r->shadow.sampler) vkDestroySampler(r->ctx->device, r->shadow.sampler, NULL);
    r->shadow.sampler = VK_NULL_HANDLE;
}
