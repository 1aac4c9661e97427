/* The example application's headless frames (tests/test_embed.sh), checked against frames of
 * each side alone:
 *   test_embed_image [-l] [-t NAME] BOTH NACRE_ONLY APP_ONLY [SAME...]
 * BOTH: the application's cube and nacre's object; NACRE_ONLY, APP_ONLY: the same frame with
 * only one of them drawn (--only), which give each one's pixels; SAME: runs that must equal BOTH
 * (other frames-in-flight counts). The cube stands in front of part of the object, so where both
 * cover a pixel a depth-tested nacre leaves the cube: a nacre that drew nothing, drew over the
 * application's colour or ignored its depth fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/image.h"
#include "testlib.h"

#define MAX_SAME 4
/* Linear-light tolerance: the frames are the same computation, written as 8-bit sRGB. */
static const float TOL = 0.02f;

static const float *px(const nacre_image *im, size_t i) { return im->rgba + 4 * i; }

static bool near(const float *a, const float *b)
{
    for (int c = 0; c < 3; ++c)
        if (fabsf(a[c] - b[c]) > TOL) return false;
    return true;
}

typedef struct regions {
    size_t app_only, nacre_only, both; /* pixels covered by the cube alone, the object alone, both */
    size_t app_only_kept, nacre_only_kept, both_cube; /* of those, how many BOTH shows rightly */
    size_t both_nacre;                 /* overlap pixels showing nacre's object instead */
    double app_x, nacre_x;             /* mean column of each one's pixels */
} regions;

static regions measure(const nacre_image *both, const nacre_image *nacre, const nacre_image *app)
{
    regions g = {0};
    /* The background: the cleared corner, in both references. */
    const float *bg_n = px(nacre, 0), *bg_a = px(app, 0);
    size_t n_app = 0, n_nacre = 0;
    for (size_t i = 0; i < (size_t)both->width * (size_t)both->height; ++i) {
        bool in_app = !near(px(app, i), bg_a), in_nacre = !near(px(nacre, i), bg_n);
        double x = (double)(i % (size_t)both->width);
        if (in_app) g.app_x += x, n_app++;
        if (in_nacre) g.nacre_x += x, n_nacre++;
        const float *p = px(both, i);
        if (in_app && in_nacre) {
            g.both++;
            g.both_cube += near(p, px(app, i));
            g.both_nacre += near(p, px(nacre, i));
        } else if (in_app) {
            g.app_only++;
            g.app_only_kept += near(p, px(app, i));
        } else if (in_nacre) {
            g.nacre_only++;
            g.nacre_only_kept += near(p, px(nacre, i));
        }
    }
    g.app_x = n_app ? g.app_x / (double)n_app : -1;
    g.nacre_x = n_nacre ? g.nacre_x / (double)n_nacre : -1;
    return g;
}

static void test_nacre_drawn(const regions *g, size_t pixels)
{
    CHECK_MSG(g->nacre_only + g->both > pixels / 20, "nacre's object covers %zu of %zu pixels", g->nacre_only + g->both,
              pixels);
    CHECK_MSG(g->nacre_only_kept >= g->nacre_only * 98 / 100, "%zu of %zu pixels of the object alone show it",
              g->nacre_only_kept, g->nacre_only);
}

static void test_app_kept(const regions *g, size_t pixels)
{
    CHECK_MSG(g->app_only > pixels / 50, "the cube alone covers %zu of %zu pixels", g->app_only, pixels);
    CHECK_MSG(g->app_only_kept >= g->app_only * 98 / 100, "%zu of %zu pixels of the cube alone still show it",
              g->app_only_kept, g->app_only);
}

static void test_depth_tested(const regions *g, size_t pixels)
{
    CHECK_MSG(g->both > pixels / 200, "the cube hides %zu pixels of the object", g->both);
    CHECK_MSG(g->both_cube >= g->both * 95 / 100 && g->both_nacre <= g->both / 20,
              "of %zu pixels where the cube is in front, %zu show the cube and %zu nacre's object", g->both,
              g->both_cube, g->both_nacre);
}

static void test_side_by_side(const regions *g, int width)
{
    CHECK_MSG(g->app_x >= 0 && g->app_x < 0.5 * width && g->nacre_x > 0.5 * width,
              "mean column of the cube %.1f, of the object %.1f (width %d)", g->app_x, g->nacre_x, width);
}

static void test_same_frames(const nacre_image *both, const nacre_image *same, int n)
{
    for (int k = 0; k < n; ++k) {
        nacre_image_diff d;
        CHECK(nacre_image_compare(both, &same[k], &d, NULL) == NACRE_OK);
        CHECK_MSG(d.max_abs <= TOL, "run %d: max |d| %.3g against the first", k + 1, d.max_abs);
    }
}

/* img: BOTH, NACRE_ONLY, APP_ONLY, then `same` more; NULL under -l. */
static void run_cases(const regions *g, const nacre_image *img, int same)
{
    size_t pixels = img ? (size_t)img[0].width * (size_t)img[0].height : 0;
    NT_RUN_WITH(test_nacre_drawn, g, pixels);
    NT_RUN_WITH(test_app_kept, g, pixels);
    NT_RUN_WITH(test_depth_tested, g, pixels);
    NT_RUN_WITH(test_side_by_side, g, img ? img[0].width : 0);
    NT_RUN_WITH(test_same_frames, img, img ? img + 3 : NULL, same);
}

int main(int argc, char **argv)
{
    bool listing = false;
    for (int i = 1; i < argc; ++i) listing |= strcmp(argv[i], "-l") == 0;
    argc = nt_init(argc, argv, "test_embed_image");
    if (listing && argc == 1) { /* -l alone: the names, no images needed */
        regions none = {0};
        run_cases(&none, NULL, 0);
        return nt_finish("test_embed_image");
    }
    if (argc < 4 || argc > 4 + MAX_SAME) {
        fprintf(stderr, "usage: test_embed_image BOTH NACRE_ONLY APP_ONLY [SAME...]\n");
        return 2;
    }
    nacre_image img[3 + MAX_SAME] = {{0}};
    for (int i = 0; i < argc - 1; ++i) {
        nacre_error err = {0};
        if (nacre_image_read(argv[i + 1], &img[i], &err) != NACRE_OK) {
            fprintf(stderr, "%s\n", err.message);
            return 2;
        }
        if (img[i].width != img[0].width || img[i].height != img[0].height) {
            fprintf(stderr, "%s: %dx%d, not the size of %s\n", argv[i + 1], img[i].width, img[i].height, argv[1]);
            return 2;
        }
    }
    regions g = measure(&img[0], &img[1], &img[2]);
    printf("cube alone %zu px (%zu kept), object alone %zu px (%zu kept), both %zu px (%zu cube, %zu object)\n",
           g.app_only, g.app_only_kept, g.nacre_only, g.nacre_only_kept, g.both, g.both_cube, g.both_nacre);
    run_cases(&g, img, argc - 4);
    for (int i = 0; i < argc - 1; ++i) nacre_image_free(&img[i]);
    return nt_finish("test_embed_image");
}
