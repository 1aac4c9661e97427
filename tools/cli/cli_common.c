#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "nacre/scene.h"

static void say(const char *fmt, va_list ap)
{
    fputs("nacre: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    say(fmt, ap);
    va_end(ap);
}

int cli_fail(int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    say(fmt, ap);
    va_end(ap);
    return code;
}

void cli_material_error(const nacre_error *err) { fprintf(stderr, "%s\n", err->message); }

void cli_lightmap_fit_warn(const char *cmd, nacre_lightmap_fit fit)
{
    if (!fit.capped) return;
    cli_error("%s: warning: light maps held to %d^2 (at most %d a side, %d texels x layers in all): %.2f texels per "
              "pixel in the default view where %.0f^2 would give one; the lighting is coarser than the screen "
              "(--lightmap-size, or a scene's texel_density, sets it)",
              cmd, fit.side, NACRE_SCENE_LIGHTMAP_MAX, NACRE_SCENE_LIGHTMAP_LAYER_TEXELS, fit.texels_per_pixel,
              fit.wanted);
}

int cli_material_arg(const char *cmd, const char *arg, const char **material)
{
    if (arg[0] == '-' && arg[1])
        return cli_fail(CLI_USAGE, "%s: unknown option \"%s\" (try nacre %s --help)", cmd, arg, cmd);
    if (*material)
        return cli_fail(CLI_USAGE, "%s: one material at a time (got \"%s\" and \"%s\")", cmd, *material, arg);
    *material = arg;
    return CLI_OK;
}

int cli_parse_floats(const char *s, float *out, int max)
{
    int n = 0;
    const char *p = s;
    while (n < max) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v)) return 0;
        out[n++] = (float)v;
        if (*end == '\0') return n;
        if (*end != ',') return 0;
        p = end + 1;
    }
    return 0; /* more values than allowed */
}

bool cli_parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE || v < lo || v > hi) return false;
    *out = (int)v;
    return true;
}

bool cli_parse_size(const char *s, int *w, int *h)
{
    char buf[64];
    if (strlen(s) >= sizeof buf) return false;
    strcpy(buf, s);
    char *x = strchr(buf, 'x');
    if (!x) x = strchr(buf, 'X');
    if (!x) return false;
    *x = '\0';
    return cli_parse_int(buf, 1, 16384, w) && cli_parse_int(x + 1, 1, 16384, h);
}

void cli_log(void *user, nacre_log_level level, const char *msg)
{
    if (level == NACRE_LOG_VALIDATION_ERROR) fprintf(stderr, "nacre: validation error: %s\n", msg);
    else if (user) fprintf(stderr, "nacre: %s: %s\n", level == NACRE_LOG_WARNING ? "warning" : "info", msg);
}

cli_scene cli_scene_defaults(int width, int height)
{
    return (cli_scene){.mesh = "heart", .width = width, .height = height, .view = {0, 15, 0}, .view_n = 2,
                       .light = {35, 40}};
}

static bool is_power_of_two(int v) { return v > 0 && (v & (v - 1)) == 0; }

int cli_scene_option(const char *cmd, int argc, char **argv, int *i, bool overrides, cli_scene *s)
{
    static const char *const shared[] = {"--size", "--mesh", "--view", "--light"};
    static const char *const over[] = {"--mode", "--taps", "--lightmap-size"};
    const char *a = argv[*i];
    bool known = false;
    for (int k = 0; k < 4; ++k) known |= !strcmp(a, shared[k]);
    for (int k = 0; k < 3 && overrides; ++k) known |= !strcmp(a, over[k]);
    if (!known) return 0;
    if (*i + 1 >= argc) return cli_fail(CLI_USAGE, "%s: %s needs a value", cmd, a);
    const char *v = argv[++*i];
    s->mesh_set |= !strcmp(a, "--mesh");
    s->view_set |= !strcmp(a, "--view");
    s->light_set |= !strcmp(a, "--light");
    s->overrides_set |= !strcmp(a, "--mode") || !strcmp(a, "--taps") || !strcmp(a, "--lightmap-size");
    if (!strcmp(a, "--mesh")) s->mesh = v;
    else if (!strcmp(a, "--size")) {
        if (!cli_parse_size(v, &s->width, &s->height)) {
            return cli_fail(CLI_USAGE, "%s: --size wants WxH with each side 1..16384, got \"%s\"", cmd, v);
        }
    } else if (!strcmp(a, "--view")) {
        s->view_n = cli_parse_floats(v, s->view, 3);
        if (s->view_n < 2 || (s->view_n == 3 && !(s->view[2] > 0))) {
            return cli_fail(CLI_USAGE,
                            "%s: --view wants YAW,PITCH[,DISTANCE] in degrees and metres (distance > 0), got \"%s\"",
                            cmd, v);
        }
    } else if (!strcmp(a, "--light")) {
        if (cli_parse_floats(v, s->light, 2) != 2) {
            return cli_fail(CLI_USAGE, "%s: --light wants YAW,PITCH in degrees, got \"%s\"", cmd, v);
        }
    } else if (!strcmp(a, "--mode")) {
        nacre_lighting l;
        if (!nacre_lighting_from_name(v, &l)) {
            return cli_fail(CLI_USAGE, "%s: --mode wants lightmap, normal-taps or blurred-normal, got \"%s\"", cmd, v);
        }
        s->mode = v;
    } else if (!strcmp(a, "--taps")) {
        int t = 0;
        if (!cli_parse_int(v, 1, 64, &t) || (t != 1 && t != 4 && t != 8 && t != 12 && t != 16 && t != 32 && t != 64)) {
            return cli_fail(CLI_USAGE, "%s: --taps wants 1, 4, 8, 12, 16, 32 or 64, got \"%s\"", cmd, v);
        }
        s->taps = t;
    } else {
        if (!cli_parse_int(v, 16, 4096, &s->lm_size) || !is_power_of_two(s->lm_size)) {
            return cli_fail(CLI_USAGE, "%s: --lightmap-size wants a power of two from 16 to 4096, got \"%s\"", cmd, v);
        }
    }
    return 1;
}

void cli_scene_apply(const cli_scene *s, nacre_material *m)
{
    if (s->mode) nacre_lighting_from_name(s->mode, &m->lighting);
    if (s->taps) m->taps = s->taps;
    if (s->lm_size) m->lightmap_size = s->lm_size;
}

nacre_result cli_scene_mesh(const cli_scene *s, nacre_mesh **out, nacre_error *err)
{
    return nacre_mesh_is_builtin(s->mesh) ? nacre_mesh_create_builtin(s->mesh, out, err) : nacre_mesh_load(s->mesh, out, err);
}

int cli_clip_index(const char *cmd, const char *path, const char *want, const nacre_anim *a, uint32_t *clip)
{
    const uint32_t n = nacre_anim_clip_count(a);
    int index = -1;
    if (n == 0) return cli_fail(CLI_FAIL, "%s: %s has no animations to play", cmd, path);
    if (!want) index = 0;
    else if (cli_parse_int(want, 0, (int)n - 1, &index)) {
    } else
        for (uint32_t c = 0; c < n && index < 0; c++)
            if (!strcmp(nacre_anim_clip_name(a, c), want)) index = (int)c;
    if (index < 0)
        return cli_fail(CLI_USAGE, "%s: --clip %s: %s has %u animations (0..%u) and none by that name", cmd, want, path, n,
                        n - 1);
    *clip = (uint32_t)index;
    return CLI_OK;
}

int cli_open_clip(const char *cmd, const char *path, const char *want, const nacre_mesh *mesh, nacre_anim **out,
                  uint32_t *clip)
{
    *out = NULL, *clip = 0;
    if (nacre_mesh_is_builtin(path))
        return cli_fail(CLI_USAGE, "%s: --animate plays a .gltf/.glb file's animation, and the built-in %s has none "
                                   "(the beating heart: --mesh materials/heart_beat.gltf)", cmd, path);
    nacre_error err = {0};
    if (nacre_anim_load(path, mesh, out, &err) != NACRE_OK) return cli_fail(CLI_FAIL, "%s", err.message);
    int rc = cli_clip_index(cmd, path, want, *out, clip);
    if (rc != CLI_OK) {
        nacre_anim_destroy(*out);
        *out = NULL;
    }
    return rc;
}

int cli_shadows_option(const char *cmd, int argc, char **argv, int *i, cli_scene *s)
{
    if (strcmp(argv[*i], "--shadows")) return 0;
    if (*i + 1 >= argc) return cli_fail(CLI_USAGE, "%s: --shadows needs a value", cmd);
    const char *v = argv[++*i];
    if (!strcmp(v, "on")) s->shadows = NACRE_SHADOWS_ON;
    else if (!strcmp(v, "off")) s->shadows = NACRE_SHADOWS_OFF;
    else return cli_fail(CLI_USAGE, "%s: --shadows wants on or off, got \"%s\"", cmd, v);
    return 1;
}

nacre_frame_desc cli_scene_frame(const cli_scene *s)
{
    nacre_frame_desc fd = {.camera = {.yaw_deg = s->view[0], .pitch_deg = s->view[1],
                                      .distance = s->view_n == 3 ? s->view[2] : 0},
                           .light_count = 1,
                           .lights[0] = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1}};
    nacre_light_direction(s->light[0], s->light[1], fd.lights[0].direction);
    fd.lights[0].shadows = s->shadows;
    return fd;
}

int cli_scene_file_frame(const char *cmd, const cli_scene *s, const nacre_scene *scene, nacre_frame_desc *out)
{
    if (s->mesh_set)
        return cli_fail(CLI_USAGE, "%s: --mesh does not apply to a scene file: the scene names its meshes", cmd);
    if (s->overrides_set)
        return cli_fail(CLI_USAGE,
                        "%s: --mode, --taps and --lightmap-size do not apply to a scene file: edit the materials it "
                        "names (light-map sizes follow each object's texel_density, docs/scenes.md)",
                        cmd);
    if (!scene || !out) return CLI_OK; /* the options alone */
    nacre_frame_desc cli = cli_scene_frame(s);
    *out = scene->frame;
    if (!scene->has_camera || s->view_set) out->camera = cli.camera;
    if (!scene->has_lights || s->light_set) {
        out->light_count = cli.light_count;
        memcpy(out->lights, cli.lights, sizeof out->lights);
    }
    for (int i = 0; i < out->light_count && s->shadows != NACRE_SHADOWS_DEFAULT; ++i) out->lights[i].shadows = s->shadows;
    return CLI_OK;
}

int cli_env_option(const char *cmd, int argc, char **argv, int *i, cli_env *e)
{
    const char *a = argv[*i];
    if (strcmp(a, "--env") && strcmp(a, "--env-intensity") && strcmp(a, "--env-rotation")) return 0;
    if (*i + 1 >= argc) return cli_fail(CLI_USAGE, "%s: %s needs a value", cmd, a);
    const char *v = argv[++*i];
    if (!strcmp(a, "--env")) e->path = v;
    else if (!strcmp(a, "--env-intensity")) {
        if (cli_parse_floats(v, &e->intensity, 1) != 1 || e->intensity < 0 || e->intensity > 1e6)
            return cli_fail(CLI_USAGE, "%s: --env-intensity wants a number from 0 to 1e6, got \"%s\"", cmd, v);
    } else if (cli_parse_floats(v, &e->rotation, 1) != 1 || fabsf(e->rotation) > 36000) {
        return cli_fail(CLI_USAGE, "%s: --env-rotation wants degrees, got \"%s\"", cmd, v);
    }
    return 1;
}

/* --env's file read once into the SH terms and, with spec, its prefiltered radiance. */
static nacre_result cli_env_frame_parts(const cli_env *e, float sh[NACRE_ENV_SH][3], nacre_env_specular *spec,
                                        nacre_error *err)
{
    memset(sh, 0, sizeof(float) * NACRE_ENV_SH * 3);
    if (!e->path) return NACRE_OK;
    nacre_image env = {0};
    nacre_result r = nacre_image_read(e->path, &env, err);
    if (r == NACRE_OK) r = nacre_env_irradiance_sh(&env, e->intensity, e->rotation, sh, err);
    if (r == NACRE_OK && spec) r = nacre_env_specular_make(&env, spec, err);
    nacre_image_free(&env);
    if (r != NACRE_OK && err) {
        char msg[NACRE_ERROR_MESSAGE_MAX];
        snprintf(msg, sizeof msg, "--env %.200s: %.800s", e->path, err->message);
        snprintf(err->message, sizeof err->message, "%s", msg);
    }
    return r;
}

nacre_result cli_env_load(const cli_env *e, float sh[NACRE_ENV_SH][3], nacre_error *err)
{
    return cli_env_frame_parts(e, sh, NULL, err);
}

nacre_result cli_env_frame(const cli_env *e, nacre_frame_desc *frame, nacre_env_specular *spec, nacre_error *err)
{
    nacre_result r = cli_env_frame_parts(e, frame->env_sh, e->path ? spec : NULL, err);
    if (r == NACRE_OK && e->path && spec) {
        frame->env_specular = spec;
        frame->env_intensity = e->intensity, frame->env_rotation_deg = e->rotation;
    }
    return r;
}

static const char *extension(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return !dot || (slash && dot < slash) ? "" : dot;
}

bool cli_png_or_exr(const char *path)
{
    return !strcasecmp(extension(path), ".png") || !strcasecmp(extension(path), ".exr");
}

bool cli_is_exr(const char *path) { return !strcasecmp(extension(path), ".exr"); }

int cli_look_option(const char *cmd, int argc, char **argv, int *i, cli_look *l)
{
    bool tm = !strcmp(argv[*i], "--tonemap");
    if (!tm && strcmp(argv[*i], "--exposure")) return 0;
    if (*i + 1 >= argc) return cli_fail(CLI_USAGE, "%s: %s needs a value", cmd, argv[*i]);
    const char *v = argv[++*i];
    float ev;
    if (tm) {
        if (!nacre_tonemap_from_name(v, &l->tonemap))
            return cli_fail(CLI_USAGE, "%s: --tonemap wants none, neutral, aces or agx, got \"%s\"", cmd, v);
        l->tonemap_set = true;
    } else {
        if (cli_parse_floats(v, &ev, 1) != 1 || ev < -20 || ev > 20)
            return cli_fail(CLI_USAGE, "%s: --exposure wants EV from -20 to 20, got \"%s\"", cmd, v);
        l->exposure = ev, l->exposure_set = true;
    }
    return 1;
}

int cli_background_option(const char *cmd, int argc, char **argv, int *i, nacre_background *bg)
{
    if (strcmp(argv[*i], "--background")) return 0;
    if (*i + 1 >= argc) return cli_fail(CLI_USAGE, "%s: --background needs a value", cmd);
    const char *v = argv[++*i];
    float c[3];
    if (!strcmp(v, "env")) bg->kind = NACRE_BACKGROUND_ENV;
    else if (!strcmp(v, "transparent")) bg->kind = NACRE_BACKGROUND_TRANSPARENT;
    else if (cli_parse_floats(v, c, 3) == 3 && c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] <= 1e6 && c[1] <= 1e6 &&
             c[2] <= 1e6) {
        bg->kind = NACRE_BACKGROUND_COLOR;
        memcpy(bg->color, c, sizeof c);
    } else {
        return cli_fail(CLI_USAGE, "%s: --background wants env, transparent or R,G,B (linear, 0 or more), got \"%s\"", cmd, v);
    }
    return 1;
}

nacre_result cli_background_apply(const nacre_background *bg, const char *env_path, float env_intensity,
                                  float env_rotation, const nacre_frame_desc *frame, const float bounds_min[3],
                                  const float bounds_max[3], nacre_image *img, nacre_error *err)
{
    nacre_background b = *bg;
    nacre_image env = {0};
    if (b.kind == NACRE_BACKGROUND_ENV) {
        if (!env_path) {
            if (err) snprintf(err->message, sizeof err->message, "--background env needs an environment (--env FILE, or a scene's)");
            return NACRE_ERROR_INVALID_ARGUMENT;
        }
        nacre_result r = nacre_image_read(env_path, &env, err);
        if (r != NACRE_OK) return r;
        b.env = &env, b.env_intensity = env_intensity, b.env_rotation_deg = env_rotation;
    }
    float vp[16], eye[3];
    nacre_camera_eval(&frame->camera, bounds_min, bounds_max, img->width, img->height, vp, eye);
    nacre_result r = nacre_image_background(img, &b, vp, err);
    nacre_image_free(&env);
    return r;
}
