/* base_blur "pyramid" (docs/technique.md 5.2): the Gaussian pyramid's levels, the GPU's reads
 * of it against the reference's exact Gaussian on a plane whose UVs are stretched along u,
 * what is left out, and the extremes.
 *
 *   levels   engine/image/map_pyramid.c on a step edge: each level's spread is the Gaussian variance
 *            it promises (a box mip chain has a third of it and fails);
 *   stretch  blurred-normal on the plane, the blurred layer magnified, u stretched by s = 1 to 4
 *            (the blur ellipse's variance ratio s^2): the pyramid against the exact Gaussian,
 *            beside 64 Poisson taps against the exact disc; held to bounds up to a ratio of 2,
 *            where the pair of reads is exact, and printed beyond (--measure: the table of
 *            docs/technique.md 5.2 with each setting's composite time);
 *   leftout  pyramids only for maps some layer blurs, none with "taps", no bytes added;
 *   extreme  a radius past the top level (the map's mean), zero depth, 64 layers, grazing views:
 *            finite everywhere. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "nacre/util.h"
#include "map_pyramid.h"
#include "ref_store.h"
#include "render_util.h"
#include "shared.h"
#include "testlib.h"

#define TEX 256
#define PLANE_M 0.2  /* the built-in plane: metres per UV unit */
#define SIZE 64
#define DEPTH_M 0.002
#define RADIUS_TEXELS 8.0 /* the blurred layer's radius along v, texels (test_stretch also 2) */

static bool g_measure;
/* --quick (the sanitizer build, where each reference takes tens of times longer): the stretch
 * table's pyramid column at stretches 1 and 2 only, with the same bounds. */
static bool g_quick;

/* ---- levels ------------------------------------------------------------------------------- */

/* Variance (level-0 texels^2) of the edge at x = w/2 in row y of a level of side lw, from the
 * steps between texel centres (a histogram of the edge's derivative, bins 2^L wide: Sheppard's
 * h^2 / 12 is taken off). */
static double edge_variance(const uint8_t *px, int lw, int channels, int ch, bool srgb, int w)
{
    double h = (double)w / lw, m0 = 0, m1 = 0, m2 = 0;
    for (int i = lw / 4; i < 3 * lw / 4; ++i) {
        double a = px[i * channels + ch] / 255.0, b = px[(i + 1) * channels + ch] / 255.0;
        if (srgb) a = nacre_srgb_decode(a), b = nacre_srgb_decode(b);
        double d = b - a, x = (i + 1) * h - w / 2.0;
        m0 += d, m1 += d * x, m2 += d * x * x;
    }
    double mean = m1 / m0;
    return m2 / m0 - mean * mean - h * h / 12.0;
}

static void test_levels(void)
{
    /* 1024 wide: the two edges (the map wraps) stay 10 sigma apart up to level 6. */
    const int w = 1024, h = 8, levels = 7;
    for (int channels = 1; channels <= 4; channels += 3) {
        bool srgb = channels == 4;
        uint8_t *l0 = malloc((size_t)w * h * channels);
        uint8_t *out = malloc(nacre_map_pyramid_bytes(w, h, channels, levels));
        CHECK(l0 && out);
        if (!l0 || !out) return;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < channels; ++c) l0[((size_t)y * w + x) * channels + c] = x < w / 2 ? 0 : 255;
        CHECK(nacre_map_pyramid_build(l0, w, h, channels, srgb, levels, out));
        const uint8_t *lv = out;
        for (int l = 1; l < levels; ++l) {
            int lw = w >> l, lh = h >> l > 0 ? h >> l : 1;
            double want = NACRE_PYR_PREFILTER * ldexp(1.0, 2 * l);
            for (int c = 0; c < channels; ++c) {
                double got = edge_variance(lv, lw, channels, c, srgb && c < 3, w);
                printf("%s channel %d level %d: variance %.3f, want %.3f (%+.1f%%)\n", srgb ? "srgb" : "linear", c, l,
                       got, want, 100 * (got / want - 1));
                /* 6%: the 8-bit steps and the coarse bins of the top levels. */
                CHECK_MSG(fabs(got / want - 1) < 0.06, "level %d channel %d: variance %.3f, want %.3f", l, c, got, want);
            }
            lv += (size_t)lw * lh * channels;
        }
        free(l0);
        free(out);
    }
}

/* ---- the plane ---------------------------------------------------------------------------- */

/* Detail at several scales, periodic in [0, 1): cells of 16 texels, waves of 37 and 9 per side. */
static void pattern(double u, double v, const void *user, float rgba[4])
{
    (void)user;
    const double PI2 = 6.283185307179586;
    int cell = ((int)floor(u * 16) + (int)floor(v * 16)) & 1;
    rgba[0] = (float)(0.15 + 0.7 * cell);
    rgba[1] = (float)(0.5 + 0.4 * sin(PI2 * 37 * u) * sin(PI2 * 9 * v));
    rgba[2] = (float)(0.5 + 0.4 * sin(PI2 * (5 * u + 23 * v)));
    rgba[3] = 1;
}

/* A clear outer layer over the patterned one, DEPTH_M down, opaque; radius RADIUS_TEXELS along v
 * at a head-on view (no parallax: the blur alone). */
static nacre_material *plane_material(const char *map, nacre_base_blur blur, int taps, double radius_texels)
{
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return NULL;
    m->lighting = NACRE_LIGHTING_BLURRED_NORMAL;
    m->base_blur = blur;
    m->taps = taps;
    m->specular_strength = 0;
    m->view_falloff_m = 1e3f;
    m->layers[0].opacity = 0;
    nacre_layer *l = &m->layers[1];
    l->depth_m = (float)DEPTH_M;
    l->opacity = 1;
    l->base_source = NACRE_SOURCE_MAP;
    l->base_path = rt_strdup(map);
    for (int c = 0; c < 3; ++c) l->blur[c] = (float)(radius_texels / TEX * PLANE_M / DEPTH_M);
    return m;
}

/* The plane with u stretched: s UV units of u where there was one (the map repeats), so u's
 * radius in texels is s times v's. */
static void stretch_u(nacre_mesh *mesh, const nacre_mesh *plane, double s)
{
    for (uint32_t i = 0; i < plane->vertex_count; ++i) {
        mesh->vertices[i].uv[0] = (float)(plane->vertices[i].uv[0] * s);
        mesh->vertices[i].uv_density[0] = (float)(plane->vertices[i].uv_density[0] / s);
    }
    mesh->uv_density_mean[0] = (float)(plane->uv_density_mean[0] / s);
}

static const nacre_frame_desc *frame_of(nacre_frame_desc *f, float pitch, float fov)
{
    *f = (nacre_frame_desc){.camera = {.distance = 0.3f, .pitch_deg = pitch, .fov_deg = fov}, .light_count = 1};
    f->lights[0] = rt_dir_light(20, 50, 1, 1, 1, 1);
    return f;
}

/* RMSE (linear) over the pixels both cover; -1 on failure. */
static double rmse_vs_ref(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, double *ms)
{
    nacre_frame_desc f;
    frame_of(&f, 0, 12);
    nacre_image gpu = {0}, ref = {0};
    nacre_renderer *r = NULL;
    if (!rt_render(ctx, m, mesh, SIZE, SIZE, NACRE_PATH_AUTO, &f, &gpu, &r)) return -1;
    /* The steady composite: a few more frames, their median. */
    nacre_error err = {0};
    for (int i = 0; i < (g_measure ? 8 : 0); ++i) nacre_renderer_render(r, &f, &err);
    *ms = nacre_stats_median_frame_ms(nacre_renderer_stats(r));
    nacre_renderer_destroy(r);
    nacre_ref_desc d = {.material = m, .mesh = mesh, .width = SIZE, .height = SIZE, .frame = f, .tolerance = 1e-3};
    if (rt_ref_render(&d, &ref, NULL, &err) != NACRE_OK) {
        CHECK_MSG(0, "reference: %s", err.message);
        nacre_image_free(&gpu);
        return -1;
    }
    double sum = 0;
    size_t n = 0;
    for (size_t p = 0; p < (size_t)SIZE * SIZE; ++p) {
        const float *a = &gpu.rgba[4 * p], *b = &ref.rgba[4 * p];
        if (a[3] < 0.5f || b[3] < 0.5f) continue;
        for (int c = 0; c < 3; ++c) sum += (double)(a[c] - b[c]) * (a[c] - b[c]);
        n += 3;
    }
    nacre_image_free(&gpu);
    nacre_image_free(&ref);
    CHECK_MSG(n > (size_t)SIZE * SIZE, "the plane covers %zu channels only", n);
    return n ? sqrt(sum / n) : -1;
}

/* One radius: the table's rows, the pyramid held to `bound` up to a variance ratio of 2 (the
 * pair of reads exact there) and to 0.05 beyond. */
static void stretch_rows(nacre_context *ctx, const nacre_mesh *plane, const char *map, double radius, double bound)
{
    static const double ALL[] = {1, 1.25, 1.41, 2, 3, 4}, QUICK[] = {1, 2};
    const double *S = g_quick ? QUICK : ALL;
    const size_t ns = g_quick ? 2 : 6;
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &mesh, &err) == NACRE_OK);
    nacre_material *pyr = plane_material(map, NACRE_BASE_BLUR_PYRAMID, 12, radius);
    nacre_material *taps = plane_material(map, NACRE_BASE_BLUR_TAPS, 64, radius);
    nacre_material *taps12 = plane_material(map, NACRE_BASE_BLUR_TAPS, 12, radius);
    CHECK(pyr && taps && taps12);
    for (size_t i = 0; i < ns && mesh && pyr && taps && taps12; ++i) {
        stretch_u(mesh, plane, S[i]);
        double tp, t64 = NAN, t12 = NAN, e64 = NAN, e12 = NAN;
        double ep = rmse_vs_ref(ctx, pyr, mesh, &tp);
        if (!g_quick) e64 = rmse_vs_ref(ctx, taps, mesh, &t64), e12 = rmse_vs_ref(ctx, taps12, mesh, &t12);
        printf("| %.0f | %.2f | %.2f | %.5f | %.5f | %.5f |", radius, S[i], S[i] * S[i], ep, e64, e12);
        if (g_measure) printf(" %.2f | %.2f | %.2f |", tp, t64, t12);
        printf("\n");
        CHECK(ep >= 0 && (g_quick || (e64 >= 0 && e12 >= 0)));
        if (S[i] * S[i] <= 2.0) CHECK_MSG(ep < bound, "radius %.0f, stretch %.2f: pyramid rmse %.5f", radius, S[i], ep);
        else CHECK_MSG(ep < 0.05, "radius %.0f, stretch %.2f: pyramid rmse %.5f", radius, S[i], ep);
    }
    nacre_material_destroy(pyr);
    nacre_material_destroy(taps);
    nacre_material_destroy(taps12);
    nacre_mesh_destroy(mesh);
}

static void test_stretch(nacre_context *ctx, const nacre_mesh *plane, const char *map)
{
    printf("| radius (texels) | u stretch s | variance ratio | pyramid rmse | 64 taps rmse | 12 taps rmse |%s\n",
           g_measure ? " pyramid ms | 64 taps ms | 12 taps ms |" : "");
    printf("|---:|---:|---:|---:|---:|---:|%s\n", g_measure ? "---:|---:|---:|" : "");
    /* Measured up to a ratio of 2: 0.0043-0.0055 at 8 texels (64 taps: 0.0062-0.0072), and
     * 0.009-0.012 at 2 texels, the first octave (12 taps: 0.009-0.013). */
    stretch_rows(ctx, plane, map, RADIUS_TEXELS, 0.0075);
    stretch_rows(ctx, plane, map, 2.0, 0.022);
}

/* ---- leave-out ---------------------------------------------------------------------------- */

static bool listed(const nacre_stats *s, const char *kind, const char *path)
{
    char want[300];
    snprintf(want, sizeof want, "%s:%s", kind, path);
    for (uint32_t i = 0; i < s->pyramid_count; ++i)
        if (strcmp(s->pyramids[i], want) == 0) return true;
    return false;
}

static void test_leftout(nacre_context *ctx, const nacre_mesh *plane, const char *map, const char *map2)
{
    /* Layer 0: map (never blurred); 1: map2 with blur 0; 2: map2 again, blurred, with map as its
     * opacity map. Only layer 2's reads blur: base:map2 and opacity:map get pyramids. */
    for (int b = 0; b < NACRE_BASE_BLUR_COUNT; ++b) {
        nacre_material *m = nacre_material_create_default(3);
        CHECK(m != NULL);
        if (!m) return;
        m->lighting = NACRE_LIGHTING_BLURRED_NORMAL;
        m->base_blur = (nacre_base_blur)b;
        const char *base[3] = {map, map2, map2};
        for (int k = 0; k < 3; ++k) {
            nacre_layer *l = &m->layers[k];
            l->base_source = NACRE_SOURCE_MAP;
            l->base_path = rt_strdup(base[k]);
            l->depth_m = k ? 0.001f : 0.0f;
            l->opacity = 0.5f;
            for (int c = 0; c < 3; ++c) l->blur[c] = k == 1 ? 0.0f : 1.0f;
        }
        m->layers[2].opacity_source = NACRE_SOURCE_MAP;
        m->layers[2].opacity_path = rt_strdup(map);
        nacre_frame_desc f;
        nacre_image img = {0};
        nacre_renderer *r = NULL;
        bool ok = rt_render(ctx, m, plane, 32, 32, NACRE_PATH_AUTO, frame_of(&f, 0, 0), &img, &r);
        CHECK(ok);
        if (ok) {
            const nacre_stats *s = nacre_renderer_stats(r);
            printf("%s: %u pyramids, %llu texture bytes\n", b ? "pyramid" : "taps", s->pyramid_count,
                   (unsigned long long)s->texture_bytes);
            if (b == NACRE_BASE_BLUR_TAPS) {
                CHECK_MSG(s->pyramid_count == 0, "taps: %u pyramids built", s->pyramid_count);
            } else {
                CHECK_MSG(s->pyramid_count == 2, "pyramid: %u pyramids, want 2", s->pyramid_count);
                CHECK(listed(s, "base", map2) && listed(s, "opacity", map));
                CHECK(!listed(s, "base", map));
            }
            CHECK_MSG(rt_count_nonfinite(&img) == 0, "non-finite pixels");
        }
        nacre_image_free(&img);
        nacre_renderer_destroy(r);
        nacre_material_destroy(m);
    }
}

/* ---- extremes ----------------------------------------------------------------------------- */

static double mean_rgb(const nacre_image *img)
{
    double s = 0;
    size_t n = 0;
    for (size_t p = 0; p < (size_t)img->width * img->height; ++p)
        if (img->rgba[4 * p + 3] > 0.5f) s += img->rgba[4 * p] + img->rgba[4 * p + 1] + img->rgba[4 * p + 2], n += 3;
    return n ? s / n : 0;
}

static double spread_rgb(const nacre_image *img, double mean)
{
    double s = 0;
    size_t n = 0;
    for (size_t p = 0; p < (size_t)img->width * img->height; ++p)
        if (img->rgba[4 * p + 3] > 0.5f)
            for (int c = 0; c < 3; ++c) s += fabs(img->rgba[4 * p + c] - mean), n++;
    return n ? s / n : 0;
}

static void test_extreme(nacre_context *ctx, const nacre_mesh *plane, const char *map)
{
    static const struct { const char *name; double blur_scale, depth_m; int layers; float pitch; } CASES[] = {
        {"past the top level", 1e6, DEPTH_M, 2, 0},
        {"zero depth", 1, 0, 2, 0},
        {"64 layers", 1, DEPTH_M / 63, 64, 30},
        {"grazing", 1, DEPTH_M, 2, 88},
        {"grazing, 64 layers", 1, DEPTH_M / 63, 64, 88},
    };
    for (size_t i = 0; i < sizeof CASES / sizeof *CASES; ++i) {
        nacre_material *m = nacre_material_create_default(CASES[i].layers);
        CHECK(m != NULL);
        if (!m) return;
        m->lighting = NACRE_LIGHTING_BLURRED_NORMAL;
        m->base_blur = NACRE_BASE_BLUR_PYRAMID;
        m->specular_strength = 0;
        for (int k = 1; k < m->layer_count; ++k) {
            nacre_layer *l = &m->layers[k];
            l->base_source = NACRE_SOURCE_MAP;
            l->base_path = rt_strdup(map);
            l->depth_m = (float)CASES[i].depth_m;
            l->opacity = k == m->layer_count - 1 ? 1.0f : k % 2 ? 0.0f : 0.3f;
            for (int c = 0; c < 3; ++c)
                l->blur[c] = (float)fmin(1000.0, CASES[i].blur_scale * RADIUS_TEXELS / TEX * PLANE_M / DEPTH_M);
        }
        m->layers[0].opacity = 0;
        if (CASES[i].blur_scale > 1) m->layers[1].depth_m = 1e3f * m->unit_m; /* 1000 units: the file format's most */
        nacre_frame_desc f;
        nacre_image img = {0};
        bool ok = rt_render(ctx, m, plane, 32, 32, NACRE_PATH_AUTO, frame_of(&f, CASES[i].pitch, 0), &img, NULL);
        CHECK_MSG(ok, "%s: render failed", CASES[i].name);
        size_t bad = ok ? rt_count_nonfinite(&img) : 0;
        printf("%s: %zu non-finite, mean %.4f\n", CASES[i].name, bad, ok ? mean_rgb(&img) : 0.0);
        CHECK_MSG(bad == 0, "%s: %zu non-finite channels", CASES[i].name, bad);
        if (ok && CASES[i].blur_scale > 1) {
            /* Blurred past the top level: the map's mean everywhere, no pattern left. */
            double mu = mean_rgb(&img), sp = spread_rgb(&img, mu);
            CHECK_MSG(sp < 0.05 * mu + 1e-3, "%s: spread %.4f around %.4f", CASES[i].name, sp, mu);
        }
        nacre_image_free(&img);
        nacre_material_destroy(m);
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_map_pyramid");
    for (int i = 1; i < argc; ++i) {
        g_measure |= strcmp(argv[i], "--measure") == 0;
        g_quick |= strcmp(argv[i], "--quick") == 0;
    }
    NT_RUN(test_levels);
    nacre_context *ctx = rt_context_create();
    nacre_error err = {0};
    nacre_mesh *plane = NULL;
    char map[512], map2[512];
    rt_scratch(map, sizeof map, "pyramid_pattern.png");
    rt_scratch(map2, sizeof map2, "pyramid_pattern2.png");
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    CHECK(rt_write_texture(map, TEX, TEX, false, pattern, NULL));
    CHECK(rt_write_texture(map2, TEX / 2, TEX / 2, false, pattern, NULL));
    if (plane && ctx) {
        NT_RUN_WITH(test_stretch, ctx, plane, map);
        NT_RUN_WITH(test_leftout, ctx, plane, map, map2);
        NT_RUN_WITH(test_extreme, ctx, plane, map);
    }
    nacre_mesh_destroy(plane);
    rt_context_finish(ctx);
    return nt_finish("test_map_pyramid");
}
