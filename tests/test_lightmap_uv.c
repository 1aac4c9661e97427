/* Light maps on meshes whose UV0 cannot hold them as it is (mirrored halves, stacked islands,
 * tiled UVs, a separate TEXCOORD_1; tests/data/lm_*.gltf from tools/gen_fixture.c) and on every
 * glTF under $NACRE_SHARED_ASSETS/gltf (with --assets; skipped where that folder is absent): on a two-layer material of constant colours, light-map
 * mode and normal-taps compute the same light up to the light-map blur, so the two images must
 * agree within PSNR_MIN over several views (the built-in sphere, whose UV0 is unique, gives about
 * 80 dB; a light map shared by two parts of a mesh gives 15-30 dB). Both shading paths are run in
 * light-map mode. A mesh whose UV0 island overlaps itself (lm_folded, the duck's case) gets charts of
 * its geometry and passes too.
 * Parallax offsets reach the light maps through each island's 2x2: a textured, deep material on a
 * sphere renders the same through an atlas as through UV0.
 *
 * Side-by-side pictures (light-map | normal-taps | x10 difference, one row per view) go to
 * $NACRE_BINARY_DIR/test-scratch/lightmap_uv_<mesh>.png. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mesh_uv.h"
#include "render_util.h"
#include "testlib.h"

#define PSNR_MIN 40.0
#define PARALLAX_PSNR_MIN 55.0
#define SIZE 128

static const float VIEWS[][2] = {{30, 20}, {150, 15}, {-110, -25}, {-20, 60}};
enum { VIEW_COUNT = sizeof VIEWS / sizeof VIEWS[0] };

/* Two constant layers: a half-opaque skin over an opaque red one 0.5 mm below. */
static nacre_material *constant_material(nacre_lighting lighting)
{
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return NULL;
    m->lighting = lighting;
    m->lightmap_size = 512;
    const float base0[3] = {0.8f, 0.6f, 0.5f}, base1[3] = {0.7f, 0.15f, 0.1f};
    memcpy(m->layers[0].base_color, base0, sizeof base0);
    memcpy(m->layers[1].base_color, base1, sizeof base1);
    m->layers[0].opacity = 0.6f;
    m->layers[1].opacity = 1.0f;
    m->layers[1].depth_m = 0.0005f;
    return m;
}

/* PSNR of `got` against `want` over the pixels both cover, peak = the brightest channel of want. */
static double psnr(const nacre_image *got, const nacre_image *want, size_t *covered)
{
    double se = 0, peak = 0;
    size_t n = 0;
    for (size_t i = 0; i < (size_t)want->width * want->height; ++i) {
        const float *a = got->rgba + 4 * i, *b = want->rgba + 4 * i;
        if (!(a[3] > 0.5f) || !(b[3] > 0.5f)) continue;
        for (int c = 0; c < 3; ++c) {
            double d = (double)a[c] - b[c];
            se += isfinite(d) ? d * d : 1e6;
            if (b[c] > peak) peak = b[c];
        }
        n++;
    }
    *covered = n;
    if (n == 0 || !(peak > 0)) return 0;
    double mse = se / (3.0 * (double)n);
    return mse > 0 ? 10.0 * log10(peak * peak / mse) : 200.0;
}

/* Copies img into row `row`, column `col` of the sheet (SIZE x SIZE cells). */
static void blit(nacre_image *sheet, const nacre_image *img, int col, int row, float scale, const nacre_image *minus)
{
    for (int y = 0; y < SIZE; ++y)
        for (int x = 0; x < SIZE; ++x) {
            const float *s = img->rgba + 4 * ((size_t)y * SIZE + x);
            float *d = sheet->rgba + 4 * ((size_t)(row * SIZE + y) * sheet->width + (size_t)(col * SIZE + x));
            for (int c = 0; c < 3; ++c) {
                float v = s[c];
                if (minus) v = fabsf(v - minus->rgba[4 * ((size_t)y * SIZE + x) + c]);
                d[c] = v * scale;
            }
            d[3] = 1;
        }
}

static void basename_no_ext(const char *path, char *out, size_t n)
{
    const char *b = strrchr(path, '/');
    snprintf(out, n, "%s", b ? b + 1 : path);
    char *dot = strrchr(out, '.');
    if (dot) *dot = 0;
}

/* Light-map mode (fragment and compute paths) against normal-taps over VIEWS; returns the
 * worst PSNR. */
static double compare_modes(nacre_context *ctx, const nacre_mesh *mesh, const char *label)
{
    nacre_material *lm = constant_material(NACRE_LIGHTING_LIGHTMAP);
    nacre_material *nt = constant_material(NACRE_LIGHTING_NORMAL_TAPS);
    nacre_image sheet = {3 * SIZE, VIEW_COUNT * SIZE, calloc((size_t)3 * SIZE * VIEW_COUNT * SIZE * 4, sizeof(float))};
    double worst = INFINITY;
    size_t total = 0;
    for (int v = 0; v < VIEW_COUNT && lm && nt; ++v) {
        nacre_frame_desc f = {.camera = {.yaw_deg = VIEWS[v][0], .pitch_deg = VIEWS[v][1]}};
        nacre_image want, got[2];
        if (!rt_render(ctx, nt, mesh, SIZE, SIZE, NACRE_PATH_FRAGMENT, &f, &want, NULL)) {
            CHECK_MSG(false, "%s: normal-taps render failed", label);
            break;
        }
        static const nacre_shading_path paths[2] = {NACRE_PATH_FRAGMENT, NACRE_PATH_COMPUTE};
        for (int p = 0; p < 2; ++p) {
            if (!rt_render(ctx, lm, mesh, SIZE, SIZE, paths[p], &f, &got[p], NULL)) {
                CHECK_MSG(false, "%s: light-map render failed", label);
                got[p] = (nacre_image){0};
                continue;
            }
            size_t covered;
            double db = psnr(&got[p], &want, &covered);
            printf("  %-12s view yaw %4.0f pitch %3.0f, %s path: %6.1f dB over %zu pixels\n", label, VIEWS[v][0],
                   VIEWS[v][1], p ? "compute" : "fragment", db, covered);
            /* a one-sided sheet (lm_folded) may show no front face in a view */
            total += covered;
            if (covered > 0 && db < worst) worst = db;
        }
        if (sheet.rgba && got[0].rgba) {
            blit(&sheet, &got[0], 0, v, 1, NULL);
            blit(&sheet, &want, 1, v, 1, NULL);
            blit(&sheet, &got[0], 2, v, 10, &want);
        }
        nacre_image_free(&want);
        nacre_image_free(&got[0]);
        nacre_image_free(&got[1]);
    }
    CHECK_MSG(total > 1000 * VIEW_COUNT, "%s: only %zu pixels covered over %d views", label, total, VIEW_COUNT);
    if (sheet.rgba) {
        char name[256], file[320], path[2048];
        basename_no_ext(label, name, sizeof name);
        snprintf(file, sizeof file, "lightmap_uv_%s.png", name);
        nacre_image_write(rt_scratch(path, sizeof path, file), &sheet, NULL);
    }
    free(sheet.rgba);
    nacre_material_destroy(lm);
    nacre_material_destroy(nt);
    return worst;
}

static void check_mesh(nacre_context *ctx, const char *path_or_builtin)
{
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_mesh_is_builtin(path_or_builtin) ? nacre_mesh_create_builtin(path_or_builtin, &mesh, &err)
                                                            : nacre_mesh_load(path_or_builtin, &mesh, &err);
    CHECK_MSG(r == NACRE_OK, "%s: %s", path_or_builtin, err.message);
    if (r != NACRE_OK) return;
    char label[256];
    basename_no_ext(path_or_builtin, label, sizeof label);
    double worst = compare_modes(ctx, mesh, label);
    printf("%s: worst %.1f dB (need >= %.0f)\n", label, worst, PSNR_MIN);
    CHECK_MSG(worst >= PSNR_MIN, "%s: light-map mode differs from normal-taps: %.1f dB < %.0f dB", label, worst,
              PSNR_MIN);
    nacre_mesh_destroy(mesh);
}

/* Parallax through the atlas: heart.json (normal maps, 3 mm deep) on a sphere whose UV0 covers a
 * quarter of the unit square, against the same sphere with UV0 moved by one tile, where the
 * layer maps read the same texels but the light maps go through an atlas at about four times the
 * scale. The parallax offsets must be carried through the 2x2 to match. */
static nacre_mesh *quarter_sphere(float shift)
{
    nacre_mesh *m = NULL;
    if (nacre_mesh_create_builtin("sphere", &m, NULL) != NACRE_OK) return NULL;
    for (uint32_t i = 0; i < m->vertex_count; ++i) {
        nacre_vertex *v = &m->vertices[i];
        for (int k = 0; k < 2; ++k) v->uv[k] = 0.25f * v->uv[k] + (k == 0 ? shift : 0.0f), v->uv_density[k] *= 4.0f;
    }
    m->uv_density_mean[0] *= 4.0f, m->uv_density_mean[1] *= 4.0f;
    if (nacre_mesh_lightmap_setup(m, NULL, NULL) != NACRE_OK) nacre_mesh_destroy(m), m = NULL;
    return m;
}

static void check_parallax(nacre_context *ctx)
{
    nacre_material *mat = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_load(nt_src("materials/heart.json"), &mat, &err) == NACRE_OK, "%s", err.message);
    nacre_mesh *plain = quarter_sphere(0), *atlas = quarter_sphere(1);
    if (!mat || !plain || !atlas) return;
    CHECK(plain->lightmap_uv == NACRE_LIGHTMAP_UV_UV0 && atlas->lightmap_uv == NACRE_LIGHTMAP_UV_ATLAS);
    mat->lightmap_size = 2048;
    mat->layers[1].depth_m = 0.01f; /* deep, for a long parallax offset */
    nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 10}};
    nacre_image want, got;
    if (rt_render(ctx, mat, plain, 192, 192, NACRE_PATH_FRAGMENT, &f, &want, NULL)) {
        for (int p = 0; p < 2; ++p) {
            if (!rt_render(ctx, mat, atlas, 192, 192, p ? NACRE_PATH_COMPUTE : NACRE_PATH_FRAGMENT, &f, &got, NULL)) {
                CHECK(false);
                continue;
            }
            size_t covered;
            double db = psnr(&got, &want, &covered);
            printf("parallax through the atlas (scale %.2f), %s path: %.1f dB\n",
                   atlas->vertices[atlas->indices[0]].lm_from_uv[0], p ? "compute" : "fragment", db);
            /* 61 dB measured on lavapipe; the light-map lookups without the 2x2 give 47 dB */
            CHECK_MSG(db >= PARALLAX_PSNR_MIN, "heart.json on the atlas differs from UV0: %.1f dB < %.0f dB", db,
                      PARALLAX_PSNR_MIN);
            nacre_image_free(&got);
        }
        nacre_image_free(&want);
    }
    nacre_material_destroy(mat);
    nacre_mesh_destroy(plain);
    nacre_mesh_destroy(atlas);
}

static bool has_suffix(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* Every .gltf/.glb under dir, depth first, in name order. */
static int check_assets(nacre_context *ctx, const char *dir, int depth)
{
    struct dirent **list = NULL;
    int n = scandir(dir, &list, NULL, alphasort), found = 0;
    for (int i = 0; i < n; ++i) {
        const char *e = list[i]->d_name;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e);
        struct stat st;
        if (e[0] != '.' && stat(path, &st) == 0) {
            if (S_ISDIR(st.st_mode) && depth < 4) found += check_assets(ctx, path, depth + 1);
            else if (S_ISREG(st.st_mode) && (has_suffix(e, ".gltf") || has_suffix(e, ".glb"))) {
                check_mesh(ctx, path);
                found++;
            }
        }
        free(list[i]);
    }
    free(list);
    return found;
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_lightmap_uv");
    if (argc > 1 && strcmp(argv[1], "--assets") == 0) {
        const char *root = getenv("NACRE_SHARED_ASSETS");
        char dir[4096];
        snprintf(dir, sizeof dir, "%s/gltf", root ? root : "../shared/assets");
        struct stat st;
        if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
            printf("shared assets not found (%s): skipping\n", dir);
            return 77;
        }
        nacre_context *ctx = rt_context_create();
        NT_CASE("assets", {
            int n = check_assets(ctx, dir, 0);
            printf("%d shared glTF assets checked\n", n);
            CHECK(n > 0);
        });
        rt_context_finish(ctx);
        return nt_finish("test_lightmap_uv_assets");
    }
    nacre_context *ctx = rt_context_create();
    NT_CASE("sphere", check_mesh(ctx, "sphere"));
    static const char *const fixtures[] = {"mirrored", "stacked", "tiled", "uv1", "folded"};
    for (size_t i = 0; i < sizeof fixtures / sizeof fixtures[0]; ++i) {
        char rel[64];
        snprintf(rel, sizeof rel, "tests/data/lm_%s.gltf", fixtures[i]);
        NT_CASE(fixtures[i], check_mesh(ctx, nt_src(rel)));
    }
    NT_RUN_WITH(check_parallax, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_lightmap_uv");
}
