/* `nacre view`: the display transform on the way to the window (tone_pass.c). The engine's image
 * is linear, scene-referred light; before the swapchain's blit encodes it as sRGB, a compute pass
 * (shaders/tonemap.comp.glsl) applies the exposure and tone map of the CLI's PNGs, from the one
 * implementation both compile (nacre/tonemap.h). */
#ifndef NACRE_VIEW_TONE_PASS_H
#define NACRE_VIEW_TONE_PASS_H

#include "swapchain.h"

typedef struct view_tone {
    VkDevice device;
    const view_swap *swap;         /* memory types, barriers */
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout layout;
    VkPipeline pipeline;
    VkDescriptorPool pool;
    VkDescriptorSet set;
    VkImage image;                 /* rgba16f, the size of the last source; GENERAL once used */
    VkDeviceMemory memory;
    VkImageView view;
    uint32_t width, height;
    nacre_tonemap op;              /* what the next frames show (the panel's "Look") */
    float exposure;                /* EV */
} view_tone;

nacre_result view_tone_create(view_tone *t, const view_swap *swap, nacre_error *err);
/* Records into `cmd`: `in` copied into the pass's own image, mapped there; `*out` is that image
 * (in GENERAL layout), to be shown instead. The command buffer's previous use must be finished
 * (view_swap_frame waits for it), since the image may be made anew for a new size. */
nacre_result view_tone_record(view_tone *t, VkCommandBuffer cmd, const view_source *in, view_source *out,
                              nacre_error *err);
void view_tone_destroy(view_tone *t);

#endif
