/* nacre render MATERIAL: headless render to PNG/EXR, with per-pass GPU stats. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre render MATERIAL [options]\n"
            "\n"
            "  -o, --output FILE       image to write: .png (8-bit sRGB) or .exr (half float, linear);\n"
            "                          default: the material's name + .png in the current directory\n"
            "  --size WxH              image size in pixels (default 512x512)\n"
            "  --mesh NAME|FILE        sphere, plane, cube, heart (default) or a .gltf/.glb file\n"
            "  --view YAW,PITCH[,DIST] orbit camera in degrees (default 0,15), distance in metres\n"
            "                          (default: fit the mesh)\n"
            "  --light YAW,PITCH       directional light, degrees, same convention (default 35,40)\n"
            "  --mode MODE             lightmap | normal-taps | blurred-normal (default: the material's)\n"
            "  --taps N                Poisson taps: 1, 4, 8, 12, 16, 32 or 64 (default: the material's)\n"
            "  --lightmap-size N       light map texels per side, power of two 16..4096\n"
            "  --path PATH             auto | fragment | compute: where the composite runs (default auto:\n"
            "                          fragment on CPU devices, compute on GPUs)\n"
            "  --frames N              render N frames, the camera orbiting 360 degrees when N > 1;\n"
            "                          prints the median GPU frame time; the image is the last frame\n"
            "  --stats FILE.json       write passes (GPU ms), targets (bytes), variants, textures\n"
            "  --validate              Khronos validation + synchronization validation; any error\n"
            "                          makes the exit status 1 (also NACRE_VALIDATE=1)\n"
            "  --device SUBSTRING      pick the Vulkan device by name (also NACRE_DEVICE)\n"
            "  --list-devices          print the Vulkan devices and exit\n"
            "  --verbose               print validation warnings too\n"
            "\n"
            "The output is written to a temporary file and renamed, so a failed run never leaves a\n"
            "half-written or clobbered image.\n");
}

typedef struct render_opts {
    const char *material, *output, *mesh, *stats, *device, *mode;
    int width, height, taps, frames, lm_size;
    float view[3];
    int view_n;
    float light[2];
    nacre_shading_path path;
    bool validate, verbose, list_devices;
} render_opts;

static bool is_power_of_two(int v) { return v > 0 && (v & (v - 1)) == 0; }

static int parse(int argc, char **argv, render_opts *o)
{
    *o = (render_opts){.mesh = "heart", .width = 512, .height = 512, .frames = 1, .view = {0, 15, 0}, .view_n = 2,
                       .light = {35, 40}};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        bool takes_value = strcmp(a, "--validate") && strcmp(a, "--verbose") && strcmp(a, "--list-devices");
        if (a[0] == '-' && takes_value && i + 1 >= argc) {
            cli_error("render: %s needs a value", a);
            return CLI_USAGE;
        }
        const char *v = takes_value ? argv[i + 1] : NULL;
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) o->output = v, ++i;
        else if (!strcmp(a, "--size")) {
            if (!cli_parse_size(v, &o->width, &o->height)) {
                cli_error("render: --size wants WxH with each side 1..16384, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--mesh")) o->mesh = v, ++i;
        else if (!strcmp(a, "--view")) {
            o->view_n = cli_parse_floats(v, o->view, 3);
            if (o->view_n < 2 || (o->view_n == 3 && !(o->view[2] > 0))) {
                cli_error("render: --view wants YAW,PITCH[,DISTANCE] in degrees and metres (distance > 0), got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--light")) {
            if (cli_parse_floats(v, o->light, 2) != 2) {
                cli_error("render: --light wants YAW,PITCH in degrees, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--mode")) {
            nacre_lighting l;
            if (!nacre_lighting_from_name(v, &l)) {
                cli_error("render: --mode wants lightmap, normal-taps or blurred-normal, got \"%s\"", v);
                return CLI_USAGE;
            }
            o->mode = v, ++i;
        } else if (!strcmp(a, "--taps")) {
            if (!cli_parse_int(v, 1, 64, &o->taps) ||
                (o->taps != 1 && o->taps != 4 && o->taps != 8 && o->taps != 12 && o->taps != 16 && o->taps != 32 && o->taps != 64)) {
                cli_error("render: --taps wants 1, 4, 8, 12, 16, 32 or 64, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--lightmap-size")) {
            if (!cli_parse_int(v, 16, 4096, &o->lm_size) || !is_power_of_two(o->lm_size)) {
                cli_error("render: --lightmap-size wants a power of two from 16 to 4096, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--path")) {
            if (!strcmp(v, "auto")) o->path = NACRE_PATH_AUTO;
            else if (!strcmp(v, "fragment")) o->path = NACRE_PATH_FRAGMENT;
            else if (!strcmp(v, "compute")) o->path = NACRE_PATH_COMPUTE;
            else {
                cli_error("render: --path wants auto, fragment or compute, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--frames")) {
            if (!cli_parse_int(v, 1, 100000, &o->frames)) {
                cli_error("render: --frames wants a count from 1 to 100000, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--stats")) o->stats = v, ++i;
        else if (!strcmp(a, "--device")) o->device = v, ++i;
        else if (!strcmp(a, "--validate")) o->validate = true;
        else if (!strcmp(a, "--verbose")) o->verbose = true;
        else if (!strcmp(a, "--list-devices")) o->list_devices = true;
        else if (a[0] == '-' && a[1]) {
            cli_error("render: unknown option \"%s\" (try nacre render --help)", a);
            return CLI_USAGE;
        } else if (o->material) {
            cli_error("render: one material at a time (got \"%s\" and \"%s\")", o->material, a);
            return CLI_USAGE;
        } else o->material = a;
    }
    if (!o->material && !o->list_devices) {
        usage(stderr);
        return CLI_USAGE;
    }
    return CLI_OK;
}

static const char *extension(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return dot && (!slash || dot > slash) ? dot : "";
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
    nacre_context *ctx = NULL;
    nacre_renderer *r = NULL;
    nacre_image img = {0};
    rc = CLI_FAIL;

    if (o.output) {
        const char *ext = extension(o.output);
        if (strcasecmp(ext, ".png") && strcasecmp(ext, ".exr")) {
            cli_error("render: output \"%s\" must end in .png or .exr", o.output);
            return CLI_USAGE;
        }
    }
    if (!o.list_devices) {
        if (nacre_material_load(o.material, &m, &err) != NACRE_OK) {
            fprintf(stderr, "%s\n", err.message);
            goto done;
        }
        if (o.mode) nacre_lighting_from_name(o.mode, &m->lighting);
        if (o.taps) m->taps = o.taps;
        if (o.lm_size) m->lightmap_size = o.lm_size;
        if (!o.output) {
            snprintf(default_out, sizeof default_out, "%s.png", m->name && *m->name ? m->name : "nacre");
            o.output = default_out;
        }
        nacre_result mr = nacre_mesh_is_builtin(o.mesh) ? nacre_mesh_create_builtin(o.mesh, &mesh, &err)
                                                        : nacre_mesh_load(o.mesh, &mesh, &err);
        if (mr != NACRE_OK) {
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
    nacre_renderer_desc rd = {.material = m, .mesh = mesh, .width = o.width, .height = o.height, .path = o.path};
    if (nacre_renderer_create(ctx, &rd, &r, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    nacre_frame_desc fd = {.camera = {.yaw_deg = o.view[0], .pitch_deg = o.view[1], .distance = o.view_n == 3 ? o.view[2] : 0},
                           .light_count = 1,
                           .lights[0] = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1}};
    nacre_light_direction(o.light[0], o.light[1], fd.lights[0].direction);
    for (int f = 0; f < o.frames; ++f) {
        if (o.frames > 1) fd.camera.yaw_deg = o.view[0] + 360.0f * (float)f / (float)o.frames;
        if (nacre_renderer_render(r, &fd, &err) != NACRE_OK) {
            cli_error("%s", err.message);
            goto done;
        }
    }
    if (nacre_renderer_read_image(r, &img, &err) != NACRE_OK || nacre_image_write(o.output, &img, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    const nacre_stats *s = nacre_renderer_stats(r);
    if (o.stats && nacre_stats_write_json(s, o.stats, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    printf("%s: %dx%d, %d layers, %s, %s path on %s", o.output, o.width, o.height, s->layer_count, s->lighting, s->path,
           s->device);
    if (o.frames > 1) printf(", median GPU frame %.3f ms over %d frames", nacre_stats_median_frame_ms(s), o.frames);
    else printf(", GPU frame %.3f ms", s->frame_ms[0]);
    printf("\n");
    rc = CLI_OK;
done:
    if (ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("%u validation error(s)", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    nacre_image_free(&img);
    nacre_renderer_destroy(r);
    nacre_context_destroy(ctx);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
    return rc;
}
