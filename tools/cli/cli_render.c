/* nacre render MATERIAL|SCENE: headless render to PNG/EXR, with per-pass GPU stats. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_animate.h"
#include "nacre/util.h"
#include "cli_progress.h"
#include "nacre/scene.h"

/* What the first frame computes: ", light maps 512^2" (the largest), or "". */
static const char *lm_side(const nacre_material *m, const nacre_scene *scene)
{
    static char buf[48];
    int side = nacre_material_uses_lightmaps(m) ? m->lightmap_size : 0;
    for (uint32_t i = 0; scene && i < scene->object_count; ++i) {
        const nacre_material *om = scene->objects[i].material;
        if (nacre_material_uses_lightmaps(om) && om->lightmap_size > side) side = om->lightmap_size;
    }
    if (side) snprintf(buf, sizeof buf, " (light maps up to %d^2)", side);
    else buf[0] = '\0';
    return buf;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre render MATERIAL [options]\n"
            "       nacre render SCENE.json [options]\n"
            "\n"
            "A scene file (docs/scenes.md) names its meshes, materials, and optionally its camera\n"
            "and lights; --view and --light replace those, and --mesh, --mode, --taps and\n"
            "--lightmap-size do not apply to it.\n"
            "\n"
            "  -o, --output FILE       image to write: .png (8-bit sRGB) or .exr (half float, linear);\n"
            "                          default: the material's (or scene file's) name + .png in the\n"
            "                          current directory\n"
            "  --size WxH              image size in pixels (default 512x512)\n"
            "  --mesh NAME|FILE        sphere, plane, cube, heart (default) or a .gltf/.glb file\n"
            "  --view YAW,PITCH[,DIST] orbit camera in degrees (default 0,15), distance in metres\n"
            "                          (default: fit the mesh)\n"
            "  --light YAW,PITCH       directional light, degrees, same convention (default 35,40)\n"
            "  --shadows on|off        every light's shadow maps (default: each light's own \"shadows\",\n"
            "                          on; a lone convex mesh casts none, docs/lookdev.md)\n"
            "  --mode MODE             lightmap | normal-taps | blurred-normal (default: the material's)\n"
            "  --taps N                Poisson taps: 1, 4, 8, 12, 16, 32 or 64 (default: the material's)\n"
            "  --lightmap-size N       light map texels per side, power of two 16..4096 (default: the\n"
            "                          material's; on a .gltf/.glb file, the smallest at which the\n"
            "                          default view's median pixel covers a light-map texel, at most\n"
            "                          2048: docs/scenes.md)\n"
            "  --path PATH             auto | fragment | compute: where the composite runs (default auto:\n"
            "                          fragment on CPU devices, compute on GPUs)\n"
            "  --tonemap OP            none | neutral | aces | agx: the PNG's display transform (default\n"
            "                          neutral, Khronos PBR Neutral; docs/lookdev.md); EXR stays linear\n"
            "  --exposure EV           scales the PNG's light by 2^EV before the tone map (default 0)\n"
            "  --env FILE              environment light: an equirectangular .exr or .hdr of radiance;\n"
            "                          its diffuse part as 9 SH terms through the layers, its specular\n"
            "                          prefiltered (GGX, split sum) on the outer surface (docs/lookdev.md)\n"
            "  --env-intensity X       the environment's radiance times X (default 1)\n"
            "  --env-rotation DEG      the environment turned about +Y (default 0)\n"
            "  --background BG         env | transparent | R,G,B (linear): behind the objects (default\n"
            "                          a scene's \"background\", else transparent, alpha 0; env needs\n"
            "                          --env or a scene's environment)\n"
            "  --aa N                  anti-aliasing: N samples per pixel, 1, 4, 9 or 16 (default 1),\n"
            "                          supersampled and box-filtered; edges get fractional alpha\n"
            "  --frames N              render N frames, the camera orbiting 360 degrees when N > 1;\n"
            "                          prints the median GPU frame time; the image is the last frame\n"
            "  --animate               play the mesh file's animation (its first clip, or --clip) over\n"
            "                          the frames instead of orbiting: frame f of N at f/N of the clip,\n"
            "                          posed on the GPU, the light maps recomputed every frame; for a\n"
            "                          scene, every glTF object with animations on its own clip at\n"
            "                          f/N of the longest (docs/scenes.md)\n"
            "  --clip N|NAME           which of the file's animations --animate plays (default 0)\n"
            "  --skin gpu|cpu          --animate's posing: the GPU's skin pass (default) or the CPU's\n"
            "                          (the reference; its vertices uploaded every frame)\n"
            "  --stats FILE.json       write passes (GPU ms), targets (bytes), variants, textures\n"
            "  --validate              Khronos validation + synchronization validation; any error\n"
            "                          makes the exit status 1 (also NACRE_VALIDATE=1)\n"
            "  --device SUBSTRING      pick the Vulkan device by name (also NACRE_DEVICE)\n"
            "  --list-devices          print the Vulkan devices and exit\n"
            "  --verbose               print validation warnings too\n"
            "  --progress              progress lines on stderr for work past two seconds even when\n"
            "                          stderr is not a terminal (on a terminal they are printed anyway)\n"
            "\n"
            "The output is written to a temporary file and renamed, so a failed run never leaves a\n"
            "half-written or clobbered image.\n");
}

typedef struct render_opts {
    const char *material, *output, *stats, *device;
    cli_scene scene;
    int frames;
    const char *clip; /* --clip: an index or a name */
    int samples;
    cli_env env;
    nacre_background background;
    bool background_set; /* given: a scene's "background" gives way */
    cli_look look; /* --tonemap, --exposure */
    nacre_shading_path path;
    bool animate, validate, verbose, list_devices, progress;
    bool skin_cpu, skin_set; /* --skin cpu; --skin given */
} render_opts;

static int parse(int argc, char **argv, render_opts *o)
{
    *o = (render_opts){.scene = cli_scene_defaults(512, 512), .frames = 1, .samples = 1, .env = {.intensity = 1}};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        int taken = cli_scene_option("render", argc, argv, &i, true, &o->scene);
        if (!taken) taken = cli_shadows_option("render", argc, argv, &i, &o->scene);
        if (!taken) taken = cli_env_option("render", argc, argv, &i, &o->env);
        if (!taken && (taken = cli_background_option("render", argc, argv, &i, &o->background)) == 1)
            o->background_set = true;
        if (!taken) taken = cli_look_option("render", argc, argv, &i, &o->look);
        if (taken == CLI_USAGE) return CLI_USAGE;
        if (taken) continue;
        bool flag = !strcmp(a, "--validate") || !strcmp(a, "--verbose") || !strcmp(a, "--list-devices") ||
                    !strcmp(a, "--progress") || !strcmp(a, "--animate");
        if (a[0] == '-' && a[1] && !flag && i + 1 >= argc) return cli_fail(CLI_USAGE, "render: %s needs a value", a);
        const char *v = flag ? NULL : argv[i + 1];
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) o->output = v, ++i;
        else if (!strcmp(a, "--path")) {
            if (!strcmp(v, "auto")) o->path = NACRE_PATH_AUTO;
            else if (!strcmp(v, "fragment")) o->path = NACRE_PATH_FRAGMENT;
            else if (!strcmp(v, "compute")) o->path = NACRE_PATH_COMPUTE;
            else {
                return cli_fail(CLI_USAGE, "render: --path wants auto, fragment or compute, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--frames")) {
            if (!cli_parse_int(v, 1, 100000, &o->frames)) {
                return cli_fail(CLI_USAGE, "render: --frames wants a count from 1 to 100000, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--aa")) {
            if (!cli_parse_int(v, 1, 16, &o->samples) ||
                (o->samples != 1 && o->samples != 4 && o->samples != 9 && o->samples != 16))
                return cli_fail(CLI_USAGE, "render: --aa wants 1, 4, 9 or 16 samples per pixel, got \"%s\"", v);
            ++i;
        } else if (!strcmp(a, "--stats")) o->stats = v, ++i;
        else if (!strcmp(a, "--device")) o->device = v, ++i;
        else if (!strcmp(a, "--clip")) o->clip = v, ++i;
        else if (!strcmp(a, "--skin")) {
            if (strcmp(v, "gpu") && strcmp(v, "cpu")) return cli_fail(CLI_USAGE, "render: --skin wants gpu or cpu, got \"%s\"", v);
            o->skin_cpu = !strcmp(v, "cpu"), o->skin_set = true, ++i;
        }
        else if (!strcmp(a, "--animate")) o->animate = true;
        else if (!strcmp(a, "--validate")) o->validate = true;
        else if (!strcmp(a, "--verbose")) o->verbose = true;
        else if (!strcmp(a, "--list-devices")) o->list_devices = true;
        else if (!strcmp(a, "--progress")) o->progress = true;
        else if (cli_material_arg("render", a, &o->material) != CLI_OK) return CLI_USAGE;
    }
    if (!o->material && !o->list_devices) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (o->clip && !o->animate) return cli_fail(CLI_USAGE, "render: --clip needs --animate");
    if (o->skin_set && !o->animate) return cli_fail(CLI_USAGE, "render: --skin needs --animate");
    return CLI_OK;
}

int cli_render(int argc, char **argv)
{
    render_opts o;
    int rc = parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;

    char default_out[512];
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    nacre_scene *scene = NULL;
    nacre_frame_desc fd = {0};
    nacre_env_specular env_spec = {0};
    nacre_context *ctx = NULL;
    nacre_renderer *r = NULL;
    nacre_image img = {0};
    static cli_anim anim; /* large: not on the stack */
    memset(&anim, 0, sizeof anim);
    rc = CLI_FAIL;

    if (o.output && !cli_png_or_exr(o.output)) {
        return cli_fail(CLI_USAGE, "render: output \"%s\" must end in .png or .exr", o.output);
    }
    if (!o.list_devices) cli_progress_start("render", o.progress);
    if (!o.list_devices && nacre_scene_file_is_scene(o.material)) {
        if ((rc = cli_scene_file_frame("render", &o.scene, NULL, NULL)) != CLI_OK) goto done;
        rc = CLI_FAIL;
        cli_progress_stage("loading %s", o.material);
        if (nacre_scene_load(o.material, &scene, &err) != NACRE_OK) {
            cli_material_error(&err);
            rc = CLI_FAIL;
            goto done;
        }
        cli_scene_file_frame("render", &o.scene, scene, &fd);
        cli_lightmap_fit_warn("render", nacre_scene_fit_lightmaps(scene, o.scene.width, o.scene.height));
        if (o.animate && (rc = cli_anim_open_scene(&anim, "render", scene, o.clip)) != CLI_OK) goto done;
        rc = CLI_FAIL;
        if (!o.output) {
            const char *base = strrchr(o.material, '/');
            snprintf(default_out, sizeof default_out, "%s", base ? base + 1 : o.material);
            char *dot = strrchr(default_out, '.');
            if (dot) *dot = 0;
            strncat(default_out, ".png", sizeof default_out - strlen(default_out) - 1);
            o.output = default_out;
        }
    } else if (!o.list_devices) {
        cli_progress_stage("loading %s", o.material);
        if (nacre_material_load(o.material, &m, &err) != NACRE_OK) {
            cli_material_error(&err);
            goto done;
        }
        cli_scene_apply(&o.scene, m);
        if (!o.output) {
            snprintf(default_out, sizeof default_out, "%s.png", m->name && *m->name ? m->name : "nacre");
            o.output = default_out;
        }
        cli_progress_stage("loading mesh %s", o.scene.mesh);
        if (cli_scene_mesh(&o.scene, &mesh, &err) != NACRE_OK) {
            cli_error("%s", err.message);
            goto done;
        }
        /* The light maps as fine as the picture's pixels in the default view, as in a scene, on
         * a built-in mesh too (nacre view sizes them so, and its screenshots equal these
         * pictures); --lightmap-size keeps a size. */
        if (!o.scene.lm_size && nacre_material_uses_lightmaps(m)) {
            nacre_lightmap_fit lf = nacre_mesh_fit_lightmap(mesh, m->layer_count, o.scene.width, o.scene.height);
            m->lightmap_size = lf.side;
            cli_lightmap_fit_warn("render", lf);
        }
        fd = cli_scene_frame(&o.scene);
        if (o.animate && (rc = cli_anim_open_mesh(&anim, "render", o.scene.mesh, o.clip, mesh)) != CLI_OK) goto done;
        rc = CLI_FAIL;
    }
    if (o.env.path && !o.list_devices) {
        cli_progress_stage("loading environment %s", o.env.path);
        if (cli_env_frame(&o.env, &fd, &env_spec, &err) != NACRE_OK) {
            cli_error("%s", err.message);
            goto done;
        }
    }
    nacre_context_desc cd = {.device = o.device, .validate = o.validate, .log = cli_log,
                             .log_user = o.verbose ? (void *)&o : NULL};
    if (nacre_context_create(&cd, &ctx, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    if (o.list_devices) {
        char buf[4096];
        nacre_context_list_devices(ctx, buf, sizeof buf);
        fputs(buf, stdout);
        rc = CLI_OK;
        goto done;
    }
    cli_progress_stage("making the renderer (pipelines, textures)");
    nacre_renderer_desc rd = {.material = m, .mesh = mesh, .scene = scene, .width = o.scene.width,
                              .height = o.scene.height, .samples = o.samples,
                              .path = o.path};
    if (nacre_renderer_create(ctx, &rd, &r, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    if (anim.count) cli_anim_attach(&anim, r, !o.skin_cpu);
    float yaw0 = fd.camera.yaw_deg;
    for (int f = 0; f < o.frames; ++f) {
        /* The orbit; a placed camera (a scene's) stays where it is; an animation plays instead. */
        if (anim.count && !cli_anim_frame(&anim, r, f, o.frames)) goto done;
        if (o.frames > 1 && !fd.camera.placed && !anim.count) fd.camera.yaw_deg = yaw0 + 360.0f * (float)f / (float)o.frames;
        if (f == 0) cli_progress_stage("rendering%s", lm_side(m, scene));
        else cli_progress_stage("rendering frame %d of %d", f + 1, o.frames);
        if (nacre_renderer_render(r, &fd, &err) != NACRE_OK) {
            cli_error("%s", err.message);
            goto done;
        }
    }
    cli_progress_stage("writing %s", o.output);
    char kept[1200];
    snprintf(kept, sizeof kept, "%s as it was", o.output);
    nacre_interrupt_set_kept(kept);
    if (nacre_renderer_read_image(r, &img, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    /* The background, in linear light (the tone map takes it with the objects): --background,
     * else the scene's; of --env's environment, else the scene's. */
    const char *env_path = o.env.path ? o.env.path : scene && scene->has_environment ? scene->env_map : NULL;
    const nacre_background *bg = o.background_set || !scene || !scene->has_background ? &o.background : &scene->background;
    if (cli_background_apply(bg, env_path, o.env.path ? o.env.intensity : fd.env_intensity,
                             o.env.path ? o.env.rotation : fd.env_rotation_deg, &fd, scene ? scene->bounds_min : mesh->bounds_min,
                             scene ? scene->bounds_max : mesh->bounds_max, &img, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    /* PNG is display-referred: the scene file's transform unless the command line gives one. */
    if (!cli_is_exr(o.output)) {
        nacre_tonemap tm = o.look.tonemap_set || !scene || !scene->has_tonemap ? o.look.tonemap : scene->tonemap;
        double ev = o.look.exposure_set || !scene || !scene->has_exposure ? o.look.exposure : scene->exposure;
        nacre_image_tonemap(&img, tm, ev);
    }
    if (nacre_image_write(o.output, &img, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    const nacre_stats *s = nacre_renderer_stats(r);
    snprintf(kept, sizeof kept, "%s written, %s as it was", o.output, o.stats ? o.stats : "no stats");
    nacre_interrupt_set_kept(kept);
    if (o.stats && nacre_stats_write_json(s, o.stats, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    printf("%s: %dx%d, %d layers, %s, %s path on %s", o.output, o.scene.width, o.scene.height, s->layer_count, s->lighting, s->path,
           s->device);
    if (o.frames > 1) printf(", median GPU frame %.3f ms over %d frames", nacre_stats_median_frame_ms(s), o.frames);
    else printf(", GPU frame %.3f ms", s->frame_ms[0]);
    if (anim.count == 1 && !scene)
        printf(", clip %u (%s, %.3g s)", anim.item[0].clip, nacre_anim_clip_name(anim.item[0].anim, anim.item[0].clip),
               anim.span);
    else if (anim.count)
        printf(", %u animated objects over %.3g s", anim.count, anim.span);
    if (anim.count)
        printf(" posed %s in %.3f ms of CPU a frame (median%s)", cli_anim_gpu_count(&anim) ? "on the GPU" : "on the CPU",
               cli_anim_median_pose_ms(&anim), cli_anim_gpu_count(&anim) ? ": the palettes" : "");
    printf("\n");
    for (uint32_t i = 0; scene && i < s->object_count; ++i) {
        const nacre_object_stats *os = &s->objects[i];
        printf("  %s: %s, %d layers, %s", os->name, os->material, os->layer_count, os->lighting);
        if (os->lightmap_size)
            printf(", light maps %d^2 through %s (%s)", os->lightmap_size, os->lightmap_uv, os->lightmap_coverage);
        printf("\n");
    }
    rc = CLI_OK;
done:
    nacre_env_specular_free(&env_spec);
    cli_progress_stop();
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    nacre_image_free(&img);
    nacre_renderer_destroy(r);
    cli_anim_finish(&anim); /* after the renderer, which borrows the animations */
    nacre_context_destroy(ctx);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
    nacre_scene_destroy(scene);
    return rc;
}
