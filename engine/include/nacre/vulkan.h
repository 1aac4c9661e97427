/* nacre/vulkan.h - interop with an application's own Vulkan code (the viewer's swapchain).
 *
 * Most users never include this. An application that presents nacre's images in a window
 * passes a nacre_vulkan_interop in nacre_context_desc.vulkan: extra instance and device
 * extensions, and a callback that makes its VkSurfaceKHR as soon as the instance exists, so the
 * device chosen can present to it. It then reads the handles below and copies the renderer's
 * colour image into its swapchain after nacre_renderer_render() returns (the frame is finished
 * by then: render waits for it).
 *
 * Threads: nacre submits on the context's queue from whichever thread calls it (a renderer built
 * on a worker uploads its textures while the main thread renders). Every vkQueueSubmit,
 * vkQueueWaitIdle and vkQueuePresentKHR of the application on that queue goes between
 * nacre_context_queue_lock and nacre_context_queue_unlock, as Vulkan's external synchronization
 * of queues requires; nacre holds the lock only for the call itself, never while a frame runs.
 * (vkDeviceWaitIdle needs every thread's work stopped: join the threads first.)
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

/* Embedding: the application's own Vulkan objects (nacre_context_desc.external). The device must
 * be Vulkan 1.3 with the dynamicRendering and synchronization2 features enabled (and
 * samplerAnisotropy is not needed); nacre makes its own command pool on `queue_family`, and
 * submits on `queue` (and waits for it to be idle) only in nacre_renderer_create (uploads),
 * nacre_renderer_set_material, the read-backs, nacre_renderer_render and nacre_renderer_destroy,
 * never from nacre_renderer_record. Queue access is externally synchronized, as Vulkan requires. */
typedef struct nacre_vulkan_external {
    VkInstance instance;
    VkPhysicalDevice physical_device;
    VkDevice device;
    VkQueue queue;
    uint32_t queue_family;
} nacre_vulkan_external;

/* Where nacre_renderer_record draws: the application's colour and depth images. At record time
 * the colour image must be in COLOR_ATTACHMENT_OPTIMAL and the depth image in
 * DEPTH_ATTACHMENT_OPTIMAL (or DEPTH_STENCIL_ATTACHMENT_OPTIMAL, named in depth_layout), with
 * every earlier write to them made available to the colour-attachment and fragment-test stages
 * (the usual barrier before a render pass); nacre leaves them in those layouts. Colour is written
 * as linear light (an _SRGB format encodes it); nacre's objects are depth-tested against what the
 * application drew. */
typedef struct nacre_vk_target {
    VkImageView color_view;
    VkFormat color_format;
    VkImageView depth_view;
    VkFormat depth_format;
    VkImageLayout depth_layout; /* 0: DEPTH_ATTACHMENT_OPTIMAL */
    uint32_t width, height;
} nacre_vk_target;

/* Records a frame into the application's command buffer `cmd` (recording, outside a render
 * pass): light-map updates where the lights or an object changed, then each object drawn into
 * `target` (fragment path). No submit, no CPU wait: the application submits `cmd` and fences it.
 * Host-written data rotates through desc.frames_in_flight slots, so call it for a new frame only
 * once the frame recorded frames_in_flight calls earlier has finished on the GPU (its fence).
 * Every submission of nacre's commands must go to the context's queue. Pipelines for the target's
 * formats are built on the first call with them. GPU times in the stats arrive one ring turn
 * late (read without waiting, when the slot is reused). */
nacre_result nacre_renderer_record(nacre_renderer *r, VkCommandBuffer cmd, const nacre_frame_desc *frame,
                                   const nacre_vk_target *target, nacre_error *err);

VkInstance nacre_vk_instance(const nacre_context *ctx);
VkPhysicalDevice nacre_vk_physical_device(const nacre_context *ctx);
VkDevice nacre_vk_device(const nacre_context *ctx);
VkQueue nacre_vk_queue(const nacre_context *ctx);
uint32_t nacre_vk_queue_family(const nacre_context *ctx);
VkSurfaceKHR nacre_vk_surface(const nacre_context *ctx); /* VK_NULL_HANDLE without interop */

/* The lock nacre takes around each use of the context's queue (see "Threads" above). Not
 * recursive; do not call nacre between lock and unlock. */
void nacre_context_queue_lock(nacre_context *ctx);
void nacre_context_queue_unlock(nacre_context *ctx);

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
/* The same for object `object` of a scene (image VK_NULL_HANDLE out of range too). */
nacre_vk_image_info nacre_renderer_vk_object_lightmaps(const nacre_renderer *r, uint32_t object);

#ifdef __cplusplus
}
#endif
#endif
