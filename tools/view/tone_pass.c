/* The viewer's tone pass: a copy of the engine's image (a blit, so any colour format and a
 * light-map layer alike), exposure and tone map in place by a compute shader, then shown by the
 * swapchain in its stead. In a compute pass of its own rather than in the engine, because only
 * the window is display-referred: the engine's image, its read-back and the EXRs stay linear. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "spv_view.h" /* shaders/tonemap.comp.glsl (tools/view/view.cmake) */
#include "tone_pass.h"
#include "vk_fail.h"

/* shaders/tonemap.comp.glsl's push constants. */
typedef struct tone_push {
    float scale; /* 2^EV */
    int32_t op;  /* NACRE_TM_*, nacre_tonemap's numbers */
} tone_push;

static const VkFormat TONE_FORMAT = VK_FORMAT_R16G16B16A16_SFLOAT; /* storage and blit target on every device */

nacre_result view_tone_create(view_tone *t, const view_swap *swap, nacre_error *err)
{
    memset(t, 0, sizeof *t);
    t->device = swap->device, t->swap = swap;
    VkDescriptorSetLayoutBinding b = {.binding = 0, .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                      .descriptorCount = 1, .stageFlags = VK_SHADER_STAGE_COMPUTE_BIT};
    VkDescriptorSetLayoutCreateInfo sl = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
                                          .bindingCount = 1, .pBindings = &b};
    VKF(err, vkCreateDescriptorSetLayout(t->device, &sl, NULL, &t->set_layout));
    VkPushConstantRange pr = {VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(tone_push)};
    VkPipelineLayoutCreateInfo pl = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, .setLayoutCount = 1,
                                     .pSetLayouts = &t->set_layout, .pushConstantRangeCount = 1,
                                     .pPushConstantRanges = &pr};
    VKF(err, vkCreatePipelineLayout(t->device, &pl, NULL, &t->layout));
    VkShaderModuleCreateInfo mi = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                   .codeSize = sizeof nacre_spv_tonemap_comp, .pCode = nacre_spv_tonemap_comp};
    VkShaderModule mod;
    VKF(err, vkCreateShaderModule(t->device, &mi, NULL, &mod));
    VkComputePipelineCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
                                      .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                                                .stage = VK_SHADER_STAGE_COMPUTE_BIT, .module = mod, .pName = "main"},
                                      .layout = t->layout};
    VkResult vr = vkCreateComputePipelines(t->device, VK_NULL_HANDLE, 1, &ci, NULL, &t->pipeline);
    vkDestroyShaderModule(t->device, mod, NULL);
    if (vr != VK_SUCCESS) return FAIL(err, NACRE_ERROR_VULKAN, "tone pass: vkCreateComputePipelines failed (VkResult %d)", (int)vr);
    VkDescriptorPoolSize ps = {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1};
    VkDescriptorPoolCreateInfo dp = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, .maxSets = 1,
                                     .poolSizeCount = 1, .pPoolSizes = &ps};
    VKF(err, vkCreateDescriptorPool(t->device, &dp, NULL, &t->pool));
    VkDescriptorSetAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, .descriptorPool = t->pool,
                                      .descriptorSetCount = 1, .pSetLayouts = &t->set_layout};
    VKF(err, vkAllocateDescriptorSets(t->device, &ai, &t->set));
    return NACRE_OK;
}

static void drop_image(view_tone *t)
{
    if (t->view) vkDestroyImageView(t->device, t->view, NULL);
    if (t->image) vkDestroyImage(t->device, t->image, NULL);
    if (t->memory) vkFreeMemory(t->device, t->memory, NULL);
    t->view = VK_NULL_HANDLE, t->image = VK_NULL_HANDLE, t->memory = VK_NULL_HANDLE;
    t->width = t->height = 0;
}

/* The pass's image at the source's size, its view in the descriptor set. */
static nacre_result ensure_image(view_tone *t, uint32_t w, uint32_t h, nacre_error *err)
{
    if (t->image && t->width == w && t->height == h) return NACRE_OK;
    drop_image(t);
    VkImageCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, .imageType = VK_IMAGE_TYPE_2D,
                            .format = TONE_FORMAT, .extent = {w, h, 1}, .mipLevels = 1, .arrayLayers = 1,
                            .samples = VK_SAMPLE_COUNT_1_BIT, .tiling = VK_IMAGE_TILING_OPTIMAL,
                            .usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                     VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                            .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
    VKF(err, vkCreateImage(t->device, &ci, NULL, &t->image));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(t->device, t->image, &req);
    uint32_t type;
    if (!view_swap_memory_type(t->swap, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, &type) &&
        !view_swap_memory_type(t->swap, req.memoryTypeBits, 0, &type))
        return FAIL(err, NACRE_ERROR_UNSUPPORTED, "tone pass: no memory type for its image");
    VkMemoryAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = req.size,
                               .memoryTypeIndex = type};
    VKF(err, vkAllocateMemory(t->device, &ai, NULL, &t->memory));
    VKF(err, vkBindImageMemory(t->device, t->image, t->memory, 0));
    VkImageViewCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = t->image,
                                .viewType = VK_IMAGE_VIEW_TYPE_2D, .format = TONE_FORMAT,
                                .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}};
    VKF(err, vkCreateImageView(t->device, &vi, NULL, &t->view));
    VkDescriptorImageInfo di = {.imageView = t->view, .imageLayout = VK_IMAGE_LAYOUT_GENERAL};
    VkWriteDescriptorSet wr = {.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = t->set, .dstBinding = 0,
                               .descriptorCount = 1, .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                               .pImageInfo = &di};
    vkUpdateDescriptorSets(t->device, 1, &wr, 0, NULL);
    t->width = w, t->height = h;
    return NACRE_OK;
}

nacre_result view_tone_record(view_tone *t, VkCommandBuffer cmd, const view_source *in, view_source *out,
                              nacre_error *err)
{
    if (in->held) { /* its image keeps the last complete picture, toned */
        *out = (view_source){t->image, VK_IMAGE_LAYOUT_GENERAL, TONE_FORMAT, t->width, t->height, 0, false};
        return NACRE_OK;
    }
    nacre_result r = ensure_image(t, in->width, in->height, err);
    if (r) return r;
    const VkPipelineStageFlags T = VK_PIPELINE_STAGE_TRANSFER_BIT, C = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    /* The last frame's reads of the image are done (the fence): its contents may go. */
    view_swap_barrier(cmd, t->image, 0, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, T | C, 0, T,
                      VK_ACCESS_TRANSFER_WRITE_BIT);
    VkImageLayout read_layout = in->layout == VK_IMAGE_LAYOUT_GENERAL ? VK_IMAGE_LAYOUT_GENERAL
                                                                      : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    view_swap_barrier(cmd, in->image, in->layer, in->layout, read_layout, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                      VK_ACCESS_MEMORY_WRITE_BIT, T, VK_ACCESS_TRANSFER_READ_BIT);
    VkImageBlit blit = {.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, in->layer, 1},
                        .srcOffsets = {{0, 0, 0}, {(int32_t)in->width, (int32_t)in->height, 1}},
                        .dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                        .dstOffsets = {{0, 0, 0}, {(int32_t)in->width, (int32_t)in->height, 1}}};
    vkCmdBlitImage(cmd, in->image, read_layout, t->image, VK_IMAGE_LAYOUT_GENERAL, 1, &blit, VK_FILTER_NEAREST);
    view_swap_barrier(cmd, in->image, in->layer, read_layout, in->layout, T, VK_ACCESS_TRANSFER_READ_BIT,
                      VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
    view_swap_barrier(cmd, t->image, 0, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL, T,
                      VK_ACCESS_TRANSFER_WRITE_BIT, C, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    tone_push push = {(float)exp2(t->exposure), (int32_t)t->op};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, t->pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, t->layout, 0, 1, &t->set, 0, NULL);
    vkCmdPushConstants(cmd, t->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, (in->width + 7) / 8, (in->height + 7) / 8, 1);
    /* The swapchain's blit reads it next (its own barrier waits on all commands' writes). */
    *out = (view_source){t->image, VK_IMAGE_LAYOUT_GENERAL, TONE_FORMAT, in->width, in->height, 0, false};
    return NACRE_OK;
}

void view_tone_destroy(view_tone *t)
{
    if (!t->device) return;
    drop_image(t);
    if (t->pool) vkDestroyDescriptorPool(t->device, t->pool, NULL);
    if (t->pipeline) vkDestroyPipeline(t->device, t->pipeline, NULL);
    if (t->layout) vkDestroyPipelineLayout(t->device, t->layout, NULL);
    if (t->set_layout) vkDestroyDescriptorSetLayout(t->device, t->set_layout, NULL);
    memset(t, 0, sizeof *t);
}
