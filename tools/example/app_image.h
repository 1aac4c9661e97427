/* The example application's images and buffers, each with its own allocation. */
#ifndef APP_IMAGE_H
#define APP_IMAGE_H

#include <stdbool.h>

#include "app_vulkan.h"

typedef struct app_image {
    VkImage image;
    VkDeviceMemory memory;
    VkImageView view;
    VkFormat format;
    uint32_t width, height;
} app_image;

typedef struct app_buffer {
    VkBuffer buffer;
    VkDeviceMemory memory;
    VkDeviceSize size;
    void *mapped; /* host-visible, coherent, mapped for its life */
} app_buffer;

bool app_image_create(const app_vk *vk, uint32_t w, uint32_t h, VkFormat format, VkImageUsageFlags usage,
                      VkImageAspectFlags aspect, app_image *out);
void app_image_destroy(VkDevice device, app_image *img);
bool app_buffer_create(const app_vk *vk, VkDeviceSize size, VkBufferUsageFlags usage, app_buffer *out);
void app_buffer_destroy(VkDevice device, app_buffer *b);

#endif
