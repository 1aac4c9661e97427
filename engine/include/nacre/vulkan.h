/* nacre/vulkan.h - interop with an application's own Vulkan code (the viewer's swapchain).
 *
 * Most users never include this. An application that presents nacre's images in a window
 * passes a nacre_vulkan_interop in nacre_context_desc.vulkan: extra instance and device
 * extensions, and a callback that makes its VkSurfaceKHR as soon as the instance exists, so the
 * device chosen can present to it. It then reads the handles below and copies the renderer's
 * colour image into its swapchain after nacre_renderer_render() returns (the frame is finished
 * by then: render waits for it).
 */
#ifndef NACRE_VULKAN_H
#define NACRE_VULKAN_H

#include <vulkan/vulkan.h>

#include "nacre/nacre.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct nacre_vulkan_interop {
    const char *const *instance_extensions;
    uint32_t instance_extension_count;
    const char *const *device_extensions;   /* e.g. VK_KHR_SWAPCHAIN_EXTENSION_NAME */
    uint32_t device_extension_count;
    /* Called once the instance exists; the context destroys the surface with itself. */
    VkResult (*create_surface)(void *user, VkInstance instance, VkSurfaceKHR *out);
    void *user;
} nacre_vulkan_interop;

VkInstance nacre_vk_instance(const nacre_context *ctx);
VkPhysicalDevice nacre_vk_physical_device(const nacre_context *ctx);
VkDevice nacre_vk_device(const nacre_context *ctx);
VkQueue nacre_vk_queue(const nacre_context *ctx);
uint32_t nacre_vk_queue_family(const nacre_context *ctx);
VkSurfaceKHR nacre_vk_surface(const nacre_context *ctx); /* VK_NULL_HANDLE without interop */

typedef struct nacre_vk_image_info {
    VkImage image;
    VkImageView view;
    VkFormat format;
    VkImageLayout layout; /* the layout the image is left in after each frame */
    uint32_t width, height;
} nacre_vk_image_info;

/* The last frame's colour image (rgba16f, linear light, alpha = coverage). A copy out of it
 * must return it to `layout` before the next nacre_renderer_render. */
nacre_vk_image_info nacre_renderer_vk_color(const nacre_renderer *r);

/* The light maps (a 2D array, one layer per material layer, GENERAL layout), or image
 * VK_NULL_HANDLE in the two lighting modes that have none. */
nacre_vk_image_info nacre_renderer_vk_lightmaps(const nacre_renderer *r);

#ifdef __cplusplus
}
#endif
#endif
