/* nacre fit MATERIAL: the parameters of a material that have no physical counterpart
 * (blur_per_depth, view_falloff, the blur scales, an absorption in the tints) searched so that
 * nacre's image matches the physical reference (nacre phys) over a set of views and lights,
 * then checked on views and lights held out of the fit (docs/physics.md, "Fitting"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "fit/fit.h"
#include "nacre/scene.h"
#include "nacre/util.h"
#include "phys/phys.h"

#define MAX_ANGLES 8

static void usage(FILE *f)
{
    fprintf(f,
            "usage: nacre fit MATERIAL [options]\n"
            "\n"
            "Searches the material's free parameters (those with no physical counterpart,\n"
            "docs/physics.md) so that nacre's images match the physical reference (nacre phys: the\n"
            "sheets, and a medium when --medium is given) over every pair of --views and --lights,\n"
            "then measures the error on the pairs of --check-views and --check-lights, which the fit\n"
            "never saw. Writes the fitted material through the engine's material writer.\n"
            "\n"
            "  -o, --output FILE       the fitted material (default: the material's name + -fit.json)\n"
            "  --reference FILE        the material whose physical scene is the reference (default the\n"
            "                          material itself): a medium sliced into more layers is measured\n"
            "                          against the scene of its coarsest slicing, which is the same\n"
            "  --evals N               at most N evaluations of the error (default 60); each renders\n"
            "                          every fitted pair; 0 measures the material as it is and writes\n"
            "                          nothing\n"
            "  --free LIST             what to fit, comma-separated (default blur_per_depth,view_falloff):\n"
            "                          blur_per_depth (one factor, the channels' ratio kept),\n"
            "                          blur_per_depth.rgb (a factor per channel), view_falloff,\n"
            "                          blur (every layer's blur scale, one factor), tint (an absorption\n"
            "                          per channel spread over the depth), inner_opacity and inner_base\n"
            "                          (the opacity and constant colour of the layers between the outer\n"
            "                          and the deepest, all alike: a medium's slices), tint.outer\n"
            "                          (layer 0's tint alone: the first gap's own absorption, as an\n"
            "                          epidermis over a dermis)\n"
            "  --views LIST            fitted cameras, YAW,PITCH[,DIST] separated by ';'\n"
            "                          (default \"0,0;40,0;0,60\")\n"
            "  --lights LIST           fitted lights, YAW,PITCH separated by ';' (default \"20,20;-45,10\")\n"
            "  --check-views LIST      held-out cameras (default \"-25,30;65,10\")\n"
            "  --check-lights LIST     held-out lights (default \"10,-40\")\n"
            "  --size WxH              image size of every render and reference (default 64x64)\n"
            "  --mesh NAME|FILE        plane (default), sphere, cube, heart or a .gltf/.glb\n"
            "  --medium S,A[,G][@T];...  the reference's media between the sheets (as nacre phys)\n"
            "  --truth                 against the continuous-medium ground truth (as nacre phys --truth,\n"
            "                          docs/physics.md section 12) of the --reference material\n"
            "  --tolerance T, --samples N, --max-samples N, --filter box|point, --cache DIR,\n"
            "  --blender FILE          the references' convergence, pixel filter and cache, as nacre\n"
            "                          phys; nacre renders at the same filter (--aa 16 for box)\n"
            "  --device SUBSTRING      the Vulkan device (also NACRE_DEVICE)\n"
            "  --validate              Khronos validation; any error fails the run\n"
            "\n"
            "The error is the RMS difference over RGB of the pixels either image covers, linear,\n"
            "averaged over the pairs; \"less the references' noise\" takes each reference's own noise\n"
            "(its last change) out in quadrature: the error against a converged reference. The\n"
            "fit minimizes the first (the noise is a constant there). The output is written atomically; nothing is written when\n"
            "anything fails.\n");
}

typedef struct angles {
    float v[MAX_ANGLES][3];
    int n[MAX_ANGLES], count;
} angles;

typedef struct fit_opts {
    const char *material, *output, *free, *cache, *blender, *device, *reference;
    bool validate;
    cli_scene scene;
    phys_settings set;
    int evals;
    angles views, lights, check_views, check_lights;
} fit_opts;

/* "Y,P[,D];Y,P[,D];..." with `max` numbers each (2 or 3). */
static bool parse_angles(const char *s, int max, angles *out)
{
    out->count = 0;
    while (s && *s) {
        const char *end = strchr(s, ';');
        size_t n = end ? (size_t)(end - s) : strlen(s);
        char one[64];
        if (n == 0 || n >= sizeof one || out->count == MAX_ANGLES) return false;
        memcpy(one, s, n), one[n] = '\0';
        int k = cli_parse_floats(one, out->v[out->count], max);
        if (k < 2) return false;
        out->n[out->count++] = k;
        s = end ? end + 1 : NULL;
    }
    return out->count > 0;
}

static int parse(int argc, char **argv, fit_opts *o)
{
    *o = (fit_opts){.scene = cli_scene_defaults(64, 64), .free = "blur_per_depth,view_falloff", .evals = 60,
                    .set = {.start_samples = 16, .max_samples = 2048, .tolerance = 2e-3}};
    o->scene.mesh = "plane";
    parse_angles("0,0;40,0;0,60", 3, &o->views);
    parse_angles("20,20;-45,10", 2, &o->lights);
    parse_angles("-25,30;65,10", 3, &o->check_views);
    parse_angles("10,-40", 2, &o->check_lights);
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        }
        if (!strcmp(a, "--validate") || !strcmp(a, "--truth")) {
            *(a[2] == 'v' ? &o->validate : &o->set.truth) = true;
            continue;
        }
        if (!strcmp(a, "--view") || !strcmp(a, "--light")) {
            return cli_fail(CLI_USAGE, "fit: %s: a fit takes several, give --%ss \"YAW,PITCH;...\"", a, a + 2);
        }
        int taken = cli_scene_option("fit", argc, argv, &i, false, &o->scene);
        if (taken == CLI_USAGE) return CLI_USAGE;
        if (taken) continue;
        if (a[0] == '-' && a[1] && i + 1 >= argc) return cli_fail(CLI_USAGE, "fit: %s needs a value", a);
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        angles *list = !strcmp(a, "--views") ? &o->views : !strcmp(a, "--lights") ? &o->lights
                     : !strcmp(a, "--check-views") ? &o->check_views : !strcmp(a, "--check-lights") ? &o->check_lights
                     : NULL;
        if (list) {
            bool light = list == &o->lights || list == &o->check_lights;
            if (!parse_angles(v, light ? 2 : 3, list)) {
                return cli_fail(CLI_USAGE, "fit: %s wants 1 to %d of %s separated by ';', got \"%s\"", a, MAX_ANGLES,
                                light ? "YAW,PITCH" : "YAW,PITCH[,DIST]", v);
            }
            ++i;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) o->output = v, ++i;
        else if (!strcmp(a, "--free")) o->free = v, ++i;
        else if (!strcmp(a, "--reference")) o->reference = v, ++i;
        else if (!strcmp(a, "--cache")) o->cache = v, ++i;
        else if (!strcmp(a, "--blender")) o->blender = v, ++i;
        else if (!strcmp(a, "--device")) o->device = v, ++i;
        else if (!strcmp(a, "--evals")) {
            if (!cli_parse_int(v, 0, 100000, &o->evals)) return cli_fail(CLI_USAGE, "fit: --evals wants 0 to 100000, got \"%s\"", v);
            ++i;
        } else if ((taken = cli_phys_setting("fit", a, v, &o->set))) {
            if (taken == CLI_USAGE) return CLI_USAGE;
            ++i;
        } else if (cli_material_arg("fit", a, &o->material) != CLI_OK) {
            return CLI_USAGE;
        }
    }
    if (!o->material) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (o->scene.view_set || o->scene.light_set) {
        return cli_fail(CLI_USAGE, "fit: --view and --light take one; a fit takes --views and --lights");
    }
    if (cli_phys_settings_check("fit", &o->set)) return CLI_USAGE;
    return CLI_OK;
}

static void add_pairs(fit_problem *st, const angles *views, const angles *lights, cli_scene base)
{
    /* Lights outermost: the light maps recompute only when the light changes. */
    for (int l = 0; l < lights->count; ++l)
        for (int v = 0; v < views->count; ++v) {
            cli_scene s = base;
            memcpy(s.view, views->v[v], sizeof s.view);
            s.view_n = views->n[v];
            memcpy(s.light, lights->v[l], sizeof s.light);
            fit_pair *p = &st->pairs[st->total++];
            p->frame = cli_scene_frame(&s);
            char dist[24] = "";
            if (s.view_n == 3) snprintf(dist, sizeof dist, ",%g", s.view[2]);
            snprintf(p->name, sizeof p->name, "view %g,%g%s light %g,%g", s.view[0], s.view[1], dist, s.light[0],
                     s.light[1]);
        }
}

/* The error of pair i before or after, and less its reference's noise. */
static void pair_line(const fit_problem *st, int i, bool after)
{
    const fit_pair *p = &st->pairs[i];
    printf("    %-8s %-40s %.5f", i < st->fitted ? "fitted" : "held out", p->name, p->before);
    if (after) printf(" -> %.5f", p->after);
    printf("   (less noise %.5f", p->before_clean);
    if (after) printf(" -> %.5f", p->after_clean);
    printf(", noise %.5f)\n", sqrt(phys_noise_ms(&p->ref)));
}

static void report(const fit_opts *o, const fit_problem *st, const nacre_material *m0, const double fit[4],
                   const double held[4], int evals, double seconds)
{
    char before[256], after[256];
    fit_space_describe(&st->space, m0, before, sizeof before);
    fit_space_describe(&st->space, st->m, after, sizeof after);
    printf("fit %s on %s, %dx%d, %d fitted pairs, %d held out%s\n", o->material, o->scene.mesh, o->scene.width,
           o->scene.height, st->fitted, st->total - st->fitted,
           o->set.truth ? ", against the ground truth" : phys_medium_on(&o->set.medium) ? ", with a medium" : "");
    printf("  before: %s\n  after:  %s\n  (%d evaluations, %.1f s)\n", before, after, evals, seconds);
    printf("  fitted pairs:    RMS error %.5f -> %.5f (%.2f -> %.2f dB); less the references' noise %.5f -> %.5f\n",
           fit[0], fit[1], -20 * log10(fit[0]), -20 * log10(fit[1]), fit[2], fit[3]);
    printf("  held-out pairs:  RMS error %.5f -> %.5f (%.2f -> %.2f dB); less the references' noise %.5f -> %.5f\n",
           held[0], held[1], -20 * log10(held[0]), -20 * log10(held[1]), held[2], held[3]);
    for (int i = 0; i < st->total; ++i) pair_line(st, i, true);
}

/* Sizes the light maps of m0 and its working copy m as nacre render would; *file_size keeps the
 * file's own, put back before the fitted file is written. */
static void fit_lightmaps_as_render(nacre_material *m0, nacre_material *m, const nacre_mesh *mesh, const cli_scene *sc,
                                    int *file_size)
{
    *file_size = m->lightmap_size;
    if (sc->lm_size || !nacre_material_uses_lightmaps(m0)) return;
    m0->lightmap_size = m->lightmap_size = nacre_mesh_fit_lightmap(mesh, m0->layer_count, sc->width, sc->height).side;
}

int cli_fit(int argc, char **argv)
{
    fit_opts o;
    int rc = parse(argc, argv, &o);
    if (rc != CLI_OK) return rc < 0 ? CLI_OK : rc;
    rc = CLI_FAIL;
    fit_problem st = {.best = INFINITY};
    nacre_material *m0 = NULL, *mref = NULL;
    nacre_mesh *mesh = NULL;
    nacre_context *ctx = NULL;
    int file_lightmap_size = 0;
    char out_default[512], msg[256], *dir = NULL;
    double x0[FIT_MAX_PARAMS] = {0}, x[FIT_MAX_PARAMS] = {0};
    if (nacre_material_load(o.material, &m0, &st.err) != NACRE_OK ||
        (o.reference && nacre_material_load(o.reference, &mref, &st.err) != NACRE_OK)) {
        cli_material_error(&st.err);
        goto done;
    }
    if (!fit_space_init(&st.space, m0, o.free, msg, sizeof msg)) {
        cli_error("fit: %s", msg);
        rc = CLI_USAGE;
        goto done;
    }
    if (!o.output) {
        snprintf(out_default, sizeof out_default, "%s-fit.json", m0->name && *m0->name ? m0->name : "nacre");
        o.output = out_default;
    }
    o.set.width = o.scene.width, o.set.height = o.scene.height;
    int count = o.views.count * o.lights.count + o.check_views.count * o.check_lights.count;
    if (!(st.pairs = calloc((size_t)count, sizeof *st.pairs))) {
        cli_error("fit: out of memory");
        goto done;
    }
    add_pairs(&st, &o.views, &o.lights, o.scene);
    st.fitted = st.total;
    add_pairs(&st, &o.check_views, &o.check_lights, o.scene);
    nacre_context_desc cd = {.device = o.device, .validate = o.validate, .log = cli_log};
    phys_run run = {.cache = o.cache, .blender = o.blender};
    if (cli_scene_mesh(&o.scene, &mesh, &st.err) != NACRE_OK ||
        !fit_references(&st, mref ? mref : m0, mesh, &o.set, &run) ||
        nacre_context_create(&cd, &ctx, &st.err) != NACRE_OK ||
        !(dir = nacre_material_dir(o.material)) ||
        nacre_material_copy(m0, dir, o.material, &st.m, &st.err) != NACRE_OK) {
        cli_error("fit: %s", st.err.message);
        goto done;
    }
    /* The light maps as nacre render sizes them (as fine as the picture's pixels), so that fit
     * measures what render shows; the file written keeps its own size. */
    fit_lightmaps_as_render(m0, st.m, mesh, &o.scene, &file_lightmap_size);
    /* nacre at the references' pixel filter (phys.h): supersampled for the box. */
    if (nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m0, .mesh = mesh, .width = o.scene.width,
                                                          .height = o.scene.height, .samples = phys_filter_aa(o.set.filter)},
                              &st.r, &st.err) != NACRE_OK) {
        cli_error("fit: %s", st.err.message);
        goto done;
    }
    double t0 = nacre_now_ms();
    /* fit and held: the RMS error before and after, then the same less the references' noise */
    double fit[4] = {NAN, NAN, NAN, NAN}, held[4] = {NAN, NAN, NAN, NAN};
    fit[0] = fit_measure(&st, x0, 0, st.fitted, false, &fit[2]);
    held[0] = fit_measure(&st, x0, st.fitted, st.total, false, &held[2]);
    double fit0 = fit[0], held0 = held[0];
    if (o.evals == 0) {
        if (!isfinite(fit0) || !isfinite(held0)) {
            cli_error("fit: %s", st.err.message[0] ? st.err.message : "an error was not finite");
            goto done;
        }
        printf("measured %s on %s, %dx%d against the %s of %s\n", o.material, o.scene.mesh, o.scene.width,
               o.scene.height, o.set.truth ? "ground truth" : "physical scene", o.reference ? o.reference : "itself");
        printf("  fitted pairs:    RMS error %.5f (%.2f dB), less the references' noise %.5f\n"
               "  held-out pairs:  RMS error %.5f (%.2f dB), less the references' noise %.5f\n",
               fit0, -20 * log10(fit0), fit[2], held0, -20 * log10(held0), held[2]);
        for (int i = 0; i < st.total; ++i) pair_line(&st, i, false);
        rc = CLI_OK;
        goto done;
    }
    int evals = 0;
    double best = isfinite(fit0) && isfinite(held0) ? fit_simplex(fit_objective_rms, &st, st.space.n, x, 0.5, o.evals, 1e-3, &evals)
                                                    : NAN;
    double fit1 = fit[1] = isfinite(best) ? fit_measure(&st, x, 0, st.fitted, true, &fit[3]) : NAN;
    double held1 = held[1] = isfinite(fit1) ? fit_measure(&st, x, st.fitted, st.total, true, &held[3]) : NAN;
    if (!isfinite(held1)) {
        cli_error("fit: %s", st.err.message[0] ? st.err.message : "an error was not finite");
        goto done;
    }
    report(&o, &st, m0, fit, held, evals, (nacre_now_ms() - t0) * 1e-3);
    if (held1 > held0) {
        cli_error("fit: warning: the held-out error rose (%.5f -> %.5f): the fit does not carry over to views and "
                  "lights it did not see",
                  held0, held1);
    }
    if (file_lightmap_size) st.m->lightmap_size = file_lightmap_size;
    if (nacre_material_write(st.m, o.output, &st.err) != NACRE_OK) {
        cli_error("fit: %s", st.err.message);
        goto done;
    }
    printf("wrote %s\n", o.output);
    rc = CLI_OK;
done:
    if (rc == CLI_OK && ctx && nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0) {
        cli_error("fit: %u validation errors", nacre_context_validation_errors(ctx));
        rc = CLI_FAIL;
    }
    for (int i = 0; st.pairs && i < st.total; ++i) nacre_image_free(&st.pairs[i].ref.image);
    free(st.pairs);
    free(dir);
    nacre_renderer_destroy(st.r);
    nacre_material_destroy(st.m);
    nacre_context_destroy(ctx);
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m0);
    nacre_material_destroy(mref);
    return rc;
}
