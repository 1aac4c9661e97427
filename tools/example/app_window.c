/* GLFW window and swapchain of the example (app_window.h). */
#include "app_window.h"

#include <stdio.h>
#include <string.h>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

bool app_window_open(app_window *w, int width, int height, char *msg, size_t len)
{
    memset(w, 0, sizeof *w);
    if (!glfwInit() || !glfwVulkanSupported()) {
        snprintf(msg, len, "no window system (GLFW could not start, or has no Vulkan): try --headless");
        return false;
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    w->window = glfwCreateWindow(width, height, "nacre embedded in an application", NULL, NULL);
    if (!w->window) {
        snprintf(msg, len, "creating the window failed");
        return false;
    }
    return true;
}

const char *const *app_window_instance_extensions(uint32_t *count) { return glfwGetRequiredInstanceExtensions(count); }

VkResult app_window_create_surface(void *user, VkInstance instance, VkSurfaceKHR *out)
{
    app_window *w = user;
    return glfwCreateWindowSurface(instance, w->window, NULL, out);
}

void app_window_drop_swapchain(app_window *w, VkDevice device)
{
    for (uint32_t i = 0; i < w->image_count; ++i)
        if (w->rendered[i]) vkDestroySemaphore(device, w->rendered[i], NULL), w->rendered[i] = VK_NULL_HANDLE;
    if (w->swapchain) vkDestroySwapchainKHR(device, w->swapchain, NULL);
    w->swapchain = VK_NULL_HANDLE;
    w->image_count = 0;
}

bool app_window_swapchain(app_window *w, const app_vk *vk, char *msg, size_t len)
{
    app_window_drop_swapchain(w, vk->device);
    VkSurfaceCapabilitiesKHR caps;
    vkGetPhysicalDeviceSurfaceCapabilitiesKHR(vk->physical, vk->surface, &caps);
    uint32_t n = 0;
    VkSurfaceFormatKHR formats[64];
    vkGetPhysicalDeviceSurfaceFormatsKHR(vk->physical, vk->surface, &n, NULL);
    if (n > 64) n = 64;
    vkGetPhysicalDeviceSurfaceFormatsKHR(vk->physical, vk->surface, &n, formats);
    if (n == 0) {
        snprintf(msg, len, "the window surface has no formats");
        return false;
    }
    VkSurfaceFormatKHR f = formats[0];
    for (uint32_t i = 0; i < n; ++i)
        if (formats[i].format == VK_FORMAT_B8G8R8A8_SRGB || formats[i].format == VK_FORMAT_R8G8B8A8_SRGB) f = formats[i];
    int fw, fh;
    glfwGetFramebufferSize(w->window, &fw, &fh);
    VkExtent2D e = caps.currentExtent;
    if (e.width == UINT32_MAX) e = (VkExtent2D){(uint32_t)fw, (uint32_t)fh};
    if (e.width == 0 || e.height == 0) return true; /* minimized: no swapchain until it has a size */
    uint32_t count = caps.minImageCount + 1;
    if (caps.maxImageCount && count > caps.maxImageCount) count = caps.maxImageCount;
    VkSwapchainCreateInfoKHR ci = {.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR, .surface = vk->surface,
                                   .minImageCount = count, .imageFormat = f.format, .imageColorSpace = f.colorSpace,
                                   .imageExtent = e, .imageArrayLayers = 1,
                                   .imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                   .imageSharingMode = VK_SHARING_MODE_EXCLUSIVE, .preTransform = caps.currentTransform,
                                   .compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR,
                                   .presentMode = VK_PRESENT_MODE_FIFO_KHR, .clipped = VK_TRUE};
    if (vkCreateSwapchainKHR(vk->device, &ci, NULL, &w->swapchain) != VK_SUCCESS) {
        snprintf(msg, len, "vkCreateSwapchainKHR failed");
        return false;
    }
    w->format = f.format;
    w->extent = e;
    vkGetSwapchainImagesKHR(vk->device, w->swapchain, &w->image_count, NULL);
    if (w->image_count > APP_MAX_SWAPCHAIN_IMAGES) w->image_count = APP_MAX_SWAPCHAIN_IMAGES;
    vkGetSwapchainImagesKHR(vk->device, w->swapchain, &w->image_count, w->images);
    VkSemaphoreCreateInfo si = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    for (uint32_t i = 0; i < w->image_count; ++i)
        if (vkCreateSemaphore(vk->device, &si, NULL, &w->rendered[i]) != VK_SUCCESS) {
            snprintf(msg, len, "vkCreateSemaphore failed");
            return false;
        }
    return true;
}

bool app_window_should_close(app_window *w)
{
    glfwPollEvents();
    return glfwWindowShouldClose(w->window);
}

void app_window_close(app_window *w)
{
    if (w->window) glfwDestroyWindow(w->window);
    glfwTerminate();
    memset(w, 0, sizeof *w);
}
