/* Stability at grazing angles: the plane seen from 0 to 89.9 degrees off its normal and the
 * sphere (whose rim is grazing everywhere), for a textured 2-layer material with steep normal
 * maps and a 64-layer material with mixed depths, in all three lighting modes, under grazing,
 * near and ordinary lights. Every channel of every pixel, and of every light map, must be
 * finite. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"

#define SIZE 96
#define LM_SIZE 64

static const double TAU = 6.283185307179586;

static void base_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    p[0] = (float)(0.5 + 0.5 * sin(TAU * 5 * u));
    p[1] = (float)(0.5 + 0.5 * cos(TAU * 3 * v));
    p[2] = (float)(0.5 + 0.5 * sin(TAU * (u + v) * 4));
    /* Opacity from exactly 0 to exactly 1. */
    double a = 0.5 + 0.6 * sin(TAU * 2 * u) * sin(TAU * 2 * v);
    p[3] = (float)(a < 0 ? 0 : a > 1 ? 1 : a);
}

/* Steep bumps: normals down to a few degrees above the surface plane, and some pointing
 * exactly sideways, so R.z reaches zero and below. */
static void normal_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double x = 3.0 * sin(TAU * 4 * u), y = 3.0 * cos(TAU * 4 * v), z = 1.0;
    if (u > 0.45 && u < 0.55) x = 1, y = 0, z = 0; /* a band of horizontal normals */
    double l = sqrt(x * x + y * y + z * z);
    p[0] = (float)(0.5 + 0.5 * x / l);
    p[1] = (float)(0.5 + 0.5 * y / l);
    p[2] = (float)(0.5 + 0.5 * z / l);
    p[3] = 1;
}

static void opacity_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    double a = (u < 0.5) == (v < 0.5) ? 1.0 : 0.0; /* hard 0/1 checker */
    p[0] = p[1] = p[2] = (float)a; /* opacity maps read R; the writer encodes, so 0/1 stay 0/1 */
    p[3] = 1;
}

typedef struct paths {
    char base[2048], normal[2048], opacity[2048];
} paths;

static nacre_material *two_layer(const paths *t)
{
    nacre_material *m = nacre_material_create_default(2);
    m->specular_strength = 1.0f;
    m->specular_power = 80;
    m->lightmap_size = LM_SIZE;
    nacre_layer *o = &m->layers[0], *i = &m->layers[1];
    o->base_source = NACRE_SOURCE_MAP, o->base_path = rt_strdup(t->base);
    o->opacity_source = NACRE_SOURCE_BASE_ALPHA;
    o->normal_path = rt_strdup(t->normal);
    o->normal_strength = 2.0f;
    i->base_source = NACRE_SOURCE_MAP, i->base_path = rt_strdup(t->base);
    i->normal_path = rt_strdup(t->normal);
    i->depth_m = 0.002f;
    return m;
}

/* 64 layers, depths 0..5 mm in a fixed mixed order (zeros included), mostly thin opacity so
 * the deep layers still show; maps on some layers. */
static nacre_material *deep64(const paths *t)
{
    nacre_material *m = nacre_material_create_default(NACRE_MAX_LAYERS);
    m->specular_strength = 0.5f;
    m->lightmap_size = LM_SIZE;
    m->taps = 4;
    unsigned seed = 12345u;
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        seed = seed * 1103515245u + 12345u;
        int r = (int)((seed >> 16) % 11); /* 0..10 -> 0, 0.5, ..., 5 mm */
        l->depth_m = k == 0 ? 0.0f : 0.0005f * (float)r;
        l->opacity = 0.05f + 0.25f * (float)((seed >> 8) % 5) / 4.0f;
        l->tint[0] = 1.0f, l->tint[1] = 0.9f, l->tint[2] = 0.8f;
        for (int c = 0; c < 3; ++c) l->blur[c] = (k % 7 == 3) ? 0.0f : 1.0f + 0.5f * (float)(k % 3);
        l->base_color[0] = 0.2f + 0.01f * (float)k;
        l->base_color[1] = 0.8f - 0.01f * (float)k;
        l->base_color[2] = 0.5f;
        if (k % 5 == 0) l->base_source = NACRE_SOURCE_MAP, l->base_path = rt_strdup(t->base);
        if (k % 5 == 0 && k % 2 == 0) l->opacity_source = NACRE_SOURCE_BASE_ALPHA;
        if (k % 9 == 4) l->opacity_source = NACRE_SOURCE_MAP, l->opacity_path = rt_strdup(t->opacity);
        if (k % 6 == 0) l->normal_path = rt_strdup(t->normal), l->normal_strength = 1.5f;
    }
    m->layers[NACRE_MAX_LAYERS - 1].opacity = 1.0f;
    return m;
}

static size_t check_lightmaps(nacre_renderer *r, int layers, const char *label)
{
    size_t bad = 0;
    for (int k = 0; k < layers; ++k) {
        nacre_image lm;
        nacre_error err = {0};
        if (nacre_renderer_read_lightmap(r, k, &lm, &err) != NACRE_OK) {
            CHECK_MSG(0, "%s: cannot read light map %d: %s", label, k, err.message);
            continue;
        }
        size_t n = rt_count_nonfinite(&lm);
        CHECK_MSG(n == 0, "%s: light map %d has %zu non-finite channels", label, k, n);
        bad += n;
        nacre_image_free(&lm);
    }
    return bad;
}

typedef struct view {
    float pitch, distance; /* distance 0: fit the mesh */
} view;

static void sweep(nacre_context *ctx, nacre_material *m, const char *mat_name, const nacre_mesh *mesh,
                  const view *views, int view_count)
{
    for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
        m->lighting = (nacre_lighting)mode;
        double t0 = nt_now_s();
        nacre_renderer *r = NULL;
        nacre_error err = {0};
        nacre_result res = nacre_renderer_create(
            ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = SIZE, .height = SIZE}, &r, &err);
        CHECK_MSG(res == NACRE_OK, "%s on %s: %s", mat_name, mesh->name, err.message);
        if (res != NACRE_OK) continue;
        double t1 = nt_now_s();
        size_t nonfinite = 0, lm_bad = 0;
        char covers[512] = "";
        for (int pi = 0; pi < view_count; ++pi) {
            /* A grazing light, a point light 1 mm off the surface, an ordinary light: fixed over
             * the sweep, so the light maps are made once. */
            nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = views[pi].pitch, .distance = views[pi].distance},
                                  .light_count = 3};
            f.lights[0] = rt_dir_light(0, 89.9f, 2.0f, 1, 1, 1);
            f.lights[1] = (nacre_light){.type = NACRE_LIGHT_POINT, .position = {0.0f, 0.0f, 0.001f}, .intensity = 1e-3f};
            f.lights[2] = rt_dir_light(30, 40, 1.0f, 1, 0.9f, 0.8f);
            nacre_image img;
            if ((res = nacre_renderer_render(r, &f, &err)) != NACRE_OK ||
                (res = nacre_renderer_read_image(r, &img, &err)) != NACRE_OK) {
                CHECK_MSG(0, "%s on %s at pitch %g: %s", mat_name, mesh->name, views[pi].pitch, err.message);
                continue;
            }
            rt_image_info info = rt_inspect(&img);
            CHECK_MSG(info.nonfinite == 0, "%s %s %s pitch %g: %zu non-finite channels", mat_name, mesh->name,
                      nacre_lighting_name(m->lighting), views[pi].pitch, info.nonfinite);
            /* Up to 80 degrees, and close up at any angle, the surface fills a good part of the frame. */
            if (views[pi].pitch <= 80 || views[pi].distance > 0)
                CHECK_MSG(info.covered > 300, "pitch %g covers %zu px", views[pi].pitch, info.covered);
            nonfinite += info.nonfinite;
            size_t len = strlen(covers);
            snprintf(covers + len, sizeof covers - len, " %g%s:%zu", views[pi].pitch, views[pi].distance > 0 ? "c" : "",
                     info.covered);
            if (pi == 0 && m->lighting == NACRE_LIGHTING_LIGHTMAP) {
                char label[128];
                snprintf(label, sizeof label, "%s on %s", mat_name, mesh->name);
                lm_bad = check_lightmaps(r, m->layer_count, label);
            }
            nacre_image_free(&img);
        }
        printf("%-9s %-6s %-14s non-finite %zu (light maps %s%zu), coverage pitch:px%s (create %.1f s, frames %.1f s)\n",
               mat_name, mesh->name, nacre_lighting_name(m->lighting), nonfinite,
               m->lighting == NACRE_LIGHTING_LIGHTMAP ? "" : "n/a ", lm_bad, covers, t1 - t0, nt_now_s() - t1);
        nacre_renderer_destroy(r);
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_grazing");
    nacre_context *ctx = rt_context_create();
    paths t;
    rt_scratch(t.base, sizeof t.base, "grazing_base.png");
    rt_scratch(t.normal, sizeof t.normal, "grazing_normal.png");
    rt_scratch(t.opacity, sizeof t.opacity, "grazing_opacity.png");
    CHECK(rt_write_texture(t.base, 64, 64, false, base_texel, NULL));
    CHECK(rt_write_texture(t.normal, 64, 64, true, normal_texel, NULL));
    CHECK(rt_write_texture(t.opacity, 64, 64, false, opacity_texel, NULL));

    nacre_mesh *plane = NULL, *sphere = NULL;
    CHECK(nacre_mesh_create_builtin("plane", &plane, NULL) == NACRE_OK);
    CHECK(nacre_mesh_create_builtin("sphere", &sphere, NULL) == NACRE_OK);
    nacre_material *mats[2] = {two_layer(&t), deep64(&t)};
    const char *names[2] = {"2-layer", "64-layer"};
    CHECK(mats[0] && mats[1]);
    /* Far off the normal the fitted plane shrinks below a pixel, so the steepest views are also
     * taken from 5 cm ("c"), where the eye is a fraction of a millimetre above the plane and
     * sees it spread over many rows at grazing angles. */
    const view plane_views[] = {{0, 0},  {30, 0},    {60, 0},    {75, 0},    {85, 0},   {88, 0},
                                {89, 0}, {89.5f, 0}, {89.9f, 0}, {89, 0.05f}, {89.9f, 0.05f}};
    const view sphere_views[] = {{0, 0}, {45, 0}, {89.9f, 0}};
    if (plane && sphere && mats[0] && mats[1])
        for (int i = 0; i < 2; ++i)
            NT_CASE(names[i], {
                printf("%s: total depth %.1f mm\n", names[i], nacre_material_total_depth(mats[i]) * 1e3);
                sweep(ctx, mats[i], names[i], plane, plane_views, (int)(sizeof plane_views / sizeof *plane_views));
                sweep(ctx, mats[i], names[i], sphere, sphere_views, (int)(sizeof sphere_views / sizeof *sphere_views));
            });
    for (int i = 0; i < 2; ++i) nacre_material_destroy(mats[i]);
    nacre_mesh_destroy(plane);
    nacre_mesh_destroy(sphere);
    rt_context_finish(ctx);
    return nt_finish("test_render_grazing");
}
