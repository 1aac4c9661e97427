/* Light-map texels from a per-picture budget (engine/scene/scene_texels.c): the sides the
 * density gives, lowered together until the objects at the default density fit one texel per
 * output pixel; a density the scene file or an entry sets is kept. Then the printed
 * measurement of issue 21: a 3 m asset's first picture (tests/data/scenes/big_asset.json) against
 * the built-in heart's light maps, with and without the budget. Times are printed, never
 * asserted. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "nacre/scene.h"
#include "render_util.h"
#include "testlib.h"

static nacre_scene *load(const char *rel)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_load(nt_src(rel), &s, &err) == NACRE_OK, "%s", err.message);
    return s;
}

static double lightmap_texels(const nacre_scene *s, bool budget_only)
{
    double t = 0;
    for (uint32_t i = 0; i < s->object_count; ++i) {
        const nacre_scene_object *o = &s->objects[i];
        if (o->material->lighting != NACRE_LIGHTING_LIGHTMAP || (budget_only && !o->texel_budget)) continue;
        t += (double)o->material->lightmap_size * o->material->lightmap_size;
    }
    return t;
}

static void test_sides(void)
{
    CHECK(nacre_lightmap_side(0.125, 1400) == 512); /* the built-in sphere: sqrt(0.125) * 1400 = 495 */
    CHECK(nacre_lightmap_side(0.125, 350) == 128);
    CHECK(nacre_lightmap_side(100, 1400) == NACRE_SCENE_LIGHTMAP_MAX);
    CHECK(nacre_lightmap_side(0, 1400) == NACRE_SCENE_LIGHTMAP_MIN);
}

/* The 3 m asset: 2048^2 at the default density; a 512x512 picture's budget holds 512^2. */
static void test_big_asset(void)
{
    nacre_scene *s = load("tests/data/scenes/big_asset.json");
    if (!s) return;
    nacre_scene_object *o = &s->objects[0];
    CHECK(s->object_count == 1 && o->texel_budget && o->material->lightmap_size == 2048);
    float d = nacre_scene_fit_lightmaps(s, 512, 512);
    CHECK_MSG(o->material->lightmap_size == 512, "%d", o->material->lightmap_size);
    CHECK(d < NACRE_SCENE_TEXEL_DENSITY && o->texel_density == d);
    /* A larger picture takes more, up to the default density (never finer). */
    nacre_scene_fit_lightmaps(s, 1500, 1500);
    CHECK_MSG(o->material->lightmap_size == 1024, "%d", o->material->lightmap_size);
    d = nacre_scene_fit_lightmaps(s, 8192, 8192);
    CHECK(o->material->lightmap_size == 2048 && d == NACRE_SCENE_TEXEL_DENSITY);
    nacre_scene_destroy(s);
}

/* Several objects share the budget by area; the glTF entry's own texel_density 800 is kept. */
static void test_shared_budget(void)
{
    nacre_scene *s = load("tests/data/scenes/three.json");
    if (!s) return;
    int before[NACRE_SCENE_MAX_PARTS];
    for (uint32_t i = 0; i < s->object_count; ++i) before[i] = s->objects[i].material->lightmap_size;
    CHECK(s->objects[0].texel_budget && s->objects[1].texel_budget && !s->objects[2].texel_budget);
    CHECK(lightmap_texels(s, true) > 256.0 * 160);
    nacre_scene_fit_lightmaps(s, 256, 160);
    CHECK_MSG(lightmap_texels(s, true) <= 256.0 * 160, "%.0f texels", lightmap_texels(s, true));
    /* One factor for all: the heart and the sphere keep their order. */
    CHECK((before[0] >= before[1]) == (s->objects[0].material->lightmap_size >= s->objects[1].material->lightmap_size));
    for (uint32_t i = 0; i < s->object_count; ++i)
        if (!s->objects[i].texel_budget) CHECK(s->objects[i].material->lightmap_size == before[i]);
    nacre_scene_destroy(s);

    const char *text = "{ \"nacre_scene\": 1, \"texel_density\": 1400, \"objects\": [\n"
                       "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"scale\": 4 } ] }";
    nacre_error err = {0};
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", nt_src("tests/data/scenes"));
    CHECK_MSG(nacre_scene_parse(text, strlen(text), "set.json", dir, &s, &err) == NACRE_OK, "%s", err.message);
    if (!s) return;
    CHECK(!s->objects[0].texel_budget);
    nacre_scene_fit_lightmaps(s, 64, 64);
    CHECK(s->objects[0].material->lightmap_size == 2048); /* the file's density, as written */
    nacre_scene_destroy(s);
}

static void test_mesh_size(void)
{
    nacre_mesh *sphere = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("sphere", &sphere, &err) == NACRE_OK);
    if (!sphere) return;
    CHECK(nacre_mesh_lightmap_size(sphere, 512, 512) == 512);
    CHECK(nacre_mesh_lightmap_size(sphere, 4096, 4096) == 512); /* the default density at most */
    CHECK(nacre_mesh_lightmap_size(sphere, 128, 128) == 128);
    CHECK(nacre_mesh_lightmap_size(sphere, 1, 1) == NACRE_SCENE_LIGHTMAP_MIN);
    nacre_mesh_destroy(sphere);
}

/* Light-map GPU ms of a renderer's first frame, and the wall seconds from creation to it. */
static bool first_picture(nacre_context *ctx, const nacre_renderer_desc *rd, const nacre_frame_desc *fd, double *lm_ms,
                          double *wall_s)
{
    nacre_error err = {0};
    nacre_renderer *r = NULL;
    double t0 = nt_now_s();
    nacre_result res = nacre_renderer_create(ctx, rd, &r, &err);
    if (!res) res = nacre_renderer_render(r, fd, &err);
    *wall_s = nt_now_s() - t0;
    CHECK_MSG(res == NACRE_OK, "%s", err.message);
    *lm_ms = 0;
    if (!res) {
        const nacre_stats *s = nacre_renderer_stats(r);
        for (uint32_t i = 0; i < s->pass_count; ++i)
            if (strcmp(s->passes[i].name, "composite") && strcmp(s->passes[i].name, "gbuffer"))
                *lm_ms += s->passes[i].last_ms;
    }
    nacre_renderer_destroy(r);
    return res == NACRE_OK;
}

static void measure(nacre_context *ctx)
{
    nacre_material *heart_m = NULL;
    nacre_mesh *heart = NULL;
    nacre_error err = {0};
    nacre_scene *s = load("tests/data/scenes/big_asset.json");
    CHECK(nacre_material_load(nt_src("tests/data/materials/two_layer.json"), &heart_m, &err) == NACRE_OK);
    CHECK(nacre_mesh_create_builtin("heart", &heart, &err) == NACRE_OK);
    if (s && heart_m && heart) {
        nacre_frame_desc fd = {.light_count = 1, .lights[0] = rt_dir_light(35, 40, 1, 1, 1, 1)};
        double h_ms, h_s, a_ms, a_s, b_ms, b_s;
        nacre_renderer_desc hd = {.material = heart_m, .mesh = heart, .width = 512, .height = 512};
        nacre_renderer_desc sd = {.scene = s, .width = 512, .height = 512};
        /* Once to warm the pipelines and the driver, so the first measured picture pays no more
         * than the others. */
        bool ok = first_picture(ctx, &hd, &fd, &h_ms, &h_s) && first_picture(ctx, &hd, &fd, &h_ms, &h_s);
        ok = ok && first_picture(ctx, &sd, &fd, &b_ms, &b_s); /* the density alone: 2048^2 */
        nacre_scene_fit_lightmaps(s, 512, 512);
        ok = ok && first_picture(ctx, &sd, &fd, &a_ms, &a_s);
        if (ok) {
            printf("  heart (%d^2 light maps): light maps %.1f ms GPU, first picture %.2f s\n", heart_m->lightmap_size,
                   h_ms, h_s);
            printf("  3 m asset, density alone (2048^2): light maps %.1f ms GPU (%.1fx the heart's), first picture "
                   "%.2f s\n",
                   b_ms, b_ms / h_ms, b_s);
            printf("  3 m asset, 512x512 budget (%d^2): light maps %.1f ms GPU (%.1fx the heart's), first picture %.2f "
                   "s\n",
                   s->objects[0].material->lightmap_size, a_ms, a_ms / h_ms, a_s);
        }
    }
    nacre_scene_destroy(s);
    nacre_material_destroy(heart_m);
    nacre_mesh_destroy(heart);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_budget");
    NT_RUN(test_sides);
    NT_RUN(test_big_asset);
    NT_RUN(test_shared_budget);
    NT_RUN(test_mesh_size);
    nacre_context *ctx = rt_context_create();
    if (ctx) NT_RUN_WITH(measure, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_render_budget");
}
