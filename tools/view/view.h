/* Internal to `nacre view`: the pieces of the viewer and the state they share. C11; the one C++
 * file is imgui_wrap.cpp, reached only through imgui_wrap.h. */
#ifndef NACRE_VIEW_H
#define NACRE_VIEW_H

#include <stdbool.h>
#include <stdint.h>
#include <sys/types.h>
#include <time.h>

#include "nacre/nacre.h"
#include "nacre/vulkan.h"

typedef struct GLFWwindow GLFWwindow;

/* ---- command line (cli_view.c) ------------------------------------------------------ */
typedef struct view_opts {
    const char *material;      /* the file to view and watch */
    const char *mesh;          /* built-in name or .gltf/.glb */
    const char *device;
    const char *screenshot;    /* engine colour image: the screenshot key, and on exit with --frames */
    const char *window_shot;   /* the whole window, panel included */
    const char *save_as;       /* write the (edited) material here on exit */
    int width, height;         /* window size; the render follows the window */
    int frames;                /* 0: interactive; N: exit after N presented frames */
    int beat;                  /* -1: on for the heart sample, 0 off, 1 on */
    int render_scale;          /* render at 1/N of the window; 0: 2 for CPU devices interactively */
    float view[3];
    int view_n;
    float light[2];
    bool validate, verbose, no_panel;
} view_opts;

int view_run(const view_opts *o);

/* ---- window and input (window.c) ---------------------------------------------------- */
#define VIEW_MAX_KEYS 32

typedef struct view_key {
    int key, mods;
} view_key;

typedef struct view_input {
    double drag_dx[3], drag_dy[3]; /* cursor motion per held button, since last taken */
    bool down[3];                  /* button held, pressed outside the panel */
    int press_mods[3];             /* modifiers when it was pressed */
    double last_x, last_y;
    bool have_last;
    double scroll;
    view_key keys[VIEW_MAX_KEYS];
    int key_count;
    char *dropped;                 /* last file dropped on the window (malloc'd) */
    bool events;                   /* anything happened since last taken */
    bool ui_ready;                 /* forward events to the ImGui wrapper */
} view_input;

/* Creates the GLFW window (no client API); fills err->message on failure. */
GLFWwindow *view_window_create(int width, int height, const char *title, view_input *in, nacre_error *err);
void view_window_destroy(GLFWwindow *w);
/* nacre_vulkan_interop.create_surface: `user` is the GLFWwindow. */
VkResult view_window_create_surface(void *user, VkInstance instance, VkSurfaceKHR *out);
/* GLFW's required instance extensions. */
const char *const *view_window_instance_extensions(uint32_t *count);
void view_input_take(view_input *in);  /* clears the per-frame deltas, keys and events */

/* ---- swapchain and presentation (swapchain.c) --------------------------------------- */
#define VIEW_MAX_IMAGES 8

typedef struct view_swap {
    VkPhysicalDevice physical;
    VkDevice device;
    VkQueue queue;
    uint32_t queue_family;
    VkSurfaceKHR surface;
    VkSwapchainKHR chain;
    VkFormat format;            /* of the swapchain images */
    VkFormat stage_format;      /* the sRGB image blitted into before a byte copy, or UNDEFINED */
    bool linear_ui;             /* the UI draws into an _SRGB target: style colours linearised */
    VkColorSpaceKHR color_space;
    VkPresentModeKHR present_mode;
    VkImageUsageFlags usage;
    VkExtent2D extent;
    uint32_t image_count, min_image_count;
    VkImage images[VIEW_MAX_IMAGES];
    VkImageView views[VIEW_MAX_IMAGES];
    VkFramebuffer framebuffers[VIEW_MAX_IMAGES];
    VkSemaphore rendered[VIEW_MAX_IMAGES];
    VkSemaphore acquired;
    VkRenderPass pass;
    VkCommandPool pool;
    VkCommandBuffer cmd;
    VkFence fence;
    bool fence_pending;
    VkImage stage;
    VkDeviceMemory stage_memory;
    VkBuffer readback;
    VkDeviceMemory readback_memory;
    VkDeviceSize readback_size;
    VkPhysicalDeviceMemoryProperties mem;
    bool stale;                 /* out of date or suboptimal: recreate before the next frame */
    bool presented;             /* the last view_swap_frame reached the screen */
} view_swap;

/* What to show: an image of the engine's, aspect-fitted and centred. */
typedef struct view_source {
    VkImage image;              /* VK_NULL_HANDLE: background only */
    VkImageLayout layout;
    VkFormat format;
    uint32_t width, height, layer;
} view_source;

typedef void (*view_draw_fn)(VkCommandBuffer cmd, void *user);

nacre_result view_swap_create(view_swap *s, nacre_context *ctx, bool prefer_immediate, nacre_error *err);
/* Recreates for the window's framebuffer size; *ok false while minimised (size 0). */
nacre_result view_swap_resize(view_swap *s, uint32_t width, uint32_t height, bool *ok, nacre_error *err);
/* Acquires, copies `src` in, lets `draw` record the UI inside the render pass, presents. With
 * `shot` non-NULL, also reads the finished image back as linear RGBA (alpha 1). Sets s->stale
 * when the swapchain must be recreated (the frame is then skipped or already presented). */
nacre_result view_swap_frame(view_swap *s, const view_source *src, view_draw_fn draw, void *user,
                             nacre_image *shot, nacre_error *err);
void view_swap_destroy(view_swap *s);

/* ---- orbit camera and light (camera.c) ---------------------------------------------- */
typedef struct view_camera {
    float yaw, pitch, distance;  /* distance 0: the engine's fit */
    float target[3];             /* pan */
    float light_yaw, light_pitch;
    float fit_distance, radius;  /* from the mesh bounds */
    float home[5];               /* yaw, pitch, distance, light yaw, light pitch */
} view_camera;

void view_camera_init(view_camera *c, const float view[3], int view_n, const float light[2]);
void view_camera_fit(view_camera *c, const nacre_mesh *mesh);  /* new mesh: new radius, no pan */
void view_camera_reset(view_camera *c);
/* Applies drags and scroll; returns true when the view or the light changed. */
bool view_camera_input(view_camera *c, view_input *in, int fb_height);
void view_camera_frame(const view_camera *c, nacre_frame_desc *out);

/* ---- file watching (reload.c) ------------------------------------------------------- */
typedef struct view_stamp {
    bool exists;
    struct timespec mtime;
    off_t size;
    ino_t ino;
} view_stamp;

typedef struct view_watch {
    char *paths[1 + 3 * NACRE_MAX_LAYERS]; /* the material file, then each texture once */
    view_stamp stamps[1 + 3 * NACRE_MAX_LAYERS];
    int count;
} view_watch;

/* Watches `material_path` and, when `m` is given, every texture it references. */
void view_watch_set(view_watch *w, const char *material_path, const nacre_material *m);
/* stat()s every file; true when any changed (appeared, vanished, new mtime, size or inode). */
bool view_watch_poll(view_watch *w);
void view_watch_free(view_watch *w);

/* ---- material files ------------------------------------------------------------------ */
/* Written, copied and their paths by the engine (nacre/material.h): save as is
 * nacre_material_write, the drawn copy nacre_material_copy. */
static inline char *view_dirname(const char *path) { return nacre_material_dir(path); }
static inline char *view_relative_path(const char *path, const char *dir)
{
    return nacre_material_relative_path(path, dir);
}

/* ---- the beating heart (pulse.c) ---------------------------------------------------- */
/* Scale factor of a gentle lub-dub at about 66 beats a minute, t in seconds. */
float view_pulse_scale(double t);
/* rest's vertices scaled by `s` about its bounds centre into out (uv density scales with it). */
void view_pulse_apply(const nacre_mesh *rest, float s, nacre_vertex *out);

/* ---- screenshots (screenshot.c) ----------------------------------------------------- */
/* The engine's last colour image, exactly what `nacre render` writes. */
nacre_result view_screenshot_engine(nacre_renderer *r, const char *path, nacre_error *err);
/* "<name>-view-<n>.png" in the current directory, the first that does not exist. */
void view_screenshot_default_name(const char *name, const char *suffix, char *out, size_t len);

/* ---- the viewer (viewer.c) and its panel (panel.c) --------------------------------- */
#define VIEW_FRAME_HISTORY 120
#define VIEW_PATH_MAX 1024

typedef enum view_origin { VIEW_FROM_FILE = 0, VIEW_FROM_PANEL = 1 } view_origin;

typedef struct view_state {
    const view_opts *opts;
    GLFWwindow *window;
    view_input input;
    nacre_context *ctx;
    view_swap swap;
    VkDescriptorPool ui_pool;
    bool ui, panel_visible;
    int ui_frames;                 /* frames still to draw for the UI to settle after input */

    char material_path[VIEW_PATH_MAX];
    char material_dir[VIEW_PATH_MAX];
    nacre_material *edit;          /* the last good file, plus the panel's edits */
    bool edit_dirty;               /* panel edits not saved */
    bool panel_sync;               /* refresh the panel's text fields from `edit` */
    char file_error[NACRE_ERROR_MESSAGE_MAX];
    char panel_error[NACRE_ERROR_MESSAGE_MAX];
    view_watch watch;
    double next_poll;
    unsigned reloads;

    bool hidden[NACRE_MAX_LAYERS];
    int solo;                      /* -1: none */
    int show_lightmap;             /* -1: the colour image, else this layer's light map */
    int render_scale;              /* 1, 2 or 4: render at 1/scale of the window */

    char mesh_name[VIEW_PATH_MAX];
    nacre_mesh *mesh;
    nacre_vertex *pulse;
    bool beat;
    double beat_t0;

    nacre_renderer *renderer;
    bool want_renderer;            /* material, mesh, size or display changed */
    view_origin want_origin;
    double next_rebuild;           /* throttles rebuilds from panel edits */
    double size_changed_at;
    bool need_render;              /* the engine must draw a frame */
    bool have_frame;

    view_camera cam;

    float frame_ms[VIEW_FRAME_HISTORY];
    int frame_i;
    double last_present, last_render_ms, last_gpu_ms, create_ms;
    uint32_t pass_runs[NACRE_STATS_MAX_PASSES];
    bool pass_ran[NACRE_STATS_MAX_PASSES];

    char save_path[VIEW_PATH_MAX];
    char message[VIEW_PATH_MAX + 128];
    double message_at;             /* when it was first shown (0: not yet) */
    char path_bufs[NACRE_MAX_LAYERS][3][512];
    bool shot, window_shot;
    unsigned frames;
} view_state;

/* Builds the panel (between vg_new_frame and vg_render). */
void view_panel(view_state *v);
void view_status_line(view_state *v, double now);
/* Material edits the panel makes go through these. */
void view_material_changed(view_state *v);        /* rebuild the renderer from v->edit */
bool view_layer_insert(view_state *v, int at);    /* a default layer at index `at` */
void view_layer_remove(view_state *v, int k);
bool view_save_as(view_state *v, const char *path);
bool view_set_mesh(view_state *v, const char *name_or_path);
void view_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
