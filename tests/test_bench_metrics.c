/* nacre bench's CPU parts: the error metrics (RMSE, PSNR, SSIM over covered pixels; the gains,
 * the sRGB PSNR and CIEDE2000 against Sharma et al.'s test data), the fetch
 * model against hand counts of the shader loops, and the generated layer family. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/bench.h"
#include "testlib.h"

static nacre_image make(int w, int h, float r, float g, float b)
{
    nacre_image img = {w, h, calloc((size_t)w * h * 4, sizeof(float))};
    for (int i = 0; i < w * h; ++i) {
        float *p = img.rgba + 4 * i;
        p[0] = r, p[1] = g, p[2] = b, p[3] = 1;
    }
    return img;
}

/* A textured image: smooth stripes, so SSIM has structure to compare. */
static nacre_image stripes(int w, int h, double phase)
{
    nacre_image img = make(w, h, 0, 0, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float v = (float)(0.3 + 0.25 * sin(0.5 * x + phase) * cos(0.3 * y));
            float *p = img.rgba + 4 * ((size_t)y * w + x);
            p[0] = v, p[1] = v * 0.8f, p[2] = v * 0.6f;
        }
    return img;
}

static void test_identical_and_offset(void)
{
    nacre_image a = stripes(40, 32, 0), b = stripes(40, 32, 0);
    bench_error e;
    CHECK(bench_compare(&a, &b, &e));
    CHECK_NEAR(e.rmse, 0, 1e-12);
    CHECK_NEAR(e.psnr_db, 200, 1e-9); /* identical: the cap, finite */
    CHECK_NEAR(e.ssim, 1, 1e-9);
    CHECK(e.covered == 40 * 32);
    /* A constant offset of 0.01 on every channel: RMSE 0.01, PSNR 40 dB exactly. */
    for (int i = 0; i < 40 * 32; ++i)
        for (int c = 0; c < 3; ++c) b.rgba[4 * i + c] += 0.01f;
    CHECK(bench_compare(&b, &a, &e));
    CHECK_NEAR(e.rmse, 0.01, 1e-6);
    CHECK_NEAR(e.psnr_db, 40, 1e-3);
    CHECK_NEAR(e.max_abs, 0.01, 1e-6);
    CHECK(e.ssim < 1 && e.ssim > 0.95); /* same structure, slightly brighter */
    nacre_image_free(&a), nacre_image_free(&b);
}

static void test_coverage(void)
{
    /* Pixels neither image covers do not count, however different they are. */
    nacre_image a = make(32, 32, 0.5f, 0.5f, 0.5f), b = make(32, 32, 0.5f, 0.5f, 0.5f);
    for (int i = 0; i < 32 * 16; ++i) {
        a.rgba[4 * i + 3] = b.rgba[4 * i + 3] = 0;
        a.rgba[4 * i] = 7;
    }
    bench_error e;
    CHECK(bench_compare(&a, &b, &e));
    CHECK(e.covered == 32 * 16);
    CHECK_NEAR(e.rmse, 0, 1e-12);
    /* A pixel covered in one image only counts. */
    a.rgba[3] = 1;
    CHECK(bench_compare(&a, &b, &e));
    CHECK(e.covered == 32 * 16 + 1);
    CHECK(e.rmse > 0.1);
    /* Nothing covered: no numbers (not a perfect score). */
    for (int i = 0; i < 32 * 32; ++i) a.rgba[4 * i + 3] = b.rgba[4 * i + 3] = 0;
    CHECK(!bench_compare(&a, &b, &e));
    CHECK(isnan(e.rmse));
    nacre_image_free(&a), nacre_image_free(&b);
}

static void test_nonfinite_and_size(void)
{
    nacre_image a = make(16, 16, 0.2f, 0.2f, 0.2f), b = make(16, 16, 0.2f, 0.2f, 0.2f), c = make(8, 8, 0, 0, 0);
    a.rgba[0] = NAN;
    bench_error e;
    CHECK(bench_compare(&a, &b, &e));
    CHECK(isfinite(e.rmse) && e.rmse > 1); /* a NaN is a large error, never a hidden one */
    CHECK(!bench_compare(&a, &c, &e));
    nacre_image_free(&a), nacre_image_free(&b), nacre_image_free(&c);
}

static void test_ssim_orders_damage(void)
{
    nacre_image ref = stripes(48, 48, 0), shifted = stripes(48, 48, 0.6), flat = make(48, 48, 0.3f, 0.24f, 0.18f);
    bench_error e1, e2;
    CHECK(bench_compare(&shifted, &ref, &e1));
    CHECK(bench_compare(&flat, &ref, &e2));
    CHECK(e1.ssim < 0.99);
    CHECK_MSG(e2.ssim < e1.ssim, "flat %.4f should be worse than shifted %.4f", e2.ssim, e1.ssim);
    /* Under 11 pixels there is no full window: no SSIM rather than a made-up one. */
    float tiny[100] = {0};
    CHECK(isnan(bench_ssim_luma(tiny, tiny, NULL, 10, 10)));
    nacre_image_free(&ref), nacre_image_free(&shifted), nacre_image_free(&flat);
}

/* A two-layer material like heart.json, by hand. */
static nacre_material *two_layers(void)
{
    nacre_material *m = nacre_material_create_default(2);
    m->layers[0].base_source = NACRE_SOURCE_MAP;
    m->layers[0].base_path = strdup("b0.png");
    m->layers[0].opacity_source = NACRE_SOURCE_BASE_ALPHA;
    m->layers[0].normal_path = strdup("n0.png");
    m->layers[1].base_source = NACRE_SOURCE_MAP;
    m->layers[1].base_path = strdup("b1.png");
    m->layers[1].depth_m = 0.003f;
    m->layers[1].blur[0] = m->layers[1].blur[1] = m->layers[1].blur[2] = 0.35f;
    m->taps = 12;
    m->lightmap_size = 512;
    return m;
}

/* Sharma, Wu and Dalal, "The CIEDE2000 color-difference formula: implementation notes,
 * supplementary test data, and mathematical observations", Color Research and Application
 * 30(1):21-30, 2005, Table 1: the 34 pairs (L*, a*, b* of each) and their Delta E00 to four
 * decimals, typed from the paper; they exercise the hue wrap-around, the mean hue's branches
 * and the G term near neutral. */
static const double SHARMA[34][7] = {
    {50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425},
    {50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615},
    {50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412},
    {50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, -1.1848, -84.8006, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, -0.9009, -85.5211, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669},
    {50.0000, -1.0000, 2.0000, 50.0000, 0.0000, 0.0000, 2.3669},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0009, 7.1792},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0010, 7.1792},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0012, 7.2195},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0009, -2.4900, 4.8045},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0010, -2.4900, 4.8045},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0011, -2.4900, 4.7461},
    {50.0000, 2.5000, 0.0000, 50.0000, 0.0000, -2.5000, 4.3065},
    {50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492},
    {50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977},
    {50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030},
    {50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.2972, 0.0000, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 1.8634, 0.5757, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.2592, 0.3350, 1.0000},
    {60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644},
    {63.0109, -31.0961, -5.8663, 62.8187, -29.7946, -4.0864, 1.2630},
    {61.2901, 3.7196, -5.3901, 61.4292, 2.2480, -4.9620, 1.8731},
    {35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645},
    {22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373},
    {36.4612, 47.8580, 18.3852, 36.2715, 50.5065, 21.2231, 1.4146},
    {90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441},
    {90.9257, -0.5406, -0.9208, 88.6381, -0.8985, -0.7239, 1.5381},
    {6.7747, -0.2908, -2.4247, 5.8714, -0.0985, -2.2286, 0.6377},
    {2.0776, 0.0795, -1.1350, 0.9033, -0.0636, -0.5514, 0.9082},
};

static void test_ciede2000_sharma(void)
{
    double worst = 0;
    for (int i = 0; i < 34; ++i) {
        const double *p = SHARMA[i];
        double d = bench_ciede2000(p, p + 3), back = bench_ciede2000(p + 3, p);
        worst = fmax(worst, fabs(d - p[6]));
        CHECK_MSG(fabs(d - p[6]) < 5e-5 && fabs(back - d) < 1e-12, "pair %d: %.5f, the paper %.4f (reversed %.5f)", i + 1, d,
                  p[6], back);
    }
    printf("CIEDE2000: 34 pairs of Sharma et al. within %.2e\n", worst);
    /* sRGB white is L* 100 at a* = b* = 0; black 0. */
    double lab[3], white[3] = {1, 1, 1}, black[3] = {0, 0, 0};
    bench_linear_srgb_to_lab(white, lab);
    CHECK(fabs(lab[0] - 100) < 1e-3 && fabs(lab[1]) < 1e-3 && fabs(lab[2]) < 1e-3);
    bench_linear_srgb_to_lab(black, lab);
    CHECK(fabs(lab[0]) < 1e-9);
}

/* The level metrics: a test image that is the reference with each channel scaled has that
 * channel's inverse as its gain and nothing left after it; the display metrics see a
 * difference the linear ones weight little (dark pixels). */
static void test_gain_and_display(void)
{
    nacre_image ref = stripes(40, 32, 0), test = stripes(40, 32, 0);
    const float scale[3] = {0.5f, 0.8f, 1.25f};
    for (int i = 0; i < 40 * 32; ++i)
        for (int c = 0; c < 3; ++c) test.rgba[4 * i + c] *= scale[c];
    bench_error e;
    CHECK(bench_compare(&test, &ref, &e));
    for (int c = 0; c < 3; ++c) CHECK_NEAR(e.gain[c], 1.0 / scale[c], 1e-6);
    CHECK(e.rmse > 0.02);
    CHECK_NEAR(e.rmse_gain, 0, 1e-6);
    CHECK(e.psnr_srgb_db < 40 && e.de2000 > 1);
    CHECK(bench_compare(&ref, &ref, &e));
    CHECK(e.psnr_srgb_db == 200 && e.de2000 == 0 && e.rmse_gain == 0);
    /* An offset of 0.01 in the shadows (0.01 -> 0.02) against one in the lights (0.5 -> 0.51):
     * one linear RMSE, but the display metrics call the dark one larger. */
    nacre_image dark = make(16, 16, 0.01f, 0.01f, 0.01f), dark2 = make(16, 16, 0.02f, 0.02f, 0.02f);
    nacre_image light = make(16, 16, 0.5f, 0.5f, 0.5f), light2 = make(16, 16, 0.51f, 0.51f, 0.51f);
    bench_error ed, el;
    CHECK(bench_compare(&dark2, &dark, &ed) && bench_compare(&light2, &light, &el));
    printf("offset 0.01: shadows %.2f dB sRGB, dE00 %.3f; lights %.2f dB, dE00 %.3f (linear RMSE %.4f, %.4f)\n",
           ed.psnr_srgb_db, ed.de2000, el.psnr_srgb_db, el.de2000, ed.rmse, el.rmse);
    CHECK_NEAR(ed.rmse, el.rmse, 1e-6);
    CHECK(ed.psnr_srgb_db < el.psnr_srgb_db && ed.de2000 > el.de2000);
    nacre_image_free(&ref), nacre_image_free(&test), nacre_image_free(&dark), nacre_image_free(&dark2);
    nacre_image_free(&light), nacre_image_free(&light2);
}

static void test_fetch_model(void)
{
    nacre_material *m = two_layers();
    /* Light-map mode: layer 0 = base (no blur at depth 0) + normal, layer 1 = base centre + 12
     * taps; one light-map read per layer. */
    bench_fetches f = bench_composite_fetches(m);
    CHECK_NEAR(f.rgba8, 1 + 1 + 13, 1e-12);
    CHECK_NEAR(f.rgba16f, 2, 1e-12);
    /* base_blur "pyramid": layer 1's base is four trilinear reads (8 fetches) whatever the taps;
     * layer 0's stays one read. */
    m->base_blur = NACRE_BASE_BLUR_PYRAMID;
    f = bench_composite_fetches(m);
    CHECK_NEAR(f.rgba8, 1 + 1 + 8, 1e-12);
    m->base_blur = NACRE_BASE_BLUR_TAPS;
    /* normal-taps: the inner light is 13 taps of the outer normal map instead. */
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    f = bench_composite_fetches(m);
    CHECK_NEAR(f.rgba8, 15 + 13, 1e-12);
    CHECK_NEAR(f.rgba16f, 0, 1e-12);
    /* blurred-normal: one coarse sample. */
    m->lighting = NACRE_LIGHTING_BLURRED_NORMAL;
    f = bench_composite_fetches(m);
    CHECK_NEAR(f.rgba8, 16, 1e-12);
    /* taps = 1 is the centre alone; an opacity map adds one sample; an inner normal map one. */
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    m->taps = 1;
    m->layers[1].opacity_source = NACRE_SOURCE_MAP;
    m->layers[1].opacity_path = strdup("o1.png");
    m->layers[1].normal_path = strdup("n1.png");
    f = bench_composite_fetches(m);
    CHECK_NEAR(f.rgba8, 2 + 1 + 1 + 1, 1e-12);
    /* Propagation: one pass for layer 1 over 512^2 texels, centre + 1 (taps = 1 gives 0 disc
     * taps), light map and layer 0's base alpha at each; plus the stretch map when used. */
    bench_fetches p = bench_propagate_fetches(m, false, NULL);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0, 1e-6);
    CHECK_NEAR(p.rgba8, 512.0 * 512.0, 1e-6);
    m->taps = 8;
    p = bench_propagate_fetches(m, true, NULL);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0 * 10, 1e-6);
    CHECK_NEAR(p.rgba8, 512.0 * 512.0 * 9, 1e-6);
    /* A radius per channel: the centre once, a disc of 8 taps per channel, in the propagation
     * and in the composite's base blur (which blurs with the layer's own scales) alike. */
    m->layers[1].blur[0] = 0.7f;
    p = bench_propagate_fetches(m, false, NULL);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0 * 25, 1e-6);
    CHECK_NEAR(p.rgba8, 512.0 * 512.0 * 25, 1e-6);
    CHECK_NEAR(bench_composite_fetches(m).rgba8, 3 * 9 + 1 + 1 + 1 + 1, 1e-12);
    m->blur_per_depth[0] = 0.5f; /* r = 0.5 x 0.7 against 1 x 0.35: one radius again */
    CHECK_NEAR(bench_propagate_fetches(m, false, NULL).rgba16f, 512.0 * 512.0 * 9, 1e-6);
    m->layers[1].blur[0] = 0.35f, m->blur_per_depth[0] = 1.0f;
    /* The Gaussian propagation: per pass the centre and 2 reads a side per two texels of a
     * 3-sigma window (sigma 1.05 r/2), at most taps/2 a side; pass v reads the temporary and the
     * centre's coverage. At sigma = 1 texel: 5 reads a pass; without a density, the cap of 9. */
    m->propagation = NACRE_PROPAGATION_GAUSSIAN;
    double r[3];
    nacre_material_light_radii(m, 1, r, NULL);
    const float dens[2] = {(float)(1.05 * 0.5 * r[0] * 512), (float)(1.05 * 0.5 * r[0] * 512)};
    p = bench_propagate_fetches(m, false, dens);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0 * (5 + 5 + 1), 1e-6);
    CHECK_NEAR(p.rgba8, 512.0 * 512.0 * 5, 1e-6);
    p = bench_propagate_fetches(m, true, NULL);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0 * (9 + 9 + 1 + 2), 1e-6);
    CHECK_NEAR(p.rgba8, 512.0 * 512.0 * 9, 1e-6);
    /* The pyramid: level 0 (the light map, the opacity once), level L's nine reads a texel of
     * its quarter-size level, the coverage and one trilinear read (two fetches). At sigma = 1
     * texel level 1 is the top (variance 1.25); without a density every level, to 1x1, and the
     * stretch texel; axes 2x apart in density (4x in variance) read a comb of 7. */
    m->propagation = NACRE_PROPAGATION_PYRAMID;
    const float d1[2] = {(float)(0.5 * r[0] * 512), (float)(0.5 * r[0] * 512)};
    p = bench_propagate_fetches(m, false, d1);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0 * (1 + 9.0 / 4 + 1 + 2), 1e-6);
    CHECK_NEAR(p.rgba8, 512.0 * 512.0, 1e-6);
    p = bench_propagate_fetches(m, true, NULL);
    CHECK_NEAR(p.rgba16f, 512.0 * 512.0 * (1 + 3 * (1 - pow(4, -9)) + 1 + 1 + 2), 1e-3);
    const float d2[2] = {d1[0], 2 * d1[1]};
    CHECK_NEAR(bench_propagate_fetches(m, false, d2).rgba16f, 512.0 * 512.0 * (1 + 9.0 / 4 + 1 + 2 * 7), 1e-6);
    m->propagation = NACRE_PROPAGATION_DISC;
    m->interlayer_shadowing = false;
    CHECK_NEAR(bench_propagate_fetches(m, false, NULL).rgba8, 0, 1e-12);
    m->lighting = NACRE_LIGHTING_BLURRED_NORMAL;
    CHECK_NEAR(bench_propagate_fetches(m, false, NULL).rgba16f, 0, 1e-12);
    /* Time at the peak: 1e9 fetches per second each. */
    CHECK_NEAR(bench_fetch_ms((bench_fetches){2, 3}, 1e6, 1e9, 1e9), 5.0, 1e-9);
    CHECK(isnan(bench_fetch_ms((bench_fetches){2, 3}, 1e6, 0, 1e9)));
    nacre_material_destroy(m);
}

/* Shares are quoted against the best pattern of the probe; an unmeasured one (NaN, as read
 * from a peak.csv written before the plain pattern) never counts. */
static void test_peak_best(void)
{
    nacre_peak_result p;
    memset(&p, 0, sizeof p);
    for (int s = 0; s < NACRE_PEAK_STAGE_COUNT; ++s)
        for (int f = 0; f < NACRE_PEAK_FORMAT_COUNT; ++f) {
            p.rate[NACRE_PEAK_PLAIN][s][f].fetches_per_s = 2e9 + s * 1e8 + f * 1e7;
            p.rate[NACRE_PEAK_SPIRAL][s][f].fetches_per_s = 1e9;
        }
    p.rate[NACRE_PEAK_SPIRAL][NACRE_PEAK_COMPUTE][NACRE_PEAK_RGBA16F].fetches_per_s = 3e9;
    CHECK_NEAR(bench_peak_best(&p, NACRE_PEAK_FRAGMENT, NACRE_PEAK_RGBA16F), 2.11e9, 1);
    CHECK_NEAR(bench_peak_best(&p, NACRE_PEAK_COMPUTE, NACRE_PEAK_RGBA16F), 3e9, 1);
    CHECK_NEAR(bench_peak_rate(&p, NACRE_PATH_COMPUTE, NACRE_PEAK_RGBA8_SRGB), 2e9, 1);
    CHECK_NEAR(bench_peak_rate(&p, NACRE_PATH_FRAGMENT, NACRE_PEAK_RGBA8_SRGB), 2.1e9, 1);
    CHECK_NEAR(bench_peak_rate(&p, NACRE_PATH_AUTO, NACRE_PEAK_RGBA8_SRGB), 2.1e9, 1);
    p.rate[NACRE_PEAK_PLAIN][NACRE_PEAK_FRAGMENT][NACRE_PEAK_RGBA8_SRGB].fetches_per_s = NAN;
    CHECK_NEAR(bench_peak_best(&p, NACRE_PEAK_FRAGMENT, NACRE_PEAK_RGBA8_SRGB), 1e9, 1);
    p.rate[NACRE_PEAK_SPIRAL][NACRE_PEAK_FRAGMENT][NACRE_PEAK_RGBA8_SRGB].fetches_per_s = NAN;
    CHECK(isnan(bench_peak_best(&p, NACRE_PEAK_FRAGMENT, NACRE_PEAK_RGBA8_SRGB)));
}

static void test_family(void)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", nt_src("materials/textures"));
    static const int L[] = {1, 2, 4, 8, 16, 32, 64};
    double per_layer = -1;
    for (size_t i = 0; i < sizeof L / sizeof L[0]; ++i) {
        nacre_material *m = bench_family_create(L[i], dir);
        CHECK(m != NULL);
        if (!m) continue;
        CHECK(m->layer_count == L[i]);
        CHECK_STR_CONTAINS(m->name, "family-");
        double keep = 1;
        for (int k = 0; k < m->layer_count; ++k) {
            const nacre_layer *l = &m->layers[k];
            FILE *f = fopen(l->base_path, "rb");
            CHECK_MSG(f != NULL, "family texture %s", l->base_path);
            if (f) fclose(f);
            if (k < m->layer_count - 1) keep *= 1 - l->opacity;
        }
        /* The stack never falls under the early exit's 1/1024 before its floor. */
        CHECK_MSG(keep > 1.0 / 1024, "%d layers keep %.5f", L[i], keep);
        CHECK_NEAR(m->layers[m->layer_count - 1].opacity, 1, 0);
        /* Every added layer adds the same fetches (the point of the family). */
        if (L[i] >= 2) {
            nacre_material *prev = bench_family_create(L[i] / 2 > 1 ? L[i] / 2 : 1, dir);
            double d = bench_composite_fetches(m).rgba8 - bench_composite_fetches(prev).rgba8;
            double per = d / (L[i] - prev->layer_count);
            if (L[i] > 2) CHECK_NEAR(per, per_layer, 1e-9);
            per_layer = per;
            nacre_material_destroy(prev);
        }
        nacre_material_destroy(m);
    }
    CHECK_NEAR(per_layer, 13, 1e-9); /* 12 taps + centre of the base map */
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "bench_metrics");
    NT_RUN(test_identical_and_offset);
    NT_RUN(test_coverage);
    NT_RUN(test_nonfinite_and_size);
    NT_RUN(test_ssim_orders_damage);
    NT_RUN(test_ciede2000_sharma);
    NT_RUN(test_gain_and_display);
    NT_RUN(test_fetch_model);
    NT_RUN(test_peak_best);
    NT_RUN(test_family);
    return nt_finish("bench_metrics");
}
