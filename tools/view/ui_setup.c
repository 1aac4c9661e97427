/* The panel's ImGui wrapper on Vulkan: a descriptor pool for its font, its GLFW and Vulkan
 * backends on the swapchain's render pass, and the font uploaded once through the swapchain's
 * command buffer and fence. */
#include <stdint.h>
#include <stdio.h>

#include "imgui_wrap.h"
#include "ui_setup.h"

nacre_result view_ui_start(view_ui *ui, nacre_context *ctx, GLFWwindow *window, view_swap *swap, nacre_error *err)
{
    VkDescriptorPoolSize size = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                     .flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT, .maxSets = 4,
                                     .poolSizeCount = 1, .pPoolSizes = &size};
    VkDevice dev = nacre_vk_device(ctx);
    if (vkCreateDescriptorPool(dev, &pi, NULL, &ui->pool) != VK_SUCCESS) {
        snprintf(err->message, sizeof err->message, "vkCreateDescriptorPool failed for the panel");
        return err->code = NACRE_ERROR_VULKAN;
    }
    vg_vulkan vk = {.instance = nacre_vk_instance(ctx), .physical = nacre_vk_physical_device(ctx),
                    .device = dev, .queue_family = nacre_vk_queue_family(ctx), .queue = nacre_vk_queue(ctx),
                    .descriptor_pool = ui->pool, .render_pass = swap->pass,
                    .min_image_count = swap->min_image_count,
                    .image_count = swap->image_count > swap->min_image_count ? swap->image_count : swap->min_image_count,
                    .linear_target = swap->linear_ui};
    if (!vg_init(window, &vk)) {
        snprintf(err->message, sizeof err->message, "the ImGui Vulkan backend failed to start");
        return err->code = NACRE_ERROR_VULKAN;
    }
    ui->started = true;
    /* Fonts: one upload through the swapchain's command buffer. */
    VkCommandBuffer cmd = swap->cmd;
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    vkResetCommandBuffer(cmd, 0);
    vkBeginCommandBuffer(cmd, &bi);
    vg_upload_fonts(cmd);
    vkEndCommandBuffer(cmd);
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &cmd};
    nacre_context_queue_lock(ctx);
    VkResult sr = vkQueueSubmit(swap->queue, 1, &si, swap->fence);
    nacre_context_queue_unlock(ctx);
    if (sr != VK_SUCCESS ||
        vkWaitForFences(dev, 1, &swap->fence, VK_TRUE, UINT64_MAX) != VK_SUCCESS) {
        snprintf(err->message, sizeof err->message, "uploading the panel's font failed");
        return err->code = NACRE_ERROR_VULKAN;
    }
    vkResetFences(dev, 1, &swap->fence);
    vg_fonts_uploaded();
    return NACRE_OK;
}

void view_ui_stop(view_ui *ui, nacre_context *ctx)
{
    if (ui->started) vg_shutdown();
    if (ui->pool) vkDestroyDescriptorPool(nacre_vk_device(ctx), ui->pool, NULL);
    ui->started = false;
    ui->pool = VK_NULL_HANDLE;
}
