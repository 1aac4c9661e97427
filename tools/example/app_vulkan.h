/* The example application's own Vulkan objects: an instance (with the Khronos validation layer
 * and synchronization validation when asked, and a messenger that counts validation errors), a
 * Vulkan 1.3 device with dynamicRendering and synchronization2, one graphics+compute queue.
 * This is what an application that embeds nacre already has; nacre runs on it. */
#ifndef APP_VULKAN_H
#define APP_VULKAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <vulkan/vulkan.h>

typedef struct app_vk_desc {
    bool validate;
    const char *const *instance_extensions; /* e.g. GLFW's surface extensions */
    uint32_t instance_extension_count;
    bool swapchain;                          /* enable VK_KHR_swapchain on the device */
    /* Called once the instance exists, so the device chosen can present to the surface. */
    VkResult (*create_surface)(void *user, VkInstance instance, VkSurfaceKHR *out);
    void *user;
} app_vk_desc;

typedef struct app_vk {
    VkInstance instance;
    VkDebugUtilsMessengerEXT messenger;
    VkSurfaceKHR surface;
    VkPhysicalDevice physical;
    VkDevice device;
    VkQueue queue;
    uint32_t queue_family;
    char device_name[256];
    /* Messages of validation type and error severity seen by the messenger (best-practice
     * warnings and the loader's GENERAL messages are not errors). */
    uint32_t validation_errors;
} app_vk;

/* On failure writes why into msg and returns false; app_vk_destroy cleans up either way. */
bool app_vk_create(const app_vk_desc *desc, app_vk *vk, char *msg, size_t len);
/* Returns the validation errors counted over the objects' life, those reported while destroying
 * the device (objects left on it) included. */
uint32_t app_vk_destroy(app_vk *vk);
/* A memory type index with the bits of `type_bits` and the properties `props`; UINT32_MAX when none. */
uint32_t app_vk_memory_type(const app_vk *vk, uint32_t type_bits, VkMemoryPropertyFlags props);

#endif
