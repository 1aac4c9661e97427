/* The application's cube pipeline (app_cube.h). */
#include "app_cube.h"

#include <stdio.h>
#include <string.h>

#include "embed_cube_frag.h"
#include "embed_cube_vert.h"

struct cube_push {
    float view_proj[16];
    float centre_half[4];
    float colour[4];
    float light[4];
};

static bool module(VkDevice device, const uint32_t *code, size_t size, VkShaderModule *out)
{
    VkShaderModuleCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, .codeSize = size, .pCode = code};
    return vkCreateShaderModule(device, &ci, NULL, out) == VK_SUCCESS;
}

bool app_cube_create(VkDevice device, VkFormat color_format, VkFormat depth_format, app_cube *c, char *msg, size_t len)
{
    memset(c, 0, sizeof *c);
    if (!module(device, embed_cube_vert, sizeof embed_cube_vert, &c->vs) ||
        !module(device, embed_cube_frag, sizeof embed_cube_frag, &c->fs)) {
        snprintf(msg, len, "creating the cube's shader modules failed");
        return false;
    }
    VkPushConstantRange pcr = {VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(struct cube_push)};
    VkPipelineLayoutCreateInfo li = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
                                     .pushConstantRangeCount = 1, .pPushConstantRanges = &pcr};
    if (vkCreatePipelineLayout(device, &li, NULL, &c->layout) != VK_SUCCESS) {
        snprintf(msg, len, "creating the cube's pipeline layout failed");
        return false;
    }
    /* The same fixed state as nacre's own raster passes (nacre_graphics_pipeline in
     * engine/gpu/pipeline.c), written out here on purpose: this is the application's pipeline,
     * and an application sees only nacre's public API. */
    VkPipelineShaderStageCreateInfo stages[2] = {
        {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, .stage = VK_SHADER_STAGE_VERTEX_BIT,
         .module = c->vs, .pName = "main"},
        {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, .stage = VK_SHADER_STAGE_FRAGMENT_BIT,
         .module = c->fs, .pName = "main"}};
    VkPipelineVertexInputStateCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia = {.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO,
                                                 .topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST};
    VkPipelineViewportStateCreateInfo vp = {.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
                                            .viewportCount = 1, .scissorCount = 1};
    /* No culling: the faces' winding does not matter, the depth test sorts them. */
    VkPipelineRasterizationStateCreateInfo rs = {.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
                                                 .polygonMode = VK_POLYGON_MODE_FILL, .cullMode = VK_CULL_MODE_NONE,
                                                 .lineWidth = 1.0f};
    VkPipelineMultisampleStateCreateInfo ms = {.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
                                               .rasterizationSamples = VK_SAMPLE_COUNT_1_BIT};
    VkPipelineDepthStencilStateCreateInfo ds = {.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO,
                                                .depthTestEnable = VK_TRUE, .depthWriteEnable = VK_TRUE,
                                                .depthCompareOp = VK_COMPARE_OP_LESS};
    VkPipelineColorBlendAttachmentState cba = {.colorWriteMask = 0xf};
    VkPipelineColorBlendStateCreateInfo cb = {.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
                                              .attachmentCount = 1, .pAttachments = &cba};
    VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy = {.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
                                           .dynamicStateCount = 2, .pDynamicStates = dyn};
    VkPipelineRenderingCreateInfo ri = {.sType = VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO,
                                        .colorAttachmentCount = 1, .pColorAttachmentFormats = &color_format,
                                        .depthAttachmentFormat = depth_format};
    VkGraphicsPipelineCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, .pNext = &ri,
                                       .stageCount = 2, .pStages = stages, .pVertexInputState = &vi,
                                       .pInputAssemblyState = &ia, .pViewportState = &vp, .pRasterizationState = &rs,
                                       .pMultisampleState = &ms, .pDepthStencilState = &ds, .pColorBlendState = &cb,
                                       .pDynamicState = &dy, .layout = c->layout};
    if (vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &ci, NULL, &c->pipeline) != VK_SUCCESS) {
        snprintf(msg, len, "creating the cube's pipeline failed");
        return false;
    }
    return true;
}

void app_cube_draw(const app_cube *c, VkCommandBuffer cmd, const app_cube_place *p)
{
    struct cube_push push;
    memcpy(push.view_proj, p->view_proj, sizeof push.view_proj);
    for (int i = 0; i < 3; ++i) {
        push.centre_half[i] = p->centre[i];
        push.colour[i] = p->colour[i];
        push.light[i] = p->light[i];
    }
    push.centre_half[3] = p->half;
    push.colour[3] = push.light[3] = 0;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, c->pipeline);
    vkCmdPushConstants(cmd, c->layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
    vkCmdDraw(cmd, 36, 1, 0, 0);
}

void app_cube_destroy(VkDevice device, app_cube *c)
{
    if (c->pipeline) vkDestroyPipeline(device, c->pipeline, NULL);
    if (c->layout) vkDestroyPipelineLayout(device, c->layout, NULL);
    if (c->vs) vkDestroyShaderModule(device, c->vs, NULL);
    if (c->fs) vkDestroyShaderModule(device, c->fs, NULL);
    memset(c, 0, sizeof *c);
}
