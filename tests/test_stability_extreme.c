/* Stiff and extreme materials: depths 0, 1e-9 m and 1e4 m (parallax offsets far beyond the
 * texture) and neighbouring layers whose depths differ by 1e6; 64 layers of opacity 0.99
 * (transmittance underflow) and of opacity 0; opacities exactly 0 and 1; blur radii from 0 to
 * far larger than the texture; light maps from 1x1 to the largest size; 1x1 textures.
 * For every case, in all three lighting modes: no NaN or Inf in the image or in any light map
 * (read back); continuity in the parameter (neighbours differ by less than a stated bound, and
 * bisecting the worst step shrinks the difference, which a jump would not); and the energy
 * bound: a white, fully lit, specular-free material never returns more than ambient + light.
 * The Gaussian propagation (propagation "gaussian", light-map mode) gets the cases where it
 * differs: radii 0, tiny and huge, one per channel with one 0, 64 layers of opacity 0.99 and 0,
 * opacities exactly 0 and 1, at the smallest cap (4 taps) and the largest (64); the pyramid
 * propagation ("pyramid") the same cases once (it reads no taps), the huge radius past its top. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "test_stability_util.h"
#include "testlib.h"

/* Neighbour bounds (max |difference| of any channel), measured on lavapipe, see
 * docs/stability.md, with margin. */
#define BOUND_DEPTH_STEP 0.28    /* depth 0..4 mm in 0.5 mm steps */
#define BOUND_DEPTH_TINY 2e-3    /* depth 0 against 1e-9 m, and 1e-9 against 2e-9 */
#define BOUND_DEPTH_HUGE 0.05    /* 1e4 m against 1.01e4 m */
#define BOUND_OPACITY_STEP 0.12  /* outer opacity 0..1 in steps of 0.1 */
#define BOUND_BLUR_STEP 0.2      /* blur scale 0..4 in steps of 0.5 */
#define BOUND_BLUR_TINY 2e-3     /* blur 0 against 1e-6 */
#define BOUND_PYRAMID_ON 0.1     /* base_blur "pyramid": blur 0 against 1e-6, where the maps change from box mips to
                                  * Gaussian levels (0.0605 at the view's minified pixels) */
#define REFINE_LEVELS 5
#define REFINE_SHRINK 0.5
#define REFINE_FLOOR 0.01
#define ENERGY_TOL 2e-3

static const float LIMIT[3] = {1.03f, 1.03f, 1.03f}; /* ambient 0.03 + one light of 1 */

static void checker_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double a = ((int)(u * 8) + (int)(v * 8)) % 2 ? 1.0 : 0.0;
    p[0] = p[1] = p[2] = (float)a, p[3] = 1;
}

static char base_png[2048], bump_png[2048], check_png[2048];

/* Textured: outer base map (alpha as opacity) and normal map, a textured half-clear middle
 * layer, an opaque backing; `depth` is the middle layer's. */
static nacre_material *textured(double depth, double backing_depth)
{
    nacre_material *m = nacre_material_create_default(3);
    /* In metres: a length may be 1e6 of the material's unit, and these reach 1e4 m. */
    free(m->units), m->units = rt_strdup("m"), m->unit_m = 1.0f;
    m->lightmap_size = 64;
    m->specular_strength = 0.5f;
    nacre_layer *l = m->layers;
    l[0].base_source = NACRE_SOURCE_MAP, l[0].base_path = rt_strdup(base_png);
    l[0].opacity_source = NACRE_SOURCE_BASE_ALPHA, l[0].opacity = 0.6f;
    l[0].normal_path = rt_strdup(bump_png);
    l[1].base_source = NACRE_SOURCE_MAP, l[1].base_path = rt_strdup(base_png);
    l[1].opacity = 0.5f, l[1].depth_m = (float)depth;
    l[1].tint[0] = 1, l[1].tint[1] = 0.6f, l[1].tint[2] = 0.4f;
    l[2].depth_m = (float)backing_depth;
    l[2].base_color[0] = 0.6f, l[2].base_color[1] = 0.1f, l[2].base_color[2] = 0.1f;
    return m;
}

/* The same stack in white with no specular: the energy-bound material. */
static void make_white(nacre_material *m)
{
    m->specular_strength = 0;
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        for (int c = 0; c < 3; ++c) l->base_color[c] = 1.0f, l->tint[c] = 1.0f;
        if (l->base_source == NACRE_SOURCE_MAP) {
            l->base_source = NACRE_SOURCE_CONSTANT;
            free(l->base_path), l->base_path = NULL;
            if (l->opacity_source == NACRE_SOURCE_BASE_ALPHA) l->opacity_source = NACRE_SOURCE_CONSTANT;
        }
    }
    for (int c = 0; c < 3; ++c) m->ambient[c] = 0.03f;
}

/* 45 degrees off the normal, light along the normal (fully lit). */
static nacre_frame_desc view45(void)
{
    nacre_frame_desc f = {.camera = {.pitch_deg = 45}, .light_count = 1};
    f.lights[0] = st_light_along((const float[3]){0, 0, 1}, 1.0f);
    return f;
}

static nacre_context *ctx;
static nacre_mesh *plane;
static double worst_excess = -INFINITY; /* over every white render, for the record */
static int white_renders;

/* The energy bound on a white material w: no pixel above ambient + light. */
static void check_white(nacre_material *w, const nacre_frame_desc *f, const char *label)
{
    st_frame fr;
    if (st_render(ctx, w, plane, &(st_opts){.frame = f}, label, &fr)) {
        double ex = st_energy_excess(&fr.img, LIMIT);
        CHECK_MSG(ex <= ENERGY_TOL * LIMIT[0], "%s: a pixel exceeds ambient + light by %.4g", label, ex);
        worst_excess = fmax(worst_excess, ex);
        white_renders++;
        st_frame_free(&fr);
    }
}

/* Renders m, and its white twin for the energy bound, in every lighting mode. Returns the
 * light-map-mode image of m in *keep when keep is not NULL. */
static void check_case(nacre_material *m, const char *label, nacre_image *keep)
{
    nacre_frame_desc f = view45();
    nacre_material *w = st_material_copy(m);
    make_white(w);
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        m->lighting = w->lighting = (nacre_lighting)mode;
        char l[200];
        snprintf(l, sizeof l, "%s, %s", label, nacre_lighting_name(m->lighting));
        st_frame fr;
        if (st_render(ctx, m, plane, &(st_opts){.frame = &f}, l, &fr)) {
            if (mode == 0 && keep) *keep = fr.img, fr.img.rgba = NULL;
            st_frame_free(&fr);
        }
        snprintf(l, sizeof l, "%s, white, %s", label, nacre_lighting_name(m->lighting));
        check_white(w, &f, l);
    }
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    nacre_material_destroy(w);
}

/* ---- continuity sweeps: a parameter -> material function, rendered in light-map mode ---- */

typedef nacre_material *(*make_fn)(double p);
typedef struct sweep_job {
    make_fn make;
    nacre_lighting mode;
} sweep_job;

static bool render_param(double p, void *user, st_frame *out)
{
    const sweep_job *j = user;
    nacre_material *m = j->make(p);
    m->lighting = j->mode;
    nacre_frame_desc f = view45();
    char l[96];
    snprintf(l, sizeof l, "parameter %g, %s", p, nacre_lighting_name(j->mode));
    bool ok = st_render(ctx, m, plane, &(st_opts){.frame = &f}, l, out);
    nacre_material_destroy(m);
    return ok;
}

static double pair_diff(make_fn make, nacre_lighting mode, double a, double b)
{
    sweep_job j = {make, mode};
    st_frame fa, fb;
    if (!render_param(a, &j, &fa)) return INFINITY;
    if (!render_param(b, &j, &fb)) {
        st_frame_free(&fa);
        return INFINITY;
    }
    double d = st_image_diff(&fa.img, &fb.img).max_abs;
    st_frame_free(&fa);
    st_frame_free(&fb);
    return d;
}

/* Sweeps values[] in every mode: the largest neighbour difference must be under `bound`, and
 * bisecting the worst step must shrink it. Returns the largest over the modes. */
static double sweep(const char *name, make_fn make, const double *values, int n, double bound)
{
    double worst = 0;
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        sweep_job j = {make, (nacre_lighting)mode};
        double max_step = 0, lo = 0, hi = 0;
        st_frame prev = {0};
        bool have = false;
        for (int i = 0; i < n; ++i) {
            st_frame f;
            if (!render_param(values[i], &j, &f)) continue;
            if (have) {
                double d = st_image_diff(&prev.img, &f.img).max_abs;
                if (d > max_step) max_step = d, lo = values[i - 1], hi = values[i];
                st_frame_free(&prev);
            }
            prev = f, have = true;
        }
        if (have) st_frame_free(&prev);
        double dd[REFINE_LEVELS + 1] = {0};
        bool refined = max_step > 0 && st_bisect(render_param, &j, lo, hi, REFINE_LEVELS, dd);
        printf("  %-22s %-14s largest step %.4f (%g..%g)", name, nacre_lighting_name(j.mode), max_step, lo, hi);
        if (refined) {
            printf(", bisected:");
            for (int l = 1; l <= REFINE_LEVELS; ++l) printf(" %.4f", dd[l]);
        }
        printf("\n");
        CHECK_MSG(max_step < bound, "%s %s: neighbours differ by %.4f (bound %.3g)", name, nacre_lighting_name(j.mode),
                  max_step, bound);
        if (refined)
            CHECK_MSG(dd[REFINE_LEVELS] <= REFINE_SHRINK * dd[0] + REFINE_FLOOR,
                      "%s %s: the step %g..%g does not shrink under bisection (%.4f -> %.4f)", name,
                      nacre_lighting_name(j.mode), lo, hi, dd[0], dd[REFINE_LEVELS]);
        if (max_step > worst) worst = max_step;
    }
    return worst;
}

/* ---- depths ---- */

static nacre_material *mid_depth(double d) { return textured(d, 0.002); }

static void test_depths(void)
{
    printf("depths\n");
    static const double cases[] = {0, 1e-9, 1e-6, 1e-3, 1, 1e4};
    char l[128];
    for (int i = 0; i < 6; ++i) {
        nacre_material *m = textured(cases[i], 0.002);
        snprintf(l, sizeof l, "middle layer depth %g m", cases[i]);
        check_case(m, l, NULL);
        nacre_material_destroy(m);
        m = textured(0.001, cases[i]); /* the backing */
        snprintf(l, sizeof l, "backing depth %g m", cases[i]);
        check_case(m, l, NULL);
        nacre_material_destroy(m);
    }
    /* Neighbours 1e6 apart, both ways round, tiny and large. */
    static const double pairs[][2] = {{1e-3, 1e-9}, {1e-9, 1e-3}, {1, 1e-6}, {1e-6, 1}, {1e4, 1e-2}};
    for (int i = 0; i < 5; ++i) {
        nacre_material *m = textured(pairs[i][0], pairs[i][1]);
        snprintf(l, sizeof l, "depths %g then %g m", pairs[i][0], pairs[i][1]);
        check_case(m, l, NULL);
        nacre_material_destroy(m);
    }
    static const double linear[] = {0, 0.0005, 0.001, 0.0015, 0.002, 0.0025, 0.003, 0.0035, 0.004};
    double w = sweep("depth 0..4 mm", mid_depth, linear, 9, BOUND_DEPTH_STEP);
    double d0 = 0, dtiny = 0, dhuge = 0;
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        d0 = fmax(d0, pair_diff(mid_depth, (nacre_lighting)mode, 0, 1e-9));
        dtiny = fmax(dtiny, pair_diff(mid_depth, (nacre_lighting)mode, 1e-9, 2e-9));
        dhuge = fmax(dhuge, pair_diff(mid_depth, (nacre_lighting)mode, 1e4, 1.01e4));
    }
    printf("  depth 0 vs 1e-9 m: %.2e; 1e-9 vs 2e-9 m: %.2e; 1e4 vs 1.01e4 m: %.2e; 0..4 mm steps: %.4f\n", d0, dtiny,
           dhuge, w);
    CHECK_MSG(d0 < BOUND_DEPTH_TINY, "depth 0 -> 1e-9 m changes the image by %.3g", d0);
    CHECK_MSG(dtiny < BOUND_DEPTH_TINY, "depth 1e-9 -> 2e-9 m changes the image by %.3g", dtiny);
    CHECK_MSG(dhuge < BOUND_DEPTH_HUGE, "depth 1e4 -> 1.01e4 m changes the image by %.3g", dhuge);
}

/* ---- opacities ---- */

static nacre_material *outer_opacity(double a)
{
    nacre_material *m = textured(0.001, 0.002);
    m->layers[0].opacity_source = NACRE_SOURCE_CONSTANT;
    m->layers[0].opacity = (float)a;
    return m;
}

/* 64 layers of one opacity, 0.5 mm apart, at 4 taps. */
static const float STACKS[] = {0.99f, 0.0f};
static nacre_material *uniform_stack(float opacity)
{
    nacre_material *m = nacre_material_create_default(NACRE_MAX_LAYERS);
    m->lightmap_size = 64;
    m->taps = 4;
    for (int k = 0; k < m->layer_count; ++k) {
        m->layers[k].opacity = opacity;
        m->layers[k].depth_m = k ? 0.0005f : 0.0f;
        m->layers[k].base_color[0] = 0.2f + 0.01f * (float)k;
    }
    return m;
}

/* The textured stack with layer k's opacity exactly a (0 or 1). */
static nacre_material *exact_opacity(int k, int a)
{
    nacre_material *m = textured(0.001, 0.002);
    m->layers[k].opacity_source = NACRE_SOURCE_CONSTANT;
    m->layers[k].opacity = (float)a;
    return m;
}

static void test_opacities(void)
{
    printf("opacities\n");
    char l[128];
    /* 64 layers of 0.99: transmittance 0.01^k underflows (the light maps reach 0 after a few
     * layers in half floats); 64 of 0 (all clear, black backing). 0.5 mm apart. */
    for (int s = 0; s < 2; ++s) {
        nacre_material *m = uniform_stack(STACKS[s]);
        snprintf(l, sizeof l, "64 layers of opacity %g", STACKS[s]);
        check_case(m, l, NULL);
        /* Every light map below the underflow is exactly 0 or finite: checked in st_render. */
        nacre_material_destroy(m);
    }
    /* Exactly 0 and exactly 1 on each layer in turn. */
    for (int k = 0; k < 3; ++k)
        for (int a = 0; a <= 1; ++a) {
            nacre_material *m = exact_opacity(k, a);
            snprintf(l, sizeof l, "layer %d opacity exactly %d", k, a);
            check_case(m, l, NULL);
            nacre_material_destroy(m);
        }
    static const double steps[] = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1};
    sweep("outer opacity 0..1", outer_opacity, steps, 11, BOUND_OPACITY_STEP);
}

/* ---- blur radii ---- */

static nacre_material *mid_blur(double b)
{
    nacre_material *m = textured(0.002, 0.002);
    for (int c = 0; c < 3; ++c) m->layers[1].blur[c] = m->layers[2].blur[c] = (float)b;
    return m;
}

/* radius = blur_per_depth x blur x depth: with 2 mm depths up to 1000 x 1000 x 2 mm = 2 km,
 * ten thousand times the 0.2 m plane. */
static void blur_cases(make_fn make, const char *label)
{
    char l[160];
    static const double scales[] = {0, 1e-6, 1e-3, 1, 100, 1000};
    for (int i = 0; i < 6; ++i)
        for (int b = 0; b < 2; ++b) {
            nacre_material *m = make(scales[i]);
            for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = b ? 1000.0f : 1.0f;
            snprintf(l, sizeof l, "%sblur %g, blur_per_depth %g (radius %g m)", label, scales[i],
                     m->blur_per_depth[0], scales[i] * m->blur_per_depth[0] * 0.002);
            check_case(m, l, NULL);
            nacre_material_destroy(m);
        }
}

static void test_blurs(void)
{
    printf("blur radii\n");
    blur_cases(mid_blur, "");
    static const double steps[] = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4};
    double w = sweep("blur scale 0..4", mid_blur, steps, 9, BOUND_BLUR_STEP);
    double d0 = 0;
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode)
        d0 = fmax(d0, pair_diff(mid_blur, (nacre_lighting)mode, 0, 1e-6));
    printf("  blur 0 vs 1e-6: %.2e; 0..4 steps: %.4f\n", d0, w);
    CHECK_MSG(d0 < BOUND_BLUR_TINY, "blur 0 -> 1e-6 changes the image by %.3g", d0);
}

/* ---- the Gaussian and pyramid propagations ---- */

/* Light-map mode only, and the white twin's energy bound. */
static void check_prop(nacre_material *m, nacre_propagation prop, const char *label)
{
    nacre_frame_desc f = view45();
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    m->propagation = prop;
    const char *name = prop == NACRE_PROPAGATION_PYRAMID ? "pyramid" : "gaussian";
    nacre_material *w = st_material_copy(m);
    make_white(w);
    char l[200];
    st_frame fr;
    snprintf(l, sizeof l, "%s, %d taps, %s", name, m->taps, label);
    if (st_render(ctx, m, plane, &(st_opts){.frame = &f}, l, &fr)) st_frame_free(&fr);
    snprintf(l, sizeof l, "%s, %d taps, %s, white", name, m->taps, label);
    if (st_render(ctx, w, plane, &(st_opts){.frame = &f}, l, &fr)) {
        double ex = st_energy_excess(&fr.img, LIMIT);
        CHECK_MSG(ex <= ENERGY_TOL * LIMIT[0], "%s: a pixel exceeds ambient + light by %.4g", l, ex);
        worst_excess = fmax(worst_excess, ex);
        white_renders++;
        st_frame_free(&fr);
    }
    nacre_material_destroy(w);
}

static nacre_material *mid_blur_gauss(double b)
{
    nacre_material *m = mid_blur(b);
    m->propagation = NACRE_PROPAGATION_GAUSSIAN;
    return m;
}

static nacre_material *mid_blur_pyramid(double b)
{
    nacre_material *m = mid_blur(b);
    m->propagation = NACRE_PROPAGATION_PYRAMID;
    return m;
}

/* Radii 0, tiny, 1 and huge (past the pyramid's top), one per channel with one 0, 64 layers of
 * opacity 0.99 and 0, opacities exactly 0 and 1. */
static void prop_cases(nacre_propagation prop, int taps)
{
    char l[128];
    static const double scales[] = {0, 1e-6, 1, 1000};
    for (int i = 0; i < 4; ++i) {
        nacre_material *m = mid_blur(scales[i]);
        m->taps = taps;
        for (int c = 0; c < 3; ++c) m->blur_per_depth[c] = 1000.0f;
        snprintf(l, sizeof l, "blur %g (radius %g m)", scales[i], scales[i] * 1000.0 * 0.002);
        check_prop(m, prop, l);
        nacre_material_destroy(m);
    }
    nacre_material *m = mid_blur(1);
    m->taps = taps;
    m->layers[1].blur[0] = 0, m->layers[1].blur[2] = 50; /* one channel 0, one 50x */
    check_prop(m, prop, "radii per channel, red 0");
    nacre_material_destroy(m);
    static const float stacks[] = {0.99f, 0.0f};
    for (int s = 0; s < 2; ++s) {
        m = nacre_material_create_default(NACRE_MAX_LAYERS);
        m->lightmap_size = 64;
        m->taps = taps;
        for (int k = 0; k < m->layer_count; ++k) {
            m->layers[k].opacity = stacks[s];
            m->layers[k].depth_m = k ? 0.0005f : 0.0f;
            m->layers[k].base_color[0] = 0.2f + 0.01f * (float)k;
        }
        snprintf(l, sizeof l, "64 layers of opacity %g", stacks[s]);
        check_prop(m, prop, l);
        nacre_material_destroy(m);
    }
    for (int k = 0; k < 3; ++k)
        for (int a = 0; a <= 1; ++a) {
            m = textured(0.001, 0.002);
            m->taps = taps;
            m->layers[k].opacity_source = NACRE_SOURCE_CONSTANT;
            m->layers[k].opacity = (float)a;
            snprintf(l, sizeof l, "layer %d opacity exactly %d", k, a);
            check_prop(m, prop, l);
            nacre_material_destroy(m);
        }
}

static void test_gaussian(void)
{
    printf("the Gaussian propagation\n");
    prop_cases(NACRE_PROPAGATION_GAUSSIAN, 4); /* the smallest cap and the largest */
    prop_cases(NACRE_PROPAGATION_GAUSSIAN, 64);
    /* Continuity at radius 0: the centre alone is the limit of the kernel. */
    double d0 = pair_diff(mid_blur_gauss, NACRE_LIGHTING_LIGHTMAP, 0, 1e-6);
    printf("  gaussian blur 0 vs 1e-6: %.2e\n", d0);
    CHECK_MSG(d0 < BOUND_BLUR_TINY, "gaussian: blur 0 -> 1e-6 changes the image by %.3g", d0);
}

/* The pyramid reads no taps: one run. A radius past the top level clamps to it. */
static void test_pyramid(void)
{
    printf("the pyramid propagation\n");
    prop_cases(NACRE_PROPAGATION_PYRAMID, 12);
    /* Continuity at radius 0: level 0 alone is the limit of the level mixture. */
    double d0 = pair_diff(mid_blur_pyramid, NACRE_LIGHTING_LIGHTMAP, 0, 1e-6);
    printf("  pyramid blur 0 vs 1e-6: %.2e\n", d0);
    CHECK_MSG(d0 < BOUND_BLUR_TINY, "pyramid: blur 0 -> 1e-6 changes the image by %.3g", d0);
}

/* ---- base maps from pyramids (base_blur "pyramid") ---- */

static nacre_material *mid_blur_base_pyramid(double b)
{
    nacre_material *m = mid_blur(b);
    m->base_blur = NACRE_BASE_BLUR_PYRAMID;
    return m;
}

/* The blur cases of test_blurs with the inner base maps read from their pyramids: finite and
 * energy-bounded from radius 0 to 2 km (past the top level: the map's mean), continuous over the
 * blur sweep. At exactly 0 no map is blurred, so the maps keep their box mips; the smallest
 * radius gives them Gaussian levels, which differ where the view minifies (docs/stability.md). */
static void test_base_pyramid(void)
{
    printf("base maps from pyramids\n");
    blur_cases(mid_blur_base_pyramid, "pyramid, ");
    static const double steps[] = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4};
    double w = sweep("pyramid blur scale 0..4", mid_blur_base_pyramid, steps, 9, BOUND_BLUR_STEP);
    double d0 = 0, d1 = 0;
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        d0 = fmax(d0, pair_diff(mid_blur_base_pyramid, (nacre_lighting)mode, 0, 1e-6));
        d1 = fmax(d1, pair_diff(mid_blur_base_pyramid, (nacre_lighting)mode, 1e-6, 2e-6));
    }
    printf("  pyramid blur 0 vs 1e-6: %.2e, 1e-6 vs 2e-6: %.2e; 0..4 steps: %.4f\n", d0, d1, w);
    CHECK_MSG(d1 < BOUND_BLUR_TINY, "pyramid: blur 1e-6 -> 2e-6 changes the image by %.3g", d1);
    CHECK_MSG(d0 < BOUND_PYRAMID_ON, "pyramid: blur 0 -> 1e-6 changes the image by %.3g", d0);
}

/* ---- sizes ---- */

static void test_sizes(void)
{
    printf("light-map and texture sizes\n");
    char l[128];
    /* 1x1 up to 256 here; 1..8 only through the API (the file format starts at 16). Each is
     * compared with the 256 result: a coarse light map is a blurrier one, not a broken one. */
    static const int sizes[] = {1, 2, 4, 8, 16, 32, 64, 128, 256};
    nacre_image ref = {0};
    nacre_image imgs[9] = {{0}};
    for (int i = 8; i >= 0; --i) {
        nacre_material *m = textured(0.001, 0.002);
        m->lightmap_size = sizes[i];
        snprintf(l, sizeof l, "light map %dx%d", sizes[i], sizes[i]);
        check_case(m, l, &imgs[i]);
        nacre_material_destroy(m);
    }
    ref = imgs[8];
    printf("  light-map size against 256x256 (RMSE):");
    for (int i = 0; i < 8; ++i) {
        if (imgs[i].rgba && ref.rgba) printf(" %d:%.4f", sizes[i], st_image_diff(&imgs[i], &ref).rmse);
        nacre_image_free(&imgs[i]);
    }
    printf("\n");
    nacre_image_free(&ref);
    /* The largest size the file format allows, 4096: two layers, the fewest that have light
     * maps (one layer is lit per pixel and gets none), which keeps it to seconds on lavapipe. */
    nacre_material *m = textured(0.001, 0.002);
    m->layer_count = 2;
    m->lightmap_size = 4096;
    nacre_frame_desc f = view45();
    st_frame fr;
    double t0 = nt_now_s();
    if (st_render(ctx, m, plane, &(st_opts){.frame = &f, .width = 32, .height = 32}, "light map 4096x4096", &fr)) {
        printf("  (4096: %.1f s)\n", nt_now_s() - t0);
        printf("  light map 4096x4096: finite (light maps up to %.3f)\n", fr.lm_max);
        st_frame_free(&fr);
    }
    nacre_material_destroy(m);

    /* 1x1 textures of every kind: base (with alpha), opacity and normal maps. */
    char one_base[2048], one_op[2048], one_n[2048];
    rt_scratch(one_base, sizeof one_base, "stab_1x1_base.png");
    rt_scratch(one_op, sizeof one_op, "stab_1x1_opacity.png");
    rt_scratch(one_n, sizeof one_n, "stab_1x1_normal.png");
    CHECK(rt_write_texture(one_base, 1, 1, false, st_base_texel, NULL));
    CHECK(rt_write_texture(one_op, 1, 1, false, checker_texel, NULL));
    CHECK(rt_write_texture(one_n, 1, 1, true, st_bump_texel, NULL));
    m = textured(0.001, 0.002);
    free(m->layers[0].base_path), free(m->layers[0].normal_path), free(m->layers[1].base_path);
    m->layers[0].base_path = rt_strdup(one_base), m->layers[0].normal_path = rt_strdup(one_n);
    m->layers[1].base_path = rt_strdup(one_base);
    m->layers[1].opacity_source = NACRE_SOURCE_MAP, m->layers[1].opacity_path = rt_strdup(one_op);
    m->layers[1].normal_path = rt_strdup(one_n);
    check_case(m, "1x1 textures", NULL);
    /* Mixed: a 1x1 map beside a 64x64 one of the same kind (resized into one array). */
    free(m->layers[1].base_path), m->layers[1].base_path = rt_strdup(base_png);
    check_case(m, "1x1 and 64x64 base maps together", NULL);
    nacre_material_destroy(m);
}

/* ---- values the file format cannot hold, set through the API ---- */

typedef struct bad_field {
    const char *name; /* in the engine's message */
    void (*set)(nacre_material *m, float v);
} bad_field;

static void set_depth(nacre_material *m, float v) { m->layers[1].depth_m = v; }
static void set_opacity(nacre_material *m, float v) { m->layers[0].opacity = v; }
static void set_blur(nacre_material *m, float v) { m->layers[1].blur[2] = v; }
static void set_tint(nacre_material *m, float v) { m->layers[0].tint[1] = v; }
static void set_base(nacre_material *m, float v) { m->layers[1].base_color[2] = v; }
static void set_normal_strength(nacre_material *m, float v) { m->layers[0].normal_strength = v; }
static void set_ambient(nacre_material *m, float v) { m->ambient[0] = v; }
static void set_spec(nacre_material *m, float v) { m->specular_strength = v; }
static void set_power(nacre_material *m, float v) { m->specular_power = v; }
static void set_falloff(nacre_material *m, float v) { m->view_falloff_m = v; }
static void set_bpd(nacre_material *m, float v) { m->blur_per_depth[0] = v; }

static bool refuses(nacre_material *m, const char *name, const char *what)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_result res =
        nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = plane, .width = 16, .height = 16}, &r, &err);
    CHECK_MSG(res == NACRE_ERROR_INVALID_ARGUMENT && r == NULL, "%s: accepted (%d)", what, res);
    CHECK_MSG(strstr(err.message, name) != NULL, "%s: message \"%s\" does not name %s", what, err.message, name);
    nacre_renderer_destroy(r);
    nacre_material_destroy(m);
    return res == NACRE_ERROR_INVALID_ARGUMENT;
}

static void test_api_limits(void)
{
    printf("material fields out of range through the API\n");
    static const bad_field fields[] = {{"depth_m", set_depth},        {"opacity", set_opacity},
                                       {"blur", set_blur},            {"tint", set_tint},
                                       {"base_color", set_base},      {"normal_strength", set_normal_strength},
                                       {"ambient", set_ambient},      {"specular strength", set_spec},
                                       {"specular power", set_power}, {"view_falloff_m", set_falloff},
                                       {"blur_per_depth", set_bpd}};
    const float bad[] = {NAN, INFINITY, -INFINITY, -1.0f, 1e30f};
    int refused = 0, total = 0;
    char what[96];
    for (size_t f = 0; f < sizeof fields / sizeof *fields; ++f)
        for (size_t b = 0; b < sizeof bad / sizeof *bad; ++b) {
            nacre_material *m = textured(0.001, 0.002);
            fields[f].set(m, bad[b]);
            snprintf(what, sizeof what, "%s = %g", fields[f].name, bad[b]);
            refused += refuses(m, fields[f].name, what);
            total++;
        }
    /* Integers: light-map sizes below 1 and above the device's limit, taps outside the table,
     * a lighting mode that does not exist. */
    static const struct {
        const char *name;
        int lm, taps, lighting;
    } ints[] = {{"lightmap_size", 0, 12, 0}, {"lightmap_size", -4, 12, 0}, {"lightmap_size", 1 << 20, 12, 0},
                {"taps", 64, 0, 0},          {"taps", 64, 3, 0},          {"taps", 64, 1000, 0},
                {"lighting", 64, 12, 7}};
    for (size_t i = 0; i < sizeof ints / sizeof *ints; ++i) {
        nacre_material *m = textured(0.001, 0.002);
        m->lightmap_size = ints[i].lm, m->taps = ints[i].taps, m->lighting = (nacre_lighting)ints[i].lighting;
        snprintf(what, sizeof what, "%s (size %d, taps %d, lighting %d)", ints[i].name, ints[i].lm, ints[i].taps,
                 ints[i].lighting);
        refused += refuses(m, ints[i].name, what);
        total++;
    }
    printf("  %d of %d refused with NACRE_ERROR_INVALID_ARGUMENT, naming the field\n", refused, total);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_stability_extreme");
    ctx = rt_context_create();
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    rt_scratch(base_png, sizeof base_png, "stab_ext_base.png");
    rt_scratch(bump_png, sizeof bump_png, "stab_ext_bump.png");
    rt_scratch(check_png, sizeof check_png, "stab_ext_checker.png");
    CHECK(rt_write_texture(base_png, 64, 64, false, st_base_texel, NULL));
    CHECK(rt_write_texture(bump_png, 64, 64, true, st_bump_texel, NULL));
    CHECK(rt_write_texture(check_png, 64, 64, false, checker_texel, NULL));
    if (plane) {
        double t0 = nt_now_s();
        NT_RUN(test_depths);
        double t1 = nt_now_s();
        NT_RUN(test_opacities);
        double t2 = nt_now_s();
        NT_RUN(test_blurs);
        NT_RUN(test_gaussian);
        NT_RUN(test_pyramid);
        NT_RUN(test_base_pyramid);
        double t3 = nt_now_s();
        NT_RUN(test_sizes);
        NT_RUN(test_api_limits);
        printf("energy: %d white renders, the brightest pixel is %.2e from ambient + light\n", white_renders,
               worst_excess);
        printf("times: depths %.1f s, opacities %.1f s, blurs %.1f s, sizes %.1f s\n", t1 - t0, t2 - t1, t3 - t2,
               nt_now_s() - t3);
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_stability_extreme");
}
