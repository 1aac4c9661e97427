/* The outer surface's glTF terms (docs/technique.md, section 5.3): "specular" "model": "ggx",
 * "emission" and "base_factor", on lavapipe and in the CPU reference.
 *  (a) GGX known answers: the plane seen along its normal, one directional light at 0, 30 and 60
 *      degrees from it, a dielectric and a metal: the centre pixel (the view along the normal)
 *      equals (1 - metallic) base I N.L + pi D Vis F I N.L written out in the angle, on the GPU
 *      and in the reference;
 *  (b) glossy black plastic (base 0.02, roughness 0.3) on the sphere shows a highlight: the
 *      share of covered pixels above 0.02 linear, against the highlight left out;
 *  (c) emission adds unlit: a black plane lit from behind shows its emission, GPU and reference;
 *  (d) base_factor multiplies a base map, channel by channel;
 *  (e) leave-out: a material without them keeps the constants it had (SPECULAR 0 or 1, SURFACE 0),
 *      and each one sets its own;
 *  (g) the surface's maps: a metallic-roughness map (G x roughness, B x metallic) against the closed
 *      form, an occlusion map that darkens the ambient and not the light (both lighting modes), an
 *      emission map times the emission; GPU and reference; and each map is loaded only where the
 *      composite reads it;
 *  (h) extremes: roughness 0 (alpha at its floor) on a metal at the highlight's centre and the
 *      largest emission are finite, with the floor's closed form;
 *  (i) the fallback leaves out a surface map on another UV set or with another transform than the
 *      base colour texture's, instead of refusing the asset;
 *  (f) the glTF fallback (tests/data/scenes/pbr.json, made by tools/fixture/gen_scene_fixture.c):
 *      each object's material carries its glTF values; in the picture the glossy black plastic
 *      shows its highlight, the gold is gold where lit, and the emissive sphere is at least as
 *      bright as its emission everywhere; the textured one takes every map by its gltf: name, and
 *      its emissive texture shows (red 1 and blue 0 over the grey base's light). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "nacre/scene.h"
#include "params.h"
#include "render_util.h"
#include "scene_internal.h"
#include "testlib.h"

#define SIDE 33 /* odd: the centre pixel's ray is the camera's axis */
#define REL_TOL 3e-3 /* rgba16f and float against double */
#define ABS_TOL 2e-4

static const double PI = 3.14159265358979323846;

static bool near(double got, double want) { return fabs(got - want) <= REL_TOL * fabs(want) + ABS_TOL; }

/* The plane's normal and a unit vector along it. */
static void plane_frame(const nacre_mesh *plane, double N[3], double T[3])
{
    for (int c = 0; c < 3; ++c) N[c] = plane->vertices[0].normal[c];
    const double a[3] = {fabs(N[0]) < 0.9 ? 1.0 : 0.0, fabs(N[0]) < 0.9 ? 0.0 : 1.0, 0};
    double d = a[0] * N[0] + a[1] * N[1] + a[2] * N[2], l = 0;
    for (int c = 0; c < 3; ++c) T[c] = a[c] - d * N[c], l += T[c] * T[c];
    for (int c = 0; c < 3; ++c) T[c] /= sqrt(l);
}

static bool ref_render(const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *f, int w, int h,
                       nacre_image *out)
{
    nacre_error err = {0};
    nacre_ref_desc d = {.material = m, .mesh = mesh, .width = w, .height = h, .frame = *f, .threads = 2};
    nacre_result r = nacre_ref_render(&d, out, &err);
    CHECK_MSG(r == NACRE_OK, "nacre_ref_render: %s", err.message);
    return r == NACRE_OK;
}

static const float *centre(const nacre_image *img) { return img->rgba + 4 * ((size_t)(img->height / 2) * img->width + img->width / 2); }

/* The centre pixel on both GPU paths and in the reference against want[3] (tol: relative). */
static void check_centre(const nacre_material *m, nacre_context *ctx, const nacre_mesh *mesh, const nacre_frame_desc *f,
                         const double want[3], double tol, const char *what)
{
    nacre_image frag = {0}, comp = {0}, ref = {0};
    bool ok = rt_render(ctx, m, mesh, SIDE, SIDE, NACRE_PATH_FRAGMENT, f, &frag, NULL);
    ok = rt_render(ctx, m, mesh, SIDE, SIDE, NACRE_PATH_COMPUTE, f, &comp, NULL) && ok;
    ok = ref_render(m, mesh, f, SIDE, SIDE, &ref) && ok;
    CHECK(ok);
    for (int c = 0; ok && c < 3; ++c) {
        const double g = centre(&frag)[c], k = centre(&comp)[c], r = centre(&ref)[c], lim = tol * want[c] + ABS_TOL;
        if (c == 0) printf("%s: red %.5f, fragment %.5f, compute %.5f, reference %.5f\n", what, want[c], g, k, r);
        CHECK_MSG(fabs(g - want[c]) <= lim && fabs(k - want[c]) <= lim && fabs(r - want[c]) <= lim,
                  "%s channel %d: fragment %.6f, compute %.6f, reference %.6f, want %.6f", what, c, g, k, r, want[c]);
    }
    nacre_image_free(&frag);
    nacre_image_free(&comp);
    nacre_image_free(&ref);
}

/* ---- (a) GGX against its closed form --------------------------------------------------- */

/* With the view along the normal (N.V = 1) and the light theta from it, H halves the angle:
 * N.H = V.H = cos(theta / 2), N.L = cos(theta). */
static double ggx_closed(double theta, double alpha, double F0, double intensity)
{
    const double nl = cos(theta), h = cos(theta / 2), a2 = alpha * alpha;
    const double D = a2 / (PI * pow((a2 - 1) * h * h + 1, 2));
    const double vis = 0.5 / (nl + sqrt(nl * nl * (1 - a2) + a2));
    const double F = F0 + (1 - F0) * pow(1 - h, 5);
    return PI * D * vis * F * intensity * nl;
}

static void test_ggx_known(nacre_context *ctx, const nacre_mesh *plane)
{
    double N[3], T[3];
    plane_frame(plane, N, T);
    const float base[3] = {0.9f, 0.6f, 0.3f};
    const double roughness = 0.4, alpha = roughness * roughness, I = 1.5;
    nacre_material *m = nacre_material_create_default(1);
    memcpy(m->layers[0].base_color, base, sizeof base);
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->specular_model = NACRE_SPECULAR_GGX;
    m->specular_roughness = (float)roughness;
    const double metals[2] = {0, 1}, angles[3] = {0, 30, 60};
    for (int mi = 0; mi < 2; ++mi)
        for (int ai = 0; ai < 3; ++ai) {
            m->specular_metallic = (float)metals[mi];
            const double th = angles[ai] * PI / 180;
            nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}, .light_count = 1};
            f.lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = (float)I};
            for (int c = 0; c < 3; ++c) f.lights[0].direction[c] = (float)(cos(th) * N[c] + sin(th) * T[c]);
            double want[3];
            for (int c = 0; c < 3; ++c) {
                const double F0 = 0.04 + (base[c] - 0.04) * metals[mi];
                want[c] = (1 - metals[mi]) * base[c] * I * cos(th) + ggx_closed(th, alpha, F0, I);
            }
            char what[64];
            snprintf(what, sizeof what, "(a) metallic %.0f, light %2.0f deg", metals[mi], angles[ai]);
            check_centre(m, ctx, plane, &f, want, REL_TOL, what);
        }
    nacre_material_destroy(m);
}

/* ---- (b) glossy black plastic ---------------------------------------------------------- */

static double share_above(const nacre_image *img, double level)
{
    size_t covered = 0, above = 0;
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f)) continue;
        covered++;
        if (fmaxf(p[0], fmaxf(p[1], p[2])) > level) above++;
    }
    return covered ? (double)above / (double)covered : 0;
}

static void test_black_plastic(nacre_context *ctx, const nacre_mesh *sphere)
{
    nacre_material *m = nacre_material_create_default(1);
    for (int c = 0; c < 3; ++c) m->layers[0].base_color[c] = 0.02f;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->specular_model = NACRE_SPECULAR_GGX;
    m->specular_roughness = 0.3f;
    /* A light that keeps the diffuse below the level (0.02 x (0.03 + 0.9) < 0.02). */
    nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 15}, .light_count = 1};
    f.lights[0] = rt_dir_light(35, 40, 0.9f, 1, 1, 1);
    nacre_image glossy = {0}, plain = {0};
    CHECK(rt_render(ctx, m, sphere, 128, 128, NACRE_PATH_AUTO, &f, &glossy, NULL));
    m->specular_model = NACRE_SPECULAR_BLINN_PHONG; /* strength 0: no highlight, the old fallback */
    CHECK(rt_render(ctx, m, sphere, 128, 128, NACRE_PATH_AUTO, &f, &plain, NULL));
    const double g = share_above(&glossy, 0.02), p = share_above(&plain, 0.02);
    printf("(b) glossy black plastic: %.2f%% of its pixels above 0.02 linear (without the highlight %.2f%%)\n", 100 * g,
           100 * p);
    CHECK_MSG(g >= 0.02, "only %.2f%% of the pixels show the highlight", 100 * g);
    CHECK_MSG(p == 0, "without the highlight %.2f%% are above 0.02: the check cannot tell", 100 * p);
    nacre_image_free(&glossy);
    nacre_image_free(&plain);
    nacre_material_destroy(m);
}

/* ---- (c) emission ---------------------------------------------------------------------- */

static void test_emission(nacre_context *ctx, const nacre_mesh *plane)
{
    double N[3], T[3];
    plane_frame(plane, N, T);
    nacre_material *m = nacre_material_create_default(1);
    memset(m->layers[0].base_color, 0, sizeof m->layers[0].base_color);
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    const float e[3] = {2.0f, 0.5f, 0.25f};
    memcpy(m->emission, e, sizeof e);
    nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}, .light_count = 1};
    f.lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 3};
    for (int c = 0; c < 3; ++c) f.lights[0].direction[c] = (float)-N[c]; /* behind: it lights nothing */
    nacre_image gpu = {0}, ref = {0};
    bool ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_AUTO, &f, &gpu, NULL);
    ok = ref_render(m, plane, &f, SIDE, SIDE, &ref) && ok;
    CHECK(ok);
    size_t covered = 0, bad = 0;
    for (size_t i = 0; ok && i < (size_t)SIDE * SIDE; ++i) {
        if (!(gpu.rgba[4 * i + 3] > 0.5f)) continue;
        covered++;
        for (int c = 0; c < 3; ++c)
            if (!near(gpu.rgba[4 * i + c], e[c]) || !near(ref.rgba[4 * i + c], e[c])) bad++;
    }
    printf("(c) emission %g %g %g unlit: %zu covered pixels, %zu channels off (centre GPU %.4f, reference %.4f)\n", e[0],
           e[1], e[2], covered, bad, ok ? centre(&gpu)[0] : 0.0, ok ? centre(&ref)[0] : 0.0);
    CHECK(covered > (size_t)SIDE * SIDE / 4);
    CHECK(bad == 0);
    nacre_image_free(&gpu);
    nacre_image_free(&ref);
    nacre_material_destroy(m);
}

/* ---- (d) base_factor times a base map -------------------------------------------------- */

static void grey_texel(double u, double v, const void *user, float rgba[4])
{
    (void)u, (void)v, (void)user;
    rgba[0] = 0.7f, rgba[1] = 0.5f, rgba[2] = 0.3f, rgba[3] = 1;
}

static void test_base_factor(nacre_context *ctx, const nacre_mesh *plane)
{
    char path[4096];
    rt_scratch(path, sizeof path, "pbr_base.png");
    CHECK(rt_write_texture(path, 8, 8, false, grey_texel, NULL));
    nacre_material *m = nacre_material_create_default(1);
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = rt_strdup(path);
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    nacre_frame_desc f = {.camera = {.yaw_deg = 10, .pitch_deg = 10}};
    nacre_image one = {0}, scaled = {0};
    bool ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_AUTO, &f, &one, NULL);
    const float k[3] = {0.5f, 0.25f, 1.0f};
    memcpy(m->layers[0].base_factor, k, sizeof k);
    ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_AUTO, &f, &scaled, NULL) && ok;
    CHECK(ok);
    const float *a = ok ? centre(&one) : NULL, *b = ok ? centre(&scaled) : NULL;
    for (int c = 0; ok && c < 3; ++c) {
        if (c == 0) printf("(d) base_factor %g %g %g: centre red %.5f -> %.5f\n", k[0], k[1], k[2], a[0], b[0]);
        CHECK_MSG(a[c] > 0.01f && near(b[c], k[c] * a[c]), "channel %d: %.5f, want %g x %.5f", c, b[c], k[c], a[c]);
    }
    nacre_image_free(&one);
    nacre_image_free(&scaled);
    nacre_material_destroy(m);
}

/* ---- (e) leave-out --------------------------------------------------------------------- */

static void spec_of(const nacre_material *m, const nacre_mesh *mesh, uint32_t spec[NACRE_SC_COUNT])
{
    static nacre_params p; /* large */
    int none[NACRE_MAX_LAYERS];
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k) none[k] = -1;
    nacre_params_init(&p, m, mesh, none, none, none, none, m->lightmap_size);
    nacre_params_spec(&p, m, 1, spec);
}

static void test_leftout(const nacre_mesh *plane)
{
    nacre_material *m = nacre_material_create_default(2);
    uint32_t s[NACRE_SC_COUNT];
    spec_of(m, plane, s);
    CHECK(s[NACRE_SC_SPECULAR] == NACRE_HL_OFF && s[NACRE_SC_SURFACE] == 0);
    m->specular_strength = 0.5f;
    spec_of(m, plane, s);
    CHECK(s[NACRE_SC_SPECULAR] == NACRE_HL_BLINN_PHONG && s[NACRE_SC_SURFACE] == 0);
    /* GGX's numbers alone change nothing: the model switches it on. */
    m->specular_roughness = 0.2f, m->specular_metallic = 1;
    spec_of(m, plane, s);
    CHECK(s[NACRE_SC_SPECULAR] == NACRE_HL_BLINN_PHONG && s[NACRE_SC_SURFACE] == 0);
    m->specular_model = NACRE_SPECULAR_GGX;
    spec_of(m, plane, s);
    CHECK(s[NACRE_SC_SPECULAR] == NACRE_HL_GGX && s[NACRE_SC_SURFACE] == 0);
    m->emission[1] = 0.1f;
    spec_of(m, plane, s);
    CHECK(s[NACRE_SC_SURFACE] == NACRE_SURFACE_EMISSION);
    m->layers[1].base_factor[2] = 0.5f;
    spec_of(m, plane, s);
    CHECK(s[NACRE_SC_SURFACE] == (NACRE_SURFACE_EMISSION | NACRE_SURFACE_BASE_FACTOR));
    nacre_material_destroy(m);
}

/* ---- (g) the surface's maps ------------------------------------------------------------ */

typedef struct texel { float rgba[4]; } texel;

static void const_texel(double u, double v, const void *user, float rgba[4])
{
    (void)u, (void)v;
    memcpy(rgba, ((const texel *)user)->rgba, 4 * sizeof *rgba);
}

/* A constant texture in the scratch directory: `encoded` keeps the bytes (linear maps). */
static char *const_texture(const char *name, bool encoded, float r, float g, float b)
{
    char path[4096];
    rt_scratch(path, sizeof path, name);
    texel t = {{r, g, b, 1}};
    CHECK(rt_write_texture(path, 4, 4, encoded, const_texel, &t));
    return rt_strdup(path);
}

static uint32_t texture_count(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh)
{
    nacre_renderer *r = NULL;
    nacre_image img = {0};
    nacre_frame_desc f = {0};
    uint32_t n = UINT32_MAX;
    if (rt_render(ctx, m, mesh, 16, 16, NACRE_PATH_AUTO, &f, &img, &r)) n = nacre_renderer_stats(r)->texture_count;
    nacre_image_free(&img);
    nacre_renderer_destroy(r);
    return n;
}

static void test_surface_maps(nacre_context *ctx, const nacre_mesh *plane)
{
    double N[3], T[3];
    plane_frame(plane, N, T);
    const float base[3] = {0.9f, 0.6f, 0.3f};
    const double I = 1.5, th = 30 * PI / 180, G = 128 / 255.0, B = 1.0;
    nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}, .light_count = 1};
    f.lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = (float)I};
    for (int c = 0; c < 3; ++c) f.lights[0].direction[c] = (float)(cos(th) * N[c] + sin(th) * T[c]);

    /* Metallic-roughness: roughness 0.8 x G, metallic 0.6 x B. */
    nacre_material *m = nacre_material_create_default(1);
    memcpy(m->layers[0].base_color, base, sizeof base);
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->specular_model = NACRE_SPECULAR_GGX;
    m->specular_roughness = 0.8f, m->specular_metallic = 0.6f;
    m->metallic_roughness_path = const_texture("pbr_mr.png", true, 0, (float)G, (float)B);
    const double rough = 0.8 * G, metal = 0.6 * B;
    double want[3];
    for (int c = 0; c < 3; ++c) {
        const double F0 = 0.04 + (base[c] - 0.04) * metal;
        want[c] = (1 - metal) * base[c] * I * cos(th) + ggx_closed(th, rough * rough, F0, I);
    }
    check_centre(m, ctx, plane, &f, want, REL_TOL, "(g) metallic-roughness map");
    CHECK(texture_count(ctx, m, plane) == 1);
    m->specular_model = NACRE_SPECULAR_BLINN_PHONG; /* the map is GGX's: not loaded */
    CHECK(texture_count(ctx, m, plane) == 0);
    free(m->metallic_roughness_path);
    m->metallic_roughness_path = NULL;

    /* Occlusion: the ambient x (1 + 0.8 (R - 1)), the light as it is, in both lighting modes. */
    const double R = 64 / 255.0, amb = 0.2, ao = 1 + 0.8 * (R - 1);
    m->specular_model = NACRE_SPECULAR_BLINN_PHONG;
    m->ambient[0] = m->ambient[1] = m->ambient[2] = (float)amb;
    m->occlusion_path = const_texture("pbr_ao.png", true, (float)R, 0, 0);
    m->occlusion_strength = 0.8f;
    const nacre_lighting modes[2] = {NACRE_LIGHTING_NORMAL_TAPS, NACRE_LIGHTING_LIGHTMAP};
    for (int i = 0; i < 2; ++i) {
        m->lighting = modes[i];
        for (int c = 0; c < 3; ++c) want[c] = base[c] * (amb * ao + I * cos(th));
        check_centre(m, ctx, plane, &f, want, REL_TOL, modes[i] == NACRE_LIGHTING_LIGHTMAP ? "(g) occlusion map, lightmap" : "(g) occlusion map, normal-taps");
    }
    CHECK(texture_count(ctx, m, plane) == 1);
    m->occlusion_strength = 0; /* reads no map */
    CHECK(texture_count(ctx, m, plane) == 0);
    free(m->occlusion_path);
    m->occlusion_path = NULL;

    /* Emission map (sRGB, decoded) x emission, on black with the light behind. */
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    memset(m->layers[0].base_color, 0, sizeof m->layers[0].base_color);
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    for (int c = 0; c < 3; ++c) f.lights[0].direction[c] = (float)-N[c];
    const float tex[3] = {0.5f, 0.25f, 1.0f};
    m->emission_path = const_texture("pbr_emission.png", false, tex[0], tex[1], tex[2]);
    CHECK(texture_count(ctx, m, plane) == 0); /* no emission: not loaded */
    m->emission[0] = m->emission[1] = m->emission[2] = 2;
    for (int c = 0; c < 3; ++c) want[c] = 2.0 * tex[c];
    check_centre(m, ctx, plane, &f, want, 0.01, "(g) emission map"); /* 8-bit sRGB */
    CHECK(texture_count(ctx, m, plane) == 1);
    nacre_material_destroy(m);
}

static void test_extremes(nacre_context *ctx, const nacre_mesh *plane, const nacre_mesh *sphere)
{
    double N[3], T[3];
    plane_frame(plane, N, T);
    nacre_material *m = nacre_material_create_default(1);
    for (int c = 0; c < 3; ++c) m->layers[0].base_color[c] = 1;
    m->ambient[0] = m->ambient[1] = m->ambient[2] = 0;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->specular_model = NACRE_SPECULAR_GGX;
    m->specular_roughness = 0, m->specular_metallic = 1;
    nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}, .light_count = 1};
    f.lights[0] = (nacre_light){.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1};
    for (int c = 0; c < 3; ++c) f.lights[0].direction[c] = (float)N[c];
    const double peak = ggx_closed(0, NACRE_GGX_ALPHA_MIN, 1.0, 1.0), want[3] = {peak, peak, peak};
    check_centre(m, ctx, plane, &f, want, REL_TOL, "(h) roughness 0, metal, at the highlight's centre");
    CHECK(peak < 65504);
    m->emission[0] = m->emission[1] = m->emission[2] = 10000;
    nacre_frame_desc g = {.camera = {.yaw_deg = 30, .pitch_deg = 20}};
    nacre_image img = {0};
    CHECK(rt_render(ctx, m, sphere, 64, 64, NACRE_PATH_AUTO, &g, &img, NULL));
    rt_image_info info = rt_inspect(&img);
    printf("(h) roughness 0, emission 10000 on the sphere: %zu non-finite, max %.1f\n", info.nonfinite, info.max_rgb);
    CHECK(info.nonfinite == 0 && info.covered > 0 && info.min_rgb >= 10000 * (1 - REL_TOL));
    nacre_image_free(&img);
    nacre_material_destroy(m);
}

static void test_fallback_uv_sets(void)
{
    nacre_io_gltf_material gm = {.name = (char *)"m", .base_color = {1, 1, 1, 1}, .metallic = 1, .roughness = 1};
    gm.base_color_texture = (nacre_io_gltf_texture){.present = 1};
    gm.occlusion_texture = (nacre_io_gltf_texture){.present = 1, .texcoord = 1};            /* UV1: left out */
    gm.emissive_texture = (nacre_io_gltf_texture){.present = 1, .has_transform = 1, .scale = {2, 2}}; /* another transform */
    gm.metallic_roughness_texture = (nacre_io_gltf_texture){.present = 1};                 /* taken */
    nacre_material *m = scene_pbr_material(&gm, "m");
    CHECK(m && m->metallic_roughness_path && !m->occlusion_path && !m->emission_path);
    nacre_material_destroy(m);
    gm.occlusion_texture.texcoord = 0;
    gm.emissive_texture.has_transform = 0;
    m = scene_pbr_material(&gm, "m");
    CHECK(m && m->metallic_roughness_path && m->occlusion_path && m->emission_path);
    nacre_material_destroy(m);
}

/* The keys through the file format: nacre_material_write writes only what reads back equal. */
static void test_write_roundtrip(void)
{
    nacre_material *m = nacre_material_create_default(1);
    m->specular_model = NACRE_SPECULAR_GGX;
    m->specular_roughness = 0.25f, m->specular_metallic = 0.75f;
    m->emission[0] = 3, m->emission[2] = 0.5f;
    m->occlusion_strength = 0.5f;
    m->layers[0].base_factor[1] = 0.5f;
    m->metallic_roughness_path = const_texture("pbr_rt_mr.png", true, 0, 0.5f, 1);
    m->occlusion_path = const_texture("pbr_rt_ao.png", true, 0.5f, 0, 0);
    m->emission_path = const_texture("pbr_rt_e.png", false, 1, 1, 1);
    char path[4096];
    rt_scratch(path, sizeof path, "pbr_roundtrip.json");
    nacre_error err = {0};
    CHECK_MSG(nacre_material_write(m, path, &err) == NACRE_OK, "%s", err.message);
    nacre_material *r = NULL;
    CHECK_MSG(nacre_material_load(path, &r, &err) == NACRE_OK, "%s", err.message);
    if (r) {
        CHECK(r->specular_model == NACRE_SPECULAR_GGX && r->specular_roughness == 0.25f && r->specular_metallic == 0.75f);
        CHECK(r->emission[0] == 3 && r->emission[1] == 0 && r->emission[2] == 0.5f && r->occlusion_strength == 0.5f);
        CHECK(r->layers[0].base_factor[0] == 1 && r->layers[0].base_factor[1] == 0.5f);
        CHECK(r->metallic_roughness_path && strstr(r->metallic_roughness_path, "pbr_rt_mr.png"));
        CHECK(r->occlusion_path && strstr(r->occlusion_path, "pbr_rt_ao.png"));
        CHECK(r->emission_path && strstr(r->emission_path, "pbr_rt_e.png"));
    }
    nacre_material_destroy(r);
    nacre_material_destroy(m);
}

/* ---- (f) the glTF fallback in a scene ---------------------------------------------------- */

static const nacre_scene_object *object_named(const nacre_scene *s, const char *name, uint32_t *index)
{
    for (uint32_t i = 0; i < s->object_count; ++i)
        if (!strcmp(s->objects[i].name, name)) return *index = i, &s->objects[i];
    CHECK_MSG(0, "no object \"%s\"", name);
    return NULL;
}

static void test_scene_fallback(nacre_context *ctx)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    if (nacre_scene_load(nt_src("tests/data/scenes/pbr.json"), &s, &err) != NACRE_OK) {
        CHECK_MSG(0, "%s", err.message);
        return;
    }
    uint32_t ib = 0, ig = 0, ie = 0, it = 0;
    const nacre_scene_object *black = object_named(s, "pbr.gltf/GlossyBlack", &ib);
    const nacre_scene_object *gold = object_named(s, "pbr.gltf/Gold", &ig), *glow = object_named(s, "pbr.gltf/Glow", &ie);
    const nacre_scene_object *tex = object_named(s, "pbr.gltf/Textured", &it);
    if (!black || !gold || !glow || !tex) {
        nacre_scene_destroy(s);
        return;
    }
    const nacre_material *mb = black->material, *mg = gold->material, *me = glow->material;
    CHECK(black->material_from_gltf && mb->specular_model == NACRE_SPECULAR_GGX);
    CHECK(mb->specular_metallic == 0 && fabsf(mb->specular_roughness - 0.3f) < 1e-6f);
    CHECK(fabsf(mb->layers[0].base_color[0] - 0.02f) < 1e-6f);
    CHECK(mg->specular_metallic == 1 && fabsf(mg->layers[0].base_color[1] - 0.766f) < 1e-6f);
    /* emissiveFactor [1, 0.5, 0.25] times emissiveStrength 2 */
    CHECK(me->emission[0] == 2 && me->emission[1] == 1 && me->emission[2] == 0.5f);
    CHECK(mb->emission[0] == 0 && mg->emission[0] == 0);
    const nacre_material *mt = tex->material;
    const nacre_layer *lt = &mt->layers[0];
    CHECK(lt->base_source == NACRE_SOURCE_MAP && !strcmp(lt->base_path, NACRE_GLTF_BASE_COLOR) && lt->base_factor[0] == 0.5f);
    CHECK(mt->metallic_roughness_path && !strcmp(mt->metallic_roughness_path, NACRE_GLTF_METALLIC_ROUGHNESS));
    CHECK(mt->occlusion_path && !strcmp(mt->occlusion_path, NACRE_GLTF_OCCLUSION) && mt->occlusion_strength == 1);
    CHECK(mt->emission_path && !strcmp(mt->emission_path, NACRE_GLTF_EMISSIVE) && mt->emission[0] == 1);
    CHECK_MSG(tex->texture_count == 4, "%u textures resolved", tex->texture_count);

    enum { W = 320, H = 112 };
    nacre_renderer *r = NULL;
    nacre_image img = {0};
    nacre_result res = nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = s, .width = W, .height = H}, &r, &err);
    if (res == NACRE_OK) res = nacre_renderer_render(r, &s->frame, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, &img, &err);
    CHECK_MSG(res == NACRE_OK, "%s", err.message);
    size_t n[4] = {0}, black_lit = 0, gold_warm = 0, glow_dim = 0, tex_dim = 0;
    double glow_min = INFINITY;
    for (int y = 0; res == NACRE_OK && y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int o = nacre_scene_pick(s, &s->frame.camera, W, H, x + 0.5f, y + 0.5f);
            const float *p = img.rgba + 4 * ((size_t)y * W + x);
            if (o == (int)ib) n[0]++, black_lit += fmaxf(p[0], fmaxf(p[1], p[2])) > 0.02f;
            if (o == (int)ig) n[1]++, gold_warm += p[0] > 0.05f && p[0] > 1.5f * p[2];
            /* The emissive texture: red 1 and blue 0, over a grey base's light. */
            if (o == (int)it) n[3]++, tex_dim += p[0] < 0.99f || p[0] - p[2] < 0.9f;
            if (o == (int)ie) {
                n[2]++;
                glow_min = fmin(glow_min, p[0]);
                glow_dim += p[0] < 0.99f * me->emission[0] || p[1] < 0.99f * me->emission[1] || p[2] < 0.99f * me->emission[2];
            }
        }
    printf("(f) scene fallback: glossy black %.1f%% of %zu px above 0.02, gold %.1f%% of %zu px warm and lit, glow's "
           "darkest red %.3f (emission %g) over %zu px\n",
           n[0] ? 100.0 * black_lit / n[0] : 0.0, n[0], n[1] ? 100.0 * gold_warm / n[1] : 0.0, n[1], glow_min,
           me->emission[0], n[2]);
    CHECK(n[0] > 500 && n[1] > 500 && n[2] > 500);
    CHECK_MSG(black_lit >= n[0] / 50, "the glossy black plastic shows %zu of %zu px", black_lit, n[0]);
    CHECK(gold_warm >= n[1] / 20);
    CHECK_MSG(glow_dim == 0, "%zu px of the emissive sphere below its emission", glow_dim);
    printf("(f) textured: %zu px, %zu without the emissive texture's red over blue\n", n[3], tex_dim);
    CHECK(n[3] > 500 && tex_dim == 0);
    nacre_image_free(&img);
    nacre_renderer_destroy(r);
    nacre_scene_destroy(s);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_pbr");
    nacre_mesh *plane = NULL, *sphere = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    CHECK(nacre_mesh_create_builtin("sphere", &sphere, &err) == NACRE_OK);
    if (plane) NT_RUN_WITH(test_leftout, plane);
    NT_RUN(test_write_roundtrip);
    NT_RUN(test_fallback_uv_sets);
    nacre_context *ctx = rt_context_create();
    if (plane && sphere) {
        NT_RUN_WITH(test_ggx_known, ctx, plane);
        NT_RUN_WITH(test_black_plastic, ctx, sphere);
        NT_RUN_WITH(test_emission, ctx, plane);
        NT_RUN_WITH(test_base_factor, ctx, plane);
        NT_RUN_WITH(test_surface_maps, ctx, plane);
        NT_RUN_WITH(test_extremes, ctx, plane, sphere);
    }
    NT_RUN_WITH(test_scene_fallback, ctx);
    nacre_mesh_destroy(plane);
    nacre_mesh_destroy(sphere);
    rt_context_finish(ctx);
    return nt_finish("test_pbr");
}
