/* The example application's frames in flight: per slot a command buffer, a fence, an "image
 * acquired" semaphore and the colour and depth images the slot's frame draws into (so frames in
 * flight never share a target). And the commands the application records around its own pass
 * and nacre's: layout transitions, the hand-off barrier, the blit to the swapchain, the read-back. */
#ifndef APP_FRAME_H
#define APP_FRAME_H

#include <stdbool.h>
#include <stddef.h>

#include "app_image.h"

#define APP_MAX_FRAMES_IN_FLIGHT 4

typedef struct app_slot {
    VkCommandBuffer cmd;
    VkFence fence;        /* signalled when the slot's last frame finished on the GPU */
    VkSemaphore acquired; /* window only: the swapchain image may be written */
    app_image color, depth;
} app_slot;

typedef struct app_frames {
    VkCommandPool pool;
    uint32_t count;
    app_slot slots[APP_MAX_FRAMES_IN_FLIGHT];
} app_frames;

bool app_frames_create(const app_vk *vk, uint32_t count, uint32_t width, uint32_t height, VkFormat color_format,
                       VkFormat depth_format, app_frames *out, char *msg, size_t len);
void app_frames_destroy(VkDevice device, app_frames *f);

/* Colour and depth of the slot into attachment layouts (their old contents discarded) and a
 * dynamic rendering pass on them, cleared; app_frame_end_pass ends it. */
void app_frame_begin_pass(VkCommandBuffer cmd, const app_slot *s, const float clear_rgba[4]);
void app_frame_end_pass(VkCommandBuffer cmd);
/* nacre_vk_target's contract: the application's attachment writes made available to the
 * colour-attachment and fragment-test stages of nacre's pass (layouts unchanged). */
void app_frame_hand_to_nacre(VkCommandBuffer cmd, const app_slot *s);
/* After nacre: the slot's colour scaled into a swapchain image left in PRESENT_SRC. */
void app_frame_blit(VkCommandBuffer cmd, const app_slot *s, VkImage swapchain_image, VkExtent2D extent);
/* After nacre: the slot's colour (tightly packed texels) into a host-visible buffer, made
 * visible to the host once the frame's fence is signalled. */
void app_frame_copy_out(VkCommandBuffer cmd, const app_slot *s, VkBuffer buffer);

#endif
