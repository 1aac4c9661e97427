/* Pipelines: one descriptor layout for all programs, variants by specialization constants,
 * built on first use and cached in the context by key. */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#include "spv_program.h"
#include "variant.h"

static const struct { const uint32_t *code; size_t size; } SPIRV[NACRE_MOD_COUNT] = {
#define NACRE_MODULE(var, source, define, use) NACRE_MODULE_##use(var)
#define NACRE_MODULE_program(var) [NACRE_MOD_##var] = {nacre_spv_##var, sizeof nacre_spv_##var},
#define NACRE_MODULE_peak(var)
#define NACRE_MODULE_skin(var) /* skin.c creates its own */
#include "programs.def"
#undef NACRE_MODULE_program
#undef NACRE_MODULE_peak
#undef NACRE_MODULE_skin
};

nacre_result nacre_pipeline_init(nacre_context *ctx, const char *cache_dir, nacre_error *err)
{
    VkDescriptorSetLayoutBinding b[NACRE_B_COUNT];
    for (uint32_t i = 0; i < NACRE_B_COUNT; ++i) {
        VkDescriptorType t = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        if (i == NACRE_B_FRAME) t = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC; /* a block per frame slot */
        else if (i == NACRE_B_LAYERS) t = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        else if (i == NACRE_B_LM_OUT || i == NACRE_B_STRETCH_OUT || i == NACRE_B_OUTPUT || i == NACRE_B_PROP_TMP_OUT)
            t = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        b[i] = (VkDescriptorSetLayoutBinding){.binding = i, .descriptorType = t, .descriptorCount = 1,
                                              .stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT |
                                                            VK_SHADER_STAGE_COMPUTE_BIT};
    }
    VkDescriptorSetLayoutCreateInfo li = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
                                          .bindingCount = NACRE_B_COUNT, .pBindings = b};
    VK_TRY(err, vkCreateDescriptorSetLayout(ctx->device, &li, NULL, &ctx->set_layout));
    VkPushConstantRange pcr = {.stageFlags = VK_SHADER_STAGE_COMPUTE_BIT, .size = sizeof(struct PassPush)};
    VkPipelineLayoutCreateInfo pli = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, .setLayoutCount = 1,
                                      .pSetLayouts = &ctx->set_layout, .pushConstantRangeCount = 1,
                                      .pPushConstantRanges = &pcr};
    VK_TRY(err, vkCreatePipelineLayout(ctx->device, &pli, NULL, &ctx->pipeline_layout));
    nacre_result cr = nacre_pipeline_cache_open(ctx, cache_dir, err);
    if (cr != NACRE_OK) return cr;
    for (int i = 0; i < NACRE_MOD_COUNT; ++i) {
        VkShaderModuleCreateInfo mi = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                       .codeSize = SPIRV[i].size, .pCode = SPIRV[i].code};
        VK_TRY(err, vkCreateShaderModule(ctx->device, &mi, NULL, &ctx->modules[i]));
    }
    return NACRE_OK;
}

void nacre_pipeline_finish(nacre_context *ctx)
{
    nacre_pipeline_cache_save(ctx);
    for (uint32_t i = 0; i < ctx->pipeline_count; ++i) vkDestroyPipeline(ctx->device, ctx->pipelines[i].pipeline, NULL);
    free(ctx->pipelines);
    ctx->pipelines = NULL;
    ctx->pipeline_count = ctx->pipeline_cap = 0;
    for (int i = 0; i < NACRE_MOD_COUNT; ++i)
        if (ctx->modules[i]) vkDestroyShaderModule(ctx->device, ctx->modules[i], NULL);
    if (ctx->vk_cache) vkDestroyPipelineCache(ctx->device, ctx->vk_cache, NULL);
    if (ctx->pipeline_layout) vkDestroyPipelineLayout(ctx->device, ctx->pipeline_layout, NULL);
    if (ctx->set_layout) vkDestroyDescriptorSetLayout(ctx->device, ctx->set_layout, NULL);
}

static nacre_result build_compute(nacre_context *ctx, VkShaderModule mod, const VkSpecializationInfo *spec,
                                  VkPipeline *out, nacre_error *err)
{
    VkComputePipelineCreateInfo ci = {
        .sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
        .flags = VK_PIPELINE_CREATE_DISPATCH_BASE_BIT, /* light-map passes in bands (pass_band.c) */
        .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, .stage = VK_SHADER_STAGE_COMPUTE_BIT,
                  .module = mod, .pName = "main", .pSpecializationInfo = spec},
        .layout = ctx->pipeline_layout};
    VK_TRY(err, vkCreateComputePipelines(ctx->device, ctx->vk_cache, 1, &ci, NULL, out));
    return NACRE_OK;
}

nacre_result nacre_graphics_pipeline(nacre_context *ctx, const nacre_graphics_desc *d, VkPipeline *out,
                                     nacre_error *err)
{
    VkPipelineShaderStageCreateInfo stages[2] = {
        {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, .stage = VK_SHADER_STAGE_VERTEX_BIT,
         .module = d->vs, .pName = "main", .pSpecializationInfo = d->spec},
        {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, .stage = VK_SHADER_STAGE_FRAGMENT_BIT,
         .module = d->fs, .pName = "main", .pSpecializationInfo = d->spec}};
    VkPipelineVertexInputStateCreateInfo no_vertices = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia = {.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO,
                                                 .topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST};
    VkPipelineViewportStateCreateInfo vp = {.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
                                            .viewportCount = 1, .scissorCount = 1};
    VkPipelineRasterizationStateCreateInfo rs = {.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
                                                 .polygonMode = VK_POLYGON_MODE_FILL, .cullMode = d->cull,
                                                 .frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE, .lineWidth = 1.0f,
                                                 .depthBiasEnable = d->depth_bias_slope != 0.0f,
                                                 .depthBiasSlopeFactor = d->depth_bias_slope};
    VkPipelineRasterizationConservativeStateCreateInfoEXT cons;
    rs.pNext = nacre_conservative_chain(&ctx->conservative, d->conservative, &cons, NULL);
    VkPipelineMultisampleStateCreateInfo ms = {.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
                                               .rasterizationSamples = VK_SAMPLE_COUNT_1_BIT};
    bool depth = d->depth_format != VK_FORMAT_UNDEFINED;
    VkPipelineDepthStencilStateCreateInfo ds = {.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO,
                                                .depthTestEnable = depth, .depthWriteEnable = depth,
                                                .depthCompareOp = d->depth_less_equal ? VK_COMPARE_OP_LESS_OR_EQUAL
                                                                                      : VK_COMPARE_OP_LESS};
    VkPipelineColorBlendAttachmentState cba[NACRE_MAX_COLOR_ATTACHMENTS];
    for (int i = 0; i < NACRE_MAX_COLOR_ATTACHMENTS; ++i)
        cba[i] = (VkPipelineColorBlendAttachmentState){.colorWriteMask = 0xf};
    VkPipelineColorBlendStateCreateInfo cb = {.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
                                              .attachmentCount = d->color_count, .pAttachments = cba};
    VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy = {.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
                                           .dynamicStateCount = 2, .pDynamicStates = dyn};
    VkPipelineRenderingCreateInfo ri = {.sType = VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO,
                                        .colorAttachmentCount = d->color_count,
                                        .pColorAttachmentFormats = d->color_formats,
                                        .depthAttachmentFormat = d->depth_format};
    VkGraphicsPipelineCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, .pNext = &ri,
                                       .stageCount = 2, .pStages = stages,
                                       .pVertexInputState = d->vertex_input ? d->vertex_input : &no_vertices,
                                       .pInputAssemblyState = &ia, .pViewportState = &vp, .pRasterizationState = &rs,
                                       .pMultisampleState = &ms, .pDepthStencilState = &ds, .pColorBlendState = &cb,
                                       .pDynamicState = &dy, .layout = d->layout};
    VK_TRY(err, vkCreateGraphicsPipelines(ctx->device, d->cache, 1, &ci, NULL, out));
    return NACRE_OK;
}

static nacre_result build_graphics(nacre_context *ctx, const nacre_variant_key *key, VkShaderModule vs,
                                   VkShaderModule fs, const VkSpecializationInfo *spec, bool depth,
                                   VkPipeline *out, nacre_error *err)
{
    VkVertexInputBindingDescription vb = {0, sizeof(nacre_vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va[] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(nacre_vertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(nacre_vertex, normal)},
        {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(nacre_vertex, uv)},
        {3, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(nacre_vertex, tangent)},
        {4, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(nacre_vertex, uv_density)},
        {5, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(nacre_vertex, lm_uv)},
        {6, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(nacre_vertex, lm_density)},
        {7, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(nacre_vertex, lm_from_uv)},
        {8, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(nacre_vertex, color)}};
    VkPipelineVertexInputStateCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO,
                                               .vertexBindingDescriptionCount = 1, .pVertexBindingDescriptions = &vb,
                                               .vertexAttributeDescriptionCount = (uint32_t)NACRE_ARRAY_LEN(va),
                                               .pVertexAttributeDescriptions = va};
    VkFormat formats[NACRE_MAX_COLOR_ATTACHMENTS];
    for (uint32_t i = 0; i < key->color_count; ++i) formats[i] = (VkFormat)key->color_formats[i];
    /* The light map rasterizes both windings (UV layouts may be mirrored); the camera pass
     * culls back faces, as every sample mesh is closed or one-sided. */
    /* The shadow pass draws both windings (a plane casts from either side), its depth pushed
     * back by the slope as well as shadow.glsl's bias in the shader. */
    bool shadow = key->program == NACRE_PROG_SHADOW;
    nacre_graphics_desc d = {.vs = vs, .fs = fs, .spec = spec, .vertex_input = &vi,
                             .cull = depth && !shadow ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE,
                             .depth_bias_slope = shadow ? 1.5f : 0.0f,
                             .conservative = key->program == NACRE_PROG_LIGHTMAP_CONS,
                             .depth_less_equal = !depth && key->depth_format, /* the light map's (conservative.h) */
                             .color_count = key->color_count, .color_formats = formats,
                             .depth_format = (VkFormat)key->depth_format,
                             .layout = ctx->pipeline_layout, .cache = ctx->vk_cache};
    return nacre_graphics_pipeline(ctx, &d, out, err);
}

static nacre_result pipeline_get(nacre_context *ctx, const nacre_variant_key *key, VkPipeline *out, bool *built,
                                 nacre_error *err)
{
    *built = false;
    for (uint32_t i = 0; i < ctx->pipeline_count; ++i)
        if (memcmp(&ctx->pipelines[i].key, key, sizeof *key) == 0) {
            *out = ctx->pipelines[i].pipeline;
            return NACRE_OK;
        }
    VkSpecializationMapEntry entries[NACRE_SPEC_COUNT];
    for (uint32_t i = 0; i < NACRE_SPEC_COUNT; ++i)
        entries[i] = (VkSpecializationMapEntry){i, i * 4, 4};
    VkSpecializationInfo spec = {NACRE_SPEC_COUNT, entries, sizeof key->spec, key->spec};
    VkPipeline p = VK_NULL_HANDLE;
    const nacre_program_info *prog = nacre_program_get(key->program);
    if (!prog) return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "unknown program %d", (int)key->program);
    nacre_result r = prog->second == NACRE_MOD_none
                         ? build_compute(ctx, ctx->modules[prog->first], &spec, &p, err)
                         : build_graphics(ctx, key, ctx->modules[prog->first], ctx->modules[prog->second], &spec,
                                          prog->depth, &p, err);
    if (r != NACRE_OK) return r;
    if (ctx->pipeline_count == ctx->pipeline_cap) {
        uint32_t cap = ctx->pipeline_cap ? ctx->pipeline_cap * 2 : 16;
        nacre_pipeline_entry *n = realloc(ctx->pipelines, cap * sizeof *n);
        if (!n) {
            vkDestroyPipeline(ctx->device, p, NULL);
            return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
        }
        ctx->pipelines = n;
        ctx->pipeline_cap = cap;
    }
    ctx->pipelines[ctx->pipeline_count++] = (nacre_pipeline_entry){*key, p};
    *out = p;
    *built = ctx->cache_built = true;
    return NACRE_OK;
}

/* Under the context's pipeline lock: a renderer built on another thread shares the list. */
nacre_result nacre_pipeline_get(nacre_context *ctx, const nacre_variant_key *key, VkPipeline *out, bool *built,
                                nacre_error *err)
{
    pthread_mutex_lock(&ctx->pipeline_lock);
    nacre_result r = pipeline_get(ctx, key, out, built, err);
    pthread_mutex_unlock(&ctx->pipeline_lock);
    return r;
}
