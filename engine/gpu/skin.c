/* The skin pass (skin.h; nacre_renderer_attach_anim, _pose_object, _read_object_vertices): an
 * object's file vertices before their pose (io.h's rig vertices), their morph deltas and the map
 * to the mesh's vertices (light-map skirts included) are uploaded once into device-local
 * buffers; a pose writes the palette (node and joint matrices) and the morph weights into two
 * small host-visible buffers, and the next frame dispatches shaders/skin.comp before the light
 * maps, writing the posed vertices into the object's vertex buffer. A frame with no new pose
 * records nothing here, and an object without an animation has none of this. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "anim_internal.h"
#include "skin.h"
#include "spv_skin.h" /* the skin module of shaders/programs.def */

_Static_assert(sizeof(nacre_vertex) == 4 * NACRE_SKIN_VTX_FLOATS, "nacre_vertex as skin.comp writes it");
_Static_assert(offsetof(nacre_vertex, position) == 4 * NACRE_SKIN_VTX_POSITION, "nacre_vertex.position");
_Static_assert(offsetof(nacre_vertex, normal) == 4 * NACRE_SKIN_VTX_NORMAL, "nacre_vertex.normal");
_Static_assert(offsetof(nacre_vertex, tangent) == 4 * NACRE_SKIN_VTX_TANGENT, "nacre_vertex.tangent");
_Static_assert(NACRE_SKIN_SKINNED == NACRE_IO_RIG_SKINNED && NACRE_SKIN_FLAT == NACRE_IO_RIG_FLAT, "rig flags");

struct nacre_skin {
    nacre_anim *anim;                    /* held (nacre_anim_retain), let go on destroy */
    nacre_buffer source, deltas, map;    /* device-local, written once */
    nacre_buffer palette, weights;       /* host-visible: a pose's matrices and morph weights */
    uint32_t slot_count, weight_count, vertex_count;
    bool file_tangents, mirrored;
    bool pending;                        /* a pose waits for the next frame's pass */
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout layout;
    VkShaderModule module;
    VkPipeline pipeline;
    VkDescriptorPool pool;
    VkDescriptorSet set;
};

void nacre_skin_destroy(nacre_renderer *r, struct nacre_skin *s)
{
    if (!s) return;
    VkDevice dev = r->ctx->device;
    if (s->pipeline) vkDestroyPipeline(dev, s->pipeline, NULL);
    if (s->module) vkDestroyShaderModule(dev, s->module, NULL);
    if (s->layout) vkDestroyPipelineLayout(dev, s->layout, NULL);
    if (s->set_layout) vkDestroyDescriptorSetLayout(dev, s->set_layout, NULL);
    if (s->pool) vkDestroyDescriptorPool(dev, s->pool, NULL);
    nacre_buffer *bufs[] = {&s->source, &s->deltas, &s->map, &s->palette, &s->weights};
    for (size_t i = 0; i < NACRE_ARRAY_LEN(bufs); ++i) nacre_buffer_destroy(r->ctx, bufs[i]);
    nacre_anim_destroy(s->anim);
    free(s);
}

/* A device-local storage buffer holding `bytes` of `data`, through a staging copy. */
static nacre_result upload(nacre_context *ctx, const void *data, size_t bytes, nacre_buffer *out, nacre_error *err)
{
    nacre_buffer staging;
    nacre_result res = nacre_buffer_create(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, &staging, err);
    if (res != NACRE_OK) return res;
    memcpy(staging.mapped, data, bytes);
    res = nacre_buffer_create(ctx, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false,
                              out, err);
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    if (res == NACRE_OK) res = nacre_cmd_begin(ctx, &cmd, err);
    if (res == NACRE_OK) {
        vkCmdCopyBuffer(cmd, staging.buffer, out->buffer, 1, &(VkBufferCopy){0, 0, bytes});
        res = nacre_cmd_submit_wait(ctx, cmd, err);
    }
    nacre_buffer_destroy(ctx, &staging);
    return res;
}

/* The rig's vertices and deltas in shared.h's layouts, uploaded. */
static nacre_result upload_rig(nacre_context *ctx, const nacre_io_gltf_rig_gpu *g, struct nacre_skin *s,
                               nacre_error *err)
{
    struct GpuSkinVertex *v = calloc(g->vertex_count ? g->vertex_count : 1, sizeof *v);
    struct GpuSkinDelta *d = calloc(g->delta_count ? g->delta_count : 1, sizeof *d);
    nacre_result res = NACRE_OK;
    if (!v || !d) res = NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the skin pass's vertices");
    for (uint32_t i = 0; res == NACRE_OK && i < g->vertex_count; ++i) {
        const nacre_io_gltf_rig_vertex *x = &g->vertices[i];
        memcpy(v[i].position, x->p, sizeof x->p);
        memcpy(v[i].normal, x->n, sizeof x->n);
        memcpy(v[i].tangent, x->t, sizeof x->t);
        memcpy(v[i].weight, x->weight, sizeof x->weight);
        memcpy(v[i].slot, x->slot, sizeof x->slot);
        memcpy(v[i].face, x->face, sizeof x->face);
        v[i].delta_first = x->delta_first, v[i].delta_count = x->delta_count;
        v[i].weight_first = x->weight_first, v[i].flags = x->flags;
    }
    for (uint32_t i = 0; res == NACRE_OK && i < g->delta_count; ++i) {
        memcpy(d[i].position, g->deltas[i].p, sizeof d[i].position);
        memcpy(d[i].normal, g->deltas[i].n, sizeof d[i].normal);
        memcpy(d[i].tangent, g->deltas[i].t, sizeof d[i].tangent);
    }
    if (res == NACRE_OK) res = upload(ctx, v, sizeof *v * (g->vertex_count ? g->vertex_count : 1), &s->source, err);
    if (res == NACRE_OK) res = upload(ctx, d, sizeof *d * (g->delta_count ? g->delta_count : 1), &s->deltas, err);
    free(v), free(d);
    return res;
}

/* The mesh's vertices: each a file vertex, a skirt's blend of mesh vertices, or one no triangle
 * uses (anim.c's map). */
static nacre_result upload_map(nacre_context *ctx, const nacre_anim *a, struct nacre_skin *s, nacre_error *err)
{
    struct GpuSkinOut *m = calloc(a->vertex_count ? a->vertex_count : 1, sizeof *m);
    if (!m) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the skin pass's map");
    for (uint32_t v = 0; v < a->vertex_count; ++v) {
        memcpy(m[v].rest_tangent, &a->rest_tangent[4 * (size_t)v], sizeof m[v].rest_tangent);
        if (v < a->tri_vertices) {
            m[v].src[0] = a->src[v];
            m[v].src[3] = a->src[v] == UINT32_MAX ? NACRE_SKIN_KEEP : NACRE_SKIN_DIRECT;
            continue;
        }
        const skirt_src *k = &a->skirt[v - a->tri_vertices];
        m[v].src[3] = NACRE_SKIN_SKIRT;
        for (int j = 0; j < 3; ++j) {
            /* find_skirt blends vertices of triangles, which have their file vertices */
            if (k->v[j] >= a->tri_vertices || a->src[k->v[j]] == UINT32_MAX) {
                free(m);
                return NACRE_ERR(err, NACRE_ERROR_MESH, "skirt vertex %u extends a vertex no triangle uses", v);
            }
            m[v].src[j] = k->v[j], m[v].w[j] = k->w[j];
        }
    }
    nacre_result res = upload(ctx, m, sizeof *m * (a->vertex_count ? a->vertex_count : 1), &s->map, err);
    free(m);
    return res;
}

static nacre_result make_pipeline(nacre_context *ctx, struct nacre_skin *s, nacre_error *err)
{
    VkDescriptorSetLayoutBinding b[NACRE_SKIN_B_COUNT];
    for (uint32_t i = 0; i < NACRE_SKIN_B_COUNT; ++i)
        b[i] = (VkDescriptorSetLayoutBinding){i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, NULL};
    VkDescriptorSetLayoutCreateInfo li = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
                                          .bindingCount = NACRE_SKIN_B_COUNT, .pBindings = b};
    VK_TRY(err, vkCreateDescriptorSetLayout(ctx->device, &li, NULL, &s->set_layout));
    VkPushConstantRange pcr = {VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(struct SkinPush)};
    VkPipelineLayoutCreateInfo pli = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, .setLayoutCount = 1,
                                      .pSetLayouts = &s->set_layout, .pushConstantRangeCount = 1,
                                      .pPushConstantRanges = &pcr};
    VK_TRY(err, vkCreatePipelineLayout(ctx->device, &pli, NULL, &s->layout));
    VkShaderModuleCreateInfo mi = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                   .codeSize = sizeof nacre_spv_skin_comp, .pCode = nacre_spv_skin_comp};
    VK_TRY(err, vkCreateShaderModule(ctx->device, &mi, NULL, &s->module));
    VkComputePipelineCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
                                      .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                                                .stage = VK_SHADER_STAGE_COMPUTE_BIT, .module = s->module,
                                                .pName = "main"},
                                      .layout = s->layout};
    VK_TRY(err, vkCreateComputePipelines(ctx->device, ctx->vk_cache, 1, &ci, NULL, &s->pipeline));
    VkDescriptorPoolSize ps = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, NACRE_SKIN_B_COUNT};
    VkDescriptorPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, .maxSets = 1,
                                     .poolSizeCount = 1, .pPoolSizes = &ps};
    VK_TRY(err, vkCreateDescriptorPool(ctx->device, &pi, NULL, &s->pool));
    VkDescriptorSetAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, .descriptorPool = s->pool,
                                      .descriptorSetCount = 1, .pSetLayouts = &s->set_layout};
    VK_TRY(err, vkAllocateDescriptorSets(ctx->device, &ai, &s->set));
    return NACRE_OK;
}

void nacre_skin_rebind(nacre_renderer *r, nacre_object *o)
{
    struct nacre_skin *s = o->skin;
    if (!s) return;
    const nacre_buffer *bufs[NACRE_SKIN_B_COUNT] = {
        [NACRE_SKIN_B_SOURCE] = &s->source,   [NACRE_SKIN_B_DELTAS] = &s->deltas,   [NACRE_SKIN_B_MAP] = &s->map,
        [NACRE_SKIN_B_PALETTE] = &s->palette, [NACRE_SKIN_B_WEIGHTS] = &s->weights, [NACRE_SKIN_B_VERTICES] = &o->vertices};
    VkDescriptorBufferInfo info[NACRE_SKIN_B_COUNT];
    VkWriteDescriptorSet w[NACRE_SKIN_B_COUNT];
    for (uint32_t i = 0; i < NACRE_SKIN_B_COUNT; ++i) {
        info[i] = (VkDescriptorBufferInfo){bufs[i]->buffer, 0, VK_WHOLE_SIZE};
        w[i] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = s->set, .dstBinding = i,
                                      .descriptorCount = 1, .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                      .pBufferInfo = &info[i]};
    }
    vkUpdateDescriptorSets(r->ctx->device, NACRE_SKIN_B_COUNT, w, 0, NULL);
}

static nacre_result skin_create(nacre_renderer *r, nacre_anim *a, struct nacre_skin *s,
                                nacre_error *err)
{
    const nacre_io_gltf_rig_gpu *g = NULL;
    nacre_result res = nacre_anim_gpu(a, &g, err);
    if (res != NACRE_OK) return res;
    s->anim = nacre_anim_retain(a), s->vertex_count = a->vertex_count, s->file_tangents = g->tangents != 0;
    s->mirrored = nacre_anim_mirrored(a);
    s->slot_count = g->slot_count, s->weight_count = g->weight_count;
    if ((res = upload_rig(r->ctx, g, s, err))) return res;
    if ((res = upload_map(r->ctx, a, s, err))) return res;
    if ((res = nacre_buffer_create(r->ctx, sizeof(float) * 16 * s->slot_count, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true,
                                   &s->palette, err)))
        return res;
    if ((res = nacre_buffer_create(r->ctx, sizeof(float) * (s->weight_count ? s->weight_count : 1),
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, &s->weights, err)))
        return res;
    return make_pipeline(r->ctx, s, err);
}

nacre_result nacre_renderer_attach_anim(nacre_renderer *r, uint32_t object, nacre_anim *a, nacre_error *err)
{
    if (!r || object >= r->object_count || !a)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "attach_anim: object %u out of range, or no animation", object);
    nacre_object *o = &r->objects[object];
    if (a->vertex_count != o->mesh_info.vertex_count)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "attach_anim: the animation is for a mesh of %u vertices, object %u has %u", a->vertex_count,
                         object, o->mesh_info.vertex_count);
    struct nacre_skin *s = calloc(1, sizeof *s);
    if (!s) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    nacre_result res = skin_create(r, a, s, err);
    if (res != NACRE_OK) {
        nacre_skin_destroy(r, s);
        return res;
    }
    nacre_queue_wait_idle(r->ctx); /* a frame may still read the skin being replaced */
    nacre_skin_destroy(r, o->skin);
    o->skin = s;
    nacre_skin_rebind(r, o);
    o->stats->skin_bytes = s->source.size + s->deltas.size + s->map.size + s->palette.size + s->weights.size;
    return NACRE_OK;
}

nacre_result nacre_renderer_pose_object(nacre_renderer *r, uint32_t object, uint32_t clip, double t, nacre_error *err)
{
    if (!r || object >= r->object_count || !r->objects[object].skin)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "pose_object: object %u has no animation attached", object);
    nacre_object *o = &r->objects[object];
    struct nacre_skin *s = o->skin;
    nacre_result res = nacre_anim_palette(s->anim, clip, t, s->palette.mapped, s->weights.mapped, err);
    if (res != NACRE_OK) return res;
    s->pending = true;
    o->moved = true; /* the light maps follow on the same frame */
    return NACRE_OK;
}

bool nacre_skin_pending(const nacre_object *o) { return o->skin && o->skin->pending; }

void nacre_skin_dispatch(nacre_renderer *r, nacre_object *o)
{
    struct nacre_skin *s = o->skin;
    VkCommandBuffer cmd = r->rec;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, s->pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, s->layout, 0, 1, &s->set, 0, NULL);
    struct SkinPush pc = {.vertex_count = s->vertex_count, .file_tangents = s->file_tangents ? 1u : 0u,
                          .mirrored = s->mirrored ? 1u : 0u};
    vkCmdPushConstants(cmd, s->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    vkCmdDispatch(cmd, (s->vertex_count + NACRE_SKIN_GROUP - 1) / NACRE_SKIN_GROUP, 1, 1);
    /* The posed vertices before the light-map raster and the camera passes read them. */
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT,
                         VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT);
    s->pending = false;
}

nacre_result nacre_renderer_read_object_vertices(nacre_renderer *r, uint32_t object, nacre_vertex *out, uint32_t count,
                                                 nacre_error *err)
{
    if (!r || object >= r->object_count || !out || (size_t)count * sizeof *out != (size_t)r->objects[object].vertices.size)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "read_object_vertices: object %u out of range, or %u vertices",
                         object, count);
    VK_TRY(err, nacre_queue_wait_idle(r->ctx));
    /* Host-visible and coherent: the frame's last barrier made the pass's writes visible to the host. */
    memcpy(out, r->objects[object].vertices.mapped, (size_t)count * sizeof *out);
    return NACRE_OK;
}
