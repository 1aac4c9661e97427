/* The nacre CLI's shared helpers: argument parsing and messages. Commands use only the
 * public API (nacre/nacre.h). */
#ifndef NACRE_CLI_H
#define NACRE_CLI_H

#include <stdbool.h>

#include "nacre/nacre.h"

/* Exit codes: 0 ok, 1 failure at run time, 2 bad command line. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

int cli_render(int argc, char **argv);
int cli_check(int argc, char **argv);
int cli_ref(int argc, char **argv);   /* NACRE_HAVE_REF */
int cli_bench(int argc, char **argv); /* NACRE_HAVE_REF */
int cli_view(int argc, char **argv);  /* NACRE_HAVE_VIEW */
int cli_phys(int argc, char **argv);  /* NACRE_HAVE_PHYS */
int cli_fit(int argc, char **argv);   /* NACRE_HAVE_PHYS */
int cli_unwrap(int argc, char **argv); /* NACRE_HAVE_PHYS (Blender) */

/* Every error the CLI prints goes through these, one form for each kind:
 * "nacre: <msg>" on stderr: usage errors as "nacre: CMD: ...", engine errors, warnings. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* cli_error, then returns `code`: `return cli_fail(CLI_USAGE, "render: ...", ...);`. */
int cli_fail(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A material file's error (nacre_material_load) alone, "file:line:col: message": the form
 * docs/materials.md promises and editors jump to. */
void cli_material_error(const nacre_error *err);
/* A warning when fitting the light maps to the picture hit a cap (nacre_lightmap_fit.capped):
 * the lighting is then coarser than the screen, and says how much. */
struct nacre_lightmap_fit;
void cli_lightmap_fit_warn(const char *cmd, struct nacre_lightmap_fit fit);
/* An argument no option of CMD took: the material, the first time; else a usage error (an
 * unknown option, a second material). Returns CLI_OK or CLI_USAGE. */
int cli_material_arg(const char *cmd, const char *arg, const char **material);
/* Parses "A,B[,C]" floats; returns how many were read (0 on a malformed string). */
int cli_parse_floats(const char *s, float *out, int max);
bool cli_parse_int(const char *s, int lo, int hi, int *out);
bool cli_parse_size(const char *s, int *w, int *h);
/* The options nacre render, ref and view share: the scene (mesh, image size, camera, light)
 * and, where the command takes them, the material overrides (mode, taps, light-map size). */
typedef struct cli_scene {
    const char *mesh, *mode; /* mode: NULL keeps the material's */
    int width, height;
    int taps, lm_size;       /* 0 keeps the material's */
    float view[3];           /* yaw, pitch degrees; distance metres when view_n == 3 */
    int view_n;
    float light[2];
    /* --shadows on|off (cli_shadows_option): every light's; DEFAULT keeps each light's own. */
    nacre_light_shadows shadows;
    /* Given on the command line (a scene file's own camera and lights give way to them; the
     * mesh and the overrides do not apply to a scene). */
    bool mesh_set, view_set, light_set, overrides_set;
} cli_scene;
/* nacre render's defaults: heart mesh, camera 0,15 at the fitted distance, light 35,40. */
cli_scene cli_scene_defaults(int width, int height);
/* Takes argv[*i] when it is a shared option (overrides: also --mode, --taps, --lightmap-size),
 * its value from argv[*i + 1], and moves *i past the value. Returns 1 when taken, 0 when the
 * option is not a shared one, CLI_USAGE (message printed as "CMD: ...") on a bad value. */
int cli_scene_option(const char *cmd, int argc, char **argv, int *i, bool overrides, cli_scene *s);
/* --shadows on|off (render, view, ref: the commands whose lights cast them), as cli_scene_option
 * takes its options: 1 taken, 0 not this option, CLI_USAGE after a message. */
int cli_shadows_option(const char *cmd, int argc, char **argv, int *i, cli_scene *s);
/* The overrides applied to a loaded material. */
void cli_scene_apply(const cli_scene *s, nacre_material *m);
/* The scene's mesh: a built-in name or a .gltf/.glb file. */
nacre_result cli_scene_mesh(const cli_scene *s, nacre_mesh **out, nacre_error *err);
/* --animate: the animations of mesh file `path` for `mesh` (made from it), and the clip `want`
 * names (an index or a name; NULL: the first). CLI_OK, or the error printed and CLI_USAGE (a
 * built-in mesh, an unknown clip) or CLI_FAIL (a file that will not load or has no animation). */
int cli_open_clip(const char *cmd, const char *path, const char *want, const nacre_mesh *mesh, nacre_anim **out,
                  uint32_t *clip);
/* The clip `want` names in `a` (the animations of `path`), as cli_open_clip picks it. */
int cli_clip_index(const char *cmd, const char *path, const char *want, const nacre_anim *a, uint32_t *clip);
/* The frame: the camera and one white directional light. */
nacre_frame_desc cli_scene_frame(const cli_scene *s);
/* A scene file's frame: its camera and lights (else nacre's defaults), with --view and --light
 * taking their place where given. Prints and returns CLI_USAGE when `s` has an option a scene
 * does not take (--mesh, --mode, --taps, --lightmap-size: the scene names its meshes and
 * materials). With scene or out NULL, checks the options only. */
struct nacre_scene;
int cli_scene_file_frame(const char *cmd, const cli_scene *s, const struct nacre_scene *scene, nacre_frame_desc *out);
/* --env FILE, --env-intensity X, --env-rotation DEG (nacre render and view): the option at argv[*i]
 * with its value, *i moved past it; 1 when taken, 0 when not one of them, CLI_USAGE after a
 * message on a bad value. cli_env_load projects the file into sh (zeros without --env). */
typedef struct cli_env {
    const char *path;
    float intensity, rotation;
} cli_env;
int cli_env_option(const char *cmd, int argc, char **argv, int *i, cli_env *e);
nacre_result cli_env_load(const cli_env *e, float sh[NACRE_ENV_SH][3], nacre_error *err);
/* The same into a frame: its SH terms and, with `spec` (freed by the caller), the prefiltered
 * radiance that frame->env_specular then points at, with the option's intensity and rotation. */
nacre_result cli_env_frame(const cli_env *e, nacre_frame_desc *frame, nacre_env_specular *spec, nacre_error *err);

/* --tonemap none|neutral|aces|agx and --exposure EV (nacre render's PNG, nacre view's window):
 * 1 when taken, 0 when not one of them, CLI_USAGE after a message on a bad value. */
typedef struct cli_look {
    nacre_tonemap tonemap;
    double exposure;
    bool tonemap_set, exposure_set; /* given: a scene file's keys give way */
} cli_look;
int cli_look_option(const char *cmd, int argc, char **argv, int *i, cli_look *l);

/* --background env|transparent|R,G,B (nacre render): 1 when taken (into bg), 0 when not it,
 * CLI_USAGE after a message on a bad value. cli_background_apply puts it behind img: the
 * environment's file is read again (env_path: --env's, else a scene's), the camera from frame
 * and the bounds. */
int cli_background_option(const char *cmd, int argc, char **argv, int *i, nacre_background *bg);
nacre_result cli_background_apply(const nacre_background *bg, const char *env_path, float env_intensity,
                                  float env_rotation, const nacre_frame_desc *frame, const float bounds_min[3],
                                  const float bounds_max[3], nacre_image *img, nacre_error *err);

/* True when path ends in .png or .exr (any case): the formats the image writers know. */
bool cli_png_or_exr(const char *path);
/* True when path ends in .exr (any case): linear scene-referred output, no tone map. */
bool cli_is_exr(const char *path);

/* nacre phys and nacre fit (cli_phys.c): --tolerance, --samples, --max-samples and --medium
 * VALUE into set: 1 when `a` is one of them, 0 when not, CLI_USAGE after a message when VALUE is
 * bad. Then the check of the whole: CLI_OK, or CLI_USAGE after a message. */
struct phys_settings;
int cli_phys_setting(const char *cmd, const char *a, const char *v, struct phys_settings *set);
int cli_phys_settings_check(const char *cmd, const struct phys_settings *set);

/* Log callback: validation errors always go to stderr; warnings when user != NULL (verbose). */
void cli_log(void *user, nacre_log_level level, const char *msg);

#endif
