/* nacre ref MATERIAL: the converged CPU reference image of the same view `nacre render` draws
 * (nacre/ref.h), with a progress bar when stderr is a terminal. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "nacre/ref.h"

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
            "  --mode MODE             lightmap | normal-taps | blurred-normal (default: the material's)\n"
            "  --taps N                accepted as for nacre render; the reference integrates every disc\n"
            "                          exactly, so the image does not depend on it\n"
            "  --lightmap-size N       the material's light-map size, as for nacre render: the reference\n"
            "                          keeps its gutter (8 of its texels) and never computes coarser maps\n"
            "  --ref-lightmap-size N   the reference's own light-map size, 16..16384 (default 2048, or\n"
            "                          the material's size when larger)\n"
            "  --threads N             worker threads (default: every online CPU)\n"
            "  --tolerance T           disc-integral convergence in linear units (default 1e-4)\n"
            "\n"
            "The output is written to a temporary file and renamed, so a failed run never leaves a\n"
            "half-written or clobbered image.\n");
}

typedef struct ref_opts {
    const char *material, *output, *mesh, *mode;
    int width, height, taps, lm_size, ref_lm_size, threads;
    double tolerance;
    float view[3];
    int view_n;
    float light[2];
} ref_opts;

static bool is_power_of_two(int v) { return v > 0 && (v & (v - 1)) == 0; }

static int parse(int argc, char **argv, ref_opts *o)
{
    *o = (ref_opts){.mesh = "heart", .width = 512, .height = 512, .view = {0, 15, 0}, .view_n = 2, .light = {35, 40}};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        if (a[0] == '-' && a[1] && i + 1 >= argc) {
            cli_error("ref: %s needs a value", a);
            return CLI_USAGE;
        }
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) o->output = v, ++i;
        else if (!strcmp(a, "--size")) {
            if (!cli_parse_size(v, &o->width, &o->height)) {
                cli_error("ref: --size wants WxH with each side 1..16384, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--mesh")) o->mesh = v, ++i;
        else if (!strcmp(a, "--view")) {
            o->view_n = cli_parse_floats(v, o->view, 3);
            if (o->view_n < 2 || (o->view_n == 3 && !(o->view[2] > 0))) {
                cli_error("ref: --view wants YAW,PITCH[,DISTANCE] in degrees and metres (distance > 0), got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--light")) {
            if (cli_parse_floats(v, o->light, 2) != 2) {
                cli_error("ref: --light wants YAW,PITCH in degrees, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--mode")) {
            nacre_lighting l;
            if (!nacre_lighting_from_name(v, &l)) {
                cli_error("ref: --mode wants lightmap, normal-taps or blurred-normal, got \"%s\"", v);
                return CLI_USAGE;
            }
            o->mode = v, ++i;
        } else if (!strcmp(a, "--taps")) {
            if (!cli_parse_int(v, 1, 64, &o->taps) ||
                (o->taps != 1 && o->taps != 4 && o->taps != 8 && o->taps != 12 && o->taps != 16 && o->taps != 32 && o->taps != 64)) {
                cli_error("ref: --taps wants 1, 4, 8, 12, 16, 32 or 64, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--lightmap-size")) {
            if (!cli_parse_int(v, 16, 4096, &o->lm_size) || !is_power_of_two(o->lm_size)) {
                cli_error("ref: --lightmap-size wants a power of two from 16 to 4096, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--ref-lightmap-size")) {
            if (!cli_parse_int(v, 16, 16384, &o->ref_lm_size)) {
                cli_error("ref: --ref-lightmap-size wants a size from 16 to 16384, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--threads")) {
            if (!cli_parse_int(v, 1, 256, &o->threads)) {
                cli_error("ref: --threads wants a count from 1 to 256, got \"%s\"", v);
                return CLI_USAGE;
            }
            ++i;
        } else if (!strcmp(a, "--tolerance")) {
            float t;
            if (cli_parse_floats(v, &t, 1) != 1 || !(t > 0) || t > 1) {
                cli_error("ref: --tolerance wants a number in (0, 1], got \"%s\"", v);
                return CLI_USAGE;
            }
            o->tolerance = t, ++i;
        } else if (a[0] == '-' && a[1]) {
            cli_error("ref: unknown option \"%s\" (try nacre ref --help)", a);
            return CLI_USAGE;
        } else if (o->material) {
            cli_error("ref: one material at a time (got \"%s\" and \"%s\")", o->material, a);
            return CLI_USAGE;
        } else o->material = a;
    }
    if (!o->material) {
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

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

typedef struct bar {
    double start;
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
    double el = now_s() - b->start;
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
    if (o.output) {
        const char *ext = extension(o.output);
        if (strcasecmp(ext, ".png") && strcasecmp(ext, ".exr")) {
            cli_error("ref: output \"%s\" must end in .png or .exr", o.output);
            return CLI_USAGE;
        }
    }
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    nacre_image img = {0};
    char default_out[512];
    rc = CLI_FAIL;
    if (nacre_material_load(o.material, &m, &err) != NACRE_OK) {
        fprintf(stderr, "%s\n", err.message);
        goto done;
    }
    if (o.mode) nacre_lighting_from_name(o.mode, &m->lighting);
    if (o.taps) m->taps = o.taps;
    if (o.lm_size) m->lightmap_size = o.lm_size;
    if (!o.output) {
        snprintf(default_out, sizeof default_out, "%s-ref.png", m->name && *m->name ? m->name : "nacre");
        o.output = default_out;
    }
    nacre_result mr = nacre_mesh_is_builtin(o.mesh) ? nacre_mesh_create_builtin(o.mesh, &mesh, &err)
                                                    : nacre_mesh_load(o.mesh, &mesh, &err);
    if (mr != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    bar b = {now_s(), false};
    nacre_ref_stats stats;
    nacre_ref_desc d = {.material = m, .mesh = mesh, .width = o.width, .height = o.height, .threads = o.threads,
                        .tolerance = o.tolerance, .lightmap_size = o.ref_lm_size, .stats = &stats};
    d.frame = (nacre_frame_desc){.camera = {.yaw_deg = o.view[0], .pitch_deg = o.view[1], .distance = o.view_n == 3 ? o.view[2] : 0},
                                 .light_count = 1,
                                 .lights[0] = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1}};
    nacre_light_direction(o.light[0], o.light[1], d.frame.lights[0].direction);
    if (isatty(STDERR_FILENO)) d.progress = on_progress, d.progress_user = &b;
    nacre_result r = nacre_ref_render(&d, &img, &err);
    if (b.drawn) fputc('\n', stderr);
    if (r != NACRE_OK || nacre_image_write(o.output, &img, &err) != NACRE_OK) {
        cli_error("%s", err.message);
        goto done;
    }
    printf("%s: %dx%d, %d layers, %s, reference", o.output, o.width, o.height, m->layer_count, nacre_lighting_name(m->lighting));
    if (stats.lightmap_size) printf(" (light maps %d)", stats.lightmap_size);
    printf(" on %d threads in %.2f s; %llu disc means, %llu samples, %llu unconverged\n", stats.threads, stats.seconds,
           (unsigned long long)stats.disc_integrals, (unsigned long long)stats.disc_samples,
           (unsigned long long)stats.unconverged);
    rc = CLI_OK;
done:
    nacre_image_free(&img);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
    return rc;
}
