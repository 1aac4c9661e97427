/* The environment light's diffuse part (docs/lookdev.md): the spherical-harmonic projection on
 * the CPU against known answers (a uniform sky, one bright spot), and on the GPU in every
 * lighting mode on both paths: a made HDRI with one bright spot lights the side of a sphere that
 * faces it, the side `--light` at the same yaw and pitch lights; rotating it moves the light; a
 * change of environment recomputes the light maps; no environment changes nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"
#ifdef NACRE_HAVE_REF
#include "nacre/ref.h"
#endif

#define PI 3.14159265358979323846

/* rt_make_env with the 8-degree spot these cases use. */
static nacre_image make_env(int w, int h, float base, float spot, double yaw, double pitch)
{
    return rt_make_env(w, h, base, spot, yaw, pitch, 8);
}

static void test_sh_known(void)
{
    float sh[NACRE_ENV_SH][3];
    nacre_error err = {0};
    /* A uniform sky of radiance 1: irradiance pi from every direction. */
    nacre_image u = make_env(128, 64, 1, 1, 0, 0);
    CHECK(nacre_env_irradiance_sh(&u, 1, 30, sh, &err) == NACRE_OK);
    const double dirs[4][3] = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {0, 0, -1}};
    for (int k = 0; k < 4; ++k) {
        double e[3];
        nacre_env_irradiance(sh, dirs[k], e);
        CHECK_NEAR(e[0], PI, 0.01 * PI);
    }
    CHECK(nacre_env_irradiance_sh(&u, 2.5, 0, sh, &err) == NACRE_OK);
    double e[3];
    nacre_env_irradiance(sh, dirs[0], e);
    CHECK_NEAR(e[1], 2.5 * PI, 0.025 * PI);
    nacre_image_free(&u);
    /* One spot at yaw 90 (+X): the normal facing it gets about its power (radiance x solid angle
     * x cos, a little less through 9 terms), the opposite side little (the 9 terms ring a few per cent there). */
    nacre_image s = make_env(256, 128, 0, 100, 90, 0);
    CHECK(nacre_env_irradiance_sh(&s, 1, 0, sh, &err) == NACRE_OK);
    double power = 100 * 2 * PI * (1 - cos(8 * PI / 180)), facing[3], away[3], up[3];
    nacre_env_irradiance(sh, (double[3]){1, 0, 0}, facing);
    nacre_env_irradiance(sh, (double[3]){-1, 0, 0}, away);
    nacre_env_irradiance(sh, (double[3]){0, 1, 0}, up);
    printf("spot of power %.3f: facing %.3f, side %.3f, away %.3f\n", power, facing[0], up[0], away[0]);
    CHECK(facing[0] > 0.8 * power && facing[0] < 1.1 * power);
    CHECK(away[0] < 0.08 * power); /* 9 terms ring: about 6% of the power opposite a point-like spot */
    CHECK(up[0] > away[0] && up[0] < facing[0]);
    /* Rotation: 180 degrees about +Y puts the spot at -X. */
    CHECK(nacre_env_irradiance_sh(&s, 1, 180, sh, &err) == NACRE_OK);
    nacre_env_irradiance(sh, (double[3]){-1, 0, 0}, e);
    CHECK_NEAR(e[0], facing[0], 0.01 * facing[0]);
    /* Refusals. */
    s.rgba[7 * 4] = NAN;
    CHECK(nacre_env_irradiance_sh(&s, 1, 0, sh, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "not a radiance");
    CHECK(nacre_env_irradiance_sh(NULL, 1, 0, sh, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_image_free(&s);
}

/* Mean luminance of covered pixels in the image's left and right thirds. */
static void sides(const nacre_image *img, double *left, double *right)
{
    double sum[2] = {0}, n[2] = {0};
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            const float *p = img->rgba + ((size_t)y * (size_t)img->width + (size_t)x) * 4;
            int side = x < img->width / 3 ? 0 : x >= img->width * 2 / 3 ? 1 : -1;
            if (side < 0 || p[3] < 0.5f) continue;
            sum[side] += (p[0] + p[1] + p[2]) / 3, n[side] += 1;
        }
    *left = n[0] ? sum[0] / n[0] : 0, *right = n[1] ? sum[1] / n[1] : 0;
}

static void test_gpu_spot(nacre_context *ctx, nacre_material *m, const nacre_mesh *mesh, nacre_shading_path path)
{
    float sh[NACRE_ENV_SH][3];
    nacre_image s = make_env(256, 128, 0, 20, 90, 0);
    CHECK(nacre_env_irradiance_sh(&s, 1, 0, sh, NULL) == NACRE_OK);
    nacre_image_free(&s);
    const nacre_lighting modes[3] = {NACRE_LIGHTING_LIGHTMAP, NACRE_LIGHTING_NORMAL_TAPS, NACRE_LIGHTING_BLURRED_NORMAL};
    for (int k = 0; k < 3; ++k) {
        m->lighting = modes[k];
        /* The one light all but off (intensity 0 means 1), the camera at yaw 0: +X is right. */
        nacre_frame_desc dark = {.light_count = 1, .lights[0] = rt_dir_light(0, 90, 1e-6f, 1, 1, 1)};
        for (int c = 0; c < 3; ++c) m->ambient[c] = 0;
        nacre_frame_desc env = dark, turned = dark, sun = {.light_count = 1, .lights[0] = rt_dir_light(90, 0, 1, 1, 1, 1)};
        memcpy(env.env_sh, sh, sizeof sh);
        for (int i = 0; i < NACRE_ENV_SH; ++i) /* rotation 180: odd bands in x and z change sign */
            for (int c = 0; c < 3; ++c) turned.env_sh[i][c] = (i == 2 || i == 3 || i == 5 || i == 4 ? -1 : 1) * sh[i][c];
        nacre_image a = {0}, b = {0}, c = {0}, d = {0};
        bool ok = rt_render(ctx, m, mesh, 64, 64, path, &dark, &a, NULL) && rt_render(ctx, m, mesh, 64, 64, path, &env, &b, NULL) &&
                  rt_render(ctx, m, mesh, 64, 64, path, &turned, &c, NULL) && rt_render(ctx, m, mesh, 64, 64, path, &sun, &d, NULL);
        CHECK(ok);
        if (ok) {
            double l[4], r[4];
            sides(&a, &l[0], &r[0]), sides(&b, &l[1], &r[1]), sides(&c, &l[2], &r[2]), sides(&d, &l[3], &r[3]);
            printf("%s, %s: left/right dark %.4f/%.4f, env spot at +X %.4f/%.4f, turned 180 %.4f/%.4f, --light 90,0 "
                   "%.4f/%.4f\n", rt_mode_name(modes[k]), path == NACRE_PATH_COMPUTE ? "compute" : "fragment", l[0], r[0],
                   l[1], r[1], l[2], r[2], l[3], r[3]);
            CHECK(r[0] < 0.01 && l[0] < 0.01);
            CHECK_MSG(r[1] > 4 * l[1] && r[1] > 0.05, "the lit side faces the spot: right %.4f, left %.4f", r[1], l[1]);
            CHECK_MSG(l[2] > 4 * r[2] && l[2] > 0.05, "turned: left %.4f, right %.4f", l[2], r[2]);
            CHECK(r[3] > 4 * l[3]); /* the light from the same yaw lights the same side */
            CHECK(rt_count_nonfinite(&b) == 0);
        }
        nacre_image_free(&a), nacre_image_free(&b), nacre_image_free(&c), nacre_image_free(&d);
    }
}

/* Down the stack: the environment enters layer 0's light map and propagates as the lights do,
 * so layer 1's light map under an opaque membrane holds next to none of it, under a clear one
 * all of it (the sky from above lights the top half of the sphere). */
static double mean_rgb(const nacre_image *img)
{
    double s = 0;
    size_t n = 0;
    for (size_t i = 0; i < (size_t)img->width * (size_t)img->height; ++i)
        if (img->rgba[i * 4 + 3] > 0.5f) s += (img->rgba[i * 4] + img->rgba[i * 4 + 1] + img->rgba[i * 4 + 2]) / 3, ++n;
    return n ? s / (double)n : 0;
}

static void test_through_layers(nacre_context *ctx, const nacre_mesh *mesh)
{
    float sh[NACRE_ENV_SH][3];
    nacre_image sky = make_env(128, 64, 0, 5, 0, 90); /* a bright cap straight up */
    CHECK(nacre_env_irradiance_sh(&sky, 1, 0, sh, NULL) == NACRE_OK);
    nacre_image_free(&sky);
    nacre_frame_desc f = {.light_count = 1, .lights[0] = rt_dir_light(0, -90, 1e-6f, 1, 1, 1)};
    memcpy(f.env_sh, sh, sizeof sh);
    double under[2] = {0};
    for (int opaque = 0; opaque < 2; ++opaque) {
        nacre_material *m = nacre_material_create_default(2);
        CHECK(m != NULL);
        if (!m) return;
        m->lighting = NACRE_LIGHTING_LIGHTMAP;
        m->lightmap_size = 64;
        for (int c = 0; c < 3; ++c) m->ambient[c] = 0;
        m->layers[1].depth_m = 0.002;
        m->layers[0].opacity = opaque ? 1.0f : 0.0f;
        nacre_renderer *r = NULL;
        nacre_image img = {0}, lm0 = {0}, lm1 = {0};
        nacre_error err = {0};
        bool ok = rt_render(ctx, m, mesh, 32, 32, NACRE_PATH_AUTO, &f, &img, &r) &&
                  nacre_renderer_read_lightmap(r, 0, &lm0, &err) == NACRE_OK &&
                  nacre_renderer_read_lightmap(r, 1, &lm1, &err) == NACRE_OK;
        CHECK_MSG(ok, "%s", err.message);
        if (ok) {
            under[opaque] = mean_rgb(&lm1);
            printf("membrane opacity %d: layer 0's light map %.4f, layer 1's %.4f\n", opaque, mean_rgb(&lm0), under[opaque]);
            CHECK(mean_rgb(&lm0) > 0.05);
        }
        nacre_image_free(&img), nacre_image_free(&lm0), nacre_image_free(&lm1);
        nacre_renderer_destroy(r);
        nacre_material_destroy(m);
    }
    CHECK_MSG(under[1] < 0.05 * under[0] && under[0] > 0.05, "layer 1 under a clear membrane %.4f, under an opaque one %.4f",
              under[0], under[1]);
}

#ifdef NACRE_HAVE_REF
/* The CPU reference integrates the same environment: against it, the GPU's error with the
 * environment is a small part of what the environment changes. */
static void test_against_reference(nacre_context *ctx, nacre_material *m, const nacre_mesh *mesh)
{
    float sh[NACRE_ENV_SH][3];
    nacre_image s = make_env(128, 64, 0.05f, 20, 120, 20);
    CHECK(nacre_env_irradiance_sh(&s, 1, 0, sh, NULL) == NACRE_OK);
    nacre_image_free(&s);
    const nacre_lighting modes[2] = {NACRE_LIGHTING_LIGHTMAP, NACRE_LIGHTING_NORMAL_TAPS};
    for (int k = 0; k < 2; ++k) {
        m->lighting = modes[k];
        nacre_frame_desc plain = {.light_count = 1, .lights[0] = rt_dir_light(-60, 30, 0.5f, 1, 1, 1)}, env = plain;
        memcpy(env.env_sh, sh, sizeof sh);
        nacre_image gpu = {0}, ref = {0}, ref0 = {0};
        nacre_error err = {0};
        nacre_ref_desc d = {.material = m, .mesh = mesh, .width = 32, .height = 32, .frame = env, .tolerance = 1e-3,
                            .lightmap_size = m->lightmap_size};
        bool ok = rt_render(ctx, m, mesh, 32, 32, NACRE_PATH_AUTO, &env, &gpu, NULL) &&
                  nacre_ref_render(&d, &ref, &err) == NACRE_OK;
        d.frame = plain;
        ok = ok && nacre_ref_render(&d, &ref0, &err) == NACRE_OK;
        CHECK_MSG(ok, "%s", err.message);
        nacre_image_diff e, moved;
        if (ok && nacre_image_compare(&gpu, &ref, &e, NULL) == NACRE_OK &&
            nacre_image_compare(&ref0, &ref, &moved, NULL) == NACRE_OK) {
            printf("%s: GPU vs reference with the environment: rmse %.4f; the environment moves the reference by rmse "
                   "%.4f\n", rt_mode_name(modes[k]), e.rmse, moved.rmse);
            CHECK_MSG(e.rmse < 0.25 * moved.rmse, "rmse %.4f against %.4f", e.rmse, moved.rmse);
        }
        nacre_image_free(&gpu), nacre_image_free(&ref), nacre_image_free(&ref0);
    }
}
#endif

/* A change of environment alone recomputes the light maps; the camera alone does not. */
static void test_lightmap_updates(nacre_context *ctx, nacre_material *m, const nacre_mesh *mesh)
{
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = 32, .height = 32}, &r,
                                &err) == NACRE_OK);
    if (!r) return;
    nacre_frame_desc f = {0};
    CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK);
    f.camera.yaw_deg = 40;
    CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK);
    CHECK(nacre_renderer_stats(r)->lightmap_updates == 1);
    f.env_sh[0][1] = 0.5f;
    CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK);
    CHECK(nacre_renderer_stats(r)->lightmap_updates == 2);
    nacre_renderer_destroy(r);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_env");
    NT_RUN(test_sh_known);
    nacre_context *ctx = rt_context_create();
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    if (rt_load("materials/heart.json", "sphere", &m, &mesh)) {
        m->lightmap_size = 128;
        NT_CASE("gpu_spot_fragment", test_gpu_spot(ctx, m, mesh, NACRE_PATH_FRAGMENT));
        NT_CASE("gpu_spot_compute", test_gpu_spot(ctx, m, mesh, NACRE_PATH_COMPUTE));
        NT_RUN_WITH(test_lightmap_updates, ctx, m, mesh);
        NT_RUN_WITH(test_through_layers, ctx, mesh);
#ifdef NACRE_HAVE_REF
        NT_RUN_WITH(test_against_reference, ctx, m, mesh);
#endif
    }
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    return nt_finish("test_render_env");
}
