/* The knife-edge widths against Cycles (docs/physics.md section 13.6): an opaque black half-plane
 * at the surface over 2 mm of a scattering medium given by its coefficients (nacre/optics.h
 * derives the gap's glow, absorption and light radius), a white floor below, lit along the
 * normal and seen 40 degrees off it. The medium's own glow is lit through the open half only, so
 * the image crosses from black to the glow across a band as wide as the light spreads sideways
 * in the medium: Cycles' random walk there (nacre phys, the sheets' scene of section 1 with the
 * gap's medium), nacre's derived radius run through the Gaussian propagation. Per channel, the
 * 10-90% edge-spread width of each image's mean profile over the middle rows, nacre's against
 * Cycles'. Measured (64 x 64, Cycles at 512 samples): Cycles 5.78 / 4.46 / 2.95 px, nacre 8.86 /
 * 7.46 / 5.41 px (R / G / B): nacre's edge is 1.5 to 1.8 times as wide, most in blue. The glow
 * is read from the light at the gap's floor, after the whole gap's spread, where most of what a
 * medium sends back has scattered near its top (docs/physics.md 13.6). The test holds that
 * ratio, so a change of the derivation shows, and that both order the channels as the medium
 * does (red, the least absorbed, widest). The renders skip (77) without Blender. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli_run.h"
#include "nacre/image.h"
#include "testlib.h"

#define SIZE 64
#define RATIO_LO 1.3 /* nacre's width over Cycles', per channel (measured 1.53, 1.67, 1.83) */
#define RATIO_HI 2.1

static void write_knife(void)
{
    char text[2048];
    snprintf(text, sizeof text,
             "{ \"nacre\": 1, \"name\": \"knife\", \"units\": \"mm\", \"ambient\": 0, \"lightmap_size\": 1024,\n"
             "  \"specular\": { \"strength\": 0 }, \"view_falloff\": 1000000, \"propagation\": \"gaussian\",\n"
             "  \"layers\": [ { \"base\": [0, 0, 0], \"opacity\": \"%s\", \"depth\": 0 },\n"
             "    { \"base\": [1, 1, 1], \"opacity\": 1, \"depth\": 2, \"sigma_s\": 3, \"sigma_a\": [0.02, 0.1, 0.4], "
             "\"g\": 0 } ] }\n",
             nt_src("tests/data/model/knife_edge.png"));
    cr_write_file("knife.json", text);
}

/* The 10-90% width, in pixels, of channel c's profile across the rows' middle half (NAN: none). */
static double edge_width(const nacre_image *img, int c)
{
    double prof[SIZE] = {0}, lo = INFINITY, hi = -INFINITY;
    for (int x = 0; x < SIZE; ++x) {
        for (int y = SIZE / 4; y < 3 * SIZE / 4; ++y) prof[x] += img->rgba[4 * ((size_t)y * SIZE + (size_t)x) + c];
        prof[x] /= SIZE / 2;
        lo = fmin(lo, prof[x]), hi = fmax(hi, prof[x]);
    }
    if (!(hi > lo)) return NAN;
    double at[2] = {NAN, NAN};
    const double f[2] = {0.1, 0.9};
    for (int i = 0; i < 2; ++i) {
        const double t = lo + f[i] * (hi - lo);
        for (int x = 0; x + 1 < SIZE && isnan(at[i]); ++x)
            if ((prof[x] - t) * (prof[x + 1] - t) <= 0 && prof[x] != prof[x + 1])
                at[i] = x + (t - prof[x]) / (prof[x + 1] - prof[x]);
    }
    return fabs(at[1] - at[0]);
}

static void test_widths(void)
{
    write_knife();
    const char *view = "--mesh plane --size 64x64 --view 40,0,0.02 --light 0,0";
    char args[4096];
    snprintf(args, sizeof args, "phys '%s' %s --samples 64 --max-samples 512 --tolerance 0.004 -o '%s' --cache '%s'",
             cr_in_dir("knife.json"), view, cr_in_dir("cycles.exr"), cr_in_dir("cache"));
    int rc = cr_run("", args);
    CHECK_MSG(rc == 0, "%s", cr_slurp("err"));
    snprintf(args, sizeof args, "render '%s' %s --aa 16 --lightmap-size 1024 -o '%s'", cr_in_dir("knife.json"), view,
             cr_in_dir("nacre.exr"));
    int rn = cr_run("", args);
    CHECK_MSG(rn == 0, "%s", cr_slurp("err"));
    nacre_image cy = {0}, na = {0};
    if (rc || rn || !cr_read_image("cycles.exr", &cy) || !cr_read_image("nacre.exr", &na)) return;
    double wc[3], wn[3];
    for (int c = 0; c < 3; ++c) wc[c] = edge_width(&cy, c), wn[c] = edge_width(&na, c);
    fprintf(stderr, "knife edge through the medium, 10-90%% widths px: Cycles [%.2f %.2f %.2f], nacre [%.2f %.2f %.2f]\n",
            wc[0], wc[1], wc[2], wn[0], wn[1], wn[2]);
    for (int c = 0; c < 3; ++c)
        CHECK_MSG(isfinite(wc[c]) && isfinite(wn[c]) && wn[c] > RATIO_LO * wc[c] && wn[c] < RATIO_HI * wc[c],
                  "channel %d: nacre %.2f px, Cycles %.2f px", c, wn[c], wc[c]);
    /* Red, the least absorbed, spreads farthest in both, blue least. */
    CHECK(wc[0] > wc[1] && wc[1] > wc[2] && wn[0] > wn[1] && wn[1] > wn[2]);
    nacre_image_free(&cy);
    nacre_image_free(&na);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_knife_cycles");
    cr_init("knife_cycles");
    bool blender = cr_on_path("blender");
    if (blender) NT_RUN(test_widths);
    else fprintf(stderr, "test_knife_cycles: no blender on PATH: skipped (tools/setup.sh installs it)\n");
    int rc = cr_finish("test_knife_cycles", nt_finish("test_knife_cycles"));
    return rc == 0 && !blender ? 77 : rc;
}
