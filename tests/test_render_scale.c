/* A frame's pixel_scale (nacre_frame_desc): at scale s a W x H renderer draws its top-left
 * ceil(sW) x ceil(sH) pixels as a renderer of that size draws the whole picture, on both
 * shading paths; 0 and 1 draw every pixel; a scale outside 0..1 is refused. */
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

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

static void test_scale(nacre_context *ctx)
{
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    if (rt_load("materials/heart.json", "heart", &m, &mesh)) {
        check_path(ctx, m, mesh, NACRE_PATH_FRAGMENT, "fragment");
        check_path(ctx, m, mesh, NACRE_PATH_COMPUTE, "compute");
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
