/* What the environment costs (docs/performance.md, "Environment"), printed, never asserted: on
 * every sample material, the median steady frame (camera moving, light maps kept) with and
 * without an installed HDRI (a made one where blender-data is absent), and a change of the
 * environment (rotation: the SH terms projected again on the CPU from the prefiltered map's
 * 256 x 128 level 0, as the viewer's slider does, the light maps recomputed)
 * against a change of the light. Checked: camera frames recompute no light map with the
 * environment either, each environment change recomputes them, and the environment changes the
 * picture. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "render_util.h"
#include "testlib.h"

#define FRAMES 5
#define SIZE 128

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_d);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* kind 0: the camera moves; 1: the light moves; 2: the environment turns (SH projected again).
 * Returns the median of each frame's GPU ms plus, for kind 2, the CPU ms of the projection. */
static double run(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, const nacre_image *env,
                  const nacre_env_specular *spec, int kind, uint32_t *updates, nacre_image *last)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    if (nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = SIZE, .height = SIZE}, &r,
                              &err) != NACRE_OK) {
        CHECK_MSG(false, "%s", err.message);
        return 0;
    }
    nacre_frame_desc f = {.light_count = 1, .lights[0] = rt_dir_light(35, 40, 1, 1, 1, 1)};
    if (env) f.env_specular = spec, f.env_intensity = 1, nacre_env_irradiance_sh(env, 1, 0, f.env_sh, NULL);
    CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK); /* the first frame: pipelines, light maps */
    uint32_t before = nacre_renderer_stats(r)->lightmap_updates;
    double ms[FRAMES];
    for (int i = 0; i < FRAMES; ++i) {
        double cpu = 0;
        if (kind == 0) f.camera.yaw_deg = 10.0f * (float)(i + 1);
        else if (kind == 1) f.lights[0] = rt_dir_light(35 + 10.0f * (float)(i + 1), 40, 1, 1, 1, 1);
        else {
            double t0 = nacre_now_ms();
            f.env_rotation_deg = 10.0f * (float)(i + 1);
            nacre_image l0 = {spec->width, spec->height, spec->rgba[0]};
            nacre_env_irradiance_sh(&l0, 1, f.env_rotation_deg, f.env_sh, NULL);
            cpu = nacre_now_ms() - t0;
        }
        CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK);
        const nacre_stats *s = nacre_renderer_stats(r);
        ms[i] = s->frame_ms[s->frames - 1] + cpu;
    }
    *updates = nacre_renderer_stats(r)->lightmap_updates - before;
    if (last) CHECK(nacre_renderer_read_image(r, last, &err) == NACRE_OK);
    nacre_renderer_destroy(r);
    return median(ms, FRAMES);
}

static void test_cost(nacre_context *ctx)
{
    const char *hdri = "/usr/share/blender/datafiles/studiolights/world/courtyard.exr";
    nacre_image env = {0};
    nacre_env_specular spec = {0};
    if (nacre_image_read(hdri, &env, NULL) != NACRE_OK) {
        hdri = "a made sky";
        env = (nacre_image){256, 128, malloc(256 * 128 * 4 * sizeof(float))};
        for (int i = 0; env.rgba && i < 256 * 128 * 4; ++i) env.rgba[i] = (i / 4) % 97 == 0 ? 20.0f : 0.3f;
    }
    CHECK(env.rgba && nacre_env_specular_make(&env, &spec, NULL) == NACRE_OK);
    char *paths[32];
    int n = rt_list_materials(paths, 32);
    printf("%dx%d on the sphere, median of %d frames, GPU ms (a change of environment adds its SH projection's CPU ms); "
           "environment: %s\n", SIZE, SIZE, FRAMES, hdri);
    printf("%-10s %10s %10s %6s %12s %12s %6s\n", "material", "steady", "+env", "ratio", "light change", "env change", "ratio");
    for (int k = 0; k < n; ++k) {
        nacre_material *m = NULL;
        nacre_error err = {0};
        if (nacre_material_load(paths[k], &m, &err) != NACRE_OK) {
            CHECK_MSG(false, "%s", err.message);
            continue;
        }
        nacre_mesh *mesh = NULL;
        CHECK(nacre_mesh_create_builtin("sphere", &mesh, NULL) == NACRE_OK);
        uint32_t u0 = 0, u1 = 0, u2 = 0, u3 = 0;
        nacre_image a = {0}, b = {0};
        double steady = run(ctx, m, mesh, NULL, NULL, 0, &u0, &a), steady_env = run(ctx, m, mesh, &env, &spec, 0, &u1, &b);
        double light = run(ctx, m, mesh, NULL, NULL, 1, &u2, NULL), turn = run(ctx, m, mesh, &env, &spec, 2, &u3, NULL);
        char name[64];
        printf("%-10s %10.2f %10.2f %6.2f %12.2f %12.2f %6.2f\n", rt_stem(name, sizeof name, paths[k]), steady, steady_env,
               steady_env / steady, light, turn, turn / light);
        CHECK(u0 == 0 && u1 == 0); /* the camera alone recomputes nothing, with or without */
        bool lm = m->lighting == NACRE_LIGHTING_LIGHTMAP && m->layer_count > 1;
        CHECK_MSG(!lm || (u2 == FRAMES && u3 == FRAMES), "light-map updates: light %u, environment %u", u2, u3);
        CHECK(rt_max_diff(&a, &b) > 0.01);
        nacre_image_free(&a), nacre_image_free(&b);
        nacre_mesh_destroy(mesh);
        nacre_material_destroy(m);
        free(paths[k]);
    }
    nacre_env_specular_free(&spec);
    nacre_image_free(&env);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_envcost");
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_cost, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_render_envcost");
}
