/* Frames in flight and the application's commands around nacre's (app_frame.h). */
#include "app_frame.h"

#include <stdio.h>
#include <string.h>

bool app_frames_create(const app_vk *vk, uint32_t count, uint32_t width, uint32_t height, VkFormat color_format,
                       VkFormat depth_format, app_frames *f, char *msg, size_t len)
{
    memset(f, 0, sizeof *f);
    f->count = count;
    VkCommandPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                  .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                  .queueFamilyIndex = vk->queue_family};
    if (vkCreateCommandPool(vk->device, &pi, NULL, &f->pool) != VK_SUCCESS) {
        snprintf(msg, len, "vkCreateCommandPool failed");
        return false;
    }
    for (uint32_t i = 0; i < count; ++i) {
        app_slot *s = &f->slots[i];
        VkCommandBufferAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, .commandPool = f->pool,
                                          .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 1};
        /* Signalled at first, so the first wait on each slot returns at once. */
        VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO, .flags = VK_FENCE_CREATE_SIGNALED_BIT};
        VkSemaphoreCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        if (vkAllocateCommandBuffers(vk->device, &ai, &s->cmd) != VK_SUCCESS ||
            vkCreateFence(vk->device, &fi, NULL, &s->fence) != VK_SUCCESS ||
            vkCreateSemaphore(vk->device, &si, NULL, &s->acquired) != VK_SUCCESS) {
            snprintf(msg, len, "creating the frame slots' command buffers, fences and semaphores failed");
            return false;
        }
        if (!app_image_create(vk, width, height, color_format,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_IMAGE_ASPECT_COLOR_BIT, &s->color) ||
            !app_image_create(vk, width, height, depth_format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                              VK_IMAGE_ASPECT_DEPTH_BIT, &s->depth)) {
            snprintf(msg, len, "creating the %ux%u colour and depth images failed", width, height);
            return false;
        }
    }
    return true;
}

void app_frames_destroy(VkDevice device, app_frames *f)
{
    for (uint32_t i = 0; i < f->count; ++i) {
        app_slot *s = &f->slots[i];
        app_image_destroy(device, &s->color);
        app_image_destroy(device, &s->depth);
        if (s->acquired) vkDestroySemaphore(device, s->acquired, NULL);
        if (s->fence) vkDestroyFence(device, s->fence, NULL);
    }
    if (f->pool) vkDestroyCommandPool(device, f->pool, NULL);
    memset(f, 0, sizeof *f);
}

static VkImageMemoryBarrier2 image_barrier(VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                                           VkImageLayout to, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                                           VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access)
{
    return (VkImageMemoryBarrier2){.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2, .srcStageMask = src_stage,
                                   .srcAccessMask = src_access, .dstStageMask = dst_stage, .dstAccessMask = dst_access,
                                   .oldLayout = from, .newLayout = to,
                                   .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                   .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .image = image,
                                   .subresourceRange = {aspect, 0, 1, 0, 1}};
}

static void barriers(VkCommandBuffer cmd, const VkImageMemoryBarrier2 *b, uint32_t n)
{
    VkDependencyInfo di = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO, .imageMemoryBarrierCount = n,
                           .pImageMemoryBarriers = b};
    vkCmdPipelineBarrier2(cmd, &di);
}

static const VkPipelineStageFlags2 FRAG_TESTS =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
static const VkAccessFlags2 DEPTH_RW =
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
static const VkAccessFlags2 COLOR_RW = VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;

void app_frame_begin_pass(VkCommandBuffer cmd, const app_slot *s, const float clear_rgba[4])
{
    /* The slot's previous frame read its colour in a blit or copy, and tested its depth: those
     * finish before this frame writes them again (write-after-read needs no access masks). */
    VkImageMemoryBarrier2 b[2] = {
        image_barrier(s->color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, 0,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, COLOR_RW),
        image_barrier(s->depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, FRAG_TESTS, DEPTH_RW, FRAG_TESTS, DEPTH_RW)};
    barriers(cmd, b, 2);
    VkRenderingAttachmentInfo color = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                       .imageView = s->color.view,
                                       .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                       .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR, .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
    memcpy(color.clearValue.color.float32, clear_rgba, 4 * sizeof(float));
    /* Stored: nacre's objects are depth-tested against it. */
    VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                       .imageView = s->depth.view,
                                       .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                       .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR, .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
                                       .clearValue = {.depthStencil = {1.0f, 0}}};
    VkExtent2D e = {s->color.width, s->color.height};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = {{0, 0}, e}, .layerCount = 1,
                          .colorAttachmentCount = 1, .pColorAttachments = &color, .pDepthAttachment = &depth};
    vkCmdBeginRendering(cmd, &ri);
    VkViewport vp = {0, 0, (float)e.width, (float)e.height, 0, 1};
    VkRect2D sc = {{0, 0}, e};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
}

void app_frame_end_pass(VkCommandBuffer cmd) { vkCmdEndRendering(cmd); }

void app_frame_hand_to_nacre(VkCommandBuffer cmd, const app_slot *s)
{
    VkImageMemoryBarrier2 b[2] = {
        image_barrier(s->color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, COLOR_RW),
        image_barrier(s->depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, FRAG_TESTS, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                      FRAG_TESTS, DEPTH_RW)};
    barriers(cmd, b, 2);
}

/* Colour attachment to transfer source, after nacre's (and the application's) writes. */
static VkImageMemoryBarrier2 color_to_transfer(const app_slot *s, VkPipelineStageFlags2 transfer)
{
    return image_barrier(s->color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, transfer, VK_ACCESS_2_TRANSFER_READ_BIT);
}

void app_frame_blit(VkCommandBuffer cmd, const app_slot *s, VkImage swapchain_image, VkExtent2D extent)
{
    /* The swapchain image's wait (the acquire semaphore) is at the blit stage: chained here. */
    VkImageMemoryBarrier2 b[2] = {
        color_to_transfer(s, VK_PIPELINE_STAGE_2_BLIT_BIT),
        image_barrier(swapchain_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT, 0, VK_PIPELINE_STAGE_2_BLIT_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT)};
    barriers(cmd, b, 2);
    VkImageBlit region = {.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                          .srcOffsets = {{0, 0, 0}, {(int32_t)s->color.width, (int32_t)s->color.height, 1}},
                          .dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                          .dstOffsets = {{0, 0, 0}, {(int32_t)extent.width, (int32_t)extent.height, 1}}};
    vkCmdBlitImage(cmd, s->color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, swapchain_image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region, VK_FILTER_LINEAR);
    VkImageMemoryBarrier2 p = image_barrier(swapchain_image, VK_IMAGE_ASPECT_COLOR_BIT,
                                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                                            VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                            VK_PIPELINE_STAGE_2_NONE, 0);
    barriers(cmd, &p, 1);
}

void app_frame_copy_out(VkCommandBuffer cmd, const app_slot *s, VkBuffer buffer)
{
    VkImageMemoryBarrier2 b = color_to_transfer(s, VK_PIPELINE_STAGE_2_COPY_BIT);
    barriers(cmd, &b, 1);
    VkBufferImageCopy region = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                                .imageExtent = {s->color.width, s->color.height, 1}};
    vkCmdCopyImageToBuffer(cmd, s->color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
    VkMemoryBarrier2 host = {.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2, .srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT,
                             .srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT, .dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT,
                             .dstAccessMask = VK_ACCESS_2_HOST_READ_BIT};
    VkDependencyInfo di = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO, .memoryBarrierCount = 1, .pMemoryBarriers = &host};
    vkCmdPipelineBarrier2(cmd, &di);
}
