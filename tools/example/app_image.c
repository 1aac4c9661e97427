/* Images and buffers of the example application (app_image.h). */
#include "app_image.h"

#include <string.h>

bool app_image_create(const app_vk *vk, uint32_t w, uint32_t h, VkFormat format, VkImageUsageFlags usage,
                      VkImageAspectFlags aspect, app_image *img)
{
    memset(img, 0, sizeof *img);
    img->format = format, img->width = w, img->height = h;
    VkImageCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, .imageType = VK_IMAGE_TYPE_2D,
                            .format = format, .extent = {w, h, 1}, .mipLevels = 1, .arrayLayers = 1,
                            .samples = VK_SAMPLE_COUNT_1_BIT, .tiling = VK_IMAGE_TILING_OPTIMAL, .usage = usage,
                            .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
    if (vkCreateImage(vk->device, &ci, NULL, &img->image) != VK_SUCCESS) return false;
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(vk->device, img->image, &req);
    VkMemoryAllocateInfo ai = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = req.size,
                               .memoryTypeIndex = app_vk_memory_type(vk, req.memoryTypeBits,
                                                                     VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)};
    if (ai.memoryTypeIndex == UINT32_MAX || vkAllocateMemory(vk->device, &ai, NULL, &img->memory) != VK_SUCCESS ||
        vkBindImageMemory(vk->device, img->image, img->memory, 0) != VK_SUCCESS)
        return false;
    VkImageViewCreateInfo vi = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = img->image,
                                .viewType = VK_IMAGE_VIEW_TYPE_2D, .format = format,
                                .subresourceRange = {aspect, 0, 1, 0, 1}};
    return vkCreateImageView(vk->device, &vi, NULL, &img->view) == VK_SUCCESS;
}

void app_image_destroy(VkDevice device, app_image *img)
{
    if (img->view) vkDestroyImageView(device, img->view, NULL);
    if (img->image) vkDestroyImage(device, img->image, NULL);
    if (img->memory) vkFreeMemory(device, img->memory, NULL);
    memset(img, 0, sizeof *img);
}

bool app_buffer_create(const app_vk *vk, VkDeviceSize size, VkBufferUsageFlags usage, app_buffer *b)
{
    memset(b, 0, sizeof *b);
    b->size = size;
    VkBufferCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, .size = size, .usage = usage};
    if (vkCreateBuffer(vk->device, &ci, NULL, &b->buffer) != VK_SUCCESS) return false;
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(vk->device, b->buffer, &req);
    VkMemoryAllocateInfo ai = {
        .sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, .allocationSize = req.size,
        .memoryTypeIndex = app_vk_memory_type(vk, req.memoryTypeBits,
                                              VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)};
    if (ai.memoryTypeIndex == UINT32_MAX || vkAllocateMemory(vk->device, &ai, NULL, &b->memory) != VK_SUCCESS ||
        vkBindBufferMemory(vk->device, b->buffer, b->memory, 0) != VK_SUCCESS)
        return false;
    return vkMapMemory(vk->device, b->memory, 0, VK_WHOLE_SIZE, 0, &b->mapped) == VK_SUCCESS;
}

void app_buffer_destroy(VkDevice device, app_buffer *b)
{
    if (b->buffer) vkDestroyBuffer(device, b->buffer, NULL);
    if (b->memory) vkFreeMemory(device, b->memory, NULL);
    memset(b, 0, sizeof *b);
}
