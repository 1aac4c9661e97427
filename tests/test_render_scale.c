/* A frame's pixel_scale (nacre_frame_desc): at scale s a W x H renderer draws its top-left
 * ceil(sW) x ceil(sH) pixels as a renderer of that size draws the whole picture, on both
 * shading paths; 0 and 1 draw every pixel; a scale outside 0..1 is refused. And its band of
 * rows (check_rows). */
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "nacre/scene.h"
#include "render_util.h"
#include "testlib.h"

/* The top-left w x h of img. */
static nacre_image crop(const nacre_image *img, int w, int h)
{
    nacre_image c = {.width = w, .height = h, .rgba = calloc((size_t)w * h * 4, sizeof(float))};
    for (int y = 0; y < h && c.rgba; ++y)
        memcpy(c.rgba + (size_t)y * w * 4, img->rgba + (size_t)y * img->width * 4, (size_t)w * 4 * sizeof(float));
    return c;
}

static void check_path(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, nacre_shading_path path,
                       const char *label)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 30, .pitch_deg = 10}};
    nacre_image full = {0}, small = {0}, part = {0}, again = {0};
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    /* 80 x 48 at 0.5: 40 x 24; the small renderer's aspect is the same. */
    if (!rt_render(ctx, m, mesh, 40, 24, path, &f, &small, NULL) || !rt_render(ctx, m, mesh, 80, 48, path, &f, &full, &r))
        goto done;
    nacre_frame_desc half = f;
    half.pixel_scale = 0.5f;
    CHECK(nacre_renderer_render(r, &half, &err) == NACRE_OK && nacre_renderer_read_image(r, &part, &err) == NACRE_OK);
    nacre_image c = crop(&part, 40, 24);
    double d = rt_max_diff(&c, &small);
    CHECK_MSG(d == 0, "%s: the scaled frame's 40x24 differ from a 40x24 renderer's by %g", label, d);
    nacre_image_free(&c);
    rt_image_info info = rt_inspect(&small);
    CHECK_MSG(info.covered > 100, "%s: the mesh covers the picture (%zu pixels)", label, info.covered);
    /* Back to every pixel: the full picture again. */
    f.pixel_scale = 1;
    CHECK(nacre_renderer_render(r, &f, &err) == NACRE_OK && nacre_renderer_read_image(r, &again, &err) == NACRE_OK);
    CHECK_MSG(rt_max_diff(&again, &full) == 0, "%s: scale 1 is the full picture", label);
    printf("%s: 0.5 of 80x48 equals a 40x24 renderer's picture (diff %g)\n", label, d);
    /* Refused: outside 0..1, and NaN. */
    const float bad[] = {-0.5f, 1.5f, NAN};
    for (int i = 0; i < 3; ++i) {
        half.pixel_scale = bad[i];
        nacre_result res = nacre_renderer_render(r, &half, &err);
        CHECK_MSG(res == NACRE_ERROR_INVALID_ARGUMENT && strstr(err.message, "pixel_scale"), "%s: scale %g refused",
                  label, (double)bad[i]);
    }
done:
    nacre_renderer_destroy(r);
    nacre_image_free(&full), nacre_image_free(&small), nacre_image_free(&part), nacre_image_free(&again);
}

/* A frame's band of rows (row_first, row_count): the bands of one view, drawn in any order over
 * a renderer showing another view, make its one-frame picture bit for bit, also at a
 * pixel_scale; a band leaves the rows outside it as they were; bands off the workgroup rows or
 * outside the drawn rows are refused. */
enum { W = 80, H = 52 }; /* 52: the last band is 4 rows */

/* Largest difference of rows y0 .. y0 + n - 1 of a and b. */
static double rows_diff(const nacre_image *a, const nacre_image *b, int y0, int n)
{
    double d = 0;
    for (size_t i = (size_t)y0 * W * 4; i < (size_t)(y0 + n) * W * 4; ++i) {
        double e = a->rgba[i] > b->rgba[i] ? a->rgba[i] - b->rgba[i] : b->rgba[i] - a->rgba[i];
        if (e > d) d = e;
    }
    return d;
}

static bool draw(nacre_renderer *r, const nacre_frame_desc *f, nacre_image *out)
{
    nacre_error err = {0};
    nacre_image_free(out);
    bool ok = nacre_renderer_render(r, f, &err) == NACRE_OK && nacre_renderer_read_image(r, out, &err) == NACRE_OK;
    CHECK_MSG(ok, "band %u+%u: %s", f->row_first, f->row_count, err.message);
    return ok;
}

/* With `second`, a scene of two objects (the heart and that mesh through it: depth between
 * objects, and on the compute path a G-buffer pass and a composite each). */
static void check_rows(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, const nacre_mesh *second,
                       nacre_shading_path path, const char *label)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 30, .pitch_deg = 10}}, other = {.camera = {.yaw_deg = 200, .pitch_deg = -20}};
    nacre_image full = {0}, before = {0}, img = {0}, half = {0};
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_scene_object obj[2] = {{.name = "heart", .mesh = (nacre_mesh *)mesh, .material = (nacre_material *)m},
                                 {.name = "second", .mesh = (nacre_mesh *)second, .material = (nacre_material *)m}};
    nacre_scene scene = {.objects = obj, .object_count = 2};
    nacre_renderer_desc rd = {.scene = &scene, .width = W, .height = H, .path = path};
    bool made = second ? nacre_renderer_create(ctx, &rd, &r, &err) == NACRE_OK && draw(r, &f, &full)
                       : rt_render(ctx, m, mesh, W, H, path, &f, &full, &r);
    CHECK_MSG(made, "%s: %s", label, err.message);
    if (!made || !draw(r, &other, &before)) goto done;
    CHECK_MSG(rows_diff(&full, &before, 0, H) > 0.01, "%s: the two views differ", label);
    /* Out of order; after the first band, the rows outside it are still the other view's. */
    const uint32_t bands[][2] = {{32, 16}, {0, 16}, {48, 4}, {16, 16}};
    for (int i = 0; i < 4; ++i) {
        nacre_frame_desc b = f;
        b.row_first = bands[i][0], b.row_count = bands[i][1];
        if (!draw(r, &b, &img)) goto done;
        if (i == 0) {
            double in = rows_diff(&img, &full, 32, 16), out = rows_diff(&img, &before, 0, 32) + rows_diff(&img, &before, 48, 4);
            CHECK_MSG(in == 0 && out == 0, "%s: band 32+16 drawn (diff %g), the others kept (diff %g)", label, in, out);
        }
    }
    double d = rows_diff(&img, &full, 0, H);
    CHECK_MSG(d == 0, "%s: the four bands differ from the one-frame picture by %g", label, d);
    /* At pixel_scale 0.5 (40 x 26 drawn): two bands make the scaled frame. */
    nacre_frame_desc s = f;
    s.pixel_scale = 0.5f;
    if (!draw(r, &s, &half)) goto done;
    nacre_frame_desc s0 = s, s1 = s;
    s0.row_count = 16, s1.row_first = 16, s1.row_count = 10;
    if (!draw(r, &other, &img) || !draw(r, &s1, &img) || !draw(r, &s0, &img)) goto done;
    double dh = 0;
    for (int y = 0; y < 26; ++y)
        for (int x = 0; x < 40 * 4; ++x) {
            size_t k = (size_t)y * W * 4 + (size_t)x;
            double e = img.rgba[k] > half.rgba[k] ? img.rgba[k] - half.rgba[k] : half.rgba[k] - img.rgba[k];
            if (e > dh) dh = e;
        }
    CHECK_MSG(dh == 0, "%s: two bands at scale 0.5 differ from its frame by %g", label, dh);
    printf("%s: 4 bands of %dx%d equal the one-frame picture (diff %g); at 0.5, 2 bands (diff %g)\n", label, W, H, d, dh);
    /* Refused: off the workgroup rows, a short band not at the end, outside the rows drawn. */
    const uint32_t bad[][2] = {{4, 8}, {0, 12}, {48, 8}, {56, 0}, {8, 0}, {60, 1}};
    for (int i = 0; i < 6; ++i) {
        nacre_frame_desc b = f;
        b.row_first = bad[i][0], b.row_count = bad[i][1];
        nacre_result res = nacre_renderer_render(r, &b, &err);
        CHECK_MSG(res == NACRE_ERROR_INVALID_ARGUMENT && strstr(err.message, "row"), "%s: band %u+%u refused (%s)",
                  label, bad[i][0], bad[i][1], err.message);
    }
done:
    nacre_renderer_destroy(r);
    nacre_image_free(&full), nacre_image_free(&before), nacre_image_free(&img), nacre_image_free(&half);
}

static void test_scale(nacre_context *ctx)
{
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    if (rt_load("materials/heart.json", "heart", &m, &mesh)) {
        check_path(ctx, m, mesh, NACRE_PATH_FRAGMENT, "fragment");
        check_path(ctx, m, mesh, NACRE_PATH_COMPUTE, "compute");
        check_rows(ctx, m, mesh, NULL, NACRE_PATH_FRAGMENT, "fragment");
        check_rows(ctx, m, mesh, NULL, NACRE_PATH_COMPUTE, "compute");
        nacre_material *m2 = NULL;
        nacre_mesh *sphere = NULL;
        if (rt_load("materials/heart.json", "sphere", &m2, &sphere)) {
            check_rows(ctx, m, mesh, sphere, NACRE_PATH_FRAGMENT, "two objects, fragment");
            check_rows(ctx, m, mesh, sphere, NACRE_PATH_COMPUTE, "two objects, compute");
        }
        nacre_material_destroy(m2);
        nacre_mesh_destroy(sphere);
    }
    nacre_material_destroy(m);
    nacre_mesh_destroy(mesh);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_scale");
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_scale, ctx);
    rt_context_finish(ctx);
    return nt_finish("test_render_scale");
}
