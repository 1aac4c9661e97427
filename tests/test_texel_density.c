/* Issue 21 point 2: the light maps as fine as the screen in the default view. The footprint
 * measure (nacre_texel_footprint, engine/scene/scene_footprint.c) against a case worked out by
 * hand, and the sizes that follow the view (engine/scene/scene_texels.c): the median pixel of
 * render's default 512x512 picture covers at least one texel on the heart, a fixture, an atlas
 * and the 3 m asset, and no grid step below would; the caps hold and say so. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "nacre/material.h"
#include "nacre/scene.h"
#include "testlib.h"

static nacre_mesh *mesh(const char *name)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_is_builtin(name) ? nacre_mesh_create_builtin(name, &m, &err)
                                                 : nacre_mesh_load(nt_src(name), &m, &err);
    CHECK_MSG(r == NACRE_OK, "%s: %s", name, err.message);
    return m;
}

static nacre_texel_footprint footprint(const nacre_mesh *m, int side)
{
    nacre_texel_footprint f = {0};
    nacre_camera cam = nacre_default_view();
    CHECK(nacre_mesh_texel_footprint(m, side, &cam, 512, 512, &f) == NACRE_OK);
    return f;
}

/* The built-in plane (0.2 m square in z = 0, UV0 over [0,1]) face on (pitch 0): every point is at
 * the same depth, 2.6 x its bounding radius sqrt(0.02) away, so a pixel spans
 * 2 d tan(17.5 deg) / 512 metres and the light map S / 0.2 texels a metre, along both axes. */
static void test_plane_by_hand(void)
{
    nacre_mesh *m = mesh("plane");
    if (!m) return;
    const double d = 2.6 * sqrt(0.02), pixel_m = 2.0 * d * tan(17.5 * 3.14159265358979 / 180.0) / 512.0;
    const double want = 512.0 / 0.2 * pixel_m; /* 1.159 texels a pixel at 512^2 */
    nacre_camera cam = {.pitch_deg = 0};
    nacre_texel_footprint f;
    CHECK(nacre_mesh_texel_footprint(m, 512, &cam, 512, 512, &f) == NACRE_OK);
    CHECK_MSG(f.pixels > 100000, "%u pixels", f.pixels); /* 0.2 / pixel_m = 442 pixels a side */
    CHECK_NEAR(f.median, want, 2e-3 * want);
    CHECK_NEAR(f.p10, want, 2e-3 * want);
    CHECK_NEAR(f.p90, want, 2e-3 * want);
    CHECK_NEAR(f.min_axis_median, want, 2e-3 * want);
    /* Linear in the side and in the picture's pixels. */
    CHECK(nacre_mesh_texel_footprint(m, 1024, &cam, 512, 512, &f) == NACRE_OK);
    CHECK_NEAR(f.median, 2 * want, 4e-3 * want);
    CHECK(nacre_mesh_texel_footprint(m, 512, &cam, 256, 256, &f) == NACRE_OK);
    CHECK_NEAR(f.median, 2 * want, 4e-3 * want);
    /* Turned 60 degrees about +Y through a 2 degree lens (the plane fills the view, nearly at one
     * depth): a metre along u shows half as wide, so a pixel covers twice the texels along u and
     * as many along v: sqrt(2) x as a length, and the same along its coarsest axis. */
    cam = (nacre_camera){.yaw_deg = 60, .fov_deg = 2};
    const double narrow = 512.0 / 0.2 * 2.0 * d * tan(1.0 * 3.14159265358979 / 180.0) / 512.0;
    CHECK(nacre_mesh_texel_footprint(m, 512, &cam, 512, 512, &f) == NACRE_OK);
    CHECK(f.pixels == 512u * 512u);
    CHECK_NEAR(f.median, sqrt(2.0) * narrow, 0.02 * narrow);
    CHECK_NEAR(f.min_axis_median, narrow, 0.02 * narrow);
    nacre_mesh_destroy(m);
}

/* The side the view gives one mesh: its median pixel covers a texel; one grid step below, the
 * median would not (so it spends no more than the grid makes it). */
static void check_fit(const char *name)
{
    nacre_mesh *m = mesh(name);
    if (!m) return;
    nacre_lightmap_fit fit = nacre_mesh_fit_lightmap(m, 2, 512, 512);
    nacre_texel_footprint at = footprint(m, fit.side);
    int below = fit.side - (1 << ((int)floor(log2(fit.side - 1)) - 2));
    nacre_texel_footprint under = footprint(m, below);
    printf("  %-28s %4d^2: median %.2f texels a pixel (10%% %.2f, 90%% %.2f); at %d^2: %.2f\n", name, fit.side,
           at.median, at.p10, at.p90, below, under.median);
    CHECK_MSG(!fit.capped && at.median >= 1.0f, "%s: %d^2 gives %.3f", name, fit.side, at.median);
    CHECK_NEAR(fit.texels_per_pixel, at.median, 1e-4);
    CHECK_MSG(under.median < 1.0f, "%s: %d^2 already gives %.3f", name, below, under.median);
    nacre_mesh_destroy(m);
}

static void test_fit_meshes(void)
{
    check_fit("heart");
    check_fit("sphere");
    check_fit("tests/data/fixture.gltf");
    check_fit("tests/data/lm_mirrored.gltf"); /* an atlas */
    check_fit("tests/data/lm_slivers.gltf");  /* charts */
}

/* A larger picture asks for more, up to the cap, which is reported; a smaller for less. */
static void test_fit_picture_size(void)
{
    nacre_mesh *m = mesh("heart");
    if (!m) return;
    nacre_lightmap_fit small = nacre_mesh_fit_lightmap(m, 2, 128, 128), mid = nacre_mesh_fit_lightmap(m, 2, 512, 512);
    nacre_lightmap_fit big = nacre_mesh_fit_lightmap(m, 2, 4096, 4096);
    CHECK_MSG(small.side < mid.side && !small.capped, "%d, %d", small.side, mid.side);
    CHECK(big.side == NACRE_SCENE_LIGHTMAP_MAX && big.capped && big.wanted > NACRE_SCENE_LIGHTMAP_MAX);
    CHECK_MSG(big.texels_per_pixel < 1.0f, "%.3f", big.texels_per_pixel);
    /* Not square: measured at most 512 along the longer side, scaled to the picture. */
    nacre_lightmap_fit wide = nacre_mesh_fit_lightmap(m, 2, 1024, 512);
    CHECK_MSG(wide.side >= mid.side && !wide.capped, "%d against %d", wide.side, mid.side);
    /* Memory: 64 light maps hold 2^24 texels x layers at most. */
    nacre_lightmap_fit deep = nacre_mesh_fit_lightmap(m, 64, 512, 512);
    CHECK_MSG((double)deep.side * deep.side * 64 <= NACRE_SCENE_LIGHTMAP_LAYER_TEXELS && deep.capped, "%d",
              deep.side);
    CHECK(deep.side < mid.side);
    nacre_mesh_destroy(m);
}

static nacre_scene *load(const char *rel)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_load(nt_src(rel), &s, &err) == NACRE_OK, "%s", err.message);
    return s;
}

/* Scenes: the 3 m asset alone, and three objects of which one keeps its file's density. */
static void test_fit_scenes(void)
{
    nacre_scene *s = load("tests/data/scenes/big_asset.json");
    if (s) {
        nacre_lightmap_fit fit = nacre_scene_fit_lightmaps(s, 512, 512);
        nacre_texel_footprint f;
        nacre_camera cam = nacre_default_view();
        CHECK(nacre_scene_texel_footprint(s, &cam, 512, 512, &f) == NACRE_OK);
        printf("  3 m asset: %d^2, median %.2f texels a pixel\n", s->objects[0].material->lightmap_size, f.median);
        CHECK(fit.side == s->objects[0].material->lightmap_size && !fit.capped);
        CHECK_MSG(f.median >= 1.0f && fabsf(f.median - fit.texels_per_pixel) < 1e-4f, "%.3f, %.3f", f.median,
                  fit.texels_per_pixel);
        nacre_scene_destroy(s);
    }
    s = load("tests/data/scenes/three.json");
    if (s) {
        int kept = s->objects[2].material->lightmap_size;
        CHECK(s->objects[0].texel_budget && s->objects[1].texel_budget && !s->objects[2].texel_budget);
        nacre_lightmap_fit fit = nacre_scene_fit_lightmaps(s, 512, 512);
        CHECK(s->objects[2].material->lightmap_size == kept);
        CHECK_MSG(fit.texels_per_pixel >= 1.0f, "%.3f", fit.texels_per_pixel);
        nacre_scene_destroy(s);
    }
}

/* A scene from text, its paths against tests/data/scenes. */
static nacre_scene *parse(const char *text)
{
    nacre_error err = {0};
    nacre_scene *s = NULL;
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", nt_src("tests/data/scenes"));
    CHECK_MSG(nacre_scene_parse(text, strlen(text), "inline.json", dir, &s, &err) == NACRE_OK, "%s", err.message);
    return s;
}

/* An object the view does not show (a sphere inside a sphere twice its size) takes the shown
 * one's texels per metre: about half its side, on the grid. */
static void test_fit_hidden(void)
{
    nacre_scene *s = parse("{ \"nacre_scene\": 1, \"objects\": [\n"
                           "  { \"mesh\": \"sphere\", \"material\": \"../materials/two_layer.json\", \"scale\": 2 },\n"
                           "  { \"mesh\": \"sphere\", \"material\": \"../materials/two_layer.json\" } ] }");
    if (!s) return;
    nacre_scene_fit_lightmaps(s, 512, 512);
    int outer = s->objects[0].material->lightmap_size, inner = s->objects[1].material->lightmap_size;
    printf("  outer sphere %d^2, the hidden one inside it %d^2\n", outer, inner);
    CHECK_MSG(inner >= outer * 0.45 && inner <= outer * 0.6, "%d against %d", inner, outer);
    CHECK_NEAR(s->objects[1].texel_density, s->objects[0].texel_density, 0.25 * s->objects[0].texel_density);
    nacre_scene_destroy(s);
}

/* A density the scene file sets is used as written, whatever the picture. */
static void test_file_density_kept(void)
{
    nacre_scene *s = parse("{ \"nacre_scene\": 1, \"texel_density\": 1400, \"objects\": [\n"
                           "  { \"mesh\": \"sphere\", \"material\": \"../../../materials/skin.json\", \"scale\": 4 } ] }");
    if (!s) return;
    CHECK(!s->objects[0].texel_budget);
    nacre_scene_fit_lightmaps(s, 64, 64);
    CHECK(s->objects[0].material->lightmap_size == 2048); /* the file's density, as written */
    nacre_scene_destroy(s);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_texel_density");
    NT_RUN(test_plane_by_hand);
    NT_RUN(test_fit_meshes);
    NT_RUN(test_fit_picture_size);
    NT_RUN(test_fit_scenes);
    NT_RUN(test_fit_hidden);
    NT_RUN(test_file_density_kept);
    return nt_finish("test_texel_density");
}
