/* nacre phys MATERIAL: the physical reference of the view `nacre render` draws, path traced by
 * Blender's Cycles on the physical scene the material stands for (docs/physics.md), converged by
 * doubling the samples, cached by a hash of every input. */
#define _DEFAULT_SOURCE /* realpath */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "nacre/util.h"
#include "phys/phys.h"
#ifdef NACRE_HAVE_REF
#include "bench/bench.h"
#endif

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre phys MATERIAL [options]\n"
            "\n"
            "Renders the physical scene the material stands for (docs/physics.md: a sheet per layer at\n"
            "its depth, coverage and colour from opacity and base) with Blender's Cycles path tracer,\n"
            "headless on the CPU, with the camera and light of nacre render. The samples double until\n"
            "the image changes by less than the tolerance. Results are cached by a hash of every input.\n"
            "On a curved mesh the sheets are its offsets inward (faces joined at creases), down to half\n"
            "its smallest radius of curvature (deeper is refused: the sheets would fold).\n"
            "\n"
            "  -o, --output FILE       image to write: .png (8-bit sRGB) or .exr (half float, linear);\n"
            "                          default: the material's name + -phys.png in the current directory\n"
            "  --size WxH              image size in pixels (default 512x512)\n"
            "  --mesh NAME|FILE        plane (default), sphere, cube, heart or a .gltf/.glb\n"
            "  --view YAW,PITCH[,DIST] orbit camera in degrees (default 0,15), distance in metres\n"
            "  --light YAW,PITCH       directional light, degrees (default 35,40)\n"
            "  --tolerance T           stop when a doubling changes the image by less than T, RMS over\n"
            "                          RGB in linear units (default 0.002)\n"
            "  --samples N             samples of the first round (default 16)\n"
            "  --max-samples N         stop doubling here, converged or not (default 4096)\n"
            "  --filter box|point      the pixel filter: box (default) averages each pixel over its\n"
            "                          square, as nacre render --aa 16 does; point samples the pixel\n"
            "                          centre, as nacre render --aa 1 (silhouettes pixel for pixel)\n"
            "  --medium S,A[,G]        fill the gaps between the sheets with a homogeneous medium:\n"
            "                          scattering and absorption per mm, each a number or R/G/B\n"
            "                          (\"0.74/0.88/1.01,0.032/0.17/0.48\"), anisotropy G (default none)\n"
            "  --medium M@T;...;M      media top down, each M as above and each but the last T mm thick\n"
            "                          (epidermis over dermis: \"0.74,3.1@0.1;0.74,0.48\"); the last\n"
            "                          reaches the deepest sheet\n"
            "  --truth                 the continuous-medium ground truth: each layer but the deepest an\n"
            "                          absorbing film in the medium (the gaps' sigma_a, sigma_s, g or\n"
            "                          --medium) under the material's ior (docs/physics.md, section 12)\n"
            "  --ground                a plain diffuse floor under the object: a level square of side 6\n"
            "                          bounding radii, 0.01 radii below the mesh's bounds, albedo 0.5,\n"
            "                          lit by the same sun and world (its cast shadow)\n"
            "  --scene-out FILE.json   also write nacre's side of the same scene: a nacre scene file with\n"
            "                          the material on the mesh, the camera placed as phys's, the lights,\n"
            "                          the environment and, with --ground, the ground under a one-layer\n"
            "                          material of its albedo (FILE-ground.json), for nacre render\n"
            "  --env FILE              an equirectangular .exr/.hdr on the world (an Environment Texture),\n"
            "                          with --env-intensity X and --env-rotation DEG as nacre render's\n"
            "  --background env        the camera sees that world (default: transparent, alpha coverage)\n"
            "  --cache DIR             cache directory (default $XDG_CACHE_HOME/nacre/phys, else\n"
            "                          ~/.cache/nacre/phys)\n"
            "  --blender FILE          the Blender executable (default $NACRE_BLENDER, else blender on PATH)\n"
            "  --compare IMAGE         also print IMAGE's error against the reference (an EXR of nacre render\n"
            "                          at the same size, view and filter: --aa 16 for box, 1 for point):\n"
            "                          RMSE and PSNR in linear light, each channel's gain and the RMSE\n"
            "                          after it, the sRGB PSNR and mean CIEDE2000\n"
            "                          of both tone-mapped as nacre render's default, and the RMSE less\n"
            "                          the reference's own noise (its last change, in quadrature)\n"
            "\n"
            "Prints the sample count, the last change and the time; a cached result says so. The\n"
            "output is written to a temporary file and renamed, so a failed run never leaves a\n"
            "half-written or clobbered image.\n");
}

typedef struct phys_opts {
    const char *material, *output, *cache, *blender, *compare, *scene_out;
    cli_scene scene;
    phys_settings set;
    cli_env env;
    char env_abs[4096];
} phys_opts;

int cli_phys_setting(const char *cmd, const char *a, const char *v, phys_settings *set)
{
    if (!strcmp(a, "--tolerance")) {
        float t;
        if (cli_parse_floats(v, &t, 1) != 1 || !(t > 0) || t > 1)
            return cli_fail(CLI_USAGE, "%s: --tolerance wants a number in (0, 1], got \"%s\"", cmd, v);
        set->tolerance = t;
    } else if (!strcmp(a, "--samples") || !strcmp(a, "--max-samples")) {
        int *dst = a[2] == 's' ? &set->start_samples : &set->max_samples;
        if (!cli_parse_int(v, 1, 1 << 20, dst))
            return cli_fail(CLI_USAGE, "%s: %s wants a count from 1 to %d, got \"%s\"", cmd, a, 1 << 20, v);
    } else if (!strcmp(a, "--filter")) {
        if (!phys_filter_from_name(v, &set->filter))
            return cli_fail(CLI_USAGE, "%s: --filter wants box or point, got \"%s\"", cmd, v);
    } else if (!strcmp(a, "--medium")) {
        if (!phys_medium_parse(v, &set->medium))
            return cli_fail(CLI_USAGE, "%s: --medium wants " PHYS_MEDIUM_SYNTAX ", got \"%s\"", cmd, v);
    } else {
        return 0;
    }
    return 1;
}

int cli_phys_settings_check(const char *cmd, const phys_settings *set)
{
    if (set->max_samples < set->start_samples)
        return cli_fail(CLI_USAGE, "%s: --max-samples (%d) is below --samples (%d)", cmd, set->max_samples,
                        set->start_samples);
    return CLI_OK;
}

static int parse(int argc, char **argv, phys_opts *o)
{
    *o = (phys_opts){.scene = cli_scene_defaults(512, 512), .env = {.intensity = 1},
                     .set = {.start_samples = 16, .max_samples = 4096, .tolerance = 2e-3}};
    o->scene.mesh = "plane";
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        int taken = cli_scene_option("phys", argc, argv, &i, false, &o->scene);
        if (!taken) taken = cli_env_option("phys", argc, argv, &i, &o->env);
        nacre_background bg = {0};
        if (!taken && (taken = cli_background_option("phys", argc, argv, &i, &bg)) == 1) {
            if (bg.kind == NACRE_BACKGROUND_COLOR) return cli_fail(CLI_USAGE, "phys: --background takes env or transparent");
            o->set.env_background = bg.kind == NACRE_BACKGROUND_ENV;
        }
        if (taken == CLI_USAGE) return CLI_USAGE;
        if (taken) continue;
        if (!strcmp(a, "--truth") || !strcmp(a, "--ground")) {
            *(a[2] == 't' ? &o->set.truth : &o->set.ground) = true;
            continue;
        }
        if (a[0] == '-' && a[1] && i + 1 >= argc) return cli_fail(CLI_USAGE, "phys: %s needs a value", a);
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) o->output = v, ++i;
        else if (!strcmp(a, "--cache")) o->cache = v, ++i;
        else if (!strcmp(a, "--blender")) o->blender = v, ++i;
        else if (!strcmp(a, "--compare")) o->compare = v, ++i;
        else if (!strcmp(a, "--scene-out")) o->scene_out = v, ++i;
        else if ((taken = cli_phys_setting("phys", a, v, &o->set))) {
            if (taken == CLI_USAGE) return CLI_USAGE;
            ++i;
        } else if (cli_material_arg("phys", a, &o->material) != CLI_OK) {
            return CLI_USAGE;
        }
    }
    if (!o->material) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (cli_phys_settings_check("phys", &o->set)) return CLI_USAGE;
    if (o->set.env_background && !o->env.path) return cli_fail(CLI_USAGE, "phys: --background env needs --env FILE");
    if (o->env.path) {
        /* Blender reads it by this path; the cache key hashes its bytes. */
        if (!realpath(o->env.path, o->env_abs)) return cli_fail(CLI_FAIL, "phys: --env %s: cannot read it", o->env.path);
        o->set.env_path = o->env_abs, o->set.env_intensity = o->env.intensity, o->set.env_rotation = o->env.rotation;
    }
    size_t sl = o->scene_out ? strlen(o->scene_out) : 0;
    if (o->scene_out && (sl < 5 || strcmp(o->scene_out + sl - 5, ".json")))
        return cli_fail(CLI_USAGE, "phys: --scene-out \"%s\" must end in .json", o->scene_out);
    if (o->output && !cli_png_or_exr(o->output)) {
        return cli_fail(CLI_USAGE, "phys: output \"%s\" must end in .png or .exr", o->output);
    }
    return CLI_OK;
}

/* One line on stderr per round: redrawn in place on a terminal, one after another in a log. */
static void on_round(void *user, int samples, double change, double seconds)
{
    const phys_opts *o = user;
    bool tty = isatty(STDERR_FILENO);
    fprintf(stderr, "%sphys: %d samples, change %.3g (tolerance %.3g), %.1f s%s", tty ? "\r" : "", samples, change,
            o->set.tolerance, seconds, tty ? "   " : "\n");
    fflush(stderr);
}

/* --compare: the metrics of tools/bench/metrics.c, of IMAGE against the reference. */
static int compare(const char *path, const phys_result *r)
{
#ifdef NACRE_HAVE_REF
    nacre_image img = {0};
    nacre_error err = {0};
    if (nacre_image_read(path, &img, &err) != NACRE_OK) return cli_fail(CLI_FAIL, "phys: --compare: %s", err.message);
    bench_error e;
    const nacre_image *ref = &r->image;
    bool ok = img.width == ref->width && img.height == ref->height && bench_compare(&img, ref, &e);
    /* The reference's noise is spread over the pixels it covers; those compared are among them. */
    double noise = phys_noise_ms(r), clean = sqrt(fmax(e.rmse * e.rmse - noise, 0.0));
    if (ok)
        printf("%s against the reference: RMSE %.5f (PSNR %.2f dB), less the reference's noise %.5f (noise %.5f), "
               "gains [%.4f %.4f %.4f], RMSE after them %.5f, sRGB PSNR %.2f dB, CIEDE2000 %.3f, %ld px\n",
               path, e.rmse, e.psnr_db, clean, sqrt(noise), e.gain[0], e.gain[1], e.gain[2], e.rmse_gain,
               e.psnr_srgb_db, e.de2000, e.covered);
    int w = img.width, h = img.height;
    nacre_image_free(&img);
    if (!ok) return cli_fail(CLI_FAIL, "phys: --compare: %s is %dx%d with no pixel covered in both, or not the reference's %dx%d", path, w, h,
                             ref->width, ref->height);
    return CLI_OK;
#else
    (void)ref;
    return cli_fail(CLI_FAIL, "phys: --compare %s: this build has no metrics (tools/bench)", path);
#endif
}

int cli_phys(int argc, char **argv)
{
    phys_opts o;
    int rc = parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    phys_result r = {0};
    char default_out[512], key[17] = "";
    bool cached = false;
    rc = CLI_FAIL;
    if (nacre_material_load(o.material, &m, &err) != NACRE_OK) {
        cli_material_error(&err);
        goto done;
    }
    if (!o.output) {
        snprintf(default_out, sizeof default_out, "%s-phys.png", m->name && *m->name ? m->name : "nacre");
        o.output = default_out;
    }
    o.set.width = o.scene.width, o.set.height = o.scene.height;
    nacre_frame_desc fd = cli_scene_frame(&o.scene);
    phys_run run = {.cache = o.cache, .blender = o.blender, .progress = on_round, .user = &o};
    if (cli_scene_mesh(&o.scene, &mesh, &err) != NACRE_OK ||
        (o.scene_out && !phys_nacre_scene_write(o.scene_out, o.material, o.scene.mesh, m, mesh, &fd, &o.set, &err)) ||
        !phys_reference(m, mesh, &fd, &o.set, &run, &r, &cached, key, &err)) {
        cli_error("phys: %s", err.message);
        goto done;
    }
    if (nacre_image_write(o.output, &r.image, &err) != NACRE_OK) {
        cli_error("phys: %s", err.message);
        goto done;
    }
    printf("%s: %dx%d, %d layers, Cycles %d samples, change %.3g (tolerance %.3g)%s, %s %.2f s%s (cache %s)\n",
           o.output, o.scene.width, o.scene.height, m->layer_count, r.samples, r.change, o.set.tolerance,
           r.change < o.set.tolerance ? "" : ", NOT converged", cached ? "rendered earlier in" : "in", r.seconds,
           cached ? ", from the cache" : "", key);
    if (r.change >= o.set.tolerance) cli_error("phys: warning: stopped at --max-samples %d before the tolerance", o.set.max_samples);
    if (o.compare && compare(o.compare, &r) != CLI_OK) goto done;
    rc = CLI_OK;
done:
    nacre_image_free(&r.image);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
    return rc;
}
