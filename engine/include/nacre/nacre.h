/* nacre.h - the nacre material engine: N-layer deep materials on Vulkan.
 *
 * nacre renders surfaces that look deep (tissue, skin, jelly) as a stack of parallel layers
 * sampled with parallax, lit by light maps blurred down the layers. The model is written out in
 * docs/technique.md; the material file format in docs/materials.md.
 *
 * Objects and their lifetimes:
 *   nacre_context   - Vulkan instance + device + pipeline cache. One per process is typical.
 *   nacre_material  - a parsed, validated material (nacre/material.h). CPU only.
 *   nacre_mesh      - a triangle mesh with tangents and UV density (nacre/mesh.h). CPU only.
 *   nacre_renderer  - GPU resources for one material on one mesh at one size: textures, light
 *                     maps, targets, pipelines. Render frames with it, read the image back.
 *
 * Descriptions are zero-is-default: `nacre_renderer_desc d = {.material = m, .mesh = mesh};`
 * gives 512x512 with the device's preferred shading path. Every call that can fail returns a
 * nacre_result and fills the nacre_error passed (may be NULL). The engine never prints; Vulkan
 * validation messages go to the log callback of the context desc.
 *
 * Threads: renderers of one context may be created, rendered and destroyed on different
 * threads at the same time (the viewer builds the next renderer on a worker while its main
 * thread draws the current one); one renderer is used by one thread at a time. The context
 * serializes its queue, its one-shot command pool and its pipeline list itself; an application
 * that submits or presents on the context's queue takes nacre_context_queue_lock (nacre/vulkan.h).
 *
 * Typical use:
 *   nacre_context *ctx; nacre_context_create(&(nacre_context_desc){0}, &ctx, &err);
 *   nacre_renderer *r;  nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m,
 *                                             .mesh = mesh}, &r, &err);
 *   nacre_renderer_render(r, &(nacre_frame_desc){0}, &err);
 *   nacre_image img;    nacre_renderer_read_image(r, &img, &err);
 */
#ifndef NACRE_H
#define NACRE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "nacre/anim.h"
#include "nacre/image.h"
#include "nacre/limits.h"
#include "nacre/material.h"
#include "nacre/mesh.h"
#include "nacre/optics.h"
#include "nacre/result.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NACRE_VERSION_STRING "0.1.0"

typedef struct nacre_context nacre_context;
typedef struct nacre_renderer nacre_renderer;

typedef enum nacre_log_level {
    NACRE_LOG_INFO = 0,
    NACRE_LOG_WARNING = 1,
    NACRE_LOG_VALIDATION_ERROR = 2 /* counted in nacre_context_validation_errors */
} nacre_log_level;

typedef void (*nacre_log_fn)(void *user, nacre_log_level level, const char *message);

typedef struct nacre_context_desc {
    /* Case-insensitive substring of the device name. NULL: $NACRE_DEVICE, else the first
     * discrete GPU, else integrated, else virtual, else CPU. */
    const char *device;
    /* Khronos validation + synchronization validation. Also on when $NACRE_VALIDATE=1. */
    bool validate;
    nacre_log_fn log; /* NULL: messages are dropped (validation errors still counted) */
    void *log_user;
    /* Windowed applications only: extensions and a surface (nacre/vulkan.h). */
    const struct nacre_vulkan_interop *vulkan;
    /* Embedding: run on the application's own instance, device and queue (nacre/vulkan.h)
     * instead of creating them; `device` and `validate` are then unused (the application's
     * instance has its layers, and its messenger sees the validation messages: such a context
     * reports validation as off and counts 0 errors). The context never destroys what it did not
     * create. docs/embedding.md has the whole contract. */
    const struct nacre_vulkan_external *external;
    /* A folder for the driver's pipeline cache (VkPipelineCache), so that a later run skips the
     * compiles (the viewer passes ~/.cache/nacre). The file in it is named after the device's
     * pipelineCacheUUID, vendor and device ids, read at create (a file that is corrupt or for
     * another driver is ignored with a warning on the log) and written atomically at destroy
     * when pipelines were built. NULL: no file. */
    const char *pipeline_cache_dir;
    /* Light-map coverage: false (the default) rasterizes the light maps conservatively
     * (VK_EXT_conservative_rasterization) where the device offers it, so every triangle writes
     * the texels it touches; true keeps the packer's texel floor and the skirts alone, which are
     * all a device without it gets. $NACRE_CONSERVATIVE=0 turns it off as well. An embedded
     * context (external) never uses it. docs/technique.md, "Light-map coverage". */
    bool no_conservative_raster;
} nacre_context_desc;

nacre_result nacre_context_create(const nacre_context_desc *desc, nacre_context **out,
                                  nacre_error *err);
void nacre_context_destroy(nacre_context *ctx);
const char *nacre_context_device_name(const nacre_context *ctx);
/* VkPhysicalDeviceType as a word: "discrete", "integrated", "virtual", "cpu", "other". */
const char *nacre_context_device_type(const nacre_context *ctx);
bool nacre_context_validation_enabled(const nacre_context *ctx);
/* Validation errors seen so far (best-practice warnings and loader messages excluded). */
uint32_t nacre_context_validation_errors(const nacre_context *ctx);
/* How the light maps cover their triangles on this context: "conservative" or "skirts", and a
 * sentence saying why (the device, the desc, the environment). */
const char *nacre_context_lightmap_coverage(const nacre_context *ctx);
const char *nacre_context_lightmap_coverage_reason(const nacre_context *ctx);
/* Bytes of pipeline cache read from nacre_context_desc.pipeline_cache_dir at create (0: none, or
 * a file that was ignored). */
size_t nacre_context_pipeline_cache_loaded(const nacre_context *ctx);
/* Writes "name (type), Vulkan x.y.z, driver ..." for each device; returns chars written. */
int nacre_context_list_devices(nacre_context *ctx, char *buf, size_t len);

typedef enum nacre_shading_path {
    NACRE_PATH_AUTO = 0,     /* fragment on CPU devices (faster there), compute on GPUs */
    NACRE_PATH_FRAGMENT = 1, /* composite in the fragment shader of the mesh pass */
    NACRE_PATH_COMPUTE = 2   /* mesh pass writes a G-buffer, a compute pass composites */
} nacre_shading_path;

typedef enum nacre_lightmap_precision {
    NACRE_LIGHTMAP_HALF = 0,  /* rgba16f light maps (default; see docs/stability.md for the error) */
    NACRE_LIGHTMAP_FLOAT = 1  /* rgba32f: twice the memory, for references and stiff stacks */
} nacre_lightmap_precision;

struct nacre_scene;

typedef struct nacre_renderer_desc {
    /* One object: a material on a mesh (both copied, so the caller may free them after) ... */
    const nacre_material *material;
    const nacre_mesh *mesh;
    /* ... or a scene of several (nacre/scene.h; copied likewise): then material and mesh are NULL.
     * Objects share one colour and depth target and, where their variants are equal, pipelines;
     * each has its own light maps. */
    const struct nacre_scene *scene;
    int width, height;              /* default 512 x 512 */
    /* Anti-aliasing by supersampling: samples per pixel, 1 (also 0), 4, 9 or 16. The targets are
     * sqrt(samples) times the size on each axis, and nacre_renderer_read_image returns their box
     * mean at width x height (edges with fractional alpha). Not with frames_in_flight. */
    int samples;
    nacre_shading_path path;
    nacre_lightmap_precision lightmap_precision;
    /* Embedding (nacre_renderer_record): frames the application may have in flight at once;
     * nacre keeps that many copies of what it writes from the host each frame. 0 means 1. */
    uint32_t frames_in_flight;
    /* Light maps built over several frames (an interactive viewer): each frame records at most
     * this many light-map passes (raster, dilation, a propagation step, the final copy; or bands
     * of them, lightmap_texels) and
     * draws the last complete state meanwhile: the light maps of the last finished build with
     * the lights they were built for, or a normal-taps preview of an object whose light maps
     * were never complete (a new renderer, or set_material needing new resources). A build
     * finishes with the lights it started with; changes under it start the next one. 0: the
     * whole build in the frame that needs it (nacre render, the tests' pictures). Not with
     * frames_in_flight. */
    uint32_t lightmap_steps;
    /* With lightmap_steps: at most this many light-map texels per pass, so that one pass over a
     * large light map (2048^2) is split into bands of rows, each one step of the build, and
     * still ends in the same picture bit for bit. 0: whole passes. */
    uint32_t lightmap_texels;
} nacre_renderer_desc;

typedef enum nacre_light_type { NACRE_LIGHT_DIRECTIONAL = 0, NACRE_LIGHT_POINT = 1 } nacre_light_type;

/* Whether a light casts shadows (shadow maps, docs/lookdev.md): by default it does. */
typedef enum nacre_light_shadows {
    NACRE_SHADOWS_DEFAULT = 0, /* on */
    NACRE_SHADOWS_ON = 1,
    NACRE_SHADOWS_OFF = 2
} nacre_light_shadows;

typedef struct nacre_light {
    nacre_light_type type;
    float direction[3]; /* directional: towards the light, world space (normalized by nacre) */
    float position[3];  /* point: world position, metres; falloff 1/d^2 with d in metres */
    float color[3];     /* linear RGB; all zero means white */
    float intensity;    /* 0 means 1 */
    nacre_light_shadows shadows;
} nacre_light;

typedef struct nacre_camera {
    /* Orbit around the mesh's bounds centre. Yaw about +Y from +Z, pitch up, degrees. */
    float yaw_deg, pitch_deg;
    float distance;     /* metres; 0: fit the mesh (2.6 x its bounding radius) */
    float fov_deg;      /* vertical; 0 means 35 */
    float target[3];    /* pan: offset of the orbit centre from the bounds centre, metres */
    /* A placed camera instead of the orbit (a glTF camera, a scene file's "eye"/"at"): from `eye`
     * looking at `at`, +Y up (+Z near the poles), world metres; yaw, pitch, distance and target
     * are then unused. Near and far planes still follow the bounds. */
    bool placed;
    float eye[3], at[3];
    /* Lens shift: the image centre moves by this much in normalized device units (x right, y
     * down; 1 is half the image), e.g. to frame the part of a window a panel does not cover. */
    float shift[2];
} nacre_camera;

typedef struct nacre_frame_desc {
    nacre_camera camera;
    /* light_count 0: one white directional light from yaw 35, pitch 40 (camera convention). */
    int light_count;
    nacre_light lights[NACRE_MAX_LIGHTS];
    /* Environment light's diffuse part (docs/lookdev.md): its irradiance as spherical harmonics
     * (nacre_env_irradiance_sh), added where the material's ambient is; all zero: none. */
    float env_sh[NACRE_ENV_SH][3];
    /* Its specular part: the prefiltered radiance (nacre_env_specular_make; kept alive by the
     * caller while frames use it; NULL: none), times env_intensity (0: no specular), turned by
     * env_rotation_deg about +Y, for the outer layer's highlight and the PBR surface. The first
     * frame with a new one uploads it (and waits for the GPU); frames without it read nothing. */
    const struct nacre_env_specular *env_specular;
    float env_intensity, env_rotation_deg;
    /* Fewer pixels for the same view (an interactive viewer while the user drags): with a value
     * in (0, 1) only the top-left ceil(scale * W) x ceil(scale * H) pixels of the W x H targets
     * (nacre_renderer_vk_color's size) are drawn, the same picture as a renderer of that size
     * would make; the rest of the image is unspecified. 0 or 1: every pixel. Outside 0..1: an
     * error. nacre_renderer_render only (not nacre_renderer_record). */
    float pixel_scale;
    /* A band of the drawn rows (a viewer spreading a heavy frame over several): with row_count > 0
     * only rows row_first .. row_first + row_count - 1 of the drawn pixels are drawn and the others
     * keep what the frames before left there, so the bands of one view, drawn in any order, make
     * its whole picture bit for bit. row_first a multiple of NACRE_FRAME_ROW_ALIGN, row_count too
     * unless the band ends at the last drawn row. 0: every row. nacre_renderer_render only. */
    uint32_t row_first, row_count;
} nacre_frame_desc;
enum { NACRE_FRAME_ROW_ALIGN = 8 }; /* the composite's workgroup rows */

/* The camera's column-major view-projection (Vulkan clip space, y down, depth 0..1) and eye
 * position for a mesh's bounds: what the renderer uses, for tools that need the same view. */
void nacre_camera_eval(const nacre_camera *cam, const float bounds_min[3], const float bounds_max[3],
                       int width, int height, float view_proj[16], float eye[3]);
/* Light direction from yaw/pitch in degrees (the camera's convention). */
void nacre_light_direction(float yaw_deg, float pitch_deg, float out[3]);

nacre_result nacre_renderer_create(nacre_context *ctx, const nacre_renderer_desc *desc,
                                   nacre_renderer **out, nacre_error *err);
void nacre_renderer_destroy(nacre_renderer *r);

/* Renders one frame and waits for it. Light maps are recomputed only when the lights changed
 * since the last frame (or on the first frame); camera changes alone never recompute them. */
nacre_result nacre_renderer_render(nacre_renderer *r, const nacre_frame_desc *frame,
                                   nacre_error *err);
/* With lightmap_steps: whether a light-map build is under way after the last frame (the next
 * frames refine the picture), with its progress in passes over all objects (done of total;
 * either may be NULL). False without staging or when the picture is complete. */
bool nacre_renderer_refining(const nacre_renderer *r, uint32_t *done, uint32_t *total);
/* Replaces the mesh's vertices in place, between frames, for animation (the viewer's beating
 * heart). `count` must be the mesh's vertex count; indices, bounds (so the camera fit) and the
 * light maps stay as they are: light maps follow the new shape when the lights next change, which
 * is fine for small deformations such as a pulse. */
nacre_result nacre_renderer_update_vertices(nacre_renderer *r, const nacre_vertex *vertices,
                                            uint32_t count, nacre_error *err);
/* Objects of the renderer: 1 for a material on a mesh, the scene's count otherwise. */
uint32_t nacre_renderer_object_count(const nacre_renderer *r);
/* Object `object`'s material, replaced between frames (the viewer's edits, a reloaded file);
 * on failure the object keeps its old material. A change of numbers alone rewrites the layer
 * parameters (pipelines only when a specialization changes, light maps recomputed only when
 * what they depend on changed); layer count, lighting, propagation or light-map size rebuild the
 * object's resources. Either way only texture files that are new, or changed on disk since they
 * were read (modification time, size, inode), are read again (nacre_stats.texture_reads).
 * Staged (lightmap_steps), new resources wait beside the object until their light maps are
 * complete; a later call replaces them, and one that fails then (other than on a material or
 * mesh it refuses) leaves the object as drawn. */
nacre_result nacre_renderer_set_material(nacre_renderer *r, uint32_t object, const nacre_material *m,
                                         nacre_error *err);
/* Whether nacre_renderer_set_material would take m in place (numbers, pipelines, changed maps:
 * no new resources), decided without reading a file or touching the GPU. False also for a
 * material the object refuses. An application building a replacement renderer elsewhere (the
 * viewer on a worker thread) asks this first. */
bool nacre_renderer_takes_in_place(nacre_renderer *r, uint32_t object, const nacre_material *m);
/* As nacre_renderer_update_vertices, for one object of a scene; its light maps recompute on the
 * next frame (a moved or deformed object), the other objects' do not. */
nacre_result nacre_renderer_update_object_vertices(nacre_renderer *r, uint32_t object, const nacre_vertex *vertices,
                                                   uint32_t count, nacre_error *err);
/* Skinning and morphing on the GPU (issue 26): object `object`, whose mesh is the one `a` was
 * loaded for, keeps its file's vertices before their pose, morph deltas and joint weights in
 * device buffers, and nacre_renderer_pose_object then uploads only a frame's joint and node
 * matrices and morph weights; a compute pass before the light maps writes the posed positions,
 * normals and tangents (the light-map skirts with them) into the vertex buffer the passes read,
 * as nacre_anim_pose would on the CPU. The object holds `a` (nacre_anim_destroy by the caller
 * then lets go of the caller's hold only) until it is destroyed or given another. Fails,
 * changing nothing, where the pass cannot pose the file (a vertex with more than 4 joints):
 * pose on the CPU then (nacre_anim_pose + nacre_renderer_update_object_vertices). An object
 * without it has no skin buffers and no skin pass (nacre_object_stats.skin_bytes). */
nacre_result nacre_renderer_attach_anim(nacre_renderer *r, uint32_t object, nacre_anim *a, nacre_error *err);
/* The attached animation's clip `clip` at t seconds onto the object on the next frame: its skin
 * pass runs and its light maps follow. A frame with no new pose runs neither. As with
 * update_vertices, no frame of this renderer may be in flight (an embedding application). */
nacre_result nacre_renderer_pose_object(nacre_renderer *r, uint32_t object, uint32_t clip, double t,
                                        nacre_error *err);
/* Object `object`'s vertices as the passes read them (after the last frame's skin pass), into
 * `out` (count: the mesh's vertex count); waits for the GPU. */
nacre_result nacre_renderer_read_object_vertices(nacre_renderer *r, uint32_t object, nacre_vertex *out, uint32_t count,
                                                 nacre_error *err);
/* The last frame, linear RGBA float; alpha is coverage. Free with nacre_image_free. */
nacre_result nacre_renderer_read_image(nacre_renderer *r, nacre_image *out, nacre_error *err);
/* Light map of `layer` (lightmap mode only; else NACRE_ERROR_INVALID_ARGUMENT), of object 0. */
nacre_result nacre_renderer_read_lightmap(nacre_renderer *r, int layer, nacre_image *out,
                                          nacre_error *err);
nacre_result nacre_renderer_read_object_lightmap(nacre_renderer *r, uint32_t object, int layer, nacre_image *out,
                                                 nacre_error *err);

/* ---- statistics ---------------------------------------------------------------------- */
#define NACRE_STATS_MAX_PASSES 80
#define NACRE_STATS_MAX_TARGETS 24
#define NACRE_STATS_MAX_PIPELINES 16
#define NACRE_STATS_MAX_TEXTURES (3 * NACRE_MAX_LAYERS)
#define NACRE_STATS_MAX_FRAMES 1024

typedef struct nacre_pass_stats {
    char name[48];
    uint32_t runs;     /* how many times it ran over the renderer's life */
    double last_ms;    /* GPU time of its last run (timestamp queries) */
    double total_ms;
} nacre_pass_stats;

typedef struct nacre_target_stats {
    char name[48];
    char format[32];
    uint32_t width, height, layers, mips;
    uint64_t bytes;    /* the allocation's size */
} nacre_target_stats;

#define NACRE_STATS_MAX_OBJECT_TARGETS 8

/* One object of a scene: its own passes (light maps), targets (light maps, stretch map),
 * textures and pipelines. The scene totals in nacre_stats hold the shared passes and targets. */
typedef struct nacre_object_stats {
    char name[128];
    char material[128];
    int layer_count;
    char lighting[24];
    int lightmap_size;             /* 0 without light maps */
    char lightmap_uv[8];           /* "uv0", "uv1", "atlas", or "" without light maps */
    char lightmap_coverage[16];    /* "conservative" or "skirts" (nacre_context_lightmap_coverage), "" without */
    uint32_t lightmap_updates;
    uint64_t skin_bytes;           /* the skin pass's buffers (nacre_renderer_attach_anim), 0 without */
    uint32_t pass_count;
    nacre_pass_stats passes[NACRE_STATS_MAX_PASSES];
    uint32_t target_count;
    nacre_target_stats targets[NACRE_STATS_MAX_OBJECT_TARGETS];
    uint32_t pipeline_count;       /* pipelines this object uses (built or shared) */
    char pipelines[NACRE_STATS_MAX_PIPELINES][128];
} nacre_object_stats;

typedef struct nacre_stats {
    char device[256];
    char device_type[16];
    char path[16];                 /* "fragment" or "compute": which one ran */
    char lighting[24];
    int layer_count;
    int taps;
    int width, height;             /* the image read back (the targets are larger when samples > 1) */
    int samples;                   /* per pixel: 1, 4, 9 or 16 */
    /* The last frame had an environment light (its 9 SH terms; no GPU resource of its own) ... */
    bool environment;
    /* ... and its specular part (the targets "env-radiance" and "env-dfg", made on the first such frame). */
    bool environment_specular;
    uint32_t frames;
    uint32_t lightmap_updates;     /* frames on which the light maps were recomputed */
    uint32_t pass_count;
    nacre_pass_stats passes[NACRE_STATS_MAX_PASSES];
    uint32_t target_count;
    nacre_target_stats targets[NACRE_STATS_MAX_TARGETS];
    uint64_t target_bytes;         /* render targets + light maps + G-buffer */
    uint64_t texture_bytes;        /* material textures */
    uint32_t pipeline_count;       /* variants built for this renderer (cache misses) */
    char pipelines[NACRE_STATS_MAX_PIPELINES][128];
    uint32_t texture_count;
    char textures[NACRE_STATS_MAX_TEXTURES][256];
    /* Texture files read over the renderer's life: each map once at creation, then only those
     * nacre_renderer_set_material finds new or changed on disk. */
    uint32_t texture_reads;
    /* Maps given a Gaussian pyramid (base_blur "pyramid"; only those some layer blurs), as
     * "base:PATH" or "opacity:PATH". */
    uint32_t pyramid_count;
    char pyramids[NACRE_STATS_MAX_TEXTURES][264];
    double frame_ms[NACRE_STATS_MAX_FRAMES]; /* GPU ms of each frame (first N) */
    double cpu_frame_ms[NACRE_STATS_MAX_FRAMES];
    uint32_t validation_errors;
    uint32_t object_count;
    const nacre_object_stats *objects; /* object_count entries, owned by the renderer */
} nacre_stats;

const nacre_stats *nacre_renderer_stats(const nacre_renderer *r);
/* Median of the recorded frames' GPU times. */
double nacre_stats_median_frame_ms(const nacre_stats *s);
/* Writes the stats as JSON (atomically: temp file + rename). */
nacre_result nacre_stats_write_json(const nacre_stats *s, const char *path, nacre_error *err);

#ifdef __cplusplus
}
#endif
#endif
