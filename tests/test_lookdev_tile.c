/* The look-dev pictures' montage (tools/lookdev/tile.c): the grid's size, each image centred in
 * its cell, the gap colour between cells, an image's alpha over the cell, and the refusals; the
 * environment behind an image: empty pixels get pi x intensity x the sky, covered ones keep
 * their colour, half-covered ones blend by their coverage. */
#include <math.h>
#include <stdlib.h>

#include "testlib.h"
#include "tile.h"

static nacre_image filled(int w, int h, float r, float a)
{
    nacre_image im = {w, h, malloc((size_t)(w * h * 4) * sizeof(float))};
    for (int i = 0; i < w * h; ++i) im.rgba[4 * i] = r * a, im.rgba[4 * i + 1] = 0, im.rgba[4 * i + 2] = 0, im.rgba[4 * i + 3] = a;
    return im;
}

static const float *px(const nacre_image *im, int x, int y) { return im->rgba + 4 * (y * im->width + x); }

static void test_grid(void)
{
    /* Three images in rows of two, gap 1: cells of the largest size (3 x 2). */
    nacre_image in[3] = {filled(3, 2, 1, 1), filled(1, 2, 0.5f, 1), filled(3, 1, 0.25f, 0.5f)};
    const float grey[3] = {0.1f, 0.2f, 0.3f};
    nacre_image out = {0};
    CHECK(lookdev_tile(in, 3, 2, 1, grey, &out, NULL) == NACRE_OK);
    CHECK(out.width == 2 * (3 + 1) + 1 && out.height == 2 * (2 + 1) + 1);
    CHECK_NEAR(px(&out, 0, 0)[1], 0.2, 1e-6); /* the border */
    CHECK_NEAR(px(&out, 4, 1)[2], 0.3, 1e-6); /* between the first two cells */
    CHECK_NEAR(px(&out, 1, 1)[0], 1, 1e-6);   /* the first image fills its cell from (1, 1) */
    CHECK_NEAR(px(&out, 3, 2)[0], 1, 1e-6);
    /* The second, 1 wide, centred in its 3-wide cell at x 5..7: only x 6. */
    CHECK_NEAR(px(&out, 6, 1)[0], 0.5, 1e-6);
    CHECK_NEAR(px(&out, 5, 1)[0], 0.1, 1e-6);
    CHECK_NEAR(px(&out, 7, 2)[0], 0.1, 1e-6);
    /* The third, half covering, 1 high in a 2-high cell at y 4..5: row 4, over the gap colour. */
    CHECK_NEAR(px(&out, 2, 4)[0], 0.125 + 0.5 * 0.1, 1e-6);
    CHECK_NEAR(px(&out, 2, 4)[1], 0.5 * 0.2, 1e-6);
    CHECK_NEAR(px(&out, 2, 4)[3], 1, 1e-6);
    CHECK_NEAR(px(&out, 2, 5)[0], 0.1, 1e-6);
    /* The fourth cell is empty: the gap colour. */
    CHECK_NEAR(px(&out, 6, 5)[2], 0.3, 1e-6);
    nacre_image_free(&out);
    for (int i = 0; i < 3; ++i) nacre_image_free(&in[i]);
}

static void test_refusals(void)
{
    nacre_image one = filled(2, 2, 1, 1), big = {9000, 1, NULL}, out = {0};
    const float grey[3] = {0, 0, 0};
    nacre_error err = {0};
    CHECK(lookdev_tile(&one, 0, 1, 0, grey, &out, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(lookdev_tile(&one, 1, 0, 0, grey, &out, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(lookdev_tile(&one, 1, 1, -1, grey, &out, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_image two[2] = {big, big};
    CHECK(lookdev_tile(two, 2, 2, 0, grey, &out, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "16384");
    CHECK(out.rgba == NULL);
    nacre_image_free(&one);
}

static void test_env_behind(void)
{
    nacre_image sky = filled(16, 8, 0.5f, 1), img = filled(6, 4, 0, 0);
    for (int i = 0; i < 16 * 8; ++i) sky.rgba[4 * i + 1] = 0.25f;
    img.rgba[0] = 0.8f, img.rgba[3] = 1;                       /* (0, 0) covered */
    img.rgba[4] = 0.1f, img.rgba[5] = 0.1f, img.rgba[7] = 0.5f; /* (1, 0) half */
    nacre_mesh *mesh = NULL;
    CHECK(nacre_mesh_create_builtin("sphere", &mesh, NULL) == NACRE_OK);
    const float view[3] = {0, 15, 0};
    if (mesh) CHECK(lookdev_env_behind(&img, &sky, 2, 30, mesh, view, NULL) == NACRE_OK);
    const double pi = 3.14159265358979;
    CHECK_NEAR(px(&img, 0, 0)[0], 0.8, 1e-6);
    CHECK_NEAR(px(&img, 0, 0)[1], 0, 1e-6);
    CHECK_NEAR(px(&img, 1, 0)[0], 0.1 + 0.5 * 2 * pi * 0.5, 1e-3);
    CHECK_NEAR(px(&img, 1, 0)[1], 0.1 + 0.5 * 2 * pi * 0.25, 1e-3);
    CHECK_NEAR(px(&img, 5, 3)[0], 2 * pi * 0.5, 1e-3);
    CHECK_NEAR(px(&img, 5, 3)[1], 2 * pi * 0.25, 1e-3);
    CHECK_NEAR(px(&img, 5, 3)[3], 1, 1e-6);
    nacre_mesh_destroy(mesh);
    nacre_image_free(&img);
    nacre_image_free(&sky);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_lookdev_tile");
    NT_RUN(test_grid);
    NT_RUN(test_refusals);
    NT_RUN(test_env_behind);
    return nt_finish("test_lookdev_tile");
}
