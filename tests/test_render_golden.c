/* Golden images: heart.json and skin.json rendered at 256x256 with the CLI's defaults (heart
 * mesh, camera yaw 0 pitch 15, one white directional light from yaw 35 pitch 40, auto path)
 * against the committed tests/golden/<name>.png.
 *
 * The goldens are 8-bit sRGB PNGs; the render is clamped to [0,1] (what a PNG holds) and both
 * are compared in linear light over RGB: RMSE < 0.01 and max abs < 0.08. On a failure the render
 * and a x10 difference image go to $NACRE_BINARY_DIR/golden-out/ for inspection.
 *
 * Regenerate the goldens after an intended change in the look (then view them, and commit):
 *     NACRE_SOURCE_DIR=. VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json \
 *         BUILD/tests/test_render_golden --update
 * which writes tests/golden/heart.png and tests/golden/skin.png, rendered on lavapipe. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "render_util.h"
#include "testlib.h"

#define SIZE 256
#define RMSE_TOL 0.01
#define MAX_TOL 0.08

static void clamp01(nacre_image *img)
{
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i)
        for (int c = 0; c < 3; ++c) {
            float *v = &img->rgba[4 * i + c];
            *v = *v > 0 ? (*v < 1 ? *v : 1) : 0; /* NaN -> 0 as well; finiteness is checked apart */
        }
}

static void write_failure(const char *name, const nacre_image *got, const nacre_image *want)
{
    const char *bin = getenv("NACRE_BINARY_DIR");
    char dir[2048], path[2304];
    snprintf(dir, sizeof dir, "%s/golden-out", bin ? bin : ".");
    mkdir(dir, 0755);
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    nacre_image_write(path, got, NULL);
    fprintf(stderr, "  rendered image written to %s\n", path);
    if (!want || want->width != got->width || want->height != got->height) return;
    nacre_image diff = {got->width, got->height, malloc(sizeof(float) * 4 * (size_t)got->width * got->height)};
    if (!diff.rgba) return;
    for (size_t i = 0; i < (size_t)got->width * got->height; ++i) {
        for (int c = 0; c < 3; ++c) diff.rgba[4 * i + c] = 10.0f * fabsf(got->rgba[4 * i + c] - want->rgba[4 * i + c]);
        diff.rgba[4 * i + 3] = 1;
    }
    snprintf(path, sizeof path, "%s/%s.diff.png", dir, name);
    nacre_image_write(path, &diff, NULL);
    fprintf(stderr, "  x10 difference written to %s\n", path);
    nacre_image_free(&diff);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_render_golden");
    bool update = argc > 1 && strcmp(argv[1], "--update") == 0;
    static const char *names[] = {"heart", "skin"};
    nacre_context *ctx = rt_context_create();
    nacre_mesh *mesh = NULL;
    CHECK(nacre_mesh_create_builtin("heart", &mesh, NULL) == NACRE_OK);
    int compared = 0;
    nacre_image kept[2] = {{0}}, goldens[2] = {{0}};
    for (size_t i = 0; mesh && i < sizeof names / sizeof *names; ++i) {
        if (!nt_case(names[i])) continue; /* a case per golden; both: also told apart below */
        char rel[256], mat_path[4096], golden[4096];
        snprintf(rel, sizeof rel, "materials/%s.json", names[i]);
        snprintf(mat_path, sizeof mat_path, "%s", nt_src(rel));
        snprintf(rel, sizeof rel, "tests/golden/%s.png", names[i]);
        snprintf(golden, sizeof golden, "%s", nt_src(rel));
        nacre_material *m = NULL;
        nacre_error err = {0};
        if (nacre_material_load(mat_path, &m, &err) != NACRE_OK) {
            CHECK_MSG(0, "%s", err.message);
            continue;
        }
        /* The CLI's defaults: `nacre render materials/<name>.json --size 256x256`. */
        nacre_frame_desc f = {.camera = {.yaw_deg = 0, .pitch_deg = 15}};
        nacre_image got;
        bool ok = rt_render(ctx, m, mesh, SIZE, SIZE, NACRE_PATH_AUTO, &f, &got, NULL);
        nacre_material_destroy(m);
        CHECK(ok);
        if (!ok) continue;
        rt_image_info info = rt_inspect(&got);
        CHECK_MSG(info.nonfinite == 0, "%s: %zu non-finite channels", names[i], info.nonfinite);
        clamp01(&got);
        if (update) {
            CHECK_MSG(nacre_image_write(golden, &got, &err) == NACRE_OK, "%s", err.message);
            printf("%s: wrote %s (covered %zu px)\n", names[i], golden, info.covered);
            nacre_image_free(&got);
            continue;
        }
        nacre_image want;
        if (nacre_image_read(golden, &want, &err) != NACRE_OK) {
            CHECK_MSG(0, "cannot read golden %s: %s (regenerate with --update)", golden, err.message);
            write_failure(names[i], &got, NULL);
            nacre_image_free(&got);
            continue;
        }
        nacre_image_diff d;
        nacre_result r = nacre_image_compare(&got, &want, &d, &err);
        CHECK_MSG(r == NACRE_OK, "%s", err.message);
        if (r == NACRE_OK) {
            printf("%s: vs %s: rmse %.5f (tol %g), max abs %.4f (tol %g), psnr %.1f dB, mean rgb (%.4f %.4f %.4f) vs"
                   " (%.4f %.4f %.4f)\n",
                   names[i], rel, d.rmse, RMSE_TOL, d.max_abs, MAX_TOL, d.psnr_db, d.mean_a[0], d.mean_a[1], d.mean_a[2],
                   d.mean_b[0], d.mean_b[1], d.mean_b[2]);
            bool pass = d.rmse < RMSE_TOL && d.max_abs < MAX_TOL;
            CHECK_MSG(pass, "%s differs from its golden: rmse %.4f, max %.4f", names[i], d.rmse, d.max_abs);
            if (!pass) write_failure(names[i], &got, &want);
            compared++;
        }
        kept[i] = got;
        goldens[i] = want;
    }
    /* The tolerance must tell the two materials apart: each render against the other's golden. */
    if (kept[0].rgba && kept[1].rgba && goldens[0].rgba && goldens[1].rgba) {
        for (int i = 0; i < 2; ++i) {
            nacre_image_diff d;
            CHECK(nacre_image_compare(&kept[i], &goldens[1 - i], &d, NULL) == NACRE_OK);
            printf("%s render vs %s golden: rmse %.4f, max %.4f (must fail the tolerance)\n", names[i], names[1 - i],
                   d.rmse, d.max_abs);
            CHECK(!(d.rmse < RMSE_TOL && d.max_abs < MAX_TOL));
        }
    }
    for (int i = 0; i < 2; ++i) {
        nacre_image_free(&kept[i]);
        nacre_image_free(&goldens[i]);
    }
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    if (!update) CHECK(compared == nt_cases_run());
    return nt_finish("test_render_golden");
}
