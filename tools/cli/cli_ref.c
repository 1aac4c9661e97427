/* nacre ref MATERIAL: the converged CPU reference image of the same view `nacre render` draws
 * (nacre/ref.h), with a progress bar when stderr is a terminal. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "nacre/ref.h"
#include "nacre/util.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre ref MATERIAL [options]\n"
            "\n"
            "Renders the material on the CPU in double precision with every approximation of the GPU\n"
            "path replaced by its converged form (docs/technique.md): exact disc integrals instead of\n"
            "Poisson taps, footprint averages instead of mips, high-resolution light maps, no early\n"
            "exit. Same view, light and material options as nacre render.\n"
            "\n"
            "  -o, --output FILE       image to write: .png (8-bit sRGB) or .exr (half float, linear);\n"
            "                          default: the material's name + -ref.png in the current directory\n"
            "  --size WxH              image size in pixels (default 512x512)\n"
            "  --mesh NAME|FILE        sphere, plane, cube, heart (default) or a .gltf/.glb file\n"
            "  --view YAW,PITCH[,DIST] orbit camera in degrees (default 0,15), distance in metres\n"
            "  --light YAW,PITCH       directional light, degrees (default 35,40)\n"
            "  --shadows on|off        shadow rays, as nacre render's --shadows (default on)\n"
            "  --mode MODE             lightmap | normal-taps | blurred-normal (default: the material's)\n"
            "  --taps N                accepted as for nacre render; the reference integrates every disc\n"
            "                          exactly, so the image does not depend on it\n"
            "  --lightmap-size N       the material's light-map size, as for nacre render: the reference\n"
            "                          keeps its gutter (8 of its texels) and never computes coarser maps\n"
            "  --ref-lightmap-size N   the reference's own light-map size, 16..16384 (default 2048, or\n"
            "                          the material's size when larger)\n"
            "  --threads N             worker threads (default: every online CPU)\n"
            "  --tolerance T           disc-integral convergence in linear units (default 1e-4)\n"
            "  --env FILE              environment light, as nacre render's (with --env-intensity X,\n"
            "                          --env-rotation DEG)\n"
            "\n"
            "The output is written to a temporary file and renamed, so a failed run never leaves a\n"
            "half-written or clobbered image.\n");
}

typedef struct ref_opts {
    const char *material, *output;
    cli_scene scene;
    cli_env env;
    int ref_lm_size, threads;
    double tolerance;
} ref_opts;

static int parse(int argc, char **argv, ref_opts *o)
{
    *o = (ref_opts){.scene = cli_scene_defaults(512, 512), .env = {.intensity = 1}};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        int taken = cli_scene_option("ref", argc, argv, &i, true, &o->scene);
        if (!taken) taken = cli_shadows_option("ref", argc, argv, &i, &o->scene);
        if (!taken) taken = cli_env_option("ref", argc, argv, &i, &o->env);
        if (taken == CLI_USAGE) return CLI_USAGE;
        if (taken) continue;
        if (a[0] == '-' && a[1] && i + 1 >= argc) return cli_fail(CLI_USAGE, "ref: %s needs a value", a);
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) o->output = v, ++i;
        else if (!strcmp(a, "--ref-lightmap-size")) {
            if (!cli_parse_int(v, 16, 16384, &o->ref_lm_size)) {
                return cli_fail(CLI_USAGE, "ref: --ref-lightmap-size wants a size from 16 to 16384, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--threads")) {
            if (!cli_parse_int(v, 1, 256, &o->threads)) {
                return cli_fail(CLI_USAGE, "ref: --threads wants a count from 1 to 256, got \"%s\"", v);
            }
            ++i;
        } else if (!strcmp(a, "--tolerance")) {
            float t;
            if (cli_parse_floats(v, &t, 1) != 1 || !(t > 0) || t > 1) {
                return cli_fail(CLI_USAGE, "ref: --tolerance wants a number in (0, 1], got \"%s\"", v);
            }
            o->tolerance = t, ++i;
        } else if (cli_material_arg("ref", a, &o->material) != CLI_OK) {
            return CLI_USAGE;
        }
    }
    if (!o->material) {
        usage(stderr);
        return CLI_USAGE;
    }
    return CLI_OK;
}

typedef struct bar {
    double start_ms;
    bool drawn;
} bar;

/* A one-line bar on the terminal: fraction, elapsed, and the remaining time at the rate so far. */
static bool on_progress(void *user, double f)
{
    bar *b = user;
    const int width = 30;
    int filled = (int)(f * width + 0.5);
    char cells[64];
    for (int i = 0; i < width; ++i) cells[i] = i < filled ? '#' : '.';
    cells[width] = '\0';
    double el = (nacre_now_ms() - b->start_ms) * 1e-3;
    char rest[32] = "?";
    if (f >= 1) snprintf(rest, sizeof rest, "0 s");
    else if (f > 0.01) snprintf(rest, sizeof rest, "%.0f s", el * (1 - f) / f);
    fprintf(stderr, "\rref [%s] %3.0f%%  elapsed %.0f s  remaining %s   ", cells, f * 100, el, rest);
    fflush(stderr);
    b->drawn = true;
    return true;
}

int cli_ref(int argc, char **argv)
{
    ref_opts o;
    int rc = parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    if (o.output && !cli_png_or_exr(o.output)) {
        return cli_fail(CLI_USAGE, "ref: output \"%s\" must end in .png or .exr", o.output);
    }
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    nacre_image img = {0};
    nacre_env_specular env_spec = {0};
    char default_out[512];
    rc = CLI_FAIL;
    if (nacre_material_load(o.material, &m, &err) != NACRE_OK) {
        cli_material_error(&err);
        goto done;
    }
    cli_scene_apply(&o.scene, m);
    if (!o.output) {
        snprintf(default_out, sizeof default_out, "%s-ref.png", m->name && *m->name ? m->name : "nacre");
        o.output = default_out;
    }
    if (cli_scene_mesh(&o.scene, &mesh, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    bar b = {nacre_now_ms(), false};
    nacre_ref_stats stats;
    nacre_ref_desc d = {.material = m, .mesh = mesh, .width = o.scene.width, .height = o.scene.height,
                        .threads = o.threads, .tolerance = o.tolerance, .lightmap_size = o.ref_lm_size,
                        .stats = &stats, .frame = cli_scene_frame(&o.scene)};
    if (cli_env_frame(&o.env, &d.frame, &env_spec, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    if (isatty(STDERR_FILENO)) d.progress = on_progress, d.progress_user = &b;
    nacre_result r = nacre_ref_render(&d, &img, &err);
    if (b.drawn) fputc('\n', stderr);
    if (r != NACRE_OK || nacre_image_write(o.output, &img, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    printf("%s: %dx%d, %d layers, %s, reference", o.output, o.scene.width, o.scene.height, m->layer_count, nacre_lighting_name(m->lighting));
    if (stats.lightmap_size) printf(" (light maps %d)", stats.lightmap_size);
    printf(" on %d threads in %.2f s; %llu disc means, %llu samples, %llu unconverged\n", stats.threads, stats.seconds,
           (unsigned long long)stats.disc_integrals, (unsigned long long)stats.disc_samples,
           (unsigned long long)stats.unconverged);
    rc = CLI_OK;
done:
    nacre_env_specular_free(&env_spec);
    nacre_image_free(&img);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
    return rc;
}
