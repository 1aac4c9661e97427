/* Internal: the renderer's GPU state. A renderer draws one or more objects (a material on a
 * mesh each) into one colour and depth target; each object owns what its material needs
 * (textures, light maps, descriptor sets, its pipelines), the renderer what they share (targets,
 * samplers, stand-in images, timestamps). renderer.c: lifetime and frames; object.c: one
 * object's resources; texture.c: its maps; passes.c: command recording; stats.c: timings. */
#ifndef NACRE_RENDERER_INTERNAL_H
#define NACRE_RENDERER_INTERNAL_H

#include "internal.h"
#include "params.h"

struct nacre_scene;
struct nacre_texture_source;

/* What a texture file was when it was read (stat before the read): a file whose stamp is the
 * same is not read again. The viewer's file watch tests the same fields (tools/view/reload.c). */
typedef struct nacre_file_stamp {
    bool exists;
    int64_t mtime_s, mtime_ns, size;
    uint64_t inode;
} nacre_file_stamp;

/* The most files in one kind's array: one per layer and the outer surface's map of the kind
 * (nacre_params_surface_map). */
#define NACRE_TEX_MAX_FILES (NACRE_MAX_LAYERS + 1)

/* The files in one kind's array, layer by layer, as set_material compares them. */
typedef struct nacre_texture_files {
    int count;
    char *path[NACRE_TEX_MAX_FILES];          /* as the material names it (owned) */
    bool pyramid[NACRE_TEX_MAX_FILES];        /* levels 1.. from a Gaussian pyramid, not the blits */
    nacre_file_stamp stamp[NACRE_TEX_MAX_FILES]; /* zero for a scene's in-memory image */
    int width[NACRE_TEX_MAX_FILES], height[NACRE_TEX_MAX_FILES]; /* the file's own size */
} nacre_texture_files;

enum { NACRE_TEX_BASE, NACRE_TEX_OPACITY, NACRE_TEX_NORMAL, NACRE_TEX_KINDS };

typedef struct nacre_texture_set {
    nacre_gpu_image base, opacity, normal; /* 2D arrays; image == 0 when no layer uses the kind */
    int base_index[NACRE_MAX_LAYERS];       /* array layer per material layer, -1 if none */
    int opacity_index[NACRE_MAX_LAYERS];
    int normal_index[NACRE_MAX_LAYERS];
    int surface_index[NACRE_TEX_KINDS];      /* array layer of the surface's map of each kind, -1 if none */
    nacre_texture_files files[NACRE_TEX_KINDS];
    /* The kind's image is still the replaced object's (set_material, until it commits with
     * nacre_textures_adopt): never destroyed from here. */
    bool borrowed[NACRE_TEX_KINDS];
} nacre_texture_set;

/* The most levels of a light-map pyramid (propagation "pyramid"): 4096 texels halve 12 times. */
#define NACRE_PYR_MAX_LEVELS 16

/* The most host-written copies (frames in flight) a renderer keeps. */
#define NACRE_MAX_FRAMES_IN_FLIGHT 8

typedef struct nacre_object {
    nacre_renderer *r;
    int layer_count, taps, lm_size;
    nacre_lighting lighting;
    bool use_lightmaps, use_stretch;
    bool lm_own_uv;               /* light maps in the mesh's lm_uv, not UV0 (NACRE_SC_LM_UV) */
    nacre_params params;          /* layers, GPU layers, pushes and frame constants (params.h) */
    uint32_t spec[NACRE_SPEC_COUNT];

    nacre_buffer vertices, indices, frame_ubo, layer_ssbo; /* frame_ubo: one block per slot */
    uint32_t index_count;
    uint32_t skirt_index_count; /* light-map skirts after the triangles (nacre/mesh.h) */
    nacre_mesh mesh_info;         /* the mesh's counts, bounds and UV report (no arrays, no name) */
    /* The object's glTF images (a copy), for set_material's new material to name them too. */
    struct nacre_texture_source *sources;
    uint32_t source_count;
    nacre_texture_set tex;
    nacre_gpu_image lm, lm_raw, stretch_raw, stretch;
    nacre_gpu_image lm_depth; /* the conservative pass's depth, where it is drawn (conservative.h) */
    nacre_gpu_image charts; /* r32ui: each light-map texel's chart (uv_seams.h), for the seam-aware reads */
    /* The Gaussian propagation's u-pass result (rgba32f; 2 layers with LIGHT_CHANNELS: one
     * coverage per channel); only with light maps, propagation "gaussian" and 2+ layers. */
    bool gaussian;
    nacre_gpu_image prop_tmp;
    /* Propagation "pyramid" (only with light maps and 2+ layers): prop_tmp is then the shadowed
     * map and its Gaussian levels (rgba32f, one layer, mips 0..pyr_top_max), step k building and
     * reading levels 0..pyr_top[k] alone, the top its largest radius needs. */
    bool pyramid;
    int pyr_top[NACRE_MAX_LAYERS], pyr_top_max;
    VkImageView pyr_level[NACRE_PYR_MAX_LEVELS]; /* one mip each: a build's write and its next's read */
    VkImageView pyr_upto[NACRE_PYR_MAX_LEVELS];  /* mips 0..t: what a step of top t reads */
    VkDescriptorSet set_pyr[NACRE_PYR_MAX_LEVELS]; /* level L's build (L >= 1): L-1 in, L out */
    VkImageView lm_layer_views[NACRE_MAX_LAYERS];
    VkDescriptorPool pool;
    VkDescriptorSet set_main;
    VkDescriptorSet set_prop[NACRE_MAX_LAYERS];
    VkPipeline p_lightmap, p_dilate, p_propagate, p_composite, p_gbuffer;
    VkPipeline p_lightmap_cons; /* the overestimating light-map raster, where enabled (conservative.h) */
    VkPipeline p_gauss_u, p_gauss_v; /* the Gaussian propagation's two passes */
    VkPipeline p_pyr_shadow, p_pyr_down, p_pyr_read; /* the pyramid's: level 0, a level, the read */
    /* The fragment composite for the application's target (nacre_renderer_record), by formats. */
    VkPipeline p_target;
    uint32_t p_target_formats[2];

    bool lightmaps_valid;
    bool moved;                   /* vertices replaced since the light maps were computed */
    bool shadows_stale;           /* staged: the shadow maps were redrawn since its build started */
    nacre_frame_params last_lit;  /* the frame that last computed light maps (its lights count) */
    nacre_frame_params frame;     /* the frame being recorded */
    bool update;                  /* this frame recomputes the light maps */
    /* Staged light maps (nacre_renderer_desc.lightmap_steps, stage.c): a build writes lm a step
     * a frame or a few while the composite reads lm_shown through set_draw, the last complete
     * maps (has_shown), lit by last_lit; the build's last step copies lm there. Unstaged,
     * set_draw is set_main and lm_shown is not made. */
    VkDescriptorSet set_draw;
    nacre_gpu_image lm_shown;
    bool has_shown;
    bool building;                /* a build is under way: its next step is stage_step */
    bool stage_now;               /* this frame records the whole build (the light count changed) */
    int stage_step, stage_from, stage_to; /* this frame records steps stage_from..stage_to-1 */
    nacre_frame_params stage_lit; /* the frame the build lights by, fixed when it starts */
    struct nacre_skin *skin;      /* the skin pass (skin.c), only with an animation attached */
    nacre_object_stats *stats;    /* r->object_stats[i] */
    uint64_t texture_bytes, target_bytes;
} nacre_object;

/* One timestamp pair of a frame: the pass it times in the totals and in its object (-1: none). */
typedef struct nacre_pass_slot {
    int total, object, object_pass;
} nacre_pass_slot;

/* Shadow maps (pass_shadow.c): made on the first frame with a shadow-casting light, when a
 * shadow can land on something (several objects, or one that is not convex). */
typedef struct nacre_shadow_state {
    bool lands;                   /* some object can be shadowed by the objects */
    uint32_t mask;                /* bit i: the frame's light i casts shadows (NACRE_SC_SHADOWS) */
    bool update;                  /* this frame renders the maps */
    bool valid;                   /* the maps hold `last`'s lights and the objects' shapes */
    nacre_gpu_image map;          /* D32 2D array, a layer per directional light, 6 per point light */
    VkImageView layer_views[6 * NACRE_MAX_LIGHTS];
    VkSampler sampler;            /* nearest, border white (lit outside a map) */
    VkPipeline pipeline;
    struct GpuShadow gpu[NACRE_MAX_LIGHTS];
    nacre_gpu_mat4 vp[6 * NACRE_MAX_LIGHTS];
    uint32_t layers;              /* layers the frame's lights use */
    struct GpuShadow last_gpu[NACRE_MAX_LIGHTS];
    nacre_gpu_mat4 last_vp[6 * NACRE_MAX_LIGHTS];
} nacre_shadow_state;

struct nacre_renderer {
    nacre_context *ctx;
    int width, height;            /* of the targets: the image's size times ss */
    uint32_t draw_w, draw_h;      /* the pixels this frame draws (frame desc pixel_scale): width x height or fewer */
    uint32_t row_y0, row_n;       /* of those, the rows drawn (frame desc rows; pass_rows.c) */
    bool rows_band;               /* fewer than draw_h: the other rows keep the last frames' pixels */
    int ss;                       /* supersampling per axis (1: none), sqrt of desc.samples */
    nacre_shading_path path;      /* resolved: FRAGMENT or COMPUTE */
    bool embedded;                /* draws into the application's frame only (frames_in_flight > 0) */
    VkFormat lm_format;           /* rgba16f or rgba32f (light maps and stretch map) */
    float bounds_min[3], bounds_max[3]; /* of every object: the camera frames them all */

    uint32_t object_count;
    nacre_object *objects;
    nacre_object_stats *object_stats;

    nacre_gpu_image dummy_array, dummy_2d, dummy_2d_f32; /* f32: storage stand-in for rgba32f light maps */
    nacre_gpu_image dummy_2d_u32;                         /* the chart map's stand-in (r32ui) */
    nacre_gpu_image color, depth, gbuf[NACRE_MAX_COLOR_ATTACHMENTS]; /* gbuf 3, 4: an object with lm_own_uv;
                                                                      5: one with vertex colours */
    VkImageLayout color_layout;
    VkSampler sampler_repeat, sampler_clamp, sampler_nearest;
    /* The environment's specular part (env.c): none until a frame has one; env_id is the
     * uploaded map's (nacre_env_specular.id, 0: none uploaded). */
    nacre_gpu_image env_radiance, env_dfg;
    VkSampler env_sampler;
    unsigned long long env_id;
    bool env_on;                  /* this frame reads them (NACRE_SURFACE_ENV_SPECULAR) */
    VkQueryPool queries;          /* 2 * NACRE_STATS_MAX_PASSES per slot */
    VkCommandPool cmd_pool;       /* the renderer's own: renderers on other threads record meanwhile */
    VkCommandBuffer cmd;          /* nacre_renderer_render's own */
    VkFence fence;
    VkDeviceSize ubo_stride;      /* one FrameBlock, aligned for dynamic offsets */

    uint32_t slots, slot;         /* host-written copies, and the one being recorded */
    uint32_t lights;              /* the light count pipelines were first built for */
    VkCommandBuffer rec;          /* the command buffer being recorded into */
    bool has_frame;
    /* Staging (stage.c): at most lightmap_steps light-map steps a frame (0: unstaged); the build
     * steps bind frame blocks ubo_shift slots on, the build's lights; pending[i], when not NULL,
     * is object i's replacement, drawn once its light maps are complete. */
    uint32_t lightmap_steps, ubo_shift;
    uint32_t lightmap_texels;     /* with staging: texels per light-map step (pass_band.c); 0: whole passes */
    uint32_t stage_cursor;        /* the object the next frame's budget goes to first */
    /* A frame whose picture would be the last one (the same frame desc, no object, material,
     * shape or shown light maps changed: stage_dirty) records its build steps alone: the
     * colour target keeps that picture, and a build under a still view costs its passes only. */
    bool stage_dirty, stage_keep_picture;
    nacre_frame_desc stage_last_frame;
    struct nacre_pending **pending;

    /* Timestamp pairs recorded in each slot, read back when the slot's frame has finished. */
    uint32_t slot_pass_count[NACRE_MAX_FRAMES_IN_FLIGHT];
    nacre_pass_slot slot_pass[NACRE_MAX_FRAMES_IN_FLIGHT][NACRE_STATS_MAX_PASSES];
    bool slot_pending[NACRE_MAX_FRAMES_IN_FLIGHT];
    double slot_cpu_ms[NACRE_MAX_FRAMES_IN_FLIGHT];

    nacre_shadow_state shadow;
    nacre_stats stats;
};

/* object.c: one object's resources, its pipelines built for frames of `lights` lights (the
 * count frames are expected to have: others build theirs on first use). With `prev` (the
 * textures of the object it replaces), maps whose files did not change are taken from there. */
nacre_result nacre_object_create(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                                 const struct nacre_texture_source *textures, uint32_t texture_count, const char *name,
                                 uint32_t lights, const nacre_texture_set *prev, nacre_error *err);
/* Whether material m can go on mesh on this renderer (validated, within the device's limits). */
nacre_result nacre_object_check(nacre_renderer *r, const nacre_material *m, const nacre_mesh *mesh, nacre_error *err);
/* The object's mode, counts and flags for material m on mesh (no GPU work). */
void nacre_object_describe(nacre_object *o, const nacre_material *m, const nacre_mesh *mesh);
/* Its parameters, specialization constants and pyramid tops from the material and o->tex's
 * array layers (no GPU work). */
void nacre_object_derive(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                         uint32_t lights);
/* The pipelines of o->spec into o->p_*: from the context cache unless the variant is new. */
nacre_result nacre_object_pipelines(nacre_renderer *r, nacre_object *o, nacre_error *err);
/* Writes the object's descriptor sets again (after its texture images changed). */
void nacre_object_write_sets(nacre_renderer *r, nacre_object *o);
/* object_update.c: material m on object o in place when it needs the same GPU resources (the
 * same layers, mode, light-map size and pyramid levels): the layer block rewritten, pipelines
 * fetched only when the variant changed, only changed maps read. *in_place is false when the
 * object must be rebuilt instead (nothing changed then); on failure nothing changed either. */
/* Whether nacre_object_update would take m in place (nothing changed, no file read). */
bool nacre_object_fits(nacre_renderer *r, const nacre_object *o, const nacre_material *m, const nacre_mesh *mesh);
nacre_result nacre_object_update(nacre_renderer *r, nacre_object *o, const nacre_material *m, const nacre_mesh *mesh,
                                 bool *in_place, nacre_error *err);
void nacre_object_destroy(nacre_renderer *r, nacre_object *o);
/* The object's pipelines for frames of `lights` lights, with or without the environment's
 * specular (r->env_on): fetched again only when either changed. */
nacre_result nacre_object_follow_frame(nacre_renderer *r, nacre_object *o, uint32_t lights, nacre_error *err);
/* The same for the shadow-casting lights (NACRE_SC_SHADOWS). */
nacre_result nacre_object_follow_shadows(nacre_renderer *r, nacre_object *o, uint32_t mask, nacre_error *err);
/* The fragment composite for an application's colour and depth formats. */
nacre_result nacre_object_target_pipeline(nacre_renderer *r, nacre_object *o, VkFormat color, VkFormat depth,
                                          nacre_error *err);

/* texture.c: loads the material's maps into per-kind 2D arrays (each file once) into `out`; a
 * path found among `sources` (a scene object's glTF images) is read from there. With `prev` (may
 * be NULL: the maps of the object being replaced), a kind whose files, order and stamps are all
 * the same borrows prev's image; otherwise the files that did not change are copied from it on
 * the GPU while the array keeps its size, and only the others are read. On failure `out` holds
 * nothing. */
nacre_result nacre_textures_load(nacre_renderer *r, const nacre_material *m, const struct nacre_texture_source *sources,
                                 uint32_t source_count, const nacre_texture_set *prev, nacre_texture_set *out,
                                 nacre_error *err);
/* The array layers material m's maps get (nacre_textures_load's indices), reading no file. */
void nacre_textures_plan(const nacre_material *m, nacre_texture_set *t);
/* `next` takes the images it borrowed from `prev`, which then no longer holds them. */
void nacre_textures_adopt(nacre_texture_set *next, nacre_texture_set *prev);
/* Whether `next` (loaded with `prev`) holds other images than prev: descriptor sets to rewrite. */
bool nacre_textures_changed(const nacre_texture_set *prev, const nacre_texture_set *next);
/* The bytes of the set's images. */
uint64_t nacre_textures_bytes(const nacre_texture_set *t);
/* Destroys the images the set owns (not borrowed ones) and its file list. */
void nacre_textures_destroy(nacre_renderer *r, nacre_texture_set *t);

/* env.c: the frame's environment specular uploaded when it is new (waiting for the GPU once, as
 * every object's descriptor sets are rewritten), r->env_on set; env_destroy at the end. */
nacre_result nacre_env_prepare(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err);
void nacre_env_destroy(nacre_renderer *r);

/* passes.c: records one frame into r->rec: light maps of the objects whose `update` is set, then
 * the objects into the renderer's targets, or into the application's `target`. */
void nacre_record_frame(nacre_renderer *r, const nacre_vk_target *target);

/* renderer.c: whether two frames light the light maps alike (lights, environment, density). */
bool nacre_lights_equal(const nacre_frame_params *a, const nacre_frame_params *b);

/* The light-map passes of object o (none without light maps): 0 the raster, 1 the dilation,
 * 1 + k propagation step k, and staged the copy into lm_shown. pass_band.c: the steps they make,
 * each pass one step or, with lightmap_texels, a step per band of rows (per sweep). */
typedef struct nacre_band {
    int pass;
    int sweep;            /* a propagation's sweep (pass_band.c); -1: the whole pass, every sweep */
    uint32_t y0, rows;    /* the light-map rows of this step */
} nacre_band;
int nacre_lightmap_step_count(const nacre_renderer *r, const nacre_object *o);
nacre_band nacre_band_of_step(const nacre_renderer *r, const nacre_object *o, int step);
/* A propagation's sweeps: the Gaussian's u and v; the pyramid's level 0, its levels above, its read. */
int nacre_band_sweeps(const nacre_object *o);
/* passes.c: records step `step`; done: the steps' writes before the composite's reads, once
 * after the steps of a frame. */
void nacre_record_lightmap_step(nacre_renderer *r, nacre_object *o, int step);
void nacre_record_lightmaps_done(nacre_renderer *r);

/* pass_rows.c: the frame's band of composite rows (nacre_frame_desc rows), checked against the
 * drawn size; its area (the render area and scissor of the camera passes); and, for a band on
 * the compute path, the clear of the colour's band rows alone (the rest kept). */
nacre_result nacre_rows_set(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err);
VkRect2D nacre_rows_area(const nacre_renderer *r);
void nacre_rows_clear_color(nacre_renderer *r);

/* stage.c: light maps built over several frames. A replacement object, built beside object i
 * (its own stats until it is committed). */
typedef struct nacre_pending {
    nacre_object o;
    nacre_object_stats stats;
} nacre_pending;
/* Each object's frame blocks (the composite's with the shown light maps' lights, the build's
 * with its own), which steps this frame records, and the replacements that complete in it
 * committed first (commit: renderer.c's, which puts one in place of object i). */
nacre_result nacre_stage_prepare(nacre_renderer *r, const nacre_frame_desc *frame, int w, int h, nacre_error *err);
void nacre_stage_record(nacre_renderer *r);
/* After recording: the steps recorded are done. */
void nacre_stage_recorded(nacre_renderer *r);
void nacre_renderer_commit_pending(nacre_renderer *r, uint32_t i);
void nacre_stage_drop(nacre_renderer *r, uint32_t i);
/* The frame's shadow-casting lights (`block` holds its lights as the objects see them): the
 * maps, pipeline and sampler made on first use, each object's descriptors and pipelines
 * following, and whether this frame renders the maps. */
nacre_result nacre_shadow_prepare(nacre_renderer *r, const nacre_frame_desc *frame, const struct FrameBlock *block,
                                  nacre_error *err);
/* The shadow part of an object's frame block. */
void nacre_shadow_fill(const nacre_renderer *r, struct FrameBlock *block);
/* Records the maps' depth pass (when update is set) into r->rec. */
void nacre_shadow_record(nacre_renderer *r);
void nacre_shadow_destroy(nacre_renderer *r);

/* stats.c */
void nacre_stats_add_target(nacre_stats *s, const char *name, const nacre_gpu_image *img, const char *format);
void nacre_object_stats_add_target(nacre_object_stats *s, const char *name, const nacre_gpu_image *img,
                                   const char *format);
int nacre_stats_pass_index(nacre_stats *s, const char *name);
int nacre_object_stats_pass_index(nacre_object_stats *s, const char *name);
/* Adds the GPU times of `slot`'s passes to the stats; `wait` blocks until they are there, else
 * a slot whose results are not ready yet is skipped. */
nacre_result nacre_stats_collect(nacre_renderer *r, uint32_t slot, bool wait, nacre_error *err);

#endif
