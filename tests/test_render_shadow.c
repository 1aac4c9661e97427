/* Shadow maps (engine/gpu/pass_shadow.c, shaders/shadow.glsl): a sphere above a plane darkens
 * the plane where its shadow falls, on both shading paths, for a directional and a point light;
 * a convex surface lit from the camera is the same with shadows on and off (no acne); and the
 * maps, their pipeline and pass exist only when some light casts a shadow onto something. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "nacre/scene.h"
#include "render_util.h"
#include "testlib.h"

static nacre_scene *load_scene(const char *rel)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    if (nacre_scene_load(nt_src(rel), &s, &err) != NACRE_OK) CHECK_MSG(0, "%s: %s", rel, err.message);
    return s;
}

static void set_shadows(nacre_frame_desc *f, nacre_light_shadows on)
{
    for (int i = 0; i < f->light_count; ++i) f->lights[i].shadows = on;
}

/* Renders the scene's frame (its lights' shadows as `on`) into *out; the stats into *st. */
static bool render_scene(nacre_context *ctx, const nacre_scene *s, nacre_frame_desc f, nacre_shading_path path, int size,
                         nacre_image *out, nacre_stats *st)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_renderer_create(
        ctx, &(nacre_renderer_desc){.scene = s, .width = size, .height = size, .path = path}, &r, &err);
    if (res == NACRE_OK) res = nacre_renderer_render(r, &f, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, out, &err);
    if (res == NACRE_OK && st) *st = *nacre_renderer_stats(r);
    CHECK_MSG(res == NACRE_OK, "%s", err.message);
    nacre_renderer_destroy(r);
    return res == NACRE_OK;
}

static double luma(const float *p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

static bool has_target(const nacre_stats *s, const char *name)
{
    for (uint32_t i = 0; i < s->target_count; ++i)
        if (!strcmp(s->targets[i].name, name)) return true;
    return false;
}

static bool has_pass(const nacre_stats *s, const char *name)
{
    for (uint32_t i = 0; i < s->pass_count; ++i)
        if (!strcmp(s->passes[i].name, name)) return true;
    return false;
}

static bool has_pipeline(const nacre_stats *s, const char *prefix)
{
    for (uint32_t i = 0; i < s->pipeline_count; ++i)
        if (!strncmp(s->pipelines[i], prefix, strlen(prefix))) return true;
    return false;
}

/* Shadows on against off: the share of covered pixels darkened by more than a third, and the
 * largest brightening (shadows only take light away). */
static void compare(const nacre_image *on, const nacre_image *off, double *dark_share, double *brighter)
{
    size_t covered = 0, dark = 0;
    *brighter = 0;
    for (int i = 0; i < on->width * on->height; ++i) {
        const float *a = on->rgba + 4 * i, *b = off->rgba + 4 * i;
        if (b[3] < 0.5f) continue;
        covered++;
        double la = luma(a), lb = luma(b);
        if (la < 0.67 * lb) dark++;
        if (la - lb > *brighter) *brighter = la - lb;
    }
    *dark_share = covered ? (double)dark / (double)covered : 0;
}

/* The sphere's shadow on the plane: a real share of the picture darkens, nothing brightens, and
 * the maps exist with shadows on and not with them off. */
static void test_plane(nacre_context *ctx, nacre_shading_path path, bool point)
{
    nacre_scene *s = load_scene("tests/data/scenes/shadow_plane.json");
    if (!s) return;
    nacre_frame_desc f = s->frame;
    if (point) { /* above the sphere, a little to the side */
        f.lights[0] = (nacre_light){.type = NACRE_LIGHT_POINT, .position = {0.05f, 0.5f, 0.05f}, .color = {1, 1, 1},
                                    .intensity = 0.3f};
    }
    nacre_image on = {0}, off = {0};
    nacre_stats st_on, st_off;
    set_shadows(&f, NACRE_SHADOWS_ON);
    bool ok = render_scene(ctx, s, f, path, 96, &on, &st_on);
    set_shadows(&f, NACRE_SHADOWS_OFF);
    ok = ok && render_scene(ctx, s, f, path, 96, &off, &st_off);
    if (ok) {
        double dark, brighter;
        compare(&on, &off, &dark, &brighter);
        printf("%s, %s light: %.1f%% of the covered pixels darkened by a third or more; largest brightening %.4f\n",
               path == NACRE_PATH_COMPUTE ? "compute" : "fragment", point ? "point" : "directional", 100 * dark,
               brighter);
        CHECK_MSG(dark > 0.03 && dark < 0.4, "darkened share %.3f", dark);
        CHECK_MSG(brighter < 1e-3, "shadows brightened a pixel by %.4f", brighter);
        CHECK(has_target(&st_on, "shadow-maps") && has_pass(&st_on, "shadow") && has_pipeline(&st_on, "shadow "));
        CHECK(!has_target(&st_off, "shadow-maps") && !has_pass(&st_off, "shadow") && !has_pipeline(&st_off, "shadow "));
    }
    nacre_image_free(&on), nacre_image_free(&off);
    nacre_scene_destroy(s);
}

/* Two spheres lit from the camera: every pixel the camera sees is lit, none shadowed. */
static void test_no_acne(nacre_context *ctx, nacre_shading_path path)
{
    nacre_scene *s = load_scene("tests/data/scenes/shadow_pair.json");
    if (!s) return;
    nacre_frame_desc f = s->frame;
    nacre_image on = {0}, off = {0};
    nacre_stats st;
    set_shadows(&f, NACRE_SHADOWS_ON);
    bool ok = render_scene(ctx, s, f, path, 128, &on, &st);
    set_shadows(&f, NACRE_SHADOWS_OFF);
    ok = ok && render_scene(ctx, s, f, path, 128, &off, NULL);
    if (ok) {
        double worst = 0, sum = 0;
        size_t n = 0;
        for (int i = 0; i < on.width * on.height; ++i) {
            if (off.rgba[4 * i + 3] < 0.5f) continue;
            double d = fabs(luma(on.rgba + 4 * i) - luma(off.rgba + 4 * i)) / fmax(luma(off.rgba + 4 * i), 0.02);
            worst = fmax(worst, d), sum += d, n++;
        }
        printf("%s: shadows on vs off on the lit spheres: largest relative difference %.4f, mean %.6f over %zu pixels\n",
               path == NACRE_PATH_COMPUTE ? "compute" : "fragment", worst, n ? sum / (double)n : 0, n);
        CHECK(has_pass(&st, "shadow"));
        CHECK_MSG(worst < 0.02, "largest relative difference %.4f", worst);
    }
    nacre_image_free(&on), nacre_image_free(&off);
    nacre_scene_destroy(s);
}

/* One object: the convex sphere casts onto nothing, so no map, pipeline or pass; the heart
 * shadows itself, so it gets them (each light's default: on). */
static void test_leftout(nacre_context *ctx)
{
    const char *meshes[] = {"sphere", "cube", "plane", "heart"};
    for (int k = 0; k < 4; ++k) {
        nacre_material *m = NULL;
        nacre_mesh *mesh = NULL;
        if (rt_load("tests/data/materials/two_layer.json", meshes[k], &m, &mesh)) {
            nacre_image img = {0};
            nacre_renderer *r = NULL;
            nacre_frame_desc f = {0};
            if (rt_render(ctx, m, mesh, 48, 48, NACRE_PATH_FRAGMENT, &f, &img, &r)) {
                const nacre_stats *st = nacre_renderer_stats(r);
                bool want = k == 3, got = has_target(st, "shadow-maps");
                printf("%s alone: shadow maps %s\n", meshes[k], got ? "made" : "left out");
                CHECK_MSG(got == want, "%s: shadow maps %s", meshes[k], got ? "made" : "left out");
                CHECK(has_pass(st, "shadow") == want && has_pipeline(st, "shadow ") == want);
                nacre_renderer_destroy(r);
            }
            nacre_image_free(&img);
        }
        nacre_material_destroy(m);
        nacre_mesh_destroy(mesh);
    }
}

/* Shadows follow the lights: turning them off on a later frame relights the light maps without
 * them, and on again with them; the maps' pass runs once, as the maps still hold the same
 * lights and shapes when the shadows come back. */
static void test_updates(nacre_context *ctx)
{
    nacre_scene *s = load_scene("tests/data/scenes/shadow_plane.json");
    if (!s) return;
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_frame_desc f = s->frame;
    nacre_image a = {0}, b = {0}, c = {0};
    bool ok = nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = s, .width = 64, .height = 64}, &r, &err) ==
              NACRE_OK;
    ok = ok && nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &a, &err) == NACRE_OK;
    f.camera.yaw_deg += 10;
    ok = ok && nacre_renderer_render(r, &f, &err) == NACRE_OK;
    f.camera.yaw_deg -= 10;
    set_shadows(&f, NACRE_SHADOWS_OFF);
    ok = ok && nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &b, &err) == NACRE_OK;
    set_shadows(&f, NACRE_SHADOWS_ON);
    ok = ok && nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &c, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    if (ok) {
        const nacre_stats *st = nacre_renderer_stats(r);
        for (uint32_t i = 0; i < st->pass_count; ++i)
            if (!strcmp(st->passes[i].name, "shadow")) {
                printf("shadow pass ran %u times over 4 frames; light-map updates %u\n", st->passes[i].runs,
                       st->lightmap_updates);
                CHECK(st->passes[i].runs == 1);
            }
        CHECK(st->lightmap_updates == 3);
        double dark, brighter;
        compare(&a, &b, &dark, &brighter);
        CHECK_MSG(dark > 0.03, "off after on: darkened share %.3f", dark);
        CHECK_MSG(rt_max_diff(&a, &c) < 1e-6, "on again differs by %.6f", rt_max_diff(&a, &c));
    }
    /* The sphere moves: the plane it shadows relights too. */
    const nacre_mesh *sphere = s->objects[1].mesh;
    uint32_t before = ok ? nacre_renderer_stats(r)->objects[0].lightmap_updates : 0;
    ok = ok && nacre_renderer_update_object_vertices(r, 1, sphere->vertices, sphere->vertex_count, &err) == NACRE_OK &&
         nacre_renderer_render(r, &f, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    if (ok) CHECK(nacre_renderer_stats(r)->objects[0].lightmap_updates == before + 1);
    nacre_image_free(&a), nacre_image_free(&b), nacre_image_free(&c);
    nacre_renderer_destroy(r);
    nacre_scene_destroy(s);
}

/* An object without light maps (normal-taps) that moves once redraws the shadow maps once, and
 * the plane it shadows relights once: not on every later frame. Both build modes. */
static void test_moved_once(nacre_context *ctx, int steps)
{
    nacre_scene *s = load_scene("tests/data/scenes/shadow_plane.json");
    if (!s) return;
    s->objects[1].material->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_frame_desc f = s->frame;
    const nacre_mesh *sphere = s->objects[1].mesh;
    bool ok = nacre_renderer_create(
                  ctx, &(nacre_renderer_desc){.scene = s, .width = 48, .height = 48, .lightmap_steps = steps}, &r,
                  &err) == NACRE_OK;
    /* Settle: the staged mode builds the plane's light maps over several frames. */
    for (int i = 0; ok && i < 40; ++i) ok = nacre_renderer_render(r, &f, &err) == NACRE_OK;
    uint32_t runs0 = 0, runs1 = 0, lm0 = 0, lm1 = 0;
    const nacre_stats *st = ok ? nacre_renderer_stats(r) : NULL;
    for (uint32_t i = 0; st && i < st->pass_count; ++i)
        if (!strcmp(st->passes[i].name, "shadow")) runs0 = st->passes[i].runs;
    if (st) lm0 = st->objects[0].lightmap_updates;
    ok = ok && nacre_renderer_update_object_vertices(r, 1, sphere->vertices, sphere->vertex_count, &err) == NACRE_OK;
    for (int i = 0; ok && i < 40; ++i) ok = nacre_renderer_render(r, &f, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    if (!ok) goto done;
    st = nacre_renderer_stats(r);
    for (uint32_t i = 0; i < st->pass_count; ++i)
        if (!strcmp(st->passes[i].name, "shadow")) runs1 = st->passes[i].runs;
    lm1 = st->objects[0].lightmap_updates;
    printf("steps %d: one move of the normal-taps sphere, 40 frames: shadow pass %u more runs, plane light maps %u more\n",
           steps, runs1 - runs0, lm1 - lm0);
    CHECK(runs0 >= 1 && runs1 - runs0 == 1);
    CHECK(lm1 - lm0 == 1);
done:
    nacre_renderer_destroy(r);
    nacre_scene_destroy(s);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_shadow");
    nacre_context *ctx = rt_context_create();
    NT_CASE("plane_fragment", test_plane(ctx, NACRE_PATH_FRAGMENT, false));
    NT_CASE("plane_compute", test_plane(ctx, NACRE_PATH_COMPUTE, false));
    NT_CASE("plane_point_fragment", test_plane(ctx, NACRE_PATH_FRAGMENT, true));
    NT_CASE("plane_point_compute", test_plane(ctx, NACRE_PATH_COMPUTE, true));
    NT_CASE("no_acne_fragment", test_no_acne(ctx, NACRE_PATH_FRAGMENT));
    NT_CASE("no_acne_compute", test_no_acne(ctx, NACRE_PATH_COMPUTE));
    NT_RUN_WITH(test_leftout, ctx);
    NT_RUN_WITH(test_updates, ctx);
    NT_CASE("moved_once", test_moved_once(ctx, 0));
    NT_CASE("moved_once_staged", test_moved_once(ctx, 1));
    rt_context_finish(ctx);
    return nt_finish("test_render_shadow");
}
