/* Context: Vulkan instance, device choice, queue, validation messages; or the application's
 * instance, device and queue when embedded. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static void ctx_log(nacre_context *ctx, nacre_log_level level, const char *msg)
{
    if (ctx->log) ctx->log(ctx->log_user, level, msg);
}

static VKAPI_ATTR VkBool32 VKAPI_CALL on_debug(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                               VkDebugUtilsMessageTypeFlagsEXT type,
                                               const VkDebugUtilsMessengerCallbackDataEXT *data,
                                               void *user)
{
    nacre_context *ctx = user;
    /* Errors of validation type count; best-practice warnings and loader (GENERAL) chatter
     * are passed on as warnings or info only. */
    bool is_error = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) &&
                    (type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    if (is_error) atomic_fetch_add(&ctx->validation_errors, 1);
    nacre_log_level level = is_error ? NACRE_LOG_VALIDATION_ERROR
                            : (severity & (VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT))
                                ? NACRE_LOG_WARNING
                                : NACRE_LOG_INFO;
    ctx_log(ctx, level, data && data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
}

static bool layer_available(const char *name)
{
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, NULL);
    VkLayerProperties *props = calloc(n ? n : 1, sizeof *props);
    if (!props) return false;
    vkEnumerateInstanceLayerProperties(&n, props);
    bool found = false;
    for (uint32_t i = 0; i < n; ++i)
        if (strcmp(props[i].layerName, name) == 0) found = true;
    free(props);
    return found;
}

static bool contains_ci(const char *hay, const char *needle)
{
    size_t n = strlen(needle);
    for (const char *h = hay; *h; ++h) {
        size_t i = 0;
        while (i < n && h[i] && tolower((unsigned char)h[i]) == tolower((unsigned char)needle[i])) ++i;
        if (i == n) return true;
    }
    return n == 0;
}

static int type_rank(VkPhysicalDeviceType t)
{
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
    }
}

static const char *type_word(VkPhysicalDeviceType t)
{
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
    }
}

static bool queue_family_of(VkPhysicalDevice pd, VkSurfaceKHR surface, uint32_t *out)
{
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, NULL);
    VkQueueFamilyProperties q[32];
    if (n > 32) n = 32;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, q);
    for (uint32_t i = 0; i < n; ++i) {
        VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        VkBool32 present = VK_TRUE;
        if (surface) vkGetPhysicalDeviceSurfaceSupportKHR(pd, i, surface, &present);
        if ((q[i].queueFlags & need) == need && q[i].timestampValidBits > 0 && present) {
            *out = i;
            return true;
        }
    }
    return false;
}

static nacre_result pick_device(nacre_context *ctx, const char *want, nacre_error *err)
{
    uint32_t n = 0;
    VK_TRY(err, vkEnumeratePhysicalDevices(ctx->instance, &n, NULL));
    if (n == 0) return NACRE_ERR(err, NACRE_ERROR_NO_DEVICE, "no Vulkan device found (is mesa-vulkan-drivers installed?)");
    VkPhysicalDevice devs[16];
    if (n > 16) n = 16;
    VK_TRY(err, vkEnumeratePhysicalDevices(ctx->instance, &n, devs));
    int best = -1, best_rank = 99;
    char names[1024] = "";
    for (uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devs[i], &p);
        size_t used = strlen(names);
        snprintf(names + used, sizeof names - used, "%s\"%s\"", i ? ", " : "", p.deviceName);
        uint32_t qf;
        if (p.apiVersion < VK_API_VERSION_1_3 || !queue_family_of(devs[i], ctx->surface, &qf)) continue;
        if (want && *want && !contains_ci(p.deviceName, want)) continue;
        int rank = type_rank(p.deviceType);
        if (rank < best_rank) best = (int)i, best_rank = rank;
    }
    if (best < 0) {
        if (want && *want)
            return NACRE_ERR(err, NACRE_ERROR_NO_DEVICE, "no Vulkan 1.3 device matches \"%s\"; devices: %s", want, names);
        return NACRE_ERR(err, NACRE_ERROR_NO_DEVICE, "no Vulkan 1.3 device with graphics, compute and timestamps; devices: %s", names);
    }
    ctx->physical = devs[best];
    vkGetPhysicalDeviceProperties(ctx->physical, &ctx->props);
    vkGetPhysicalDeviceMemoryProperties(ctx->physical, &ctx->mem_props);
    queue_family_of(ctx->physical, ctx->surface, &ctx->queue_family);
    return NACRE_OK;
}

static nacre_result create_instance(nacre_context *ctx, nacre_error *err)
{
    VkApplicationInfo app = {.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO, .pApplicationName = "nacre",
                             .pEngineName = "nacre", .apiVersion = VK_API_VERSION_1_3};
    const char *layers[1] = {"VK_LAYER_KHRONOS_validation"};
    const char *exts[16] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
    uint32_t ext_count = ctx->validate ? 1 : 0;
    for (uint32_t i = 0; i < ctx->interop.instance_extension_count && ext_count < 16; ++i)
        exts[ext_count++] = ctx->interop.instance_extensions[i];
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features = {.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT,
                                        .enabledValidationFeatureCount = 1,
                                        .pEnabledValidationFeatures = enables};
    VkDebugUtilsMessengerCreateInfoEXT dbg = {
        .sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT,
        .messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
        .messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT,
        .pfnUserCallback = on_debug,
        .pUserData = ctx,
        .pNext = &features};
    VkInstanceCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, .pApplicationInfo = &app};
    if (ctx->validate) {
        if (!layer_available(layers[0]))
            return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                             "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                             "(apt-get install vulkan-validationlayers)");
        ci.enabledLayerCount = 1;
        ci.ppEnabledLayerNames = layers;
        ci.pNext = &dbg;
    }
    ci.enabledExtensionCount = ext_count;
    ci.ppEnabledExtensionNames = exts;
    VkResult r = vkCreateInstance(&ci, NULL, &ctx->instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
        return NACRE_ERR(err, NACRE_ERROR_NO_DEVICE, "no Vulkan driver could be loaded (%s); install mesa-vulkan-drivers for lavapipe", nacre_vk_result_name(r));
    VK_TRY(err, r);
    if (ctx->validate) {
        PFN_vkCreateDebugUtilsMessengerEXT create =
            (PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(ctx->instance, "vkCreateDebugUtilsMessengerEXT");
        dbg.pNext = NULL;
        if (create) VK_TRY(err, create(ctx->instance, &dbg, NULL, &ctx->messenger));
    }
    if (ctx->interop.create_surface) {
        VkResult sr = ctx->interop.create_surface(ctx->interop.user, ctx->instance, &ctx->surface);
        if (sr != VK_SUCCESS)
            return NACRE_ERR(err, NACRE_ERROR_VULKAN, "creating the window surface failed: %s", nacre_vk_result_name(sr));
    }
    return NACRE_OK;
}

/* What every context makes on its device, owned or the application's: the command pool. */
static nacre_result device_objects(nacre_context *ctx, nacre_error *err)
{
    VkCommandPoolCreateInfo pci = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                   .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                   .queueFamilyIndex = ctx->queue_family};
    VK_TRY(err, vkCreateCommandPool(ctx->device, &pci, NULL, &ctx->cmd_pool));
    ctx->timestamp_period_ns = ctx->props.limits.timestampPeriod;
    return NACRE_OK;
}

static nacre_result create_device(nacre_context *ctx, nacre_error *err)
{
    float prio = 1.0f;
    VkDeviceQueueCreateInfo q = {.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO,
                                 .queueFamilyIndex = ctx->queue_family, .queueCount = 1,
                                 .pQueuePriorities = &prio};
    VkPhysicalDeviceVulkan13Features f13 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 f2 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &f13};
    vkGetPhysicalDeviceFeatures2(ctx->physical, &f2);
    if (!f13.dynamicRendering || !f13.synchronization2)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED, "device \"%s\" lacks dynamic rendering or synchronization2", ctx->props.deviceName);
    VkPhysicalDeviceVulkan13Features want13 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES,
                                               .dynamicRendering = VK_TRUE, .synchronization2 = VK_TRUE};
    VkPhysicalDeviceFeatures2 want = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &want13};
    /* The interop's extensions, and conservative rasterization for the light maps (conservative.h). */
    const char *exts[32];
    uint32_t ext_count = 0;
    bool listed = false;
    for (uint32_t i = 0; i < ctx->interop.device_extension_count && ext_count < 31; ++i) {
        exts[ext_count++] = ctx->interop.device_extensions[i];
        listed |= strcmp(exts[i], VK_EXT_CONSERVATIVE_RASTERIZATION_EXTENSION_NAME) == 0;
    }
    if (ctx->conservative.enabled && !listed) exts[ext_count++] = VK_EXT_CONSERVATIVE_RASTERIZATION_EXTENSION_NAME;
    VkDeviceCreateInfo ci = {.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, .pNext = &want,
                             .queueCreateInfoCount = 1, .pQueueCreateInfos = &q,
                             .enabledExtensionCount = ext_count, .ppEnabledExtensionNames = exts};
    VK_TRY(err, vkCreateDevice(ctx->physical, &ci, NULL, &ctx->device));
    vkGetDeviceQueue(ctx->device, ctx->queue_family, 0, &ctx->queue);
    return device_objects(ctx, err);
}

/* Embedding: takes the application's handles after checking what can be checked. The features
 * enabled on a device cannot be queried, so dynamicRendering and synchronization2 are checked
 * as supported only; nacre.h and docs/embedding.md say they must be enabled. */
static nacre_result adopt_external(nacre_context *ctx, const nacre_vulkan_external *ext, nacre_error *err)
{
    if (!ext->instance || !ext->physical_device || !ext->device || !ext->queue)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "external Vulkan objects: instance, physical device, device and queue are all needed");
    ctx->external = true; /* first: a failure below must not destroy the application's instance */
    ctx->instance = ext->instance;
    uint32_t n = 0;
    VkPhysicalDevice devs[16];
    VK_TRY(err, vkEnumeratePhysicalDevices(ctx->instance, &n, NULL));
    if (n > 16) n = 16;
    VkResult er = vkEnumeratePhysicalDevices(ctx->instance, &n, devs);
    if (er != VK_SUCCESS && er != VK_INCOMPLETE) VK_TRY(err, er);
    bool listed = false;
    for (uint32_t i = 0; i < n; ++i) listed |= devs[i] == ext->physical_device;
    if (!listed)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "external Vulkan objects: the physical device is not one of the instance's");
    ctx->physical = ext->physical_device;
    vkGetPhysicalDeviceProperties(ctx->physical, &ctx->props);
    vkGetPhysicalDeviceMemoryProperties(ctx->physical, &ctx->mem_props);
    uint32_t v = ctx->props.apiVersion;
    if (v < VK_API_VERSION_1_3)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED, "device \"%s\" is Vulkan %u.%u; nacre needs 1.3",
                         ctx->props.deviceName, VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v));
    VkPhysicalDeviceVulkan13Features f13 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 f2 = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, .pNext = &f13};
    vkGetPhysicalDeviceFeatures2(ctx->physical, &f2);
    if (!f13.dynamicRendering || !f13.synchronization2)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED, "device \"%s\" lacks dynamic rendering or synchronization2", ctx->props.deviceName);
    uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &qn, NULL);
    VkQueueFamilyProperties q[32];
    if (qn > 32) qn = 32;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &qn, q);
    VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if (ext->queue_family >= qn)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "external Vulkan objects: queue family %u of %u",
                         ext->queue_family, qn);
    /* Timestamps: the stats' GPU times are written on every frame. */
    if ((q[ext->queue_family].queueFlags & need) != need || q[ext->queue_family].timestampValidBits == 0)
        return NACRE_ERR(err, NACRE_ERROR_UNSUPPORTED,
                         "external Vulkan objects: queue family %u of \"%s\" lacks graphics, compute or timestamps",
                         ext->queue_family, ctx->props.deviceName);
    ctx->queue_family = ext->queue_family;
    ctx->device = ext->device;
    ctx->queue = ext->queue;
    return device_objects(ctx, err);
}

nacre_result nacre_context_create(const nacre_context_desc *desc, nacre_context **out, nacre_error *err)
{
    nacre_context_desc d = desc ? *desc : (nacre_context_desc){0};
    *out = NULL;
    nacre_context *ctx = calloc(1, sizeof *ctx);
    if (!ctx) return NACRE_ERR(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    ctx->log = d.log;
    ctx->log_user = d.log_user;
    nacre_queue_locks_init(ctx);
    nacre_result r;
    if (d.external) {
        /* The application's instance has the layers and its own messenger: nacre has none. */
        if (d.vulkan) {
            r = NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                          "external Vulkan objects and a surface interop exclude each other: the application owns its surface");
            goto fail;
        }
        if ((r = adopt_external(ctx, d.external, err)) != NACRE_OK) goto fail;
        nacre_conservative_init(&ctx->conservative, ctx->physical, true, d.no_conservative_raster);
    } else {
        const char *env_validate = getenv("NACRE_VALIDATE");
        ctx->validate = d.validate || (env_validate && strcmp(env_validate, "0") != 0 && *env_validate);
        if (d.vulkan) ctx->interop = *d.vulkan;
        const char *want = d.device ? d.device : getenv("NACRE_DEVICE");
        if ((r = create_instance(ctx, err)) != NACRE_OK) goto fail;
        if ((r = pick_device(ctx, want, err)) != NACRE_OK) goto fail;
        nacre_conservative_init(&ctx->conservative, ctx->physical, false, d.no_conservative_raster);
        if ((r = create_device(ctx, err)) != NACRE_OK) goto fail;
    }
    if ((r = nacre_pipeline_init(ctx, d.pipeline_cache_dir, err)) != NACRE_OK) goto fail;
    *out = ctx;
    return NACRE_OK;
fail:
    nacre_context_destroy(ctx);
    return r;
}

void nacre_context_destroy(nacre_context *ctx)
{
    if (!ctx) return;
    if (ctx->external) {
        /* nacre's work all went to this queue; waiting on it alone leaves the application's
         * other queues (and their external synchronization) alone. */
        if (ctx->device) {
            nacre_queue_wait_idle(ctx);
            nacre_pipeline_finish(ctx);
            if (ctx->cmd_pool) vkDestroyCommandPool(ctx->device, ctx->cmd_pool, NULL);
        }
        nacre_queue_finish(ctx);
        free(ctx);
        return;
    }
    if (ctx->device) {
        vkDeviceWaitIdle(ctx->device);
        nacre_pipeline_finish(ctx);
        if (ctx->cmd_pool) vkDestroyCommandPool(ctx->device, ctx->cmd_pool, NULL);
        nacre_queue_finish(ctx);
        vkDestroyDevice(ctx->device, NULL);
    }
    if (ctx->surface) vkDestroySurfaceKHR(ctx->instance, ctx->surface, NULL);
    if (ctx->messenger) {
        PFN_vkDestroyDebugUtilsMessengerEXT destroy =
            (PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(ctx->instance, "vkDestroyDebugUtilsMessengerEXT");
        if (destroy) destroy(ctx->instance, ctx->messenger, NULL);
    }
    if (!ctx->device) nacre_queue_finish(ctx);
    if (ctx->instance) vkDestroyInstance(ctx->instance, NULL);
    free(ctx);
}

const char *nacre_context_device_name(const nacre_context *ctx) { return ctx->props.deviceName; }
const char *nacre_context_device_type(const nacre_context *ctx) { return type_word(ctx->props.deviceType); }
bool nacre_context_validation_enabled(const nacre_context *ctx) { return ctx->validate; }
uint32_t nacre_context_validation_errors(const nacre_context *ctx) { return atomic_load(&((nacre_context *)ctx)->validation_errors); }
const char *nacre_context_lightmap_coverage(const nacre_context *ctx) { return nacre_conservative_name(&ctx->conservative); }
const char *nacre_context_lightmap_coverage_reason(const nacre_context *ctx)
{
    return nacre_conservative_reason(ctx->conservative.why);
}

int nacre_context_list_devices(nacre_context *ctx, char *buf, size_t len)
{
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(ctx->instance, &n, NULL);
    VkPhysicalDevice devs[16];
    if (n > 16) n = 16;
    vkEnumeratePhysicalDevices(ctx->instance, &n, devs);
    int total = 0;
    for (uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devs[i], &p);
        int w = snprintf(buf ? buf + total : NULL, buf && (size_t)total < len ? len - (size_t)total : 0,
                         "%s (%s), Vulkan %u.%u.%u%s\n", p.deviceName, type_word(p.deviceType),
                         VK_API_VERSION_MAJOR(p.apiVersion), VK_API_VERSION_MINOR(p.apiVersion),
                         VK_API_VERSION_PATCH(p.apiVersion), devs[i] == ctx->physical ? "  [selected]" : "");
        if (w > 0) total += w;
    }
    return total;
}

VkInstance nacre_vk_instance(const nacre_context *ctx) { return ctx->instance; }
VkPhysicalDevice nacre_vk_physical_device(const nacre_context *ctx) { return ctx->physical; }
VkDevice nacre_vk_device(const nacre_context *ctx) { return ctx->device; }
VkQueue nacre_vk_queue(const nacre_context *ctx) { return ctx->queue; }
uint32_t nacre_vk_queue_family(const nacre_context *ctx) { return ctx->queue_family; }
VkSurfaceKHR nacre_vk_surface(const nacre_context *ctx) { return ctx->surface; }
