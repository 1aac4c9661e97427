/* The swapchain: each frame copies the engine's rgba16f image (or a light-map layer) into the
 * acquired image, lets the UI draw over it in a render pass, and presents.
 *
 * Colour: the engine's image is linear light. A blit into an _SRGB image encodes it. The
 * preferred set-up is a UNORM swapchain plus an _SRGB staging image: blit into the staging image
 * (encodes), copy its bytes into the swapchain image, and ImGui then draws in the UNORM space its
 * style is authored for. With only _SRGB swapchain formats on offer the blit goes straight into
 * the swapchain image and the UI style is linearised instead. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "swapchain.h"
#include "tone_pass.h"
#include "vk_fail.h"

static const VkClearColorValue BACKGROUND = {{0.018f, 0.018f, 0.022f, 1.0f}};

static VkFormat srgb_of(VkFormat f)
{
    switch (f) {
    case VK_FORMAT_B8G8R8A8_UNORM: return VK_FORMAT_B8G8R8A8_SRGB;
    case VK_FORMAT_R8G8B8A8_UNORM: return VK_FORMAT_R8G8B8A8_SRGB;
    default: return VK_FORMAT_UNDEFINED;
    }
}

static bool is_srgb(VkFormat f) { return f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_R8G8B8A8_SRGB; }

static bool can_blit_to(VkPhysicalDevice pd, VkFormat f)
{
    VkFormatProperties p;
    vkGetPhysicalDeviceFormatProperties(pd, f, &p);
    return (p.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT) != 0;
}

static bool can_filter(VkPhysicalDevice pd, VkFormat f)
{
    VkFormatProperties p;
    vkGetPhysicalDeviceFormatProperties(pd, f, &p);
    return (p.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
}

static nacre_result choose_format(view_swap *s, nacre_error *err)
{
    uint32_t n = 0;
    VKF(err, vkGetPhysicalDeviceSurfaceFormatsKHR(s->physical, s->surface, &n, NULL));
    VkSurfaceFormatKHR f[64];
    if (n > 64) n = 64;
    VKF(err, vkGetPhysicalDeviceSurfaceFormatsKHR(s->physical, s->surface, &n, f));
    if (n == 0) return FAIL(err, NACRE_ERROR_UNSUPPORTED, "the window surface offers no formats");
    /* NACRE_VIEW_SRGB_SWAPCHAIN=1 picks the direct path, to exercise it where both exist. */
    const char *force = getenv("NACRE_VIEW_SRGB_SWAPCHAIN");
    bool srgb_first = force && *force && strcmp(force, "0") != 0;
    int unorm = -1, srgb = -1;
    for (uint32_t i = 0; i < n; ++i) {
        if (f[i].colorSpace != VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) continue;
        VkFormat st = srgb_of(f[i].format);
        if (unorm < 0 && st != VK_FORMAT_UNDEFINED && can_blit_to(s->physical, st)) unorm = (int)i;
        if (srgb < 0 && is_srgb(f[i].format) && can_blit_to(s->physical, f[i].format)) srgb = (int)i;
    }
    int pick = srgb_first && srgb >= 0 ? srgb : unorm >= 0 ? unorm : srgb >= 0 ? srgb : 0;
    s->format = f[pick].format;
    s->color_space = f[pick].colorSpace;
    s->stage_format = pick == unorm ? srgb_of(s->format) : VK_FORMAT_UNDEFINED;
    s->linear_ui = is_srgb(s->format);
    return NACRE_OK;
}

static VkPresentModeKHR choose_present_mode(const view_swap *s, bool prefer_immediate)
{
    uint32_t n = 0;
    VkPresentModeKHR m[16];
    vkGetPhysicalDeviceSurfacePresentModesKHR(s->physical, s->surface, &n, NULL);
    if (n > 16) n = 16;
    vkGetPhysicalDeviceSurfacePresentModesKHR(s->physical, s->surface, &n, m);
    /* FIFO paces an interactive viewer to the display; scripted runs need not wait for it. */
    if (prefer_immediate)
        for (uint32_t i = 0; i < n; ++i)
            if (m[i] == VK_PRESENT_MODE_IMMEDIATE_KHR || m[i] == VK_PRESENT_MODE_MAILBOX_KHR) return m[i];
    return VK_PRESENT_MODE_FIFO_KHR;
}

static bool memory_type(const view_swap *s, uint32_t bits, VkMemoryPropertyFlags want, uint32_t *out)
{
    for (uint32_t i = 0; i < s->mem.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (s->mem.memoryTypes[i].propertyFlags & want) == want) {
            *out = i;
            return true;
        }
    return false;
}

static nacre_result create_pass(view_swap *s, nacre_error *err)
{
    VkAttachmentDescription att = {.format = s->format, .samples = VK_SAMPLE_COUNT_1_BIT,
                                   .loadOp = VK_ATTACHMENT_LOAD_OP_LOAD, .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
                                   .stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                   .stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                   .initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                   .finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR};
    VkAttachmentReference ref = {0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub = {.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS, .colorAttachmentCount = 1,
                                .pColorAttachments = &ref};
    /* In: after the copy that filled the image. Out: before a read-back copy (present waits on
     * the semaphore). */
    VkSubpassDependency deps[2] = {
        {.srcSubpass = VK_SUBPASS_EXTERNAL, .dstSubpass = 0, .srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT,
         .dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, .srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT,
         .dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT},
        {.srcSubpass = 0, .dstSubpass = VK_SUBPASS_EXTERNAL, .srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
         .dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT, .srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
         .dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT}};
    VkRenderPassCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, .attachmentCount = 1,
                                 .pAttachments = &att, .subpassCount = 1, .pSubpasses = &sub,
                                 .dependencyCount = 2, .pDependencies = deps};
    VKF(err, vkCreateRenderPass(s->device, &ci, NULL, &s->pass));
    return NACRE_OK;
}

nacre_result view_swap_create(view_swap *s, nacre_context *ctx, bool prefer_immediate, nacre_error *err)
{
    memset(s, 0, sizeof *s);
    s->physical = nacre_vk_physical_device(ctx);
    s->device = nacre_vk_device(ctx);
    s->ctx = ctx;
    s->queue = nacre_vk_queue(ctx);
    s->queue_family = nacre_vk_queue_family(ctx);
    s->surface = nacre_vk_surface(ctx);
    vkGetPhysicalDeviceMemoryProperties(s->physical, &s->mem);
    nacre_result r;
    if ((r = choose_format(s, err))) return r;
    s->present_mode = choose_present_mode(s, prefer_immediate);
    VkSurfaceCapabilitiesKHR caps;
    VKF(err, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(s->physical, s->surface, &caps));
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        return FAIL(err, NACRE_ERROR_UNSUPPORTED, "the window surface cannot be a copy destination");
    s->usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
               (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    s->min_image_count = caps.minImageCount + 1;
    if (caps.maxImageCount && s->min_image_count > caps.maxImageCount) s->min_image_count = caps.maxImageCount;
    if (s->min_image_count > VIEW_MAX_IMAGES) s->min_image_count = VIEW_MAX_IMAGES;
    if ((r = create_pass(s, err))) return r;
    VkCommandPoolCreateInfo pci = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                   .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                   .queueFamilyIndex = s->queue_family};
    VKF(err, vkCreateCommandPool(s->device, &pci, NULL, &s->pool));
    VkCommandBufferAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, .commandPool = s->pool,
                                      .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 1};
    VKF(err, vkAllocateCommandBuffers(s->device, &ai, &s->cmd));
    VkFenceCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VKF(err, vkCreateFence(s->device, &fi, NULL, &s->fence));
    VkSemaphoreCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VKF(err, vkCreateSemaphore(s->device, &si, NULL, &s->acquired));
    return NACRE_OK;
}

static void destroy_images(view_swap *s)
{
    for (uint32_t i = 0; i < VIEW_MAX_IMAGES; ++i) {
        if (s->framebuffers[i]) vkDestroyFramebuffer(s->device, s->framebuffers[i], NULL);
        if (s->views[i]) vkDestroyImageView(s->device, s->views[i], NULL);
        if (s->rendered[i]) vkDestroySemaphore(s->device, s->rendered[i], NULL);
        s->framebuffers[i] = VK_NULL_HANDLE, s->views[i] = VK_NULL_HANDLE, s->rendered[i] = VK_NULL_HANDLE;
    }
    if (s->stage) vkDestroyImage(s->device, s->stage, NULL);
    if (s->stage_memory) vkFreeMemory(s->device, s->stage_memory, NULL);
    if (s->readback) vkDestroyBuffer(s->device, s->readback, NULL);
    if (s->readback_memory) vkFreeMemory(s->device, s->readback_memory, NULL);
    s->stage = VK_NULL_HANDLE, s->stage_memory = VK_NULL_HANDLE;
    s->readback = VK_NULL_HANDLE, s->readback_memory = VK_NULL_HANDLE, s->readback_size = 0;
}

static nacre_result wait_idle(view_swap *s, nacre_error *err)
{
    if (s->fence_pending) {
        VKF(err, vkWaitForFences(s->device, 1, &s->fence, VK_TRUE, UINT64_MAX));
        VKF(err, vkResetFences(s->device, 1, &s->fence));
        s->fence_pending = false;
    }
    return NACRE_OK;
}

static nacre_result create_stage(view_swap *s, nacre_error *err)
{
    if (s->stage_format == VK_FORMAT_UNDEFINED) return NACRE_OK;
    VkImageCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, .imageType = VK_IMAGE_TYPE_2D,
                            .format = s->stage_format, .extent = {s->extent.width, s->extent.height, 1},
                            .mipLevels = 1, .arrayLayers = 1, .samples = VK_SAMPLE_COUNT_1_BIT,
                            .tiling = VK_IMAGE_TILING_OPTIMAL,
                            .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                            .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
    VKF(err, vkCreateImage(s->device, &ci, NULL, &s->stage));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(s->device, s->stage, &req);
    uint32_t type;
    if (!memory_type(s, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, &type) &&
        !memory_type(s, req.memoryTypeBits, 0, &type))
        return FAIL(err, NACRE_ERROR_UNSUPPORTED, "no memory type for the staging image");
    VkMemoryAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = req.size,
                               .memoryTypeIndex = type};
    VKF(err, vkAllocateMemory(s->device, &ai, NULL, &s->stage_memory));
    VKF(err, vkBindImageMemory(s->device, s->stage, s->stage_memory, 0));
    return NACRE_OK;
}

nacre_result view_swap_resize(view_swap *s, uint32_t width, uint32_t height, bool *ok, nacre_error *err)
{
    *ok = false;
    nacre_result r;
    if ((r = wait_idle(s, err))) return r;
    VkSurfaceCapabilitiesKHR caps;
    VKF(err, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(s->physical, s->surface, &caps));
    VkExtent2D e = caps.currentExtent;
    if (e.width == UINT32_MAX) {
        e.width = width < caps.minImageExtent.width ? caps.minImageExtent.width
                  : width > caps.maxImageExtent.width ? caps.maxImageExtent.width : width;
        e.height = height < caps.minImageExtent.height ? caps.minImageExtent.height
                   : height > caps.maxImageExtent.height ? caps.maxImageExtent.height : height;
    }
    if (e.width == 0 || e.height == 0 || width == 0 || height == 0) return NACRE_OK; /* minimised */
    VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    if (!(caps.supportedCompositeAlpha & alpha))
        for (uint32_t b = 1; b; b <<= 1)
            if (caps.supportedCompositeAlpha & b) { alpha = (VkCompositeAlphaFlagBitsKHR)b; break; }
    VkSwapchainKHR old = s->chain;
    VkSwapchainCreateInfoKHR ci = {.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR, .surface = s->surface,
                                   .minImageCount = s->min_image_count, .imageFormat = s->format,
                                   .imageColorSpace = s->color_space, .imageExtent = e, .imageArrayLayers = 1,
                                   .imageUsage = s->usage, .imageSharingMode = VK_SHARING_MODE_EXCLUSIVE,
                                   .preTransform = caps.currentTransform, .compositeAlpha = alpha,
                                   .presentMode = s->present_mode, .clipped = VK_TRUE, .oldSwapchain = old};
    VKF(err, vkCreateSwapchainKHR(s->device, &ci, NULL, &s->chain));
    destroy_images(s);
    if (old) vkDestroySwapchainKHR(s->device, old, NULL);
    s->extent = e;
    uint32_t n = 0;
    VKF(err, vkGetSwapchainImagesKHR(s->device, s->chain, &n, NULL));
    if (n > VIEW_MAX_IMAGES) return FAIL(err, NACRE_ERROR_UNSUPPORTED, "swapchain has %u images (at most %d)", n, VIEW_MAX_IMAGES);
    VKF(err, vkGetSwapchainImagesKHR(s->device, s->chain, &n, s->images));
    s->image_count = n;
    for (uint32_t i = 0; i < n; ++i) {
        VkImageViewCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = s->images[i],
                                    .viewType = VK_IMAGE_VIEW_TYPE_2D, .format = s->format,
                                    .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}};
        VKF(err, vkCreateImageView(s->device, &vi, NULL, &s->views[i]));
        VkFramebufferCreateInfo fi = {.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, .renderPass = s->pass,
                                      .attachmentCount = 1, .pAttachments = &s->views[i], .width = e.width,
                                      .height = e.height, .layers = 1};
        VKF(err, vkCreateFramebuffer(s->device, &fi, NULL, &s->framebuffers[i]));
        VkSemaphoreCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VKF(err, vkCreateSemaphore(s->device, &si, NULL, &s->rendered[i]));
    }
    if ((r = create_stage(s, err))) return r;
    s->stale = false;
    *ok = true;
    return NACRE_OK;
}

static void barrier(VkCommandBuffer cmd, VkImage image, uint32_t layer, VkImageLayout from, VkImageLayout to,
                    VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                    VkAccessFlags dst_access)
{
    VkImageMemoryBarrier b = {.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER, .srcAccessMask = src_access,
                              .dstAccessMask = dst_access, .oldLayout = from, .newLayout = to,
                              .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                              .image = image, .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, layer, 1}};
    vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, NULL, 0, NULL, 1, &b);
}

/* Clear, then blit the source aspect-fitted and centred. `dst` is in TRANSFER_DST_OPTIMAL after. */
static void record_fill(view_swap *s, VkImage dst, const view_source *src)
{
    VkCommandBuffer cmd = s->cmd;
    const VkPipelineStageFlags T = VK_PIPELINE_STAGE_TRANSFER_BIT;
    barrier(cmd, dst, 0, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, T, 0, T,
            VK_ACCESS_TRANSFER_WRITE_BIT);
    VkImageSubresourceRange all = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &BACKGROUND, 1, &all);
    if (!src || !src->image || !src->width || !src->height) return;
    barrier(cmd, dst, 0, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, T,
            VK_ACCESS_TRANSFER_WRITE_BIT, T, VK_ACCESS_TRANSFER_WRITE_BIT);
    /* The engine's frame finished on its fence; this orders its writes before our read. */
    VkImageLayout read_layout = src->layout == VK_IMAGE_LAYOUT_GENERAL ? VK_IMAGE_LAYOUT_GENERAL
                                                                       : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    barrier(cmd, src->image, src->layer, src->layout, read_layout, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
            VK_ACCESS_MEMORY_WRITE_BIT, T, VK_ACCESS_TRANSFER_READ_BIT);
    double sx = (double)s->extent.width / src->width, sy = (double)s->extent.height / src->height;
    double k = sx < sy ? sx : sy;
    int32_t w = (int32_t)(src->width * k + 0.5), h = (int32_t)(src->height * k + 0.5);
    if (w < 1) w = 1;
    if (h < 1) h = 1;
    int32_t x0 = ((int32_t)s->extent.width - w) / 2, y0 = ((int32_t)s->extent.height - h) / 2;
    VkImageBlit blit = {.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, src->layer, 1},
                        .srcOffsets = {{0, 0, 0}, {(int32_t)src->width, (int32_t)src->height, 1}},
                        .dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                        .dstOffsets = {{x0, y0, 0}, {x0 + w, y0 + h, 1}}};
    bool same = (uint32_t)w == src->width && (uint32_t)h == src->height;
    VkFilter filter = !same && can_filter(s->physical, src->format) ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    vkCmdBlitImage(cmd, src->image, read_layout, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, filter);
    barrier(cmd, src->image, src->layer, read_layout, src->layout, T, VK_ACCESS_TRANSFER_READ_BIT,
            VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
}

static nacre_result ensure_readback(view_swap *s, nacre_error *err)
{
    VkDeviceSize size = (VkDeviceSize)s->extent.width * s->extent.height * 4;
    if (s->readback && s->readback_size == size) return NACRE_OK;
    if (!(s->usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT))
        return FAIL(err, NACRE_ERROR_UNSUPPORTED, "the window surface cannot be read back (no TRANSFER_SRC usage)");
    VkBufferCreateInfo bi = {.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, .size = size,
                             .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT, .sharingMode = VK_SHARING_MODE_EXCLUSIVE};
    VKF(err, vkCreateBuffer(s->device, &bi, NULL, &s->readback));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(s->device, s->readback, &req);
    uint32_t type;
    if (!memory_type(s, req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, &type))
        return FAIL(err, NACRE_ERROR_UNSUPPORTED, "no host-visible memory for the read-back");
    VkMemoryAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = req.size,
                               .memoryTypeIndex = type};
    VKF(err, vkAllocateMemory(s->device, &ai, NULL, &s->readback_memory));
    VKF(err, vkBindBufferMemory(s->device, s->readback, s->readback_memory, 0));
    s->readback_size = size;
    return NACRE_OK;
}

static nacre_result read_shot(view_swap *s, nacre_image *shot, nacre_error *err)
{
    void *p;
    VKF(err, vkMapMemory(s->device, s->readback_memory, 0, VK_WHOLE_SIZE, 0, &p));
    uint32_t w = s->extent.width, h = s->extent.height;
    shot->width = (int)w, shot->height = (int)h;
    shot->rgba = malloc((size_t)w * h * 4 * sizeof(float));
    if (!shot->rgba) {
        vkUnmapMemory(s->device, s->readback_memory);
        return FAIL(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory for the window screenshot");
    }
    bool bgr = s->format == VK_FORMAT_B8G8R8A8_UNORM || s->format == VK_FORMAT_B8G8R8A8_SRGB;
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = (float)nacre_srgb_decode(i / 255.0);
    const uint8_t *px = p;
    for (size_t i = 0; i < (size_t)w * h; ++i) {
        const uint8_t *q = px + 4 * i;
        float *o = shot->rgba + 4 * i;
        o[0] = lut[bgr ? q[2] : q[0]], o[1] = lut[q[1]], o[2] = lut[bgr ? q[0] : q[2]], o[3] = 1.0f;
    }
    vkUnmapMemory(s->device, s->readback_memory);
    return NACRE_OK;
}

nacre_result view_swap_frame(view_swap *s, const view_source *src, view_draw_fn draw, void *user, nacre_image *shot,
                             nacre_error *err)
{
    nacre_result r;
    s->presented = false;
    if (!s->chain || s->stale) return NACRE_OK;
    if ((r = wait_idle(s, err))) return r;
    if (shot && (r = ensure_readback(s, err))) return r;
    uint32_t idx;
    VkResult ar = vkAcquireNextImageKHR(s->device, s->chain, 2000000000ull, s->acquired, VK_NULL_HANDLE, &idx);
    if (ar == VK_ERROR_OUT_OF_DATE_KHR) {
        s->stale = true;
        return NACRE_OK;
    }
    if (ar == VK_TIMEOUT || ar == VK_NOT_READY) return NACRE_OK; /* try again next frame */
    if (ar != VK_SUCCESS && ar != VK_SUBOPTIMAL_KHR)
        return FAIL(err, NACRE_ERROR_VULKAN, "vkAcquireNextImageKHR failed (VkResult %d)", (int)ar);

    VkCommandBuffer cmd = s->cmd;
    VKF(err, vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    VKF(err, vkBeginCommandBuffer(cmd, &bi));
    view_source toned;
    if (s->tone && src && src->image && src->width && src->height) {
        if ((r = view_tone_record(s->tone, cmd, src, &toned, err))) return r;
        src = &toned;
    }
    VkImage target = s->images[idx];
    const VkPipelineStageFlags T = VK_PIPELINE_STAGE_TRANSFER_BIT;
    if (s->stage) {
        record_fill(s, s->stage, src);
        barrier(cmd, s->stage, 0, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, T,
                VK_ACCESS_TRANSFER_WRITE_BIT, T, VK_ACCESS_TRANSFER_READ_BIT);
        barrier(cmd, target, 0, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, T, 0, T,
                VK_ACCESS_TRANSFER_WRITE_BIT);
        VkImageCopy copy = {.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                            .dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                            .extent = {s->extent.width, s->extent.height, 1}};
        vkCmdCopyImage(cmd, s->stage, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                       1, &copy);
    } else {
        record_fill(s, target, src);
    }
    VkRenderPassBeginInfo rp = {.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, .renderPass = s->pass,
                                .framebuffer = s->framebuffers[idx], .renderArea = {{0, 0}, s->extent}};
    vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    if (draw) draw(cmd, user);
    vkCmdEndRenderPass(cmd);
    if (shot) {
        /* The render pass's outgoing dependency made the UI's writes visible to transfers. */
        barrier(cmd, target, 0, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, T, 0, T,
                VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy bc = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                                .imageExtent = {s->extent.width, s->extent.height, 1}};
        vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s->readback, 1, &bc);
        barrier(cmd, target, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, T,
                VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
        VkBufferMemoryBarrier hb = {.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER,
                                    .srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT, .dstAccessMask = VK_ACCESS_HOST_READ_BIT,
                                    .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                    .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .buffer = s->readback,
                                    .size = VK_WHOLE_SIZE};
        vkCmdPipelineBarrier(cmd, T, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, NULL, 1, &hb, 0, NULL);
    }
    VKF(err, vkEndCommandBuffer(cmd));
    VkPipelineStageFlags wait_stage = T;
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .waitSemaphoreCount = 1,
                       .pWaitSemaphores = &s->acquired, .pWaitDstStageMask = &wait_stage,
                       .commandBufferCount = 1, .pCommandBuffers = &cmd, .signalSemaphoreCount = 1,
                       .pSignalSemaphores = &s->rendered[idx]};
    VkPresentInfoKHR pi = {.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR, .waitSemaphoreCount = 1,
                           .pWaitSemaphores = &s->rendered[idx], .swapchainCount = 1, .pSwapchains = &s->chain,
                           .pImageIndices = &idx};
    nacre_context_queue_lock(s->ctx); /* the engine's queue, shared with a build on the worker */
    VkResult sr = vkQueueSubmit(s->queue, 1, &si, s->fence);
    VkResult pr = sr == VK_SUCCESS ? vkQueuePresentKHR(s->queue, &pi) : VK_SUCCESS;
    nacre_context_queue_unlock(s->ctx);
    if (sr != VK_SUCCESS) return FAIL(err, NACRE_ERROR_VULKAN, "vkQueueSubmit failed (VkResult %d)", (int)sr);
    s->fence_pending = true;
    s->presented = pr == VK_SUCCESS || pr == VK_SUBOPTIMAL_KHR;
    if (pr == VK_ERROR_OUT_OF_DATE_KHR || pr == VK_SUBOPTIMAL_KHR || ar == VK_SUBOPTIMAL_KHR) s->stale = true;
    else if (pr != VK_SUCCESS) return FAIL(err, NACRE_ERROR_VULKAN, "vkQueuePresentKHR failed (VkResult %d)", (int)pr);
    if (shot) {
        if ((r = wait_idle(s, err))) return r;
        if ((r = read_shot(s, shot, err))) return r;
    }
    return NACRE_OK;
}

void view_swap_destroy(view_swap *s)
{
    if (!s->device) return;
    vkDeviceWaitIdle(s->device);
    destroy_images(s);
    if (s->chain) vkDestroySwapchainKHR(s->device, s->chain, NULL);
    if (s->acquired) vkDestroySemaphore(s->device, s->acquired, NULL);
    if (s->fence) vkDestroyFence(s->device, s->fence, NULL);
    if (s->pool) vkDestroyCommandPool(s->device, s->pool, NULL);
    if (s->pass) vkDestroyRenderPass(s->device, s->pass, NULL);
    memset(s, 0, sizeof *s);
}

bool view_swap_memory_type(const view_swap *s, uint32_t bits, VkMemoryPropertyFlags want, uint32_t *out)
{
    return memory_type(s, bits, want, out);
}

void view_swap_barrier(VkCommandBuffer cmd, VkImage image, uint32_t layer, VkImageLayout from, VkImageLayout to,
                       VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                       VkAccessFlags dst_access)
{
    barrier(cmd, image, layer, from, to, src_stage, src_access, dst_stage, dst_access);
}
