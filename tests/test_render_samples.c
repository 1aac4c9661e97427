/* Every sample material (materials/<name>.json) in every lighting mode on the sphere, the cube and
 * the glTF fixture: the image is finite, covers part of the frame, is not flat, and validation
 * stays clean.
 *
 * Usage: test_render_samples [material.json ...]   (default: every .json in materials/) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"

#define MAX_MATERIALS 64

/* Largest difference between any two covered pixels in any channel. */
static double spread(const nacre_image *img)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, s = 0;
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f)) continue;
        for (int c = 0; c < 3; ++c)
            if (isfinite(p[c])) lo[c] = fmin(lo[c], p[c]), hi[c] = fmax(hi[c], p[c]);
    }
    for (int c = 0; c < 3; ++c)
        if (hi[c] >= lo[c]) s = fmax(s, hi[c] - lo[c]);
    return s;
}

/* Mean of the covered pixels' RGB. */
static double mean_rgb(const nacre_image *img)
{
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < (size_t)img->width * img->height; ++i) {
        const float *p = img->rgba + 4 * i;
        if (!(p[3] > 0.5f) || !isfinite(p[0] + p[1] + p[2])) continue;
        sum += (p[0] + p[1] + p[2]) / 3.0;
        n++;
    }
    return n ? sum / (double)n : 0;
}

/* The three modes approximate the same light: the outer layer is lit identically (the light map
 * holds exactly the outer N.L) and only the inner layers' diffusion differs, so the frames' mean
 * brightness must agree within this factor. A light map that holds the wrong texels (an
 * overlapping UV unwrap, a stale or mis-addressed map) breaks it. */
#define MODE_MEAN_RATIO 2.0

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_render_samples");
    char *files[MAX_MATERIALS];
    int nfiles = 0;
    if (argc > 1) {
        for (int i = 1; i < argc && nfiles < MAX_MATERIALS; ++i) files[nfiles++] = rt_strdup(argv[i]);
    } else {
        nfiles = rt_list_materials(files, MAX_MATERIALS);
    }
    if (nfiles == 0) {
        printf("SKIP: no materials/*.json\n");
        return 77;
    }

    nacre_context *ctx = rt_context_create();
    const char *mesh_names[3] = {"sphere", "cube", "tests/data/fixture.gltf"};
    nacre_mesh *meshes[3] = {0};
    for (int i = 0; i < 3; ++i) {
        nacre_error err = {0};
        if (nacre_mesh_is_builtin(mesh_names[i])) {
            CHECK(nacre_mesh_create_builtin(mesh_names[i], &meshes[i], &err) == NACRE_OK);
            continue;
        }
        const char *path = nt_src(mesh_names[i]);
        FILE *f = fopen(path, "rb");
        if (!f) {
            printf("note: %s is absent; that mesh is skipped\n", mesh_names[i]);
            continue;
        }
        fclose(f);
        CHECK_MSG(nacre_mesh_load(path, &meshes[i], &err) == NACRE_OK, "%s: %s", path, err.message);
    }

    for (int fi = 0; fi < nfiles; ++fi) {
        char stem[256];
        if (!nt_case(rt_stem(stem, sizeof stem, files[fi]))) continue; /* a case per material */
        nacre_material *m = NULL;
        nacre_error err = {0};
        nacre_result res = nacre_material_load(files[fi], &m, &err);
        CHECK_MSG(res == NACRE_OK, "%s", err.message);
        if (res != NACRE_OK) continue;
        /* Deep stacks cost the most per pixel (and to compile): a smaller frame keeps them quick. */
        int size = m->layer_count > 16 ? 64 : 96;
        const nacre_lighting own = m->lighting;
        double means[NACRE_LIGHTING_COUNT][3] = {{0}};
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT; ++mode) {
            m->lighting = (nacre_lighting)mode;
            for (int mi = 0; mi < 3; ++mi) {
                if (!meshes[mi]) continue;
                double t0 = nt_now_s();
                nacre_image img;
                nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 15}};
                bool ok = rt_render(ctx, m, meshes[mi], size, size, NACRE_PATH_AUTO, &f, &img, NULL);
                CHECK_MSG(ok, "%s %s on %s", m->name, nacre_lighting_name(m->lighting), meshes[mi]->name);
                if (!ok) continue;
                rt_image_info info = rt_inspect(&img);
                double sp = spread(&img);
                uint32_t verr = nacre_context_validation_errors(ctx);
                printf("%-8s %-14s%s %-12s %dx%d: covered %5zu, non-finite %zu, rgb %.4f..%.4f, spread %.4f, "
                       "validation errors %u (%.1f s)\n",
                       m->name, nacre_lighting_name(m->lighting), m->lighting == own ? "*" : " ", meshes[mi]->name, size,
                       size, info.covered, info.nonfinite, info.min_rgb, info.max_rgb, sp, verr, nt_now_s() - t0);
                CHECK_MSG(info.nonfinite == 0, "%s %s on %s: %zu non-finite channels", m->name,
                          nacre_lighting_name(m->lighting), meshes[mi]->name, info.nonfinite);
                CHECK_MSG(info.covered > (size_t)(size * size) / 20, "%s on %s covers only %zu px", m->name,
                          meshes[mi]->name, info.covered);
                CHECK_MSG(sp > 0.01, "%s %s on %s is flat (spread %.4f)", m->name, nacre_lighting_name(m->lighting),
                          meshes[mi]->name, sp);
                CHECK_MSG(verr == 0, "validation errors after %s on %s", m->name, meshes[mi]->name);
                means[mode][mi] = mean_rgb(&img);
                nacre_image_free(&img);
            }
        }
        for (int mi = 0; mi < 3; ++mi) {
            if (!meshes[mi]) continue;
            double lm = means[NACRE_LIGHTING_LIGHTMAP][mi];
            printf("%-8s %-12s mean rgb: lightmap %.4f, normal-taps %.4f, blurred-normal %.4f\n", m->name,
                   meshes[mi]->name, lm, means[NACRE_LIGHTING_NORMAL_TAPS][mi], means[NACRE_LIGHTING_BLURRED_NORMAL][mi]);
            for (int mode = 1; mode < NACRE_LIGHTING_COUNT; ++mode) {
                double o = means[mode][mi], ratio = lm > 0 && o > 0 ? fmax(lm / o, o / lm) : INFINITY;
                CHECK_MSG(ratio <= MODE_MEAN_RATIO,
                          "%s on %s: mean brightness %.4f in lightmap mode vs %.4f in %s (x%.1f, limit x%.1f)", m->name,
                          meshes[mi]->name, lm, o, nacre_lighting_name((nacre_lighting)mode), ratio, MODE_MEAN_RATIO);
            }
        }
        nacre_material_destroy(m);
    }
    printf("(* = the material's own lighting mode)\n");
    for (int i = 0; i < 3; ++i) nacre_mesh_destroy(meshes[i]);
    for (int i = 0; i < nfiles; ++i) free(files[i]);
    rt_context_finish(ctx);
    return nt_finish("test_render_samples");
}
