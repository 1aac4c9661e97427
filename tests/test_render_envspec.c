/* The environment's specular part (docs/lookdev.md, "Environment specular"): the prefiltered
 * radiance and the split-sum table against known answers on the CPU; on the GPU, on both paths,
 * a made HDRI's one bright spot shows as a highlight where its mirror direction says, at the
 * same pixel as in the CPU reference, the GPU against the reference for GGX and Blinn-Phong,
 * and the leave-out: no environment image, sampler or pipeline variant unless a frame has one. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/util.h"
#include "render_util.h"
#include "testlib.h"
#ifdef NACRE_HAVE_REF
#include "nacre/ref.h"
#endif

#define PI 3.14159265358979323846

/* rt_make_env, as its cases name it. */
#define make_env rt_make_env

static void test_prefilter_known(void)
{
    nacre_error err = {0};
    nacre_env_specular s = {0};
    /* A uniform sky stays uniform at every level: the lobes are normalized. */
    nacre_image u = make_env(1024, 512, 2, 2, 0, 0, 1);
    double t0 = nacre_now_ms();
    CHECK(nacre_env_specular_make(&u, &s, &err) == NACRE_OK);
    printf("the prefiltered radiance of a 1024 x 512 image made in %.0f ms (one thread)\n", nacre_now_ms() - t0);
    CHECK(s.levels == NACRE_ENV_LEVELS && s.width == NACRE_ENV_WIDTH && s.id != 0);
    const double dirs[4][3] = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {0, 0.6, -0.8}};
    for (int k = 0; k < 4; ++k)
        for (double lod = 0; lod <= NACRE_ENV_LEVELS - 1; lod += 0.5) {
            double L[3];
            nacre_env_specular_read(&s, dirs[k], 30, lod, L);
            CHECK_NEAR(L[0], 2.0, 0.01);
        }
    nacre_env_specular_free(&s);
    nacre_image_free(&u);
    /* One spot at yaw 90 (+X): the mirror level sees it there and not opposite; rougher levels
     * spread it (lower peak, wider); turned 180 degrees it is at -X. */
    nacre_image p = make_env(512, 256, 0, 100, 90, 0, 6);
    CHECK(nacre_env_specular_make(&p, &s, &err) == NACRE_OK);
    double at[3], away[3], off[3], rough_at[3], rough_off[3], turned[3];
    const double X[3] = {1, 0, 0}, nX[3] = {-1, 0, 0}, off20[3] = {cos(20 * PI / 180), 0, sin(20 * PI / 180)};
    nacre_env_specular_read(&s, X, 0, 0, at);
    nacre_env_specular_read(&s, nX, 0, 0, away);
    nacre_env_specular_read(&s, off20, 0, 0, off);
    nacre_env_specular_read(&s, X, 0, NACRE_ENV_LEVELS - 1, rough_at);
    nacre_env_specular_read(&s, off20, 0, 2, rough_off);
    nacre_env_specular_read(&s, nX, 180, 0, turned);
    printf("spot: mirror %.2f at it, %.4f 20 deg off, %.4f opposite; roughness 1 %.3f; roughness 0.4 20 deg off %.3f; "
           "turned %.2f\n", at[0], off[0], away[0], rough_at[0], rough_off[0], turned[0]);
    CHECK(at[0] > 90 && away[0] < 1e-6 && off[0] < 1e-6);
    CHECK(rough_at[0] < 0.2 * at[0] && rough_at[0] > 0.1 && rough_off[0] > 0.05);
    CHECK_NEAR(turned[0], at[0], 1e-3 * at[0]);
    /* Each id is new, so a renderer uploads a new map even at the same address. */
    unsigned long long id = s.id;
    nacre_env_specular_free(&s);
    CHECK(nacre_env_specular_make(&p, &s, &err) == NACRE_OK && s.id != id);
    nacre_env_specular_free(&s);
    p.rgba[40] = NAN;
    CHECK(nacre_env_specular_make(&p, &s, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "not a radiance");
    CHECK(s.rgba[0] == NULL);
    nacre_image_free(&p);
}

/* The split-sum table: a white furnace (F0 = 1) keeps at most all of the light and, for a
 * smooth surface seen head-on, about all; Schlick's bias B is small head-on and grows towards
 * grazing; rougher loses more (Smith's shadowing); Blinn-Phong's head-on integral is 1. */
static void test_dfg_known(void)
{
    float *t = malloc((size_t)NACRE_ENV_DFG * NACRE_ENV_DFG * 4 * sizeof(float)), *t2 = malloc((size_t)NACRE_ENV_DFG * NACRE_ENV_DFG * 4 * sizeof(float));
    CHECK(t && t2);
    if (!t || !t2) return;
    nacre_env_dfg_table(t);
    nacre_env_dfg_table(t2);
    CHECK(memcmp(t, t2, (size_t)NACRE_ENV_DFG * NACRE_ENV_DFG * 4 * sizeof(float)) == 0);
    for (int i = 0; i < NACRE_ENV_DFG * NACRE_ENV_DFG; ++i) CHECK(t[i * 4] + t[i * 4 + 1] <= 1.001f && t[i * 4] >= 0);
    double smooth[3], rough[3], graze[3];
    nacre_env_dfg_read(t, 1.0, 0.05, smooth);
    nacre_env_dfg_read(t, 1.0, 1.0, rough);
    nacre_env_dfg_read(t, 0.1, 0.05, graze);
    printf("DFG head-on smooth A %.4f B %.4f C %.4f; rough A+B %.4f; grazing smooth A %.4f B %.4f\n", smooth[0],
           smooth[1], smooth[2], rough[0] + rough[1], graze[0], graze[1]);
    CHECK_NEAR(smooth[0] + smooth[1], 1.0, 0.02);
    CHECK(smooth[1] < 0.01 && graze[1] > 0.3);
    CHECK(rough[0] + rough[1] < 0.9 * (smooth[0] + smooth[1]));
    /* At the last texel's N.V (1 - 1 / (2 DFG)) a narrow lobe's v.h N.L is N.V squared. */
    CHECK_NEAR(smooth[2], pow(1 - 0.5 / NACRE_ENV_DFG, 2), 0.005);
    free(t), free(t2);
}

/* --background (nacre_image_background): a colour fills what coverage leaves (an edge pixel
 * blends), the environment is seen along each pixel's ray in nacre's units (pi x intensity x
 * radiance): a spot straight ahead of the camera at the centre, turned 10 degrees by the
 * rotation where the camera's projection puts yaw 10; transparent changes nothing. */
static void test_background_known(void)
{
    const int W = 64, H = 64;
    nacre_image img = {W, H, calloc((size_t)W * H * 4, sizeof(float))};
    CHECK(img.rgba != NULL);
    if (!img.rgba) return;
    float *edge = img.rgba + (10 * W + 10) * 4;
    edge[0] = 0.25f, edge[3] = 0.5f; /* half covered by a surface of red 0.5, premultiplied */
    float vp[16], eye[3];
    const float bmin[3] = {-1, -1, -1}, bmax[3] = {1, 1, 1};
    nacre_camera_eval(&(nacre_camera){0}, bmin, bmax, W, H, vp, eye);
    nacre_image keep = {W, H, malloc((size_t)W * H * 4 * sizeof(float))};
    memcpy(keep.rgba, img.rgba, (size_t)W * H * 4 * sizeof(float));
    CHECK(nacre_image_background(&img, &(nacre_background){0}, vp, NULL) == NACRE_OK);
    CHECK(memcmp(keep.rgba, img.rgba, (size_t)W * H * 4 * sizeof(float)) == 0);
    nacre_background bg = {.kind = NACRE_BACKGROUND_COLOR, .color = {0.2f, 0.4f, 0.6f}};
    CHECK(nacre_image_background(&img, &bg, vp, NULL) == NACRE_OK);
    CHECK_NEAR(img.rgba[0], 0.2, 1e-6);
    CHECK_NEAR(img.rgba[3], 1, 0);
    CHECK_NEAR(edge[0], 0.25 + 0.5 * 0.2, 1e-6);
    CHECK_NEAR(edge[1], 0.5 * 0.4, 1e-6);
    CHECK_NEAR(edge[3], 1, 0);
    /* The camera at yaw 0 looks along -Z: yaw 180 is straight ahead. */
    nacre_image env = make_env(720, 360, 0.01f, 1, 180, 0, 1.5);
    for (int k = 0; k < 2; ++k) {
        memcpy(img.rgba, keep.rgba, (size_t)W * H * 4 * sizeof(float));
        bg = (nacre_background){.kind = NACRE_BACKGROUND_ENV, .env = &env, .env_intensity = 2, .env_rotation_deg = k ? 10 : 0};
        CHECK(nacre_image_background(&img, &bg, vp, NULL) == NACRE_OK);
        /* The spot's centroid: the mean pixel of those above half its peak. */
        double best = -1, bx = 0, by = 0, n = 0;
        for (int i = 0; i < W * H; ++i) best = fmax(best, img.rgba[i * 4 + 1]);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                if (img.rgba[(y * W + x) * 4 + 1] > 0.5 * best) bx += x, by += y, n += 1;
        bx /= n, by /= n;
        /* Yaw 190 is 10 degrees left of the view axis (+X is right): tan 10 / tan 17.5 of the half width. */
        double want = k ? W / 2.0 - 0.5 - tan(10 * PI / 180) / tan(17.5 * PI / 180) * W / 2.0 : W / 2.0 - 0.5;
        printf("background: the spot%s at pixel (%.1f, %.1f), %.3f (2 pi = %.3f); its direction projects to x = %.1f\n",
               k ? " turned 10 degrees" : "", bx, by, best, 2 * PI, want);
        CHECK(fabs(bx - want) <= 1.0 && fabs(by - (H / 2.0 - 0.5)) <= 1.0);
        CHECK_NEAR(best, 2 * PI, 0.05 * 2 * PI);
    }
    CHECK(nacre_image_background(&img, &(nacre_background){.kind = NACRE_BACKGROUND_ENV}, vp, NULL) ==
          NACRE_ERROR_INVALID_ARGUMENT);
    nacre_image_free(&env), nacre_image_free(&img), nacre_image_free(&keep);
}

/* The brightest covered pixel's column and row. */
static void brightest(const nacre_image *img, int *bx, int *by)
{
    double best = -1;
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            const float *p = img->rgba + ((size_t)y * (size_t)img->width + (size_t)x) * 4;
            if (p[3] > 0.5f && p[0] + p[1] + p[2] > best) best = p[0] + p[1] + p[2], *bx = x, *by = y;
        }
}

/* A glossy black metal sphere lit by the spot alone: its highlight is where the sphere's normal
 * halves the view and the spot. The camera at yaw 0 looks along -Z, so a spot at yaw 0 (behind
 * the camera) shows at the centre and one at yaw 40 right of it, at the sphere's normal of yaw 20. */
static nacre_material *glossy(void)
{
    nacre_material *m = nacre_material_create_default(1);
    if (!m) return NULL;
    m->specular_model = NACRE_SPECULAR_GGX;
    m->specular_roughness = 0.15f, m->specular_metallic = 1;
    for (int c = 0; c < 3; ++c) m->layers[0].base_color[c] = 0.9f, m->ambient[c] = 0;
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    return m;
}

static void test_gpu_highlight(nacre_context *ctx, const nacre_mesh *mesh, nacre_shading_path path)
{
    nacre_material *m = glossy();
    CHECK(m != NULL);
    if (!m) return;
    const int S = 64;
    int xs[2] = {0}, ys[2] = {0};
    for (int k = 0; k < 2; ++k) {
        nacre_image e = make_env(512, 256, 0, 50, k ? 40 : 0, 0, 4);
        nacre_env_specular spec = {0};
        CHECK(nacre_env_specular_make(&e, &spec, NULL) == NACRE_OK);
        nacre_image_free(&e);
        nacre_frame_desc f = {.light_count = 1, .lights[0] = rt_dir_light(0, -90, 1e-6f, 1, 1, 1),
                              .env_specular = &spec, .env_intensity = 1};
        nacre_image img = {0};
        CHECK(rt_render(ctx, m, mesh, S, S, path, &f, &img, NULL));
        if (img.rgba) {
            brightest(&img, &xs[k], &ys[k]);
            CHECK(rt_count_nonfinite(&img) == 0);
        }
#ifdef NACRE_HAVE_REF
        nacre_ref_desc d = {.material = m, .mesh = mesh, .width = S, .height = S, .frame = f, .tolerance = 1e-3};
        nacre_image ref = {0};
        nacre_error err = {0};
        CHECK_MSG(nacre_ref_render(&d, &ref, &err) == NACRE_OK, "%s", err.message);
        if (ref.rgba) {
            int rx = -1, ry = -1;
            brightest(&ref, &rx, &ry);
            printf("spot at yaw %d: the highlight at (%d, %d) on the GPU, (%d, %d) in the reference\n", k ? 40 : 0, xs[k],
                   ys[k], rx, ry);
            CHECK(abs(rx - xs[k]) <= 1 && abs(ry - ys[k]) <= 1);
        }
        nacre_image_free(&ref);
#endif
        nacre_image_free(&img);
        nacre_env_specular_free(&spec);
    }
    /* Where the mirror direction says: the sphere's point whose normal halves the way to the eye
     * and the spot (found by iterating), projected with the renderer's camera. */
    float vp[16], eye[3];
    nacre_camera_eval(&(nacre_camera){0}, mesh->bounds_min, mesh->bounds_max, S, S, vp, eye);
    double c[3], R = 0.5 * (mesh->bounds_max[0] - mesh->bounds_min[0]), n[3] = {0, 0, 1}, P[3];
    for (int i = 0; i < 3; ++i) c[i] = 0.5 * (mesh->bounds_min[i] + mesh->bounds_max[i]);
    const double L[3] = {sin(40 * PI / 180), 0, cos(40 * PI / 180)};
    for (int it = 0; it < 20; ++it) {
        double h[3], vl = 0, hl = 0;
        for (int i = 0; i < 3; ++i) P[i] = c[i] + R * n[i], vl += (eye[i] - P[i]) * (eye[i] - P[i]);
        for (int i = 0; i < 3; ++i) h[i] = (eye[i] - P[i]) / sqrt(vl) + L[i], hl += h[i] * h[i];
        for (int i = 0; i < 3; ++i) n[i] = h[i] / sqrt(hl);
    }
    for (int i = 0; i < 3; ++i) P[i] = c[i] + R * n[i];
    double clip[4];
    for (int row = 0; row < 4; ++row) clip[row] = vp[row] * P[0] + vp[4 + row] * P[1] + vp[8 + row] * P[2] + vp[12 + row];
    double px = (clip[0] / clip[3] * 0.5 + 0.5) * S - 0.5, py = (clip[1] / clip[3] * 0.5 + 0.5) * S - 0.5;
    printf("%s: centre spot at (%d, %d), yaw-40 spot at (%d, %d), its mirror point projects to (%.1f, %.1f)\n",
           path == NACRE_PATH_COMPUTE ? "compute" : "fragment", xs[0], ys[0], xs[1], ys[1], px, py);
    CHECK(abs(xs[0] - S / 2) <= 1 && abs(ys[0] - S / 2) <= 1);
    CHECK(fabs(xs[1] - px) <= 1.01 && fabs(ys[1] - py) <= 1.01);
    nacre_material_destroy(m);
}

#ifdef NACRE_HAVE_REF
/* The GPU against the reference with an environment of some structure (a sky, a bright spot):
 * for GGX (the PBR surface) and the sample heart's Blinn-Phong, the error is a small part of
 * what the specular adds. */
static void test_against_reference(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_image e = make_env(512, 256, 0.2f, 20, 120, 20, 10);
    nacre_env_specular spec = {0};
    float sh[NACRE_ENV_SH][3];
    CHECK(nacre_env_specular_make(&e, &spec, NULL) == NACRE_OK && nacre_env_irradiance_sh(&e, 1.5, 70, sh, NULL) == NACRE_OK);
    nacre_image_free(&e);
    for (int k = 0; k < 2; ++k) {
        nacre_material *m = NULL;
        nacre_mesh *unused = NULL;
        if (k == 0) m = glossy(), m->specular_roughness = 0.4f, m->specular_metallic = 0.3f;
        else if (!rt_load("materials/heart.json", "sphere", &m, &unused)) continue;
        nacre_mesh_destroy(unused);
        /* The lobe at full strength: heart.json's interface would weight it by F (a few per cent). */
        if (k == 1) m->fresnel = false;
        nacre_frame_desc plain = {.light_count = 1, .lights[0] = rt_dir_light(-60, 30, 0.5f, 1, 1, 1)};
        memcpy(plain.env_sh, sh, sizeof sh);
        nacre_frame_desc env = plain;
        env.env_specular = &spec, env.env_intensity = 1.5f, env.env_rotation_deg = 70;
        nacre_image gpu = {0}, gpu0 = {0}, ref = {0}, ref0 = {0};
        nacre_error err = {0};
        nacre_ref_desc d = {.material = m, .mesh = mesh, .width = 32, .height = 32, .frame = env, .tolerance = 1e-3,
                            .lightmap_size = m->lightmap_size};
        bool ok = rt_render(ctx, m, mesh, 32, 32, NACRE_PATH_AUTO, &env, &gpu, NULL) &&
                  rt_render(ctx, m, mesh, 32, 32, NACRE_PATH_AUTO, &plain, &gpu0, NULL) && nacre_ref_render(&d, &ref, &err) == NACRE_OK;
        d.frame = plain;
        ok = ok && nacre_ref_render(&d, &ref0, &err) == NACRE_OK;
        CHECK_MSG(ok, "%s", err.message);
        nacre_image_diff diff, diff0, moved;
        if (ok && nacre_image_compare(&gpu, &ref, &diff, NULL) == NACRE_OK && nacre_image_compare(&gpu0, &ref0, &diff0, NULL) == NACRE_OK &&
            nacre_image_compare(&ref0, &ref, &moved, NULL) == NACRE_OK) {
            printf("%s: GPU vs reference with the environment's specular: rmse %.4f (%.4f without it); the specular moves "
                   "the reference by rmse %.4f\n", k ? "heart (Blinn-Phong)" : "GGX", diff.rmse, diff0.rmse, moved.rmse);
            /* What the specular adds to the error is a small part of what it adds to the picture. */
            CHECK_MSG(diff.rmse < diff0.rmse + 0.1 * moved.rmse && moved.rmse > 0.005, "rmse %.4f (%.4f) against %.4f",
                      diff.rmse, diff0.rmse, moved.rmse);
        }
        nacre_image_free(&gpu), nacre_image_free(&gpu0), nacre_image_free(&ref), nacre_image_free(&ref0);
        nacre_material_destroy(m);
    }
    nacre_env_specular_free(&spec);
}
#endif

static bool has_target(const nacre_stats *s, const char *name)
{
    for (uint32_t i = 0; i < s->target_count; ++i)
        if (!strcmp(s->targets[i].name, name)) return true;
    return false;
}

/* Leave-out, both ways: frames without an environment make no environment image and build no
 * variant that reads one; the first frame with one makes both images and switches the variant
 * (another pipeline); the specular changes the picture; a frame without it again is the same
 * picture as before. */
static void test_leftout(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_material *m = glossy();
    CHECK(m != NULL);
    if (!m) return;
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    CHECK(nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = 32, .height = 32}, &r,
                                &err) == NACRE_OK);
    nacre_image e = make_env(256, 128, 0.5f, 0.5f, 0, 0, 1);
    nacre_env_specular spec = {0};
    CHECK(nacre_env_specular_make(&e, &spec, NULL) == NACRE_OK);
    nacre_image_free(&e);
    if (r) {
        nacre_frame_desc f = {0};
        nacre_image a = {0}, b = {0}, c = {0};
        CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &a, &err) == NACRE_OK);
        const nacre_stats *s = nacre_renderer_stats(r);
        uint32_t pipelines = s->pipeline_count;
        CHECK(!has_target(s, "env-radiance") && !has_target(s, "env-dfg") && !s->environment_specular);
        f.env_specular = &spec, f.env_intensity = 1;
        CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &b, &err) == NACRE_OK);
        CHECK(has_target(s, "env-radiance") && has_target(s, "env-dfg") && s->environment_specular);
        CHECK_MSG(s->pipeline_count > pipelines, "pipelines %u, before %u", s->pipeline_count, pipelines);
        f.env_specular = NULL;
        CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &c, &err) == NACRE_OK);
        CHECK(!s->environment_specular);
        double moved = rt_max_diff(&a, &b), back = rt_max_diff(&a, &c);
        printf("the specular of a uniform sky of 0.5 changes a pixel by up to %.3f; without it again by %.5f\n", moved, back);
        CHECK(moved > 0.1 && back < 1e-6);
        nacre_image_free(&a), nacre_image_free(&b), nacre_image_free(&c);
        /* A map not made by nacre_env_specular_make is refused, not read. */
        nacre_env_specular bad = spec;
        bad.id = spec.id + 1000, bad.levels = 2;
        f.env_specular = &bad;
        CHECK(nacre_renderer_render(r, &f, &err) == NACRE_ERROR_INVALID_ARGUMENT);
        CHECK_STR_CONTAINS(err.message, "env_specular");
    }
    nacre_renderer_destroy(r);
    nacre_env_specular_free(&spec);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_envspec");
    NT_RUN(test_prefilter_known);
    NT_RUN(test_dfg_known);
    NT_RUN(test_background_known);
    nacre_context *ctx = rt_context_create();
    nacre_mesh *mesh = NULL;
    CHECK(nacre_mesh_create_builtin("sphere", &mesh, NULL) == NACRE_OK);
    if (mesh) {
        NT_CASE("gpu_highlight_fragment", test_gpu_highlight(ctx, mesh, NACRE_PATH_FRAGMENT));
        NT_CASE("gpu_highlight_compute", test_gpu_highlight(ctx, mesh, NACRE_PATH_COMPUTE));
        NT_RUN_WITH(test_leftout, ctx, mesh);
#ifdef NACRE_HAVE_REF
        NT_RUN_WITH(test_against_reference, ctx, mesh);
#endif
    }
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    return nt_finish("test_render_envspec");
}
