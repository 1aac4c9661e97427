/* The example application's window (GLFW) and swapchain: its frames are blitted into the
 * swapchain image and presented. Not used in --headless runs. */
#ifndef APP_WINDOW_H
#define APP_WINDOW_H

#include <stdbool.h>
#include <stddef.h>

#include "app_vulkan.h"

#define APP_MAX_SWAPCHAIN_IMAGES 8

typedef struct GLFWwindow GLFWwindow;

typedef struct app_window {
    GLFWwindow *window;
    VkSwapchainKHR swapchain;
    VkFormat format;
    VkExtent2D extent;
    uint32_t image_count;
    VkImage images[APP_MAX_SWAPCHAIN_IMAGES];
    /* Signalled by the frame's submit, waited by its present: one per swapchain image, since a
     * present holds its semaphore until that image is acquired again. */
    VkSemaphore rendered[APP_MAX_SWAPCHAIN_IMAGES];
} app_window;

bool app_window_open(app_window *w, int width, int height, char *msg, size_t len);
/* The instance extensions GLFW needs for surfaces. */
const char *const *app_window_instance_extensions(uint32_t *count);
/* For app_vk_desc.create_surface, with the app_window as `user`. */
VkResult app_window_create_surface(void *user, VkInstance instance, VkSurfaceKHR *out);
/* (Re)creates the swapchain at the window's framebuffer size; the queue must be idle. */
bool app_window_swapchain(app_window *w, const app_vk *vk, char *msg, size_t len);
bool app_window_should_close(app_window *w);
void app_window_drop_swapchain(app_window *w, VkDevice device);
/* After the surface is gone (app_vk_destroy): the window outlives its surface. */
void app_window_close(app_window *w);

#endif
