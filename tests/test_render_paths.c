/* The fragment path (composite in the mesh pass) and the compute path (G-buffer + compute
 * composite) run the same shade() and must agree: textured sample materials in every lighting
 * mode, on the sphere and the heart. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"

#define SIZE 128
/* The G-buffer stores uv, density, position, footprint in rgba32f and the frame as octahedral
 * rgba32f, so the two paths differ only by float rounding (measured on lavapipe: rmse <= 4e-6,
 * max <= 5e-4, the half-float output step); coverage must be identical. */
#define RMSE_TOL 5e-4
#define MAX_TOL 1e-2

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_paths");
    static const char *materials[] = {"materials/heart.json", "materials/alien.json", "materials/skin.json"};
    static const char *mesh_names[] = {"sphere", "heart"};
    nacre_context *ctx = rt_context_create();
    nacre_mesh *meshes[2] = {0};
    for (int i = 0; i < 2; ++i) CHECK(nacre_mesh_create_builtin(mesh_names[i], &meshes[i], NULL) == NACRE_OK);
    int tested = 0;
    for (size_t fi = 0; fi < sizeof materials / sizeof *materials; ++fi) {
        char stem[256];
        if (!nt_case(rt_stem(stem, sizeof stem, materials[fi]))) continue; /* a case per material */
        nacre_material *m = NULL;
        nacre_error err = {0};
        const char *path = nt_src(materials[fi]);
        FILE *f = fopen(path, "rb");
        if (!f) {
            printf("note: %s is absent, skipped\n", materials[fi]);
            continue;
        }
        fclose(f);
        CHECK_MSG(nacre_material_load(path, &m, &err) == NACRE_OK, "%s", err.message);
        if (!m) continue;
        m->lightmap_size = m->lightmap_size > 256 ? 256 : m->lightmap_size;
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            m->lighting = (nacre_lighting)mode;
            for (int mi = 0; mi < 2; ++mi) {
                if (!meshes[mi]) continue;
                nacre_frame_desc fr = {.camera = {.yaw_deg = -30, .pitch_deg = 20}};
                nacre_image img[2];
                nacre_renderer *r[2];
                bool ok = rt_render(ctx, m, meshes[mi], SIZE, SIZE, NACRE_PATH_FRAGMENT, &fr, &img[0], &r[0]);
                ok = rt_render(ctx, m, meshes[mi], SIZE, SIZE, NACRE_PATH_COMPUTE, &fr, &img[1], &r[1]) && ok;
                CHECK(ok);
                if (!ok) continue;
                CHECK_STR_CONTAINS(nacre_renderer_stats(r[0])->path, "fragment");
                CHECK_STR_CONTAINS(nacre_renderer_stats(r[1])->path, "compute");
                nacre_renderer_destroy(r[0]);
                nacre_renderer_destroy(r[1]);
                nacre_image_diff d;
                CHECK(nacre_image_compare(&img[0], &img[1], &d, NULL) == NACRE_OK);
                size_t cov_diff = 0, covered = 0;
                for (size_t i = 0; i < (size_t)SIZE * SIZE; ++i) {
                    bool a = img[0].rgba[4 * i + 3] > 0.5f, b = img[1].rgba[4 * i + 3] > 0.5f;
                    cov_diff += a != b;
                    covered += a;
                }
                printf("%-6s %-14s %-6s fragment vs compute: rmse %.2e, max %.2e, psnr %.1f dB, coverage %zu px,"
                       " %zu differ\n",
                       m->name, nacre_lighting_name(m->lighting), meshes[mi]->name, d.rmse, d.max_abs, d.psnr_db,
                       covered, cov_diff);
                CHECK_MSG(d.rmse < RMSE_TOL && d.max_abs < MAX_TOL, "%s %s on %s: rmse %.3g (tol %g), max %.3g (tol %g)",
                          m->name, nacre_lighting_name(m->lighting), meshes[mi]->name, d.rmse, RMSE_TOL, d.max_abs,
                          MAX_TOL);
                CHECK_MSG(cov_diff == 0, "coverage differs at %zu px", cov_diff);
                CHECK(covered > 1000);
                if (!(d.rmse < RMSE_TOL)) {
                    char out[2048], name[256];
                    for (int p = 0; p < 2; ++p) {
                        snprintf(name, sizeof name, "paths_%s_%s_%s_%s.exr", m->name, nacre_lighting_name(m->lighting),
                                 meshes[mi]->name, p ? "compute" : "fragment");
                        nacre_image_write(rt_scratch(out, sizeof out, name), &img[p], NULL);
                    }
                    fprintf(stderr, "  images written to %s\n", rt_scratch(out, sizeof out, ""));
                }
                nacre_image_free(&img[0]);
                nacre_image_free(&img[1]);
                tested++;
            }
        }
        nacre_material_destroy(m);
    }
    for (int i = 0; i < 2; ++i) nacre_mesh_destroy(meshes[i]);
    rt_context_finish(ctx);
    if (tested == 0 && nt_cases_run() > 0) {
        printf("SKIP: no sample materials\n");
        return 77;
    }
    return nt_finish("test_render_paths");
}
