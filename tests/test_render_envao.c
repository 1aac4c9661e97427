/* Ambient occlusion dims the environment's specular as well as its diffuse light (docs/lookdev.md,
 * "Environment specular"): Lagarde and de Rousiers' specular occlusion from the occlusion map and
 * the roughness. On the GPU, on both paths, for GGX and Blinn-Phong: an occlusion map of 0 takes
 * the environment's highlight away (the picture is the one without an environment), one of 1 is
 * the picture without a map; against the CPU reference with a ramp of occlusion, the error is a
 * small part of what the occlusion changes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "render_util.h"
#include "testlib.h"
#ifdef NACRE_HAVE_REF
#include "nacre/ref.h"
#endif

/* A 32 x 32 occlusion map: `lo` at u = 0 rising to `hi` at u = 1 (linear, as the map is read). */
static bool write_ao(const char *path, float lo, float hi)
{
    nacre_image img = {32, 32, malloc(32 * 32 * 4 * sizeof(float))};
    if (!img.rgba) return false;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            float *p = img.rgba + (y * 32 + x) * 4, v = lo + (hi - lo) * (float)x / 31.0f;
            p[0] = p[1] = p[2] = v, p[3] = 1;
        }
    bool ok = nacre_image_write(path, &img, NULL) == NACRE_OK;
    nacre_image_free(&img);
    return ok;
}

/* One layer with a highlight: a glossy metal for GGX (k 0), a white Blinn-Phong surface (k 1). */
static nacre_material *shiny(int k, const char *ao_path)
{
    nacre_material *m = nacre_material_create_default(1);
    if (!m) return NULL;
    if (k == 0) {
        m->specular_model = NACRE_SPECULAR_GGX;
        m->specular_roughness = 0.3f, m->specular_metallic = 1;
    } else {
        m->specular_model = NACRE_SPECULAR_BLINN_PHONG;
        m->specular_strength = 0.8f, m->specular_power = 60;
    }
    for (int c = 0; c < 3; ++c) m->layers[0].base_color[c] = 0.8f, m->ambient[c] = 0;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    if (ao_path) m->occlusion_path = strdup(ao_path), m->occlusion_strength = 1;
    return m;
}

static void test_ao_removes(nacre_context *ctx, const nacre_mesh *mesh, const char *dir)
{
    char zero[300], one[300];
    snprintf(zero, sizeof zero, "%s/ao0.png", dir), snprintf(one, sizeof one, "%s/ao1.png", dir);
    CHECK(write_ao(zero, 0, 0) && write_ao(one, 1, 1));
    nacre_image e = rt_make_env(256, 128, 0.3f, 40, 0, 0, 6);
    nacre_env_specular spec = {0};
    float sh[NACRE_ENV_SH][3];
    CHECK(nacre_env_specular_make(&e, &spec, NULL) == NACRE_OK && nacre_env_irradiance_sh(&e, 1, 0, sh, NULL) == NACRE_OK);
    nacre_image_free(&e);
    for (int p = 0; p < 2; ++p)
        for (int k = 0; k < 2; ++k) {
            nacre_shading_path path = p ? NACRE_PATH_COMPUTE : NACRE_PATH_FRAGMENT;
            nacre_frame_desc dark = {.light_count = 1, .lights[0] = rt_dir_light(0, -90, 1e-6f, 1, 1, 1)};
            nacre_frame_desc env = dark;
            memcpy(env.env_sh, sh, sizeof sh);
            env.env_specular = &spec, env.env_intensity = 1;
            nacre_material *m0 = shiny(k, zero), *m1 = shiny(k, one), *mn = shiny(k, NULL);
            nacre_image occluded = {0}, none = {0}, white = {0}, plain = {0};
            bool ok = m0 && m1 && mn && rt_render(ctx, m0, mesh, 48, 48, path, &env, &occluded, NULL) &&
                      rt_render(ctx, m0, mesh, 48, 48, path, &dark, &none, NULL) &&
                      rt_render(ctx, m1, mesh, 48, 48, path, &env, &white, NULL) &&
                      rt_render(ctx, mn, mesh, 48, 48, path, &env, &plain, NULL);
            CHECK(ok);
            if (ok) {
                double gone = rt_max_diff(&occluded, &none), kept = rt_max_diff(&white, &plain),
                       lit = rt_max_diff(&plain, &none);
                printf("%s, %s: the environment moves a pixel by up to %.3f; under occlusion 0 by %.5f; an occlusion "
                       "map of 1 changes the picture by %.5f\n", p ? "compute" : "fragment", k ? "Blinn-Phong" : "GGX",
                       lit, gone, kept);
                CHECK_MSG(lit > 0.2 && gone < 2e-3 && kept < 2e-3, "lit %.4f, gone %.5f, kept %.5f", lit, gone, kept);
            }
            nacre_image_free(&occluded), nacre_image_free(&none), nacre_image_free(&white), nacre_image_free(&plain);
            nacre_material_destroy(m0), nacre_material_destroy(m1), nacre_material_destroy(mn);
        }
    nacre_env_specular_free(&spec);
    unlink(zero), unlink(one);
}

#ifdef NACRE_HAVE_REF
/* A ramp of occlusion from 0.1 to 1 across u under a structured environment: the GPU against the
 * reference computed live, the error a small part of what the occlusion changes. */
static void test_ao_reference(nacre_context *ctx, const nacre_mesh *mesh, const char *dir)
{
    char ramp[300];
    snprintf(ramp, sizeof ramp, "%s/ramp.png", dir);
    CHECK(write_ao(ramp, 0.1f, 1));
    nacre_image e = rt_make_env(512, 256, 0.2f, 20, 120, 20, 10);
    nacre_env_specular spec = {0};
    float sh[NACRE_ENV_SH][3];
    CHECK(nacre_env_specular_make(&e, &spec, NULL) == NACRE_OK && nacre_env_irradiance_sh(&e, 1.5, 70, sh, NULL) == NACRE_OK);
    nacre_image_free(&e);
    for (int k = 0; k < 2; ++k) {
        nacre_material *m = shiny(k, ramp), *mn = shiny(k, NULL);
        nacre_frame_desc f = {.light_count = 1, .lights[0] = rt_dir_light(-60, 30, 0.5f, 1, 1, 1)};
        memcpy(f.env_sh, sh, sizeof sh);
        f.env_specular = &spec, f.env_intensity = 1.5f, f.env_rotation_deg = 70;
        nacre_image gpu = {0}, ref = {0}, ref_n = {0};
        nacre_error err = {0};
        nacre_ref_desc d = {.material = m, .mesh = mesh, .width = 32, .height = 32, .frame = f, .tolerance = 1e-3};
        bool ok = m && mn && rt_render(ctx, m, mesh, 32, 32, NACRE_PATH_AUTO, &f, &gpu, NULL) &&
                  nacre_ref_render(&d, &ref, &err) == NACRE_OK;
        d.material = mn;
        ok = ok && nacre_ref_render(&d, &ref_n, &err) == NACRE_OK;
        CHECK_MSG(ok, "%s", err.message);
        nacre_image_diff diff, moved;
        if (ok && nacre_image_compare(&gpu, &ref, &diff, NULL) == NACRE_OK &&
            nacre_image_compare(&ref_n, &ref, &moved, NULL) == NACRE_OK) {
            printf("%s with an occlusion ramp: GPU vs reference rmse %.4f; the occlusion moves the reference by rmse "
                   "%.4f\n", k ? "Blinn-Phong" : "GGX", diff.rmse, moved.rmse);
            CHECK_MSG(diff.rmse < 0.15 * moved.rmse && moved.rmse > 0.01, "rmse %.4f against %.4f", diff.rmse, moved.rmse);
        }
        nacre_image_free(&gpu), nacre_image_free(&ref), nacre_image_free(&ref_n);
        nacre_material_destroy(m), nacre_material_destroy(mn);
    }
    nacre_env_specular_free(&spec);
    unlink(ramp);
}
#endif

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_envao");
    char dir[] = "/tmp/nacre_envao_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    nacre_context *ctx = rt_context_create();
    nacre_mesh *mesh = NULL;
    CHECK(nacre_mesh_create_builtin("sphere", &mesh, NULL) == NACRE_OK);
    if (mesh) {
        NT_CASE("ao_removes", test_ao_removes(ctx, mesh, dir));
#ifdef NACRE_HAVE_REF
        NT_CASE("ao_reference", test_ao_reference(ctx, mesh, dir));
#endif
    }
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    rmdir(dir);
    return nt_finish("test_render_envao");
}
