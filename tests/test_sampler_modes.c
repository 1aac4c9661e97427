/* Per-layer sampler modes (material wrap_u, wrap_v, filter, minify; glTF's samplers):
 *  (a) the reference's reads (ref_tex.c) on a 4 x 4 map: clamp outside [0, 1] is the edge texel,
 *      mirror is symmetric about 0 and 1, nearest is the texel the point falls in, and a wide box
 *      (the summed-area path) past a clamped edge is the edge's value, past a mirrored one the
 *      mirror image's mean;
 *  (b) the GPU against the reference on a plane whose UVs reach from -0.75 to 1.75, magnified, in
 *      each mode: clamp, mirror, nearest, and clamp x mirror with nearest and the base level;
 *      the fragment and compute paths agree, and each mode changes the picture;
 *  (c) leave-out: default modes set no NACRE_SURFACE_SAMPLERS (the composite as it was), any
 *      other does;
 *  (d) the glTF fallback takes its base colour texture's sampler as the layer's modes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "params.h"
#include "ref_tex.h"
#include "render_util.h"
#include "scene_internal.h"
#include "testlib.h"

#define SIDE 64

static void grid_texel(double u, double v, const void *user, float rgba[4])
{
    (void)user;
    const int i = (int)floor(u * 4), j = (int)floor(v * 4);
    rgba[0] = (float)(i + 1) / 5.0f, rgba[1] = (float)(j + 1) / 5.0f, rgba[2] = (i + j) % 2 ? 0.8f : 0.2f, rgba[3] = 1;
}

static char *grid_map(void)
{
    char path[4096];
    rt_scratch(path, sizeof path, "sampler_grid.png");
    CHECK(rt_write_texture(path, 4, 4, false, grid_texel, NULL));
    return rt_strdup(path);
}

static uint32_t mode_of(nacre_wrap u, nacre_wrap v, nacre_filter f, nacre_minify m)
{
    return (uint32_t)u << NACRE_SAMPLER_WRAP_U_SHIFT | (uint32_t)v << NACRE_SAMPLER_WRAP_V_SHIFT |
           (f == NACRE_FILTER_NEAREST ? NACRE_SAMPLER_NEAREST : 0u) | (m == NACRE_MINIFY_BASE ? NACRE_SAMPLER_BASE_LEVEL : 0u);
}

static bool same3(const double *a, const double *b, double tol)
{
    return fabs(a[0] - b[0]) <= tol && fabs(a[1] - b[1]) <= tol && fabs(a[2] - b[2]) <= tol;
}

/* ---- (a) the reference's reads ----------------------------------------------------------- */

static void test_ref_reads(void)
{
    nacre_material *m = nacre_material_create_default(1);
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = grid_map();
    ref_tex t = {0};
    int index[NACRE_MAX_LAYERS], surface = -1;
    nacre_error err = {0};
    CHECK_MSG(ref_tex_load(&t, REF_KIND_BASE, m, index, &surface, &err) == NACRE_OK, "%s", err.message);
    if (!t.texels) {
        nacre_material_destroy(m);
        return;
    }
    const uint32_t CLAMP = mode_of(NACRE_WRAP_CLAMP, NACRE_WRAP_CLAMP, 0, 0);
    const uint32_t MIRROR = mode_of(NACRE_WRAP_MIRROR, NACRE_WRAP_MIRROR, 0, 0);
    const uint32_t NEAREST = mode_of(NACRE_WRAP_REPEAT, NACRE_WRAP_REPEAT, NACRE_FILTER_NEAREST, 0);
    double a[4], b[4];
    /* clamp: the edge texel's column (centre u = 1/8) continues; repeat would read the far side */
    ref_tex_box_mode(&t, 0, CLAMP, -0.7, 0.375, 0, a);
    ref_tex_box_mode(&t, 0, 0, 0.125, 0.375, 0, b);
    CHECK_MSG(same3(a, b, 1e-12), "clamp: %g %g %g against the edge texel %g %g %g", a[0], a[1], a[2], b[0], b[1], b[2]);
    ref_tex_box_mode(&t, 0, 0, -0.7, 0.375, 0, b);
    CHECK(!same3(a, b, 1e-3));
    ref_tex_box_mode(&t, 0, CLAMP, 1.9, -0.6, 0.18, a);
    ref_tex_box_mode(&t, 0, 0, 0.875, 0.125, 0, b);
    CHECK(same3(a, b, 1e-12));
    /* mirror: symmetric about 0 and about 1, and the period is 2 */
    for (int i = 0; i < 5; ++i) {
        const double u = 0.07 + 0.19 * i, v = 0.61 - 0.11 * i;
        ref_tex_box_mode(&t, 0, MIRROR, -u, v, 0, a);
        ref_tex_box_mode(&t, 0, MIRROR, u, v, 0, b);
        CHECK_MSG(same3(a, b, 1e-12), "mirror about 0 at %g", u);
        ref_tex_box_mode(&t, 0, MIRROR, 1 + u, 2 + v, 1.7, a); /* the direct box */
        ref_tex_box_mode(&t, 0, MIRROR, 1 - u, v, 1.7, b);
        CHECK_MSG(same3(a, b, 1e-12), "mirror about 1 at %g", u);
        ref_tex_box_mode(&t, 0, MIRROR, -3 - u, v, 6.5, a); /* the summed-area box */
        ref_tex_box_mode(&t, 0, MIRROR, 1 + u, v, 6.5, b);
        CHECK_MSG(same3(a, b, 1e-9), "mirror's wide box at %g: %g against %g", u, a[0], b[0]);
    }
    /* nearest: the texel itself anywhere inside it */
    ref_tex_box_mode(&t, 0, 0, 0.375, 0.625, 0, b);
    for (int i = 0; i < 4; ++i) {
        ref_tex_box_mode(&t, 0, NEAREST, 0.26 + 0.0625 * i, 0.51 + 0.06 * i, 0.5, a);
        CHECK_MSG(same3(a, b, 1e-12), "nearest at point %d", i);
    }
    /* a wide box wholly past a clamped edge: the edge column's value; one that reaches inside
     * is the mean of what it covers (larger than the edge's red 0.2^2.2 here) */
    ref_tex_box_mode(&t, 0, CLAMP, -3.0, 0.375, 5.0, a);
    ref_tex_box_mode(&t, 0, CLAMP, -7.0, 0.375, 5.0, b);
    CHECK_MSG(same3(a, b, 1e-9), "clamp's wide box: %g against %g", a[0], b[0]);
    ref_tex_box_mode(&t, 0, 0, 0.125, 0.375, 0, b);
    CHECK_MSG(fabs(a[0] - b[0]) < 1e-9, "clamp's wide box: red %g, the edge's %g", a[0], b[0]);
    ref_tex_box_mode(&t, 0, CLAMP, 0.3, 0.375, 5.0, a);
    CHECK(a[0] > b[0] + 0.01);
    printf("(a) the reference's clamp, mirror and nearest reads\n");
    ref_tex_free(&t);
    nacre_material_destroy(m);
}

/* ---- (b) GPU against the reference ------------------------------------------------------- */

/* The plane's UVs scaled 2.5x about the centre: -0.75 .. 1.75. */
static nacre_mesh *wide_plane(void)
{
    nacre_mesh *p = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("plane", &p, &err) == NACRE_OK);
    for (uint32_t i = 0; p && i < p->vertex_count; ++i)
        for (int a = 0; a < 2; ++a) {
            p->vertices[i].uv[a] = (p->vertices[i].uv[a] - 0.5f) * 2.5f + 0.5f;
            p->vertices[i].uv_density[a] /= 2.5f;
        }
    return p;
}

typedef struct mode_case {
    const char *name;
    nacre_wrap u, v;
    nacre_filter filter;
    nacre_minify minify;
} mode_case;

static void test_gpu_ref(nacre_context *ctx)
{
    static const mode_case CASES[] = {
        {"clamp", NACRE_WRAP_CLAMP, NACRE_WRAP_CLAMP, NACRE_FILTER_LINEAR, NACRE_MINIFY_MIPMAPS},
        {"mirror", NACRE_WRAP_MIRROR, NACRE_WRAP_MIRROR, NACRE_FILTER_LINEAR, NACRE_MINIFY_MIPMAPS},
        {"nearest", NACRE_WRAP_REPEAT, NACRE_WRAP_REPEAT, NACRE_FILTER_NEAREST, NACRE_MINIFY_MIPMAPS},
        {"clamp x mirror, nearest, base level", NACRE_WRAP_CLAMP, NACRE_WRAP_MIRROR, NACRE_FILTER_NEAREST,
         NACRE_MINIFY_BASE},
    };
    nacre_mesh *plane = wide_plane();
    if (!plane) return;
    nacre_material *m = nacre_material_create_default(1);
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = grid_map();
    const nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 0}};
    nacre_image plain = {0};
    CHECK(rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_FRAGMENT, &f, &plain, NULL));
    for (size_t c = 0; c < sizeof CASES / sizeof CASES[0]; ++c) {
        nacre_layer *L = &m->layers[0];
        L->wrap_u = CASES[c].u, L->wrap_v = CASES[c].v, L->filter = CASES[c].filter, L->minify = CASES[c].minify;
        nacre_image frag = {0}, comp = {0}, ref = {0};
        bool ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_FRAGMENT, &f, &frag, NULL);
        ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_COMPUTE, &f, &comp, NULL) && ok;
        nacre_error err = {0};
        nacre_ref_desc d = {.material = m, .mesh = plane, .width = SIDE, .height = SIDE, .frame = f, .threads = 2};
        ok = nacre_ref_render(&d, &ref, &err) == NACRE_OK && ok;
        CHECK_MSG(ok, "%s: %s", CASES[c].name, err.message);
        if (ok) {
            /* Covered pixels: on the steep ramps between texels (blue 0.2 to 0.8 in a texel) the
             * rasterizer's UV and lavapipe's 8-bit filter weights move a pixel by a few percent,
             * and nearest puts texel edges between pixels' centres, where a rounding either way
             * is right; so the share of pixels off by more than 2%. */
            size_t n = 0, off = 0, changed = 0;
            for (size_t i = 0; i < (size_t)SIDE * SIDE; ++i) {
                const float *g = frag.rgba + 4 * i, *r = ref.rgba + 4 * i, *p = plain.rgba + 4 * i;
                if (!(g[3] > 0.999f && r[3] > 0.999f)) continue;
                n++;
                bool bad = false, differs = false;
                for (int ch = 0; ch < 3; ++ch) {
                    bad = bad || fabsf(g[ch] - r[ch]) > 0.02f * fabsf(r[ch]) + 1e-3f;
                    differs = differs || fabsf(g[ch] - p[ch]) > 0.02f;
                }
                if (bad && getenv("NACRE_TEST_DEBUG"))
                    printf("  %zu,%zu: gpu %.4f %.4f %.4f ref %.4f %.4f %.4f\n", i % SIDE, i / SIDE, g[0], g[1], g[2], r[0], r[1], r[2]);
                off += bad, changed += differs;
            }
            double paths = rt_max_diff(&frag, &comp);
            printf("(b) %s: %zu covered pixels, %zu off the reference by > 2%%, %zu changed by the mode; "
                   "fragment vs compute %.2e\n",
                   CASES[c].name, n, off, changed, paths);
            CHECK(n > (size_t)SIDE * SIDE / 4);
            CHECK_MSG(off * 20 <= n, "%s: %zu of %zu pixels off the reference", CASES[c].name, off, n);
            CHECK_MSG(changed * 10 >= n, "%s: the mode changed %zu of %zu pixels", CASES[c].name, changed, n);
            CHECK_MSG(paths < 2e-3, "%s: the paths differ by %g", CASES[c].name, paths);
        }
        nacre_image_free(&frag);
        nacre_image_free(&comp);
        nacre_image_free(&ref);
    }
    nacre_image_free(&plain);
    nacre_material_destroy(m);
    nacre_mesh_destroy(plane);
}

/* ---- (c) leave-out ----------------------------------------------------------------------- */

static void test_leave_out(void)
{
    nacre_mesh *plane = wide_plane();
    if (!plane) return;
    nacre_material *m = nacre_material_create_default(2);
    static nacre_params p; /* large */
    int none[NACRE_MAX_LAYERS];
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k) none[k] = -1;
    uint32_t spec[NACRE_SC_COUNT];
    nacre_params_init(&p, m, plane, none, none, none, none, m->lightmap_size);
    nacre_params_spec(&p, m, 1, spec);
    CHECK(spec[NACRE_SC_SURFACE] == 0 && p.gpu[0].sampling == 0 && p.gpu[1].sampling == 0);
    m->layers[1].wrap_v = NACRE_WRAP_MIRROR;
    m->layers[1].filter = NACRE_FILTER_NEAREST;
    nacre_params_init(&p, m, plane, none, none, none, none, m->lightmap_size);
    nacre_params_spec(&p, m, 1, spec);
    CHECK(spec[NACRE_SC_SURFACE] == NACRE_SURFACE_SAMPLERS);
    CHECK(p.gpu[0].sampling == 0 && p.gpu[1].sampling == (2u << NACRE_SAMPLER_WRAP_V_SHIFT | NACRE_SAMPLER_NEAREST));
    nacre_material_destroy(m);
    nacre_mesh_destroy(plane);
}

/* ---- (d) the glTF fallback ---------------------------------------------------------------- */

static void test_fallback(void)
{
    nacre_io_gltf_material gm = {.base_color = {1, 1, 1, 1}, .roughness = 1};
    gm.base_color_texture = (nacre_io_gltf_texture){.present = 1, .wrap_s = 33071, .wrap_t = 33648,
                                                    .mag_filter = 9728, .min_filter = 9729, .scale = {1, 1}};
    nacre_material *m = scene_pbr_material(&gm, "m");
    CHECK(m && m->layers[0].wrap_u == NACRE_WRAP_CLAMP && m->layers[0].wrap_v == NACRE_WRAP_MIRROR);
    CHECK(m && m->layers[0].filter == NACRE_FILTER_NEAREST && m->layers[0].minify == NACRE_MINIFY_BASE);
    nacre_material_destroy(m);
    /* glTF's defaults (no sampler): repeat, the renderer's filters with mipmaps */
    gm.base_color_texture = (nacre_io_gltf_texture){.present = 1, .wrap_s = 10497, .wrap_t = 10497, .mag_filter = -1,
                                                    .min_filter = -1, .scale = {1, 1}};
    m = scene_pbr_material(&gm, "m");
    CHECK(m && m->layers[0].wrap_u == NACRE_WRAP_REPEAT && m->layers[0].wrap_v == NACRE_WRAP_REPEAT);
    CHECK(m && m->layers[0].filter == NACRE_FILTER_LINEAR && m->layers[0].minify == NACRE_MINIFY_MIPMAPS);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_sampler_modes");
    NT_RUN(test_ref_reads);
    NT_RUN(test_leave_out);
    NT_RUN(test_fallback);
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_gpu_ref, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_sampler_modes");
}
