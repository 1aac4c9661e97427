/* `nacre view`: the swapchain and presentation (swapchain.c). */
#ifndef NACRE_VIEW_SWAPCHAIN_H
#define NACRE_VIEW_SWAPCHAIN_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/nacre.h"
#include "nacre/vulkan.h"

#define VIEW_MAX_IMAGES 8

struct view_tone;

typedef struct view_swap {
    VkPhysicalDevice physical;
    VkDevice device;
    nacre_context *ctx;         /* its queue lock: a renderer may be built on another thread */
    VkQueue queue;
    uint32_t queue_family;
    VkSurfaceKHR surface;
    VkSwapchainKHR chain;
    VkFormat format;            /* of the swapchain images */
    VkFormat stage_format;      /* the sRGB image blitted into before a byte copy, or UNDEFINED */
    bool linear_ui;             /* the UI draws into an _SRGB target: style colours linearised */
    VkColorSpaceKHR color_space;
    VkPresentModeKHR present_mode;
    VkImageUsageFlags usage;
    VkExtent2D extent;
    uint32_t image_count, min_image_count;
    VkImage images[VIEW_MAX_IMAGES];
    VkImageView views[VIEW_MAX_IMAGES];
    VkFramebuffer framebuffers[VIEW_MAX_IMAGES];
    VkSemaphore rendered[VIEW_MAX_IMAGES];
    VkSemaphore acquired;
    VkRenderPass pass;
    VkCommandPool pool;
    VkCommandBuffer cmd;
    VkFence fence;
    bool fence_pending;
    VkImage stage;
    VkDeviceMemory stage_memory;
    VkBuffer readback;
    VkDeviceMemory readback_memory;
    VkDeviceSize readback_size;
    VkPhysicalDeviceMemoryProperties mem;
    bool stale;                 /* out of date or suboptimal: recreate before the next frame */
    bool presented;             /* the last view_swap_frame reached the screen */
    struct view_tone *tone;     /* the display transform the source goes through (tone_pass.h), or NULL */
} view_swap;

/* What to show: an image of the engine's, aspect-fitted and centred. */
typedef struct view_source {
    VkImage image;              /* VK_NULL_HANDLE: background only */
    VkImageLayout layout;
    VkFormat format;
    uint32_t width, height, layer;
    bool held;                  /* being redrawn (in bands): the tone pass shows the last picture it made */
} view_source;

typedef void (*view_draw_fn)(VkCommandBuffer cmd, void *user);

nacre_result view_swap_create(view_swap *s, nacre_context *ctx, bool prefer_immediate, nacre_error *err);
/* Recreates for the window's framebuffer size; *ok false while minimised (size 0). */
nacre_result view_swap_resize(view_swap *s, uint32_t width, uint32_t height, bool *ok, nacre_error *err);
/* Acquires, copies `src` in, lets `draw` record the UI inside the render pass, presents. With
 * `shot` non-NULL, also reads the finished image back as linear RGBA (alpha 1). Sets s->stale
 * when the swapchain must be recreated (the frame is then skipped or already presented). */
nacre_result view_swap_frame(view_swap *s, const view_source *src, view_draw_fn draw, void *user,
                             nacre_image *shot, nacre_error *err);
void view_swap_destroy(view_swap *s);
/* For the passes that feed the swapchain (tone_pass.c): a memory type with `want` among `bits`,
 * and one image barrier on one layer. */
bool view_swap_memory_type(const view_swap *s, uint32_t bits, VkMemoryPropertyFlags want, uint32_t *out);
void view_swap_barrier(VkCommandBuffer cmd, VkImage image, uint32_t layer, VkImageLayout from, VkImageLayout to,
                       VkPipelineStageFlags src_stage, VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                       VkAccessFlags dst_access);

#endif
