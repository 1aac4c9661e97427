/* Anti-aliasing by supersampling (nacre_renderer_desc.samples), on both shading paths: at 1
 * sample the targets are the image's size (nothing supersampled exists), at 4 and 9 they are 2x
 * and 3x on each axis; the image read back keeps its size, its silhouette gets pixels of
 * fractional coverage where one sample has none, and it stays the same picture (a box mean of
 * the same shading). Sample counts nacre does not take are refused. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "render_util.h"
#include "testlib.h"

static const nacre_target_stats *find_target(const nacre_stats *s, const char *name)
{
    for (uint32_t i = 0; i < s->target_count; ++i)
        if (!strcmp(s->targets[i].name, name)) return &s->targets[i];
    return NULL;
}

/* Pixels whose coverage is strictly between 0 and 1. */
static size_t partial(const nacre_image *img)
{
    size_t n = 0;
    for (size_t i = 0; i < (size_t)img->width * (size_t)img->height; ++i) {
        float a = img->rgba[i * 4 + 3];
        n += a > 0.02f && a < 0.98f;
    }
    return n;
}

static bool render(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, nacre_shading_path path,
                   int samples, nacre_image *out, nacre_stats *stats)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_renderer_desc d = {.material = m, .mesh = mesh, .width = 48, .height = 40, .samples = samples, .path = path};
    bool ok = nacre_renderer_create(ctx, &d, &r, &err) == NACRE_OK &&
              nacre_renderer_render(r, &(nacre_frame_desc){0}, &err) == NACRE_OK &&
              nacre_renderer_read_image(r, out, &err) == NACRE_OK;
    CHECK_MSG(ok, "samples %d: %s", samples, err.message);
    if (ok) *stats = *nacre_renderer_stats(r);
    nacre_renderer_destroy(r);
    return ok;
}

static void test_supersampling(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh,
                               nacre_shading_path path)
{
    const int counts[3] = {1, 4, 9};
    nacre_image img[3] = {{0}};
    size_t part[3] = {0};
    for (int k = 0; k < 3; ++k) {
        nacre_stats s;
        if (!render(ctx, m, mesh, path, counts[k], &img[k], &s)) continue;
        int f = k + 1; /* per axis */
        const nacre_target_stats *color = find_target(&s, "color"), *depth = find_target(&s, "depth");
        CHECK(color && depth);
        if (color && depth) {
            printf("%s, %d samples: color %ux%u, depth %ux%u, image %dx%d\n", s.path, counts[k], color->width,
                   color->height, depth->width, depth->height, img[k].width, img[k].height);
            CHECK(color->width == 48u * (uint32_t)f && color->height == 40u * (uint32_t)f);
            CHECK(depth->width == 48u * (uint32_t)f && depth->height == 40u * (uint32_t)f);
        }
        CHECK(s.samples == counts[k] && s.width == 48 && s.height == 40);
        CHECK(img[k].width == 48 && img[k].height == 40);
        CHECK(rt_count_nonfinite(&img[k]) == 0);
        part[k] = partial(&img[k]);
    }
    printf("%s: pixels of partial coverage at 1, 4, 9 samples: %zu, %zu, %zu\n",
           path == NACRE_PATH_COMPUTE ? "compute" : "fragment", part[0], part[1], part[2]);
    CHECK_MSG(part[0] == 0, "one sample per pixel has coverage 0 or 1 only, got %zu partial", part[0]);
    CHECK_MSG(part[1] > 20 && part[2] > 20, "the silhouette's edge pixels: %zu, %zu", part[1], part[2]);
    /* The same picture: the supersampled images differ from one sample only by a fraction of
     * the range (at edges and texture detail), not in what they show. */
    nacre_image_diff d;
    for (int k = 1; k < 3; ++k)
        if (img[0].rgba && img[k].rgba && nacre_image_compare(&img[0], &img[k], &d, NULL) == NACRE_OK) {
            printf("  1 vs %d samples: rmse %.4f, mean %.4f vs %.4f\n", counts[k], d.rmse, d.mean_a[0], d.mean_b[0]);
            CHECK_MSG(d.rmse < 0.06, "rmse %.4f", d.rmse);
            CHECK_NEAR(d.mean_a[0], d.mean_b[0], 0.01);
        }
    for (int k = 0; k < 3; ++k) nacre_image_free(&img[k]);
}

static void test_refused(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh)
{
    const int bad[4] = {2, 3, 25, -1};
    for (int k = 0; k < 4; ++k) {
        nacre_renderer *r = NULL;
        nacre_error err = {0};
        nacre_renderer_desc d = {.material = m, .mesh = mesh, .width = 16, .height = 16, .samples = bad[k]};
        CHECK(nacre_renderer_create(ctx, &d, &r, &err) == NACRE_ERROR_INVALID_ARGUMENT && !r);
        CHECK_STR_CONTAINS(err.message, "1, 4, 9 or 16");
    }
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_renderer_desc big = {.material = m, .mesh = mesh, .width = 8192, .height = 16, .samples = 9};
    CHECK(nacre_renderer_create(ctx, &big, &r, &err) == NACRE_ERROR_INVALID_ARGUMENT && !r);
    CHECK_STR_CONTAINS(err.message, "24576x48");
    nacre_renderer_desc app = {.material = m, .mesh = mesh, .samples = 4, .frames_in_flight = 2};
    CHECK(nacre_renderer_create(ctx, &app, &r, &err) == NACRE_ERROR_INVALID_ARGUMENT && !r);
    CHECK_STR_CONTAINS(err.message, "frames_in_flight");
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_aa");
    nacre_context *ctx = rt_context_create();
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    if (rt_load("materials/heart.json", "sphere", &m, &mesh)) {
        m->lightmap_size = 64; /* the light maps do not depend on the image's size */
        NT_CASE("fragment", test_supersampling(ctx, m, mesh, NACRE_PATH_FRAGMENT));
        NT_CASE("compute", test_supersampling(ctx, m, mesh, NACRE_PATH_COMPUTE));
        NT_RUN_WITH(test_refused, ctx, m, mesh);
    }
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    return nt_finish("test_render_aa");
}
