/* glTF's COLOR_0 times the base colour (material "vertex_color", which the glTF fallback sets):
 *  (a) a plane whose vertex colours run across its UVs: the fragment and compute composites agree,
 *      the CPU reference agrees with both, and the colour shows (the ratio to the uncoloured
 *      picture spans the colours' range);
 *  (b) leave-out: white vertices (a mesh without COLOR_0) give the picture without the key bit
 *      for bit on both paths, the same constants, and no G-buffer colour target; coloured ones set
 *      NACRE_SURFACE_VERTEX_COLOR and make that target on the compute path alone;
 *  (c) tests/data/geo/color.gltf (tools/fixture/gen_geo_fixture.c) in a scene: the fallback takes
 *      the colours, red on the square's left and green on its right, on both paths. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/ref.h"
#include "nacre/scene.h"
#include "params.h"
#include "render_util.h"
#include "testlib.h"

#define SIDE 48

static nacre_material *colored_material(bool on)
{
    nacre_material *m = nacre_material_create_default(1);
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->layers[0].base_color[0] = m->layers[0].base_color[1] = m->layers[0].base_color[2] = 0.9f;
    m->vertex_color = on;
    return m;
}

/* Colours from UV: red falls and green rises along u, blue along v. */
static void paint(nacre_mesh *mesh)
{
    for (uint32_t i = 0; i < mesh->vertex_count; ++i) {
        nacre_vertex *v = &mesh->vertices[i];
        v->color[0] = 1.0f - 0.8f * v->uv[0], v->color[1] = 0.2f + 0.8f * v->uv[0], v->color[2] = 0.5f + 0.5f * v->uv[1];
    }
}

static uint32_t surface_bits(const nacre_material *m, const nacre_mesh *mesh)
{
    static nacre_params p; /* large */
    int none[NACRE_MAX_LAYERS];
    for (int k = 0; k < NACRE_MAX_LAYERS; ++k) none[k] = -1;
    nacre_params_init(&p, m, mesh, none, none, none, none, m->lightmap_size);
    uint32_t spec[NACRE_SC_COUNT];
    nacre_params_spec(&p, m, 1, spec);
    return spec[NACRE_SC_SURFACE];
}

static bool has_target(nacre_renderer *r, const char *name)
{
    const nacre_stats *s = nacre_renderer_stats(r);
    for (uint32_t i = 0; i < s->target_count; ++i)
        if (strstr(s->targets[i].name, name)) return true;
    return false;
}

static const nacre_frame_desc FRAME = {.camera = {.yaw_deg = 20, .pitch_deg = 60}};

/* ---- (a) both paths and the reference ------------------------------------------------------ */

static void test_paths_and_reference(nacre_context *ctx)
{
    nacre_mesh *plane = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    if (!plane) return;
    paint(plane);
    nacre_material *m = colored_material(true), *plain = colored_material(false);
    nacre_image frag = {0}, comp = {0}, ref = {0}, bare = {0};
    bool ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_FRAGMENT, &FRAME, &frag, NULL);
    ok = rt_render(ctx, m, plane, SIDE, SIDE, NACRE_PATH_COMPUTE, &FRAME, &comp, NULL) && ok;
    ok = rt_render(ctx, plain, plane, SIDE, SIDE, NACRE_PATH_FRAGMENT, &FRAME, &bare, NULL) && ok;
    nacre_ref_desc d = {.material = m, .mesh = plane, .width = SIDE, .height = SIDE, .frame = FRAME, .threads = 2};
    nacre_result r = nacre_ref_render(&d, &ref, &err);
    CHECK_MSG(r == NACRE_OK, "nacre_ref_render: %s", err.message);
    CHECK(ok);
    if (ok && r == NACRE_OK) {
        double paths = rt_max_diff(&frag, &comp);
        printf("(a) fragment vs compute: largest difference %.2e\n", paths);
        CHECK_MSG(paths < 2e-3, "the paths differ by %g", paths);
        /* Against the reference: interior pixels (all four neighbours covered, away from the
         * silhouette's partial coverage), relative to the pixel. */
        double worst = 0, rmin = INFINITY, rmax = 0;
        size_t n = 0;
        for (int y = 1; y + 1 < SIDE; ++y)
            for (int x = 1; x + 1 < SIDE; ++x) {
                bool inside = true;
                for (int k = 0; k < 5; ++k) {
                    static const int dx[5] = {0, 1, -1, 0, 0}, dy[5] = {0, 0, 0, 1, -1};
                    inside = inside && ref.rgba[4 * ((size_t)(y + dy[k]) * SIDE + x + dx[k]) + 3] > 0.999f &&
                             frag.rgba[4 * ((size_t)(y + dy[k]) * SIDE + x + dx[k]) + 3] > 0.999f;
                }
                if (!inside) continue;
                const float *g = frag.rgba + 4 * ((size_t)y * SIDE + x), *c = ref.rgba + 4 * ((size_t)y * SIDE + x);
                const float *b = bare.rgba + 4 * ((size_t)y * SIDE + x);
                for (int ch = 0; ch < 3; ++ch) worst = fmax(worst, fabs(g[ch] - c[ch]) / (fabs(c[ch]) + 1e-2));
                if (b[0] > 1e-3f) rmin = fmin(rmin, g[0] / b[0]), rmax = fmax(rmax, g[0] / b[0]);
                n++;
            }
        printf("(a) %zu interior pixels: worst relative difference to the reference %.2e; red / uncoloured %.3f .. %.3f\n",
               n, worst, rmin, rmax);
        CHECK(n > SIDE * SIDE / 8);
        CHECK_MSG(worst < 2e-2, "GPU and reference differ by %g", worst);
        /* Red runs 1 .. 0.2 over u: the picture's red follows it (the plane seen whole). */
        CHECK_MSG(rmax > 0.85 && rmin < 0.35, "red ratio %g .. %g", rmin, rmax);
    }
    nacre_image_free(&frag);
    nacre_image_free(&comp);
    nacre_image_free(&ref);
    nacre_image_free(&bare);
    nacre_material_destroy(m);
    nacre_material_destroy(plain);
    nacre_mesh_destroy(plane);
}

/* ---- (b) leave-out ------------------------------------------------------------------------- */

static void test_leave_out(nacre_context *ctx)
{
    nacre_mesh *plane = NULL;
    nacre_error err = {0};
    CHECK(nacre_mesh_create_builtin("plane", &plane, &err) == NACRE_OK);
    if (!plane) return;
    nacre_material *on = colored_material(true), *off = colored_material(false);
    CHECK(surface_bits(on, plane) == 0 && surface_bits(off, plane) == 0);
    static const nacre_shading_path PATHS[2] = {NACRE_PATH_FRAGMENT, NACRE_PATH_COMPUTE};
    for (int p = 0; p < 2; ++p) {
        nacre_image a = {0}, b = {0};
        nacre_renderer *r = NULL;
        bool ok = rt_render(ctx, on, plane, SIDE, SIDE, PATHS[p], &FRAME, &a, &r);
        ok = rt_render(ctx, off, plane, SIDE, SIDE, PATHS[p], &FRAME, &b, NULL) && ok;
        CHECK(ok);
        if (ok) {
            CHECK_MSG(rt_max_diff(&a, &b) == 0, "path %d: white vertices changed the picture by %g", p, rt_max_diff(&a, &b));
            CHECK(!has_target(r, "gbuffer-vertex-color"));
        }
        nacre_renderer_destroy(r);
        nacre_image_free(&a);
        nacre_image_free(&b);
    }
    paint(plane);
    CHECK(surface_bits(on, plane) == NACRE_SURFACE_VERTEX_COLOR && surface_bits(off, plane) == 0);
    for (int p = 0; p < 2; ++p) {
        nacre_image a = {0};
        nacre_renderer *r = NULL;
        if (rt_render(ctx, on, plane, SIDE, SIDE, PATHS[p], &FRAME, &a, &r))
            CHECK_MSG(has_target(r, "gbuffer-vertex-color") == (PATHS[p] == NACRE_PATH_COMPUTE), "path %d", p);
        else
            CHECK(false);
        nacre_renderer_destroy(r);
        nacre_image_free(&a);
    }
    nacre_material_destroy(on);
    nacre_material_destroy(off);
    nacre_mesh_destroy(plane);
}

/* ---- (c) a glTF file's COLOR_0 in a scene -------------------------------------------------- */

static void test_scene(nacre_context *ctx)
{
    static const char TEXT[] = "{\"nacre_scene\": 1, \"objects\": [{\"mesh\": \"color.gltf\"}],"
                               " \"camera\": {\"yaw\": 0, \"pitch\": 0}}";
    nacre_scene *s = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_scene_parse(TEXT, sizeof TEXT - 1, "color.json", nt_src("tests/data/geo"), &s, &err);
    CHECK_MSG(res == NACRE_OK, "%s", err.message);
    if (res != NACRE_OK) return;
    CHECK(s->object_count == 1 && s->objects[0].material_from_gltf && s->objects[0].material->vertex_color);
    static const nacre_shading_path PATHS[2] = {NACRE_PATH_FRAGMENT, NACRE_PATH_COMPUTE};
    for (int p = 0; p < 2; ++p) {
        nacre_renderer *r = NULL;
        nacre_image img = {0};
        res = nacre_renderer_create(ctx, &(nacre_renderer_desc){.scene = s, .width = SIDE, .height = SIDE, .path = PATHS[p]},
                                    &r, &err);
        if (res == NACRE_OK) res = nacre_renderer_render(r, &s->frame, &err);
        if (res == NACRE_OK) res = nacre_renderer_read_image(r, &img, &err);
        CHECK_MSG(res == NACRE_OK, "%s", err.message);
        if (res == NACRE_OK) {
            /* Columns a sixth in from each side, on the middle row. */
            const float *left = img.rgba + 4 * ((size_t)(SIDE / 2) * SIDE + SIDE / 6);
            const float *right = img.rgba + 4 * ((size_t)(SIDE / 2) * SIDE + SIDE - 1 - SIDE / 6);
            printf("(c) path %d: left %.3f %.3f %.3f, right %.3f %.3f %.3f\n", p, left[0], left[1], left[2], right[0],
                   right[1], right[2]);
            CHECK(left[3] > 0.99f && right[3] > 0.99f);
            CHECK_MSG(left[0] > 2 * left[1] && right[1] > 2 * right[0], "path %d: the colours do not show", p);
        }
        nacre_image_free(&img);
        nacre_renderer_destroy(r);
    }
    nacre_scene_destroy(s);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_vertex_color");
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_paths_and_reference, ctx);
    NT_RUN_WITH(test_leave_out, ctx);
    NT_RUN_WITH(test_scene, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_vertex_color");
}
