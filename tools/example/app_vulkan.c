/* The application's instance, device and queue (app_vulkan.h). */
#include "app_vulkan.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                 VkDebugUtilsMessageTypeFlagsEXT type,
                                                 const VkDebugUtilsMessengerCallbackDataEXT *data, void *user)
{
    app_vk *vk = user;
    bool error = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) &&
                 (type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    if (error) vk->validation_errors++;
    /* Performance hints (about nacre's shaders too) are not the example's subject. */
    if (type == VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) return VK_FALSE;
    fprintf(stderr, "%s: %s\n", error ? "validation error" : "vulkan", data && data->pMessage ? data->pMessage : "?");
    return VK_FALSE;
}

static bool has_layer(const char *name)
{
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, NULL);
    VkLayerProperties *p = calloc(n ? n : 1, sizeof *p);
    if (!p) return false;
    vkEnumerateInstanceLayerProperties(&n, p);
    bool found = false;
    for (uint32_t i = 0; i < n; ++i) found |= strcmp(p[i].layerName, name) == 0;
    free(p);
    return found;
}

static bool create_instance(const app_vk_desc *d, app_vk *vk, char *msg, size_t len)
{
    VkApplicationInfo app = {.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO, .pApplicationName = "nacre-embed",
                             .apiVersion = VK_API_VERSION_1_3};
    const char *exts[16];
    uint32_t n = 0;
    for (uint32_t i = 0; i < d->instance_extension_count && n < 15; ++i) exts[n++] = d->instance_extensions[i];
    const char *layer = "VK_LAYER_KHRONOS_validation";
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features = {.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT,
                                        .enabledValidationFeatureCount = 1, .pEnabledValidationFeatures = enables};
    VkDebugUtilsMessengerCreateInfoEXT mi = {
        .sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT,
        .messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
        .messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT,
        .pfnUserCallback = on_message, .pUserData = vk, .pNext = &features};
    VkInstanceCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, .pApplicationInfo = &app};
    if (d->validate) {
        if (!has_layer(layer)) {
            snprintf(msg, len, "--validate: %s is not installed (apt-get install vulkan-validationlayers)", layer);
            return false;
        }
        exts[n++] = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = &layer;
        ci.pNext = &mi; /* messages of vkCreateInstance itself */
    }
    ci.enabledExtensionCount = n;
    ci.ppEnabledExtensionNames = exts;
    VkResult r = vkCreateInstance(&ci, NULL, &vk->instance);
    if (r != VK_SUCCESS) {
        snprintf(msg, len, "vkCreateInstance failed (%d): is a Vulkan 1.3 driver installed?", (int)r);
        return false;
    }
    if (d->validate) {
        PFN_vkCreateDebugUtilsMessengerEXT create =
            (PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(vk->instance, "vkCreateDebugUtilsMessengerEXT");
        mi.pNext = NULL;
        if (!create || create(vk->instance, &mi, NULL, &vk->messenger) != VK_SUCCESS) {
            snprintf(msg, len, "creating the debug messenger failed");
            return false;
        }
    }
    if (d->create_surface && d->create_surface(d->user, vk->instance, &vk->surface) != VK_SUCCESS) {
        snprintf(msg, len, "creating the window surface failed");
        return false;
    }
    return true;
}

/* A graphics+compute family with timestamps (nacre times its passes), presenting to the surface if any. */
static bool find_family(VkPhysicalDevice pd, VkSurfaceKHR surface, uint32_t *out)
{
    uint32_t n = 0;
    VkQueueFamilyProperties q[32];
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, NULL);
    if (n > 32) n = 32;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, q);
    VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t i = 0; i < n; ++i) {
        VkBool32 present = VK_TRUE;
        if (surface) vkGetPhysicalDeviceSurfaceSupportKHR(pd, i, surface, &present);
        if ((q[i].queueFlags & need) == need && q[i].timestampValidBits && present) {
            *out = i;
            return true;
        }
    }
    return false;
}

static bool pick_device(app_vk *vk, char *msg, size_t len)
{
    uint32_t n = 0;
    VkPhysicalDevice devs[16];
    vkEnumeratePhysicalDevices(vk->instance, &n, NULL);
    if (n > 16) n = 16;
    vkEnumeratePhysicalDevices(vk->instance, &n, devs);
    for (uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devs[i], &p);
        VkPhysicalDeviceVulkan13Features f13 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        VkPhysicalDeviceFeatures2 f2 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &f13};
        vkGetPhysicalDeviceFeatures2(devs[i], &f2);
        if (p.apiVersion < VK_API_VERSION_1_3 || !f13.dynamicRendering || !f13.synchronization2) continue;
        if (!find_family(devs[i], vk->surface, &vk->queue_family)) continue;
        vk->physical = devs[i];
        snprintf(vk->device_name, sizeof vk->device_name, "%s", p.deviceName);
        return true;
    }
    snprintf(msg, len, "no Vulkan 1.3 device with dynamic rendering, synchronization2 and a graphics+compute queue%s",
             vk->surface ? " that presents to the window" : "");
    return false;
}

static bool create_device(const app_vk_desc *d, app_vk *vk, char *msg, size_t len)
{
    float prio = 1.0f;
    VkDeviceQueueCreateInfo q = {.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO,
                                 .queueFamilyIndex = vk->queue_family, .queueCount = 1, .pQueuePriorities = &prio};
    /* What nacre needs enabled (docs/embedding.md); the application's own drawing uses them too. */
    VkPhysicalDeviceVulkan13Features f13 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES,
                                            .dynamicRendering = VK_TRUE, .synchronization2 = VK_TRUE};
    VkPhysicalDeviceFeatures2 f2 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &f13};
    const char *ext = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    VkDeviceCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, .pNext = &f2, .queueCreateInfoCount = 1,
                             .pQueueCreateInfos = &q, .enabledExtensionCount = d->swapchain ? 1 : 0,
                             .ppEnabledExtensionNames = &ext};
    if (vkCreateDevice(vk->physical, &ci, NULL, &vk->device) != VK_SUCCESS) {
        snprintf(msg, len, "vkCreateDevice failed on \"%s\"", vk->device_name);
        return false;
    }
    vkGetDeviceQueue(vk->device, vk->queue_family, 0, &vk->queue);
    return true;
}

bool app_vk_create(const app_vk_desc *desc, app_vk *vk, char *msg, size_t len)
{
    memset(vk, 0, sizeof *vk);
    return create_instance(desc, vk, msg, len) && pick_device(vk, msg, len) && create_device(desc, vk, msg, len);
}

uint32_t app_vk_destroy(app_vk *vk)
{
    if (vk->device) vkDestroyDevice(vk->device, NULL);
    if (vk->surface) vkDestroySurfaceKHR(vk->instance, vk->surface, NULL);
    if (vk->messenger) {
        PFN_vkDestroyDebugUtilsMessengerEXT destroy =
            (PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(vk->instance, "vkDestroyDebugUtilsMessengerEXT");
        if (destroy) destroy(vk->instance, vk->messenger, NULL);
    }
    uint32_t errors = vk->validation_errors;
    if (vk->instance) vkDestroyInstance(vk->instance, NULL);
    memset(vk, 0, sizeof *vk);
    return errors;
}

uint32_t app_vk_memory_type(const app_vk *vk, uint32_t type_bits, VkMemoryPropertyFlags props)
{
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(vk->physical, &mp);
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((type_bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & props) == props) return i;
    return UINT32_MAX;
}
