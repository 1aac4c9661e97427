/* Memory: buffers and images, each with its own allocation. nacre makes a few dozen large
 * objects per renderer, far below maxMemoryAllocationCount, so no sub-allocator is needed. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static bool memory_type(const nacre_context *ctx, uint32_t bits, VkMemoryPropertyFlags want, uint32_t *out)
{
    for (uint32_t i = 0; i < ctx->mem_props.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (ctx->mem_props.memoryTypes[i].propertyFlags & want) == want) {
            *out = i;
            return true;
        }
    return false;
}

static nacre_result allocate(nacre_context *ctx, VkMemoryRequirements req, VkMemoryPropertyFlags want,
                             VkDeviceMemory *out, nacre_error *err)
{
    uint32_t type;
    if (!memory_type(ctx, req.memoryTypeBits, want, &type))
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED, "no suitable Vulkan memory type");
    VkMemoryAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                               .allocationSize = req.size, .memoryTypeIndex = type};
    VK_TRY(err, vkAllocateMemory(ctx->device, &ai, NULL, out));
    return NACRE_OK;
}

nacre_result nacre_buffer_create(nacre_context *ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                                 bool host_visible, nacre_buffer *out, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    VkBufferCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, .size = size ? size : 16,
                             .usage = usage, .sharingMode = VK_SHARING_MODE_EXCLUSIVE};
    VK_TRY(err, vkCreateBuffer(ctx->device, &ci, NULL, &out->buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx->device, out->buffer, &req);
    VkMemoryPropertyFlags want = host_visible ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                              : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    nacre_result r = allocate(ctx, req, want, &out->memory, err);
    if (r != NACRE_OK) { nacre_buffer_destroy(ctx, out); return r; }
    VK_TRY(err, vkBindBufferMemory(ctx->device, out->buffer, out->memory, 0));
    out->size = ci.size;
    if (host_visible) VK_TRY(err, vkMapMemory(ctx->device, out->memory, 0, VK_WHOLE_SIZE, 0, &out->mapped));
    return NACRE_OK;
}

void nacre_buffer_destroy(nacre_context *ctx, nacre_buffer *b)
{
    if (b->buffer) vkDestroyBuffer(ctx->device, b->buffer, NULL);
    if (b->memory) vkFreeMemory(ctx->device, b->memory, NULL);
    memset(b, 0, sizeof *b);
}

static VkImageAspectFlags aspect_of(VkFormat f)
{
    return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D16_UNORM ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

nacre_result nacre_image_view_create(nacre_context *ctx, const nacre_gpu_image *img, VkImageViewType type,
                                     uint32_t base_layer, uint32_t layer_count, VkImageView *out, nacre_error *err)
{
    VkImageViewCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = img->image,
                                .viewType = type, .format = img->format,
                                .subresourceRange = {aspect_of(img->format), 0, img->mips, base_layer, layer_count}};
    VK_TRY(err, vkCreateImageView(ctx->device, &vi, NULL, out));
    return NACRE_OK;
}

bool nacre_format_filters_linear(const nacre_context *ctx, VkFormat fmt)
{
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx->physical, fmt, &fp);
    return (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
}

nacre_result nacre_image_create(nacre_context *ctx, uint32_t w, uint32_t h, uint32_t layers, uint32_t mips,
                                VkFormat format, VkImageUsageFlags usage, bool array, nacre_gpu_image *out,
                                nacre_error *err)
{
    memset(out, 0, sizeof *out);
    VkImageCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, .imageType = VK_IMAGE_TYPE_2D,
                            .format = format, .extent = {w, h, 1}, .mipLevels = mips, .arrayLayers = layers,
                            .samples = VK_SAMPLE_COUNT_1_BIT, .tiling = VK_IMAGE_TILING_OPTIMAL, .usage = usage,
                            .sharingMode = VK_SHARING_MODE_EXCLUSIVE, .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
    VkImageFormatProperties fp;
    if (vkGetPhysicalDeviceImageFormatProperties(ctx->physical, format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
                                                 usage, 0, &fp) != VK_SUCCESS ||
        w > fp.maxExtent.width || h > fp.maxExtent.height || layers > fp.maxArrayLayers)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED, "device cannot make a %ux%u image with %u layers in format %d",
                         w, h, layers, (int)format);
    VK_TRY(err, vkCreateImage(ctx->device, &ci, NULL, &out->image));
    out->format = format;
    out->width = w, out->height = h, out->layers = layers, out->mips = mips;
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx->device, out->image, &req);
    nacre_result r = allocate(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, &out->memory, err);
    if (r != NACRE_OK) { nacre_gpu_image_destroy(ctx, out); return r; }
    out->bytes = req.size;
    VK_TRY(err, vkBindImageMemory(ctx->device, out->image, out->memory, 0));
    return nacre_image_view_create(ctx, out, array ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D, 0,
                                   layers, &out->view, err);
}

void nacre_gpu_image_destroy(nacre_context *ctx, nacre_gpu_image *img)
{
    if (img->view) vkDestroyImageView(ctx->device, img->view, NULL);
    if (img->image) vkDestroyImage(ctx->device, img->image, NULL);
    if (img->memory) vkFreeMemory(ctx->device, img->memory, NULL);
    memset(img, 0, sizeof *img);
}

/* nacre_cmd_begin and nacre_cmd_submit_wait: queue.c (the one-shot pool is shared by threads). */

void nacre_barrier_image(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                         VkImageLayout to, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                         VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access, uint32_t base_mip,
                         uint32_t mip_count)
{
    VkImageMemoryBarrier2 b = {.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2,
                               .srcStageMask = src_stage, .srcAccessMask = src_access,
                               .dstStageMask = dst_stage, .dstAccessMask = dst_access,
                               .oldLayout = from, .newLayout = to,
                               .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                               .image = image,
                               .subresourceRange = {aspect, base_mip, mip_count, 0, VK_REMAINING_ARRAY_LAYERS}};
    VkDependencyInfo di = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO, .imageMemoryBarrierCount = 1,
                           .pImageMemoryBarriers = &b};
    vkCmdPipelineBarrier2(cmd, &di);
}

void nacre_barrier_memory(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                          VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access)
{
    VkMemoryBarrier2 b = {.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2, .srcStageMask = src_stage,
                          .srcAccessMask = src_access, .dstStageMask = dst_stage, .dstAccessMask = dst_access};
    VkDependencyInfo di = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO, .memoryBarrierCount = 1, .pMemoryBarriers = &b};
    vkCmdPipelineBarrier2(cmd, &di);
}

static uint32_t mip_side(uint32_t s, uint32_t m) { return s >> m ? s >> m : 1; }

nacre_result nacre_image_upload_layers(nacre_context *ctx, nacre_gpu_image *img, const uint8_t *texels,
                                       size_t texel_bytes, const uint8_t *const *mips, nacre_error *err)
{
    size_t bytes = (size_t)img->width * img->height * img->layers * texel_bytes, mip_bytes = 0;
    for (uint32_t m = 1; m < img->mips; ++m)
        mip_bytes += (size_t)mip_side(img->width, m) * mip_side(img->height, m) * texel_bytes;
    uint32_t prebuilt = 0;
    for (uint32_t i = 0; mips && i < img->layers; ++i) prebuilt += mips[i] != NULL;
    nacre_buffer staging;
    nacre_result r = nacre_buffer_create(ctx, bytes + prebuilt * mip_bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true,
                                         &staging, err);
    if (r != NACRE_OK) return r;
    memcpy(staging.mapped, texels, bytes);
    VkCommandBuffer cmd;
    if ((r = nacre_cmd_begin(ctx, &cmd, err)) != NACRE_OK) { nacre_buffer_destroy(ctx, &staging); return r; }
    const VkImageAspectFlags color = VK_IMAGE_ASPECT_COLOR_BIT;
    nacre_barrier_image(cmd, img->image, color, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT, 0, img->mips);
    VkBufferImageCopy copy = {.imageSubresource = {color, 0, 0, img->layers},
                              .imageExtent = {img->width, img->height, 1}};
    vkCmdCopyBufferToImage(cmd, staging.buffer, img->image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    /* Mip chain by linear blits, each level from the one above. */
    int32_t w = (int32_t)img->width, h = (int32_t)img->height;
    for (uint32_t m = 1; m < img->mips; ++m) {
        nacre_barrier_image(cmd, img->image, color, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                            VK_ACCESS_2_TRANSFER_READ_BIT, m - 1, 1);
        int32_t nw = w > 1 ? w / 2 : 1, nh = h > 1 ? h / 2 : 1;
        VkImageBlit blit = {.srcSubresource = {color, m - 1, 0, img->layers},
                            .srcOffsets = {{0, 0, 0}, {w, h, 1}},
                            .dstSubresource = {color, m, 0, img->layers},
                            .dstOffsets = {{0, 0, 0}, {nw, nh, 1}}};
        vkCmdBlitImage(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, img->image,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
        nacre_barrier_image(cmd, img->image, color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                            VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                            VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, m - 1, 1);
        w = nw, h = nh;
    }
    nacre_barrier_image(cmd, img->image, color, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, img->mips - 1, 1);
    if (prebuilt && img->mips > 1) {
        /* The blits made every layer's chain; the prebuilt layers' levels are written over it. */
        nacre_barrier_image(cmd, img->image, color, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT,
                            VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, 1, img->mips - 1);
        uint8_t *dst = (uint8_t *)staging.mapped + bytes;
        VkDeviceSize at = bytes;
        for (uint32_t i = 0; i < img->layers; ++i) {
            if (!mips[i]) continue;
            memcpy(dst, mips[i], mip_bytes);
            dst += mip_bytes;
            for (uint32_t m = 1; m < img->mips; ++m) {
                uint32_t w = mip_side(img->width, m), h = mip_side(img->height, m);
                VkBufferImageCopy c = {.bufferOffset = at, .imageSubresource = {color, m, i, 1},
                                       .imageExtent = {w, h, 1}};
                vkCmdCopyBufferToImage(cmd, staging.buffer, img->image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &c);
                at += (VkDeviceSize)w * h * texel_bytes;
            }
        }
        nacre_barrier_image(cmd, img->image, color, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                            VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, 1, img->mips - 1);
    }
    r = nacre_cmd_submit_wait(ctx, cmd, err);
    nacre_buffer_destroy(ctx, &staging);
    return r;
}

nacre_result nacre_image_copy_layers(nacre_context *ctx, nacre_gpu_image *dst, const nacre_gpu_image *src,
                                     const int *from, nacre_error *err)
{
    VkImageCopy *regions = calloc((size_t)dst->layers * dst->mips, sizeof *regions);
    if (!regions) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    uint32_t n = 0;
    const VkImageAspectFlags color = VK_IMAGE_ASPECT_COLOR_BIT;
    for (uint32_t i = 0; i < dst->layers; ++i)
        for (uint32_t m = 0; from[i] >= 0 && m < dst->mips; ++m)
            regions[n++] = (VkImageCopy){.srcSubresource = {color, m, (uint32_t)from[i], 1},
                                         .dstSubresource = {color, m, i, 1},
                                         .extent = {mip_side(dst->width, m), mip_side(dst->height, m), 1}};
    VkCommandBuffer cmd;
    nacre_result r = n ? nacre_cmd_begin(ctx, &cmd, err) : NACRE_OK;
    if (r != NACRE_OK || n == 0) {
        free(regions);
        return r;
    }
    const VkImageLayout RO = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const VkPipelineStageFlags2 ALL = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, XFER = VK_PIPELINE_STAGE_2_TRANSFER_BIT;
    const VkAccessFlags2 SAMPLED = VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
    nacre_barrier_image(cmd, src->image, color, RO, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, ALL, SAMPLED, XFER,
                        VK_ACCESS_2_TRANSFER_READ_BIT, 0, src->mips);
    nacre_barrier_image(cmd, dst->image, color, RO, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, ALL, SAMPLED, XFER,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT, 0, dst->mips);
    vkCmdCopyImage(cmd, src->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst->image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, n, regions);
    nacre_barrier_image(cmd, src->image, color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, RO, XFER,
                        VK_ACCESS_2_TRANSFER_READ_BIT, ALL, SAMPLED, 0, src->mips);
    nacre_barrier_image(cmd, dst->image, color, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, RO, XFER,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT, ALL, SAMPLED, 0, dst->mips);
    free(regions);
    return nacre_cmd_submit_wait(ctx, cmd, err);
}

/* IEEE half to float, for read-backs of rgba16f targets. */
static float half_to_float(uint16_t h)
{
    uint32_t sign = (uint32_t)(h & 0x8000) << 16, exp = (h >> 10) & 0x1f, man = h & 0x3ff, bits;
    if (exp == 0) {
        if (man == 0) bits = sign;
        else {
            exp = 127 - 15 + 1;
            while (!(man & 0x400)) { man <<= 1; exp--; }
            bits = sign | (exp << 23) | ((man & 0x3ff) << 13);
        }
    } else if (exp == 31) bits = sign | 0x7f800000u | (man << 13);
    else bits = sign | ((exp + 127 - 15) << 23) | (man << 13);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

nacre_result nacre_image_readback(nacre_context *ctx, const nacre_gpu_image *img, uint32_t layer,
                                  VkImageLayout layout, nacre_image *out, nacre_error *err)
{
    bool half = img->format == VK_FORMAT_R16G16B16A16_SFLOAT;
    if (!half && img->format != VK_FORMAT_R32G32B32A32_SFLOAT)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "read-back supports rgba16f/rgba32f only");
    size_t n = (size_t)img->width * img->height;
    nacre_buffer buf;
    nacre_result r = nacre_buffer_create(ctx, n * (half ? 8 : 16), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, &buf, err);
    if (r != NACRE_OK) return r;
    VkCommandBuffer cmd;
    if ((r = nacre_cmd_begin(ctx, &cmd, err)) != NACRE_OK) { nacre_buffer_destroy(ctx, &buf); return r; }
    nacre_barrier_image(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, 0, 1);
    VkBufferImageCopy copy = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, layer, 1},
                              .imageExtent = {img->width, img->height, 1}};
    vkCmdCopyImageToBuffer(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf.buffer, 1, &copy);
    nacre_barrier_image(cmd, img->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout,
                        VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT, 0, 1);
    nacre_barrier_memory(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    if ((r = nacre_cmd_submit_wait(ctx, cmd, err)) != NACRE_OK) { nacre_buffer_destroy(ctx, &buf); return r; }
    out->width = (int)img->width, out->height = (int)img->height;
    out->rgba = malloc(n * 4 * sizeof(float));
    if (!out->rgba) { nacre_buffer_destroy(ctx, &buf); return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory"); }
    if (half) {
        const uint16_t *src = buf.mapped;
        for (size_t i = 0; i < n * 4; ++i) out->rgba[i] = half_to_float(src[i]);
    } else {
        memcpy(out->rgba, buf.mapped, n * 16);
    }
    nacre_buffer_destroy(ctx, &buf);
    return NACRE_OK;
}

nacre_result nacre_images_to_general(nacre_context *ctx, nacre_gpu_image *const *imgs, size_t count, nacre_error *err)
{
    VkCommandBuffer cmd;
    nacre_result res = nacre_cmd_begin(ctx, &cmd, err);
    if (res != NACRE_OK) return res;
    for (size_t i = 0; i < count; ++i)
        if (imgs[i] && imgs[i]->image)
            nacre_barrier_image(cmd, imgs[i]->image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                                VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT, 0, 1);
    return nacre_cmd_submit_wait(ctx, cmd, err);
}
