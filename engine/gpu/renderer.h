/* Internal: the renderer's GPU state, shared by renderer.c (lifetime), texture.c (material
 * maps) and passes.c (command recording). */
#ifndef NACRE_RENDERER_INTERNAL_H
#define NACRE_RENDERER_INTERNAL_H

#include "internal.h"
#include "params.h"

typedef struct nacre_texture_set {
    nacre_gpu_image base, opacity, normal; /* 2D arrays; image == 0 when no layer uses the kind */
    int base_index[NACRE_MAX_LAYERS];       /* array layer per material layer, -1 if none */
    int opacity_index[NACRE_MAX_LAYERS];
    int normal_index[NACRE_MAX_LAYERS];
} nacre_texture_set;

struct nacre_renderer {
    nacre_context *ctx;
    int width, height;
    nacre_shading_path path;      /* resolved: FRAGMENT or COMPUTE */
    int layer_count, taps, lm_size;
    nacre_lighting lighting;
    bool use_lightmaps, use_stretch;
    bool lm_own_uv;               /* light maps in the mesh's lm_uv, not UV0 (NACRE_SC_LM_UV) */
    VkFormat lm_format;           /* rgba16f or rgba32f (light maps and stretch map) */
    nacre_params params;          /* layers, GPU layers, pushes and frame constants (params.h) */
    uint32_t spec[NACRE_SPEC_COUNT];

    nacre_buffer vertices, indices, frame_ubo, layer_ssbo;
    uint32_t index_count;
    nacre_texture_set tex;
    nacre_gpu_image dummy_array, dummy_2d, dummy_2d_f32; /* f32: storage stand-in for rgba32f light maps */
    nacre_gpu_image lm, lm_raw, stretch_raw, stretch;
    VkImageView lm_layer_views[NACRE_MAX_LAYERS];
    nacre_gpu_image color, depth, gbuf[NACRE_MAX_COLOR_ATTACHMENTS]; /* gbuf 3, 4: lm_own_uv only */
    VkImageLayout color_layout;
    VkSampler sampler_repeat, sampler_clamp;
    VkDescriptorPool pool;
    VkDescriptorSet set_main;
    VkDescriptorSet set_prop[NACRE_MAX_LAYERS];
    VkPipeline p_lightmap, p_dilate, p_propagate, p_composite, p_gbuffer;
    VkQueryPool queries;
    VkCommandBuffer cmd;
    VkFence fence;

    bool lightmaps_valid;
    nacre_frame_params last_lit;  /* the frame that last computed light maps (its lights count) */
    bool has_frame;

    /* Passes recorded in the current frame, for the timestamp read-back. */
    uint32_t frame_pass_count;
    int frame_pass_stat[NACRE_STATS_MAX_PASSES];

    nacre_stats stats;
};

/* texture.c: loads the material's maps into per-kind 2D arrays (each file once). */
nacre_result nacre_textures_load(nacre_renderer *r, const nacre_material *m, nacre_error *err);
void nacre_textures_destroy(nacre_renderer *r);

/* passes.c: records one frame into r->cmd. */
void nacre_record_frame(nacre_renderer *r, bool update_lightmaps);

/* stats.c */
void nacre_stats_add_target(nacre_stats *s, const char *name, const nacre_gpu_image *img, const char *format);
int nacre_stats_pass_index(nacre_stats *s, const char *name);

#endif
