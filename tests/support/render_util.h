/* Shared helpers for the GPU render tests (tests/test_render_*.c): one context per process,
 * rendering one frame into an image, inspecting images, and writing small generated textures
 * into the test scratch directory. */
#ifndef NACRE_RENDER_UTIL_H
#define NACRE_RENDER_UTIL_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/nacre.h"

/* Creates the test's single context (validation follows $NACRE_VALIDATE) and prints the device.
 * Exits 77 (skip) when there is no Vulkan device at all, 1 on any other failure. */
nacre_context *rt_context_create(void);
/* Checks the context saw no validation errors, then destroys it. */
void rt_context_finish(nacre_context *ctx);

/* "$NACRE_BINARY_DIR/test-scratch/<name>" (directory created); written into buf. */
const char *rt_scratch(char *buf, size_t len, const char *name);
char *rt_strdup(const char *s);
/* The sample materials (every .json in materials/ under the source tree), sorted, each path
 * malloc'ed (caller frees). Returns the count (at most max). */
int rt_list_materials(char **out, int max);
/* A file's name without its directory and extension ("materials/heart.json" -> "heart"),
 * written into buf: the case names of tests that run once per material. */
const char *rt_stem(char *buf, size_t len, const char *path);

/* A material file under the source tree and a built-in mesh, loaded; false (after a failed CHECK
 * with the message) when either fails, both then NULL or to be destroyed by the caller. */
bool rt_load(const char *material_rel, const char *builtin_mesh, nacre_material **m, nacre_mesh **mesh);

nacre_light rt_dir_light(float yaw_deg, float pitch_deg, float intensity, float r, float g, float b);
/* A w x h equirectangular environment (nacre/image.h's convention): `base` everywhere, `spot`
 * within `deg` degrees of (yaw, pitch). Free with nacre_image_free. */
nacre_image rt_make_env(int w, int h, float base, float spot, double yaw, double pitch, double deg);

/* Renders one frame of material on mesh and reads the image back. If keep is not NULL the
 * renderer is handed back there (caller destroys it), else it is destroyed. Returns false and
 * prints the engine's message on failure. */
bool rt_render(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, int w, int h,
               nacre_shading_path path, const nacre_frame_desc *frame, nacre_image *out,
               nacre_renderer **keep);

typedef struct rt_image_info {
    size_t pixels, covered;   /* covered: alpha > 0.5 */
    size_t nonfinite;         /* NaN/Inf channels over all pixels and all four channels */
    double min_rgb, max_rgb;  /* over covered pixels' finite RGB channels */
} rt_image_info;
rt_image_info rt_inspect(const nacre_image *img);
/* PSNR of `got` against `want` over the pixels both cover (alpha > 0.5; their count in
 * *covered), the peak the brightest channel of want; 200 when equal, 0 when none is covered. */
double rt_psnr(const nacre_image *got, const nacre_image *want, size_t *covered);
/* Counts non-finite channels of an image (all four channels). */
size_t rt_count_nonfinite(const nacre_image *img);

/* Writes a w x h texture; fn fills the RGBA (linear colour, linear alpha) at texel centre (u, v)
 * in [0,1). With `encoded` set, fn's RGB is taken as the wanted *stored* (encoded) values, as
 * for normal maps, which must reach the file unchanged. */
typedef void (*rt_texel_fn)(double u, double v, const void *user, float rgba[4]);
bool rt_write_texture(const char *path, int w, int h, bool encoded, rt_texel_fn fn, const void *user);

/* Copies a file byte for byte; false on any failure. */
bool rt_copy_file(const char *from, const char *to);
/* The largest channel difference between two images (INFINITY when their sizes differ or one
 * is missing). */
double rt_max_diff(const nacre_image *a, const nacre_image *b);

/* Short mode names for messages. */
const char *rt_mode_name(nacre_lighting l);

#endif
