/* `nacre view`: the ImGui wrapper brought up on the swapchain's render pass (ui_setup.c). */
#ifndef NACRE_VIEW_UI_SETUP_H
#define NACRE_VIEW_UI_SETUP_H

#include <stdbool.h>

#include "nacre/nacre.h"
#include "nacre/vulkan.h"
#include "swapchain.h"
#include "window.h"

typedef struct view_ui {
    VkDescriptorPool pool; /* the font's descriptor */
    bool started;          /* the wrapper is up (vg_init succeeded) */
} view_ui;

/* Creates the descriptor pool, starts the wrapper's GLFW and Vulkan backends and uploads the font
 * through the swapchain's command buffer. On failure, view_ui_stop still undoes what was done. */
nacre_result view_ui_start(view_ui *ui, nacre_context *ctx, GLFWwindow *window, view_swap *swap, nacre_error *err);
/* After the device is idle. */
void view_ui_stop(view_ui *ui, nacre_context *ctx);

#endif
