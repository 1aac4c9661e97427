/* Tone mapping, exposure and the supersampled box resolve (engine/image/image_display.c): known
 * values of each curve, the properties docs/lookdev.md promises, names, and the resolve's means. */
#include <math.h>
#include <stdlib.h>

#include "nacre/image.h"
#include "testlib.h"

static float grey(nacre_tonemap op, float v)
{
    float c[3] = {v, v, v};
    nacre_tonemap_rgb(op, c);
    return c[0];
}

/* Known answers: neutral's by hand, ACES's and AgX's from the published formulas evaluated apart
 * (a few lines of Python over the same constants). */
static void test_known_values(void)
{
    /* Neutral: below the compression start, the input less the 4% offset (the toe below 0.08). */
    CHECK_NEAR(grey(NACRE_TONEMAP_NEUTRAL, 0.5f), 0.46, 1e-6);
    float c[3] = {0.6f, 0.3f, 0.1f};
    nacre_tonemap_rgb(NACRE_TONEMAP_NEUTRAL, c);
    CHECK_NEAR(c[0], 0.56, 1e-6);
    CHECK_NEAR(c[1], 0.26, 1e-6);
    CHECK_NEAR(c[2], 0.06, 1e-6);
    CHECK_NEAR(grey(NACRE_TONEMAP_NEUTRAL, 0.04f), 0.04 * 0.04 * 6.25, 1e-7);
    /* Above it: new peak 1 - 0.24^2 / (peak + 0.24 - 0.76); grey stays grey, so g leaves it. */
    CHECK_NEAR(grey(NACRE_TONEMAP_NEUTRAL, 2.04f), 1.0 - 0.0576 / 1.48, 1e-6); /* peak 2 after the offset */
    /* None clips; mid grey through ACES (Hill's fit darkens it) and AgX. */
    CHECK_NEAR(grey(NACRE_TONEMAP_NONE, 0.25f), 0.25, 0);
    CHECK_NEAR(grey(NACRE_TONEMAP_NONE, 3.0f), 1.0, 0);
    CHECK_NEAR(grey(NACRE_TONEMAP_ACES, 0.18f), 0.105591, 1e-5);
    CHECK_NEAR(grey(NACRE_TONEMAP_AGX, 0.18f), 0.214467, 1e-5);
}

/* Every curve: black to black, monotone in grey, into [0, 1], white-ish at huge inputs,
 * NaN and negatives to 0; and they differ from each other. */
static void test_curve_properties(void)
{
    for (int op = 0; op < 4; ++op) {
        float prev = -1;
        bool monotone = true, bounded = true;
        for (int i = 0; i <= 400; ++i) {
            float v = grey((nacre_tonemap)op, powf(2.0f, -12.0f + (float)i * 0.05f));
            monotone &= v >= prev - 1e-6f;
            bounded &= v >= 0 && v <= 1;
            prev = v;
        }
        CHECK_MSG(monotone && bounded, "%s: monotone %d, bounded %d", nacre_tonemap_name((nacre_tonemap)op), monotone,
                  bounded);
        CHECK_MSG(grey((nacre_tonemap)op, 0) < 1e-3f, "%s(0) = %g", nacre_tonemap_name((nacre_tonemap)op),
                  grey((nacre_tonemap)op, 0));
        CHECK_MSG(grey((nacre_tonemap)op, 1e4f) > 0.95f, "%s(1e4) = %g", nacre_tonemap_name((nacre_tonemap)op),
                  grey((nacre_tonemap)op, 1e4f));
        float bad[3] = {NAN, -1.0f, INFINITY};
        nacre_tonemap_rgb((nacre_tonemap)op, bad);
        CHECK(bad[0] >= 0 && bad[0] <= 1 && bad[1] >= 0 && bad[1] <= 1 && bad[2] >= 0 && bad[2] <= 1);
    }
    /* The highlight rolls off instead of clipping: 1.5 and 3 stay apart (none: both 1). */
    for (int op = 0; op < 4; ++op) {
        float a = grey((nacre_tonemap)op, 1.5f), b = grey((nacre_tonemap)op, 3.0f);
        if (op == NACRE_TONEMAP_NONE) CHECK(a == 1 && b == 1);
        else CHECK_MSG(b - a > 0.01f, "%s: %g vs %g", nacre_tonemap_name((nacre_tonemap)op), a, b);
    }
    CHECK(fabsf(grey(NACRE_TONEMAP_ACES, 0.5f) - grey(NACRE_TONEMAP_AGX, 0.5f)) > 0.01f);
    CHECK(fabsf(grey(NACRE_TONEMAP_NEUTRAL, 0.5f) - grey(NACRE_TONEMAP_ACES, 0.5f)) > 0.01f);
}

static void test_names(void)
{
    for (int op = 0; op < 4; ++op) {
        nacre_tonemap back = (nacre_tonemap)-1;
        CHECK(nacre_tonemap_from_name(nacre_tonemap_name((nacre_tonemap)op), &back) && back == (nacre_tonemap)op);
    }
    nacre_tonemap t = NACRE_TONEMAP_AGX;
    CHECK(!nacre_tonemap_from_name("filmic", &t) && t == NACRE_TONEMAP_AGX);
    CHECK(!nacre_tonemap_from_name(NULL, &t));
    CHECK_STR_CONTAINS(nacre_tonemap_name(NACRE_TONEMAP_NEUTRAL), "neutral");
}

/* Exposure scales by 2^EV before the curve; alpha is kept; a partial-coverage pixel is mapped as
 * its own colour (premultiplied in, premultiplied out). */
static void test_image_exposure(void)
{
    float px[8] = {0.25f, 0.25f, 0.25f, 1.0f, 0.125f, 0.125f, 0.125f, 0.5f};
    nacre_image img = {2, 1, px};
    nacre_image_tonemap(&img, NACRE_TONEMAP_NONE, 1.0);
    CHECK_NEAR(px[0], 0.5, 1e-6);
    CHECK_NEAR(px[3], 1.0, 0);
    CHECK_NEAR(px[4], 0.25, 1e-6); /* 0.25 of coverage 0.5: surface 0.5 */
    CHECK_NEAR(px[7], 0.5, 0);
    float q[8] = {0.5f, 0.5f, 0.5f, 1.0f, 0.25f, 0.25f, 0.25f, 0.5f};
    nacre_image img2 = {2, 1, q};
    nacre_image_tonemap(&img2, NACRE_TONEMAP_NEUTRAL, 0.0);
    CHECK_NEAR(q[0], 0.46, 1e-6);
    CHECK_NEAR(q[4], 0.23, 1e-6);
    float r[4] = {0.5f, 0.5f, 0.5f, 1.0f};
    nacre_image img3 = {1, 1, r};
    nacre_image_tonemap(&img3, NACRE_TONEMAP_NEUTRAL, -1.0);
    CHECK_NEAR(r[0], 0.21, 1e-6);
}

static void test_box_resolve(void)
{
    /* 4x2 image, factor 2: two output pixels, each the mean of its 2x2 block. */
    float px[4 * 2 * 4];
    for (int i = 0; i < 8; ++i)
        for (int c = 0; c < 4; ++c) px[i * 4 + c] = (float)(i * 4 + c);
    nacre_image in = {4, 2, px}, out = {0};
    nacre_error err = {0};
    CHECK(nacre_image_box_resolve(&in, 2, &out, &err) == NACRE_OK);
    CHECK(out.width == 2 && out.height == 1);
    for (int c = 0; c < 4 && out.rgba; ++c) {
        CHECK_NEAR(out.rgba[c], (px[c] + px[4 + c] + px[16 + c] + px[20 + c]) / 4, 1e-6);
        CHECK_NEAR(out.rgba[4 + c], (px[8 + c] + px[12 + c] + px[24 + c] + px[28 + c]) / 4, 1e-6);
    }
    nacre_image_free(&out);
    /* An edge: a covered pixel beside an empty one gives coverage 1/2. */
    float edge[2 * 2 * 4] = {1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0};
    nacre_image e = {2, 2, edge};
    CHECK(nacre_image_box_resolve(&e, 2, &out, &err) == NACRE_OK);
    CHECK(out.rgba && out.rgba[3] == 0.5f && out.rgba[0] == 0.5f);
    nacre_image_free(&out);
    CHECK(nacre_image_box_resolve(&in, 3, &out, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK_STR_CONTAINS(err.message, "multiple of 3");
    CHECK(out.rgba == NULL);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_tonemap");
    NT_RUN(test_known_values);
    NT_RUN(test_curve_properties);
    NT_RUN(test_names);
    NT_RUN(test_image_exposure);
    NT_RUN(test_box_resolve);
    return nt_finish("test_tonemap");
}
