/* Passes: records one frame. Light maps (raster, dilate, one propagation per deeper layer) of
 * each object whose lights or shape changed; then the objects into one colour and depth target:
 * the fragment composite in one render pass, or per object a G-buffer pass (depth kept from the
 * objects before) and a compute composite that writes the pixels the object covers, or the
 * fragment composite into the application's own images. Every pass is bracketed by timestamps. */
#include <stdio.h>
#include <string.h>

#include "renderer.h"
#include "skin.h"

static const VkPipelineStageFlags2 ALL = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
static const VkAccessFlags2 RW = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
static const VkPipelineStageFlags2 FRAG_TESTS =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
static const VkAccessFlags2 DEPTH_RW =
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;

/* Times a pass in the totals (`total`: by name) and in object `o` (NULL: none). Passes may
 * nest (an object's draw inside the frame's composite): begin returns the pair to end. */
static int pass_begin(nacre_renderer *r, nacre_object *o, bool total, const char *name)
{
    uint32_t slot = r->slot, i = r->slot_pass_count[slot];
    if (i >= NACRE_STATS_MAX_PASSES) return -1;
    nacre_pass_slot *p = &r->slot_pass[slot][i];
    p->total = total ? nacre_stats_pass_index(&r->stats, name) : -1;
    /* A replacement being built (stage.c) is not one of r->objects yet: its times go to the totals. */
    bool own = o && o >= r->objects && o < r->objects + r->object_count;
    p->object = own ? (int)(o - r->objects) : -1;
    p->object_pass = own ? nacre_object_stats_pass_index(o->stats, name) : -1;
    vkCmdWriteTimestamp2(r->rec, ALL, r->queries, slot * 2 * NACRE_STATS_MAX_PASSES + 2 * i);
    r->slot_pass_count[slot]++;
    return (int)i;
}

static void pass_end(nacre_renderer *r, int i)
{
    if (i < 0) return;
    vkCmdWriteTimestamp2(r->rec, ALL, r->queries, r->slot * 2 * NACRE_STATS_MAX_PASSES + 2 * (uint32_t)i + 1);
}

static void bind(nacre_renderer *r, VkPipelineBindPoint point, VkPipeline p, VkDescriptorSet set)
{
    uint32_t offset = (uint32_t)((r->slot + r->ubo_shift) * r->ubo_stride); /* ubo_shift: stage.c */
    vkCmdBindPipeline(r->rec, point, p);
    vkCmdBindDescriptorSets(r->rec, point, r->ctx->pipeline_layout, 0, 1, &set, 1, &offset);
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

/* The triangles; with `skirts`, the light-map skirts before them (nacre/mesh.h), so that the
 * triangles keep every texel they cover. */
static void draw_mesh_with(nacre_renderer *r, nacre_object *o, bool skirts)
{
    VkDeviceSize off = 0;
    vkCmdBindVertexBuffers(r->rec, 0, 1, &o->vertices.buffer, &off);
    vkCmdBindIndexBuffer(r->rec, o->indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    if (skirts && o->skirt_index_count) vkCmdDrawIndexed(r->rec, o->skirt_index_count, 1, o->index_count, 0, 0);
    vkCmdDrawIndexed(r->rec, o->index_count, 1, 0, 0, 0);
}

static void draw_mesh(nacre_renderer *r, nacre_object *o) { draw_mesh_with(r, o, false); }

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

static void push(nacre_renderer *r, const struct PassPush *pc)
{
    vkCmdPushConstants(r->rec, r->ctx->pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof *pc, pc);
}

/* Rows y0.. of a dispatch w wide: the same workgroups as the whole one's (y0 a multiple of 8). */
static void dispatch_rows(nacre_renderer *r, uint32_t w, uint32_t y0, uint32_t rows)
{
    vkCmdDispatchBase(r->rec, 0, y0 / 8, 0, groups(w), groups(rows), 1);
}

/* A band's rows of a light-map dispatch (pass_band.c). */
static void dispatch_band(nacre_renderer *r, const nacre_object *o, const nacre_band *b)
{
    dispatch_rows(r, (uint32_t)o->lm_size, b->y0, b->rows);
}

/* Propagation "pyramid", step k: sweep 0 level 0 (the shadowed map), sweep 1 levels 1..top
 * each from the one below (a barrier between: level L reads L-1), sweep 2 light map k read
 * from them. */
static void record_pyramid_sweep(nacre_renderer *r, nacre_object *o, int k, int sweep, const nacre_band *b)
{
    VkCommandBuffer cmd = r->rec;
    uint32_t lm = (uint32_t)o->lm_size;
    int top = o->pyr_top[k];
    if (sweep == 0) {
        bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, o->p_pyr_shadow, o->set_prop[k]);
        push(r, &o->params.propagate[k]);
        dispatch_band(r, o, b);
    } else if (sweep == 1) {
        for (int l = 1; l <= top; ++l) {
            if (l > 1) compute_to_compute(cmd);
            struct PassPush pl = {.layer = l, .size = (int)(lm >> l)};
            bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, o->p_pyr_down, o->set_pyr[l]);
            push(r, &pl);
            vkCmdDispatch(cmd, groups(lm >> l), groups(lm >> l), 1);
        }
    } else {
        struct PassPush pk = o->params.propagate[k];
        pk.flags |= top << 8; /* the read stops at the top built */
        bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, o->p_pyr_read, o->set_prop[k]);
        push(r, &pk);
        dispatch_band(r, o, b);
    }
}

/* A later band: the bands before it kept, the image in layout `from` (the first band, or a
 * target never drawn, starts from UNDEFINED). */
static void band_to_attachment(VkCommandBuffer cmd, nacre_gpu_image *img, bool first, VkImageLayout from)
{
    if (first) to_attachment(cmd, img);
    else
        nacre_barrier_image(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, from, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                            ALL, RW, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                            VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, 0, 1);
}

/* Light-map step 0: the raster of the outer layer's light (and the stretch map), in rows
 * b->y0.. (the clear and the scissor: the draw is the whole one). */
static void record_raster(nacre_renderer *r, nacre_object *o, const nacre_band *b)
{
    VkCommandBuffer cmd = r->rec;
    uint32_t lm = (uint32_t)o->lm_size;
    int pass = pass_begin(r, o, true, "lightmap");
    const VkImageLayout SR = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    band_to_attachment(cmd, &o->lm_raw, b->y0 == 0, SR);
    if (o->use_stretch) band_to_attachment(cmd, &o->stretch_raw, b->y0 == 0, SR);
    VkRenderingAttachmentInfo att[2] = {color_attachment(o->lm_raw.view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL),
                                        color_attachment(o->stretch_raw.view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL)};
    VkRect2D band = {{0, (int32_t)b->y0}, {lm, b->rows}};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = band, .layerCount = 1,
                          .colorAttachmentCount = o->use_stretch ? 2 : 1, .pColorAttachments = att};
    VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = o->lm_depth.view,
                                       .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                       .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR, .storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                       .clearValue = {.depthStencil = {1.0f, 0}}};
    if (o->p_lightmap_cons) { /* each band's own: nothing is kept across bands */
        nacre_barrier_image(cmd, o->lm_depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, ALL, RW, FRAG_TESTS, DEPTH_RW, 0, 1);
        ri.pDepthAttachment = &depth;
    }
    vkCmdBeginRendering(cmd, &ri);
    viewport(cmd, lm, lm);
    vkCmdSetScissor(cmd, 0, 1, &band);
    bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, o->p_lightmap, o->set_main);
    draw_mesh_with(r, o, true);
    if (o->p_lightmap_cons) { /* every texel a triangle touches that the draws above left empty (conservative.h) */
        bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, o->p_lightmap_cons, o->set_main);
        draw_mesh(r, o);
    }
    vkCmdEndRendering(cmd);
    to_sampled(cmd, &o->lm_raw);
    if (o->use_stretch) to_sampled(cmd, &o->stretch_raw);
    pass_end(r, pass);
}

/* Step 1: the dilation into light map 0 (and the stretch map). */
static void record_dilate(nacre_renderer *r, nacre_object *o, const nacre_band *b)
{
    struct PassPush pc = {.layer = 0, .size = o->lm_size};
    int pass = pass_begin(r, o, true, "dilate");
    bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, o->p_dilate, o->set_main);
    vkCmdPushConstants(r->rec, r->ctx->pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    dispatch_band(r, o, b);
    pass_end(r, pass);
}

/* One sweep of propagation step k over the band's rows: the Gaussian's u (into the temporary)
 * or v (into light map k), the pyramid's, or the disc's one. */
static void record_sweep(nacre_renderer *r, nacre_object *o, int k, int sweep, const nacre_band *b)
{
    VkCommandBuffer cmd = r->rec;
    const struct PassPush *pk = &o->params.propagate[k];
    if (o->pyramid) {
        record_pyramid_sweep(r, o, k, sweep, b);
        return;
    }
    VkPipeline p = !o->gaussian ? o->p_propagate : sweep == 0 ? o->p_gauss_u : o->p_gauss_v;
    bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, p, o->set_prop[k]);
    vkCmdPushConstants(cmd, r->ctx->pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof *pk, pk);
    dispatch_band(r, o, b);
}

/* Step 1 + k: light map k from light map k - 1: every sweep (a barrier between: each reads
 * the one before), or the band's sweep alone. */
static void record_propagate(nacre_renderer *r, nacre_object *o, int k, const nacre_band *b)
{
    VkCommandBuffer cmd = r->rec;
    compute_to_compute(cmd);
    char name[48];
    snprintf(name, sizeof name, "propagate-%d", k);
    int pass = pass_begin(r, o, true, name);
    if (b->sweep >= 0) record_sweep(r, o, k, b->sweep, b);
    else
        for (int s = 0; s < nacre_band_sweeps(o); ++s) {
            if (s > 0) compute_to_compute(cmd);
            record_sweep(r, o, k, s, b);
        }
    pass_end(r, pass);
}

/* Staged builds' last step: the finished light maps into the ones the composite reads, all
 * layers in one copy, so a frame never shows some layers of one build and some of another. */
static void record_publish(nacre_renderer *r, nacre_object *o)
{
    VkCommandBuffer cmd = r->rec;
    int pass = pass_begin(r, o, true, "lightmap-publish");
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkImageSubresourceLayers all = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, (uint32_t)o->layer_count};
    VkImageCopy region = {.srcSubresource = all, .dstSubresource = all,
                          .extent = {(uint32_t)o->lm_size, (uint32_t)o->lm_size, 1}};
    vkCmdCopyImage(cmd, o->lm.image, VK_IMAGE_LAYOUT_GENERAL, o->lm_shown.image, VK_IMAGE_LAYOUT_GENERAL, 1, &region);
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    pass_end(r, pass);
}

void nacre_record_lightmap_step(nacre_renderer *r, nacre_object *o, int step)
{
    nacre_band b = nacre_band_of_step(r, o, step);
    if (b.pass == 0) record_raster(r, o, &b);
    else if (b.pass == 1) record_dilate(r, o, &b);
    else if (b.pass <= o->layer_count) record_propagate(r, o, b.pass - 1, &b);
    else record_publish(r, o);
}

/* After the light-map steps of a frame: their writes before the composite's reads. */
void nacre_record_lightmaps_done(nacre_renderer *r)
{
    nacre_barrier_memory(r->rec, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

/* Raster, dilate, one propagation per deeper layer, all in this frame. */
static void record_lightmaps(nacre_renderer *r, nacre_object *o)
{
    for (int s = 0; s < nacre_lightmap_step_count(r, o); ++s) nacre_record_lightmap_step(r, o, s);
    nacre_record_lightmaps_done(r);
}

/* Begins rendering into `colors` and the renderer's depth, in the frame's band of rows
 * (pass_rows.c): cleared for the first camera pass of a frame, kept (and stored) for the
 * objects after it. A clear covers the render area alone: in a band, the renderer's colour
 * (its layout kept, not discarded) keeps the rows outside it. */
static void begin_camera_pass(nacre_renderer *r, nacre_gpu_image **colors, uint32_t count, bool first, bool keep)
{
    VkCommandBuffer cmd = r->rec;
    uint32_t w = r->draw_w, h = r->draw_h; /* nacre_renderer_render: the frame's pixel_scale */
    VkRect2D area = nacre_rows_area(r);
    VkRenderingAttachmentInfo att[NACRE_MAX_COLOR_ATTACHMENTS];
    for (uint32_t i = 0; i < count; ++i) {
        bool band = r->rows_band && colors[i] == &r->color;
        band_to_attachment(cmd, colors[i], !band, r->has_frame ? r->color_layout : VK_IMAGE_LAYOUT_UNDEFINED);
        att[i] = color_attachment(colors[i]->view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    }
    const VkImageLayout DL = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    if (first)
        nacre_barrier_image(cmd, r->depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED, DL, ALL, RW,
                            FRAG_TESTS, DEPTH_RW, 0, 1);
    else
        nacre_barrier_image(cmd, r->depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, DL, DL, FRAG_TESTS,
                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, FRAG_TESTS, DEPTH_RW, 0, 1);
    VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = r->depth.view,
                                       .imageLayout = DL,
                                       .loadOp = first ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD,
                                       .storeOp = keep ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                       .clearValue = {.depthStencil = {1.0f, 0}}};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = area, .layerCount = 1,
                          .colorAttachmentCount = count, .pColorAttachments = att, .pDepthAttachment = &depth};
    vkCmdBeginRendering(cmd, &ri);
    viewport(cmd, w, h);
    vkCmdSetScissor(cmd, 0, 1, &area);
}

static void record_fragment(nacre_renderer *r)
{
    bool one = r->object_count == 1;
    int pass = pass_begin(r, one ? &r->objects[0] : NULL, true, "composite");
    nacre_gpu_image *c = &r->color;
    begin_camera_pass(r, &c, 1, true, false);
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *o = &r->objects[i];
        int draw = one ? -1 : pass_begin(r, o, false, "composite"); /* each object's draw, inside the pass */
        bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, o->p_composite, o->set_draw);
        draw_mesh(r, o);
        pass_end(r, draw);
    }
    vkCmdEndRendering(r->rec);
    pass_end(r, pass);
}

static void record_compute(nacre_renderer *r)
{
    VkCommandBuffer cmd = r->rec;
    /* Each object's composite writes only the pixels it covers; the rest stay clear. */
    if (r->rows_band) nacre_rows_clear_color(r);
    else {
        nacre_barrier_image(cmd, r->color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, ALL, RW, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT, 0, 1);
        VkClearColorValue clear = {{0, 0, 0, 0}};
        VkImageSubresourceRange range = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, r->color.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &clear, 1, &range);
        nacre_barrier_image(cmd, r->color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                            VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0, 1);
    }
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *o = &r->objects[i];
        int pass = pass_begin(r, o, true, "gbuffer");
        nacre_gpu_image *g[NACRE_MAX_COLOR_ATTACHMENTS] = {&r->gbuf[0], &r->gbuf[1], &r->gbuf[2], &r->gbuf[3], &r->gbuf[4]};
        uint32_t n = o->lm_own_uv ? 5 : 3; /* the light-map UV and its 2x2 besides */
        if (o->params.vertex_color) g[n++] = &r->gbuf[5]; /* and the vertex colour after them */
        begin_camera_pass(r, g, n, i == 0, i + 1 < r->object_count);
        bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, o->p_gbuffer, o->set_draw);
        draw_mesh(r, o);
        vkCmdEndRendering(cmd);
        for (uint32_t k = 0; k < n; ++k) to_sampled(cmd, g[k]);
        pass_end(r, pass);
        pass = pass_begin(r, o, true, "composite");
        if (i > 0) compute_to_compute(cmd); /* the objects before wrote their pixels */
        bind(r, VK_PIPELINE_BIND_POINT_COMPUTE, o->p_composite, o->set_draw);
        dispatch_rows(r, r->draw_w, r->row_y0, r->row_n);
        pass_end(r, pass);
    }
}

/* Into the application's images, after what it drew there in the same command buffer. */
static void record_target(nacre_renderer *r, const nacre_vk_target *t)
{
    VkCommandBuffer cmd = r->rec;
    VkImageLayout dl = t->depth_layout ? t->depth_layout : VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | FRAG_TESTS,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | FRAG_TESTS,
                         VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | DEPTH_RW);
    VkRenderingAttachmentInfo color = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = t->color_view,
                                       .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                       .loadOp = VK_ATTACHMENT_LOAD_OP_LOAD, .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
    VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = t->depth_view,
                                       .imageLayout = dl, .loadOp = VK_ATTACHMENT_LOAD_OP_LOAD,
                                       .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = {{0, 0}, {t->width, t->height}},
                          .layerCount = 1, .colorAttachmentCount = 1, .pColorAttachments = &color,
                          .pDepthAttachment = &depth};
    int pass = pass_begin(r, r->object_count == 1 ? &r->objects[0] : NULL, true, "composite");
    vkCmdBeginRendering(cmd, &ri);
    viewport(cmd, t->width, t->height);
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *o = &r->objects[i];
        bind(r, VK_PIPELINE_BIND_POINT_GRAPHICS, o->p_target, o->set_draw);
        draw_mesh(r, o);
    }
    vkCmdEndRendering(cmd);
    pass_end(r, pass);
}

void nacre_record_frame(nacre_renderer *r, const nacre_vk_target *target)
{
    VkCommandBuffer cmd = r->rec;
    uint32_t slot = r->slot;
    r->slot_pass_count[slot] = 0;
    vkCmdResetQueryPool(cmd, r->queries, slot * 2 * NACRE_STATS_MAX_PASSES, 2 * NACRE_STATS_MAX_PASSES);
    /* Orders every earlier submission's use of the light maps (an earlier frame, still in flight
     * on this queue, reading them) before this frame rewrites them. */
    nacre_barrier_memory(cmd, ALL, RW, ALL, RW);
    for (uint32_t i = 0; i < r->object_count; ++i)
        if (nacre_skin_pending(&r->objects[i])) { /* a new pose: skin.c, before its shadows and light maps */
            int pass = pass_begin(r, &r->objects[i], true, "skin");
            nacre_skin_dispatch(r, &r->objects[i]);
            pass_end(r, pass);
        }
    if (r->shadow.update) { /* the maps every light map and pixel below reads */
        int pass = pass_begin(r, NULL, true, "shadow");
        nacre_shadow_record(r);
        pass_end(r, pass);
    }
    if (r->lightmap_steps) nacre_stage_record(r); /* a bounded part of each build (stage.c) */
    else
        for (uint32_t i = 0; i < r->object_count; ++i)
            if (r->objects[i].update) record_lightmaps(r, &r->objects[i]);
    if (target) record_target(r, target);
    else if (r->lightmap_steps && r->stage_keep_picture) {
        /* stage.c: the last picture stands */
    } else if (r->path == NACRE_PATH_FRAGMENT) record_fragment(r);
    else record_compute(r);
    if (!target) nacre_barrier_memory(cmd, ALL, RW, VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT, RW);
    r->slot_pending[slot] = true;
}
