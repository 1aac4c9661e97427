/* Passes: records one frame. Light maps (raster, dilate, one propagation per deeper layer)
 * only when asked; then the composite, in the fragment shader or as G-buffer + compute.
 * Every pass is bracketed by timestamps. */
#include <stdio.h>
#include <string.h>

#include "renderer.h"

static const VkPipelineStageFlags2 ALL = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
static const VkAccessFlags2 RW = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;

static void pass_begin(nacre_renderer *r, const char *name)
{
    if (r->frame_pass_count >= NACRE_STATS_MAX_PASSES) return;
    int idx = nacre_stats_pass_index(&r->stats, name);
    r->frame_pass_stat[r->frame_pass_count] = idx < 0 ? 0 : idx;
    vkCmdWriteTimestamp2(r->cmd, ALL, r->queries, 2 * r->frame_pass_count);
}

static void pass_end(nacre_renderer *r)
{
    if (r->frame_pass_count >= NACRE_STATS_MAX_PASSES) return;
    vkCmdWriteTimestamp2(r->cmd, ALL, r->queries, 2 * r->frame_pass_count + 1);
    r->frame_pass_count++;
}

static void bind(nacre_renderer *r, VkPipelineBindPoint point, VkPipeline p, VkDescriptorSet set)
{
    vkCmdBindPipeline(r->cmd, point, p);
    vkCmdBindDescriptorSets(r->cmd, point, r->ctx->pipeline_layout, 0, 1, &set, 0, NULL);
}

static void viewport(VkCommandBuffer cmd, uint32_t w, uint32_t h)
{
    VkViewport vp = {0, 0, (float)w, (float)h, 0, 1};
    VkRect2D sc = {{0, 0}, {w, h}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
}

static VkRenderingAttachmentInfo color_attachment(VkImageView view, VkImageLayout layout)
{
    return (VkRenderingAttachmentInfo){.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = view,
                                       .imageLayout = layout, .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR,
                                       .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
}

static void draw_mesh(nacre_renderer *r)
{
    VkDeviceSize off = 0;
    vkCmdBindVertexBuffers(r->cmd, 0, 1, &r->vertices.buffer, &off);
    vkCmdBindIndexBuffer(r->cmd, r->indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(r->cmd, r->index_count, 1, 0, 0, 0);
}

static void to_attachment(VkCommandBuffer cmd, nacre_gpu_image *img)
{
    nacre_barrier_image(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, ALL, RW,
                        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, 0, 1);
}

static void to_sampled(VkCommandBuffer cmd, nacre_gpu_image *img)
{
    nacre_barrier_image(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, 0, 1);
}

static void compute_to_compute(VkCommandBuffer cmd)
{
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                             VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

static uint32_t groups(uint32_t n) { return (n + 7) / 8; }

static void record_lightmaps(nacre_renderer *r)
{
    VkCommandBuffer cmd = r->cmd;
    uint32_t lm = (uint32_t)r->lm_size;
    struct PassPush pc = {.layer = 0, .size = r->lm_size};

    pass_begin(r, "lightmap");
    to_attachment(cmd, &r->lm_raw);
    if (r->use_stretch) to_attachment(cmd, &r->stretch_raw);
    VkRenderingAttachmentInfo att[2] = {color_attachment(r->lm_raw.view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL),
                                        color_attachment(r->stretch_raw.view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL)};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = {{0, 0}, {lm, lm}}, .layerCount = 1,
                          .colorAttachmentCount = r->use_stretch ? 2 : 1, .pColorAttachments = att};
    vkCmdBeginRendering(cmd, &ri);
    viewport(cmd, lm, lm);
    bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, r->p_lightmap, r->set_main);
    draw_mesh(r);
    vkCmdEndRendering(cmd);
    to_sampled(cmd, &r->lm_raw);
    if (r->use_stretch) to_sampled(cmd, &r->stretch_raw);
    pass_end(r);

    pass_begin(r, "dilate");
    bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, r->p_dilate, r->set_main);
    vkCmdPushConstants(cmd, r->ctx->pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    vkCmdDispatch(cmd, groups(lm), groups(lm), 1);
    pass_end(r);

    for (int k = 1; k < r->layer_count; ++k) {
        compute_to_compute(cmd);
        char name[48];
        snprintf(name, sizeof name, "propagate-%d", k);
        pass_begin(r, name);
        const struct PassPush *pk = &r->params.propagate[k];
        bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, r->p_propagate, r->set_prop[k]);
        vkCmdPushConstants(cmd, r->ctx->pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof *pk, pk);
        vkCmdDispatch(cmd, groups(lm), groups(lm), 1);
        pass_end(r);
    }
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

static void record_camera_pass(nacre_renderer *r, VkPipeline p, nacre_gpu_image **colors, uint32_t count)
{
    VkCommandBuffer cmd = r->cmd;
    uint32_t w = (uint32_t)r->width, h = (uint32_t)r->height;
    VkRenderingAttachmentInfo att[NACRE_MAX_COLOR_ATTACHMENTS];
    for (uint32_t i = 0; i < count; ++i) {
        to_attachment(cmd, colors[i]);
        att[i] = color_attachment(colors[i]->view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    }
    nacre_barrier_image(cmd, r->depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                        VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, ALL, RW,
                        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, 0, 1);
    VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = r->depth.view,
                                       .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                       .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR, .storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                       .clearValue = {.depthStencil = {1.0f, 0}}};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = {{0, 0}, {w, h}}, .layerCount = 1,
                          .colorAttachmentCount = count, .pColorAttachments = att, .pDepthAttachment = &depth};
    vkCmdBeginRendering(cmd, &ri);
    viewport(cmd, w, h);
    bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, p, r->set_main);
    draw_mesh(r);
    vkCmdEndRendering(cmd);
}

void nacre_record_frame(nacre_renderer *r, bool update_lightmaps)
{
    VkCommandBuffer cmd = r->cmd;
    r->frame_pass_count = 0;
    vkCmdResetQueryPool(cmd, r->queries, 0, 2 * NACRE_STATS_MAX_PASSES);
    /* The previous frame finished on the host's fence wait; this orders its accesses before ours. */
    nacre_barrier_memory(cmd, ALL, RW, ALL, RW);
    if (update_lightmaps) record_lightmaps(r);

    if (r->path == NACRE_PATH_FRAGMENT) {
        pass_begin(r, "composite");
        nacre_gpu_image *c = &r->color;
        record_camera_pass(r, r->p_composite, &c, 1);
        pass_end(r);
    } else {
        pass_begin(r, "gbuffer");
        nacre_gpu_image *g[NACRE_MAX_COLOR_ATTACHMENTS] = {&r->gbuf[0], &r->gbuf[1], &r->gbuf[2], &r->gbuf[3], &r->gbuf[4]};
        uint32_t n = r->lm_own_uv ? 5 : 3; /* the light-map UV and its 2x2 besides */
        record_camera_pass(r, r->p_gbuffer, g, n);
        for (uint32_t i = 0; i < n; ++i) to_sampled(cmd, &r->gbuf[i]);
        pass_end(r);
        pass_begin(r, "composite");
        nacre_barrier_image(cmd, r->color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_GENERAL, ALL, RW, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0, 1);
        bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, r->p_composite, r->set_main);
        vkCmdDispatch(cmd, groups((uint32_t)r->width), groups((uint32_t)r->height), 1);
        pass_end(r);
    }
    nacre_barrier_memory(cmd, ALL, RW, VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT, RW);
}
