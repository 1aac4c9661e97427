/* Internal: the Vulkan side of nacre, shared between context, memory, pipeline, texture,
 * passes and renderer. Not installed. */
#ifndef NACRE_INTERNAL_H
#define NACRE_INTERNAL_H

#include <pthread.h>
#include <stdatomic.h>
#include <vulkan/vulkan.h>

#include "conservative.h"
#include "error.h"
#include "nacre/nacre.h"
#include "nacre/vulkan.h"
#include "shared.h"

#define NACRE_ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* Returns a nacre_result from a failed VkResult, naming the call. */
#define VK_TRY(err, call)                                                                   \
    do {                                                                                    \
        VkResult vr_ = (call);                                                              \
        if (vr_ != VK_SUCCESS)                                                              \
            return NACRE_ERR(err, vr_ == VK_ERROR_OUT_OF_DEVICE_MEMORY ||                   \
                                      vr_ == VK_ERROR_OUT_OF_HOST_MEMORY                    \
                                  ? NACRE_ERROR_OUT_OF_MEMORY                               \
                                  : NACRE_ERROR_VULKAN,                                     \
                             "%s failed: %s", #call, nacre_vk_result_name(vr_));            \
    } while (0)

const char *nacre_vk_result_name(VkResult r);

/* ---- pipeline cache (context-owned, keyed by shader pair + specialization + formats) ---- */
/* The SPIR-V modules programs are built from (shaders/programs.def), created per context. */
typedef enum nacre_module {
#define NACRE_MODULE(var, source, define, use) NACRE_MODULE_##use(var)
#define NACRE_MODULE_program(var) NACRE_MOD_##var,
#define NACRE_MODULE_peak(var) /* peak.c creates its own */
#define NACRE_MODULE_skin(var) /* skin.c creates its own */
#include "programs.def"
#undef NACRE_MODULE_program
#undef NACRE_MODULE_peak
#undef NACRE_MODULE_skin
    NACRE_MOD_COUNT,
    NACRE_MOD_none = -1 /* the second module of a compute program */
} nacre_module;

/* Programs (shaders/programs.def): a module pair or one compute module. */
typedef enum nacre_program {
#define NACRE_PROGRAM(id, name, first, second, depth, f32) NACRE_PROG_##id,
#include "programs.def"
    NACRE_PROG_COUNT
} nacre_program;

#define NACRE_SPEC_COUNT NACRE_SC_COUNT /* shared.h: the last id + 1 */
/* The G-buffer with a light-map UV of its own and vertex colours (gbuffer.frag) has the most. */
#define NACRE_MAX_COLOR_ATTACHMENTS 6
typedef struct nacre_variant_key {
    nacre_program program;
    uint32_t spec[NACRE_SPEC_COUNT];
    uint32_t color_formats[NACRE_MAX_COLOR_ATTACHMENTS]; /* VkFormat of each colour attachment (graphics only) */
    uint32_t color_count;
    uint32_t depth_format; /* VkFormat of the depth attachment (camera passes), else 0 */
} nacre_variant_key;

typedef struct nacre_pipeline_entry {
    nacre_variant_key key;
    VkPipeline pipeline;
} nacre_pipeline_entry;

struct nacre_context {
    VkInstance instance;
    VkDebugUtilsMessengerEXT messenger;
    VkSurfaceKHR surface;   /* only with interop */
    nacre_vulkan_interop interop;
    /* Embedding (nacre_context_desc.external): instance, device and queue are the application's,
     * never destroyed here; there is no messenger of nacre's own. */
    bool external;
    VkPhysicalDevice physical;
    VkPhysicalDeviceProperties props;
    VkPhysicalDeviceMemoryProperties mem_props;
    VkDevice device;
    VkQueue queue;
    uint32_t queue_family;
    VkCommandPool cmd_pool; /* one-shot commands only (queue.c), under oneshot_lock */
    /* Threads (queue.c): the queue is shared with an embedder's presents and other threads'
     * renderers; the one-shot pool and fence from nacre_cmd_begin to nacre_cmd_submit_wait; the
     * pipeline list. Taken in that order where nested: oneshot_lock, then queue_lock. */
    pthread_mutex_t queue_lock, oneshot_lock, pipeline_lock;
    VkFence oneshot_fence;
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout pipeline_layout;
    VkPipelineCache vk_cache;
    char cache_path[4096];  /* pipeline_cache.c: the file (nacre_context_desc.pipeline_cache_dir), or "" */
    size_t cache_loaded;    /* bytes of it the driver was given */
    bool cache_built;       /* a pipeline was compiled since: the file is rewritten at destroy */
    VkShaderModule modules[NACRE_MOD_COUNT];
    nacre_pipeline_entry *pipelines;
    uint32_t pipeline_count, pipeline_cap;
    nacre_conservative conservative; /* the light maps' coverage (conservative.h) */
    bool validate;
    atomic_uint validation_errors; /* the messenger may be called from any thread */
    nacre_log_fn log;
    void *log_user;
    double timestamp_period_ns;
    uint32_t timestamp_valid_bits;
};

/* A graphics pipeline as every nacre raster pass builds one: triangle lists filled, dynamic
 * viewport and scissor, one sample, no blending, dynamic rendering into the given formats; the
 * depth test and write (LESS) when depth_format is not VK_FORMAT_UNDEFINED. */
typedef struct nacre_graphics_desc {
    VkShaderModule vs, fs;
    const VkSpecializationInfo *spec;                         /* NULL: none */
    const VkPipelineVertexInputStateCreateInfo *vertex_input; /* NULL: no vertex buffers */
    VkCullModeFlags cull;                                     /* counter-clockwise faces are front */
    uint32_t color_count;
    const VkFormat *color_formats;
    VkFormat depth_format;
    VkPipelineLayout layout;
    VkPipelineCache cache; /* VK_NULL_HANDLE: none */
    float depth_bias_slope; /* 0: no depth bias (the shadow pass sets one) */
    bool conservative;      /* overestimating raster where the context enabled it (conservative.h) */
    bool depth_less_equal;  /* the depth test LESS_OR_EQUAL instead of LESS */
} nacre_graphics_desc;
nacre_result nacre_graphics_pipeline(nacre_context *ctx, const nacre_graphics_desc *d, VkPipeline *out,
                                     nacre_error *err);

/* Looks up or builds a pipeline; *built is set when this call compiled it. */
nacre_result nacre_pipeline_get(nacre_context *ctx, const nacre_variant_key *key, VkPipeline *out,
                                bool *built, nacre_error *err);
nacre_result nacre_pipeline_init(nacre_context *ctx, const char *cache_dir, nacre_error *err);
/* pipeline_cache.c: ctx->vk_cache, seeded from the file in `dir` (NULL: none); the file
 * rewritten (at nacre_pipeline_finish) when pipelines were built. */
nacre_result nacre_pipeline_cache_open(nacre_context *ctx, const char *dir, nacre_error *err);
void nacre_pipeline_cache_save(nacre_context *ctx);
void nacre_pipeline_finish(nacre_context *ctx);
const char *nacre_program_name(nacre_program p);

/* ---- memory: buffers and images with their own allocation (few, large objects) -------- */
typedef struct nacre_buffer {
    VkBuffer buffer;
    VkDeviceMemory memory;
    VkDeviceSize size;
    void *mapped; /* host-visible buffers stay mapped */
} nacre_buffer;

typedef struct nacre_gpu_image {
    VkImage image;
    VkDeviceMemory memory;
    VkImageView view;        /* all layers, all mips (2D or 2D array as created) */
    VkFormat format;
    uint32_t width, height, layers, mips;
    VkDeviceSize bytes;
} nacre_gpu_image;

nacre_result nacre_buffer_create(nacre_context *ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                                 bool host_visible, nacre_buffer *out, nacre_error *err);
void nacre_buffer_destroy(nacre_context *ctx, nacre_buffer *b);
/* array: view type 2D_ARRAY even with one layer. */
/* Whether the device filters fmt linearly in sampled optimal-tiling images (an optional format
 * feature for 32-bit floats, which the float light maps and the Gaussian's temporary need). */
bool nacre_format_filters_linear(const nacre_context *ctx, VkFormat fmt);
nacre_result nacre_image_create(nacre_context *ctx, uint32_t w, uint32_t h, uint32_t layers,
                                uint32_t mips, VkFormat format, VkImageUsageFlags usage,
                                bool array, nacre_gpu_image *out, nacre_error *err);
nacre_result nacre_image_view_create(nacre_context *ctx, const nacre_gpu_image *img,
                                     VkImageViewType type, uint32_t base_layer,
                                     uint32_t layer_count, VkImageView *out, nacre_error *err);
void nacre_gpu_image_destroy(nacre_context *ctx, nacre_gpu_image *img);

/* ---- queue.c: the context's queue shared by threads --------------------------------------- */
void nacre_queue_locks_init(nacre_context *ctx);
void nacre_queue_finish(nacre_context *ctx); /* after the device is idle */
/* vkQueueSubmit and vkQueueWaitIdle under the queue lock: every use of ctx->queue goes here. */
VkResult nacre_queue_submit(nacre_context *ctx, uint32_t count, const VkSubmitInfo *si, VkFence fence);
VkResult nacre_queue_wait_idle(nacre_context *ctx);

/* One-shot command buffers for uploads and read-backs, from the context's pool: a successful
 * nacre_cmd_begin holds it (any thread's next one waits) until nacre_cmd_submit_wait, which
 * must follow, returns. The wait is on a fence, so other threads' frames go on meanwhile. */
nacre_result nacre_cmd_begin(nacre_context *ctx, VkCommandBuffer *out, nacre_error *err);
nacre_result nacre_cmd_submit_wait(nacre_context *ctx, VkCommandBuffer cmd, nacre_error *err);

void nacre_barrier_image(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                         VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 src_stage,
                         VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                         VkAccessFlags2 dst_access, uint32_t base_mip, uint32_t mip_count);
void nacre_barrier_memory(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage,
                          VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                          VkAccessFlags2 dst_access);

/* Moves the images given (those with an image; NULL entries and empty ones are skipped) from
 * UNDEFINED to GENERAL, where storage images and light maps live, and waits. */
nacre_result nacre_images_to_general(nacre_context *ctx, nacre_gpu_image *const *imgs, size_t count, nacre_error *err);

/* Uploads RGBA8/R8 layers into a 2D array and builds its mip chain by blits; leaves it in
 * SHADER_READ_ONLY_OPTIMAL. `texels` holds layer after layer, tightly packed. With `mips`
 * (may be NULL), a layer whose entry is not NULL takes its levels 1.. from there instead
 * (packed level after level, as nacre_map_pyramid_build writes them). */
nacre_result nacre_image_upload_layers(nacre_context *ctx, nacre_gpu_image *img,
                                       const uint8_t *texels, size_t texel_bytes,
                                       const uint8_t *const *mips, nacre_error *err);
/* Copies every mip of layer from[i] of `src` into layer i of `dst` for each i with from[i] >= 0
 * (same size, format and mip count; both in SHADER_READ_ONLY_OPTIMAL, where they stay), and
 * waits: maps kept across a material change without reading their files again. */
nacre_result nacre_image_copy_layers(nacre_context *ctx, nacre_gpu_image *dst, const nacre_gpu_image *src,
                                     const int *from, nacre_error *err);
/* Reads mip 0 of one layer of an rgba16f/rgba32f image in `layout` into float RGBA. */
nacre_result nacre_image_readback(nacre_context *ctx, const nacre_gpu_image *img, uint32_t layer,
                                  VkImageLayout layout, nacre_image *out, nacre_error *err);

#endif
