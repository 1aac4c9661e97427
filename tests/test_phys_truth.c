/* nacre phys --truth (docs/physics.md, section 12): the continuous-medium ground truth. A slab
 * of known coefficients under a dielectric boundary, lit by a uniform sky, returns the optics
 * module's closed form (Kubelka-Munk closed by the interface for diffuse light); a layer's
 * texture is absorption at its depth (a grey half darkens what the medium returns, where the
 * sheets' scene would reflect it); and a material with no ior or no medium is refused. The
 * renders skip (77) without Blender; the refusals run everywhere. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "nacre/image.h"
#include "nacre/optics.h"
#include "testlib.h"

#define SIZE 32

/* The slab: a clear film at the surface over 2 mm of dermis-like medium (mm) on a black floor
 * (the sky would otherwise light it from below, through the slab). */
#define SLAB_SIGMA_A 0.05
#define SLAB_SIGMA_S 25.0
#define SLAB_G 0.8
#define SLAB_DEPTH_MM 2.0
#define SLAB_IOR 1.4

static void write_slab(const char *name, const char *layer0)
{
    char text[2048];
    snprintf(text, sizeof text,
             "{ \"nacre\": 1, \"name\": \"%s\", \"units\": \"mm\", \"ambient\": 1, \"ior\": %g,\n"
             "  \"layers\": [ { %s, \"depth\": 0 },\n"
             "    { \"base\": [0, 0, 0], \"opacity\": 1, \"depth\": %g, \"sigma_a\": %g, \"sigma_s\": %g, \"g\": %g } ] }\n",
             name, SLAB_IOR, layer0, SLAB_DEPTH_MM, SLAB_SIGMA_A, SLAB_SIGMA_S, SLAB_G);
    char file[256];
    snprintf(file, sizeof file, "%s.json", name);
    cr_write_file(file, text);
}

/* The slab's reflectance for a uniform sky of radiance 1, seen face on: light enters through
 * 1 - r_e (F over the cosine-weighted hemisphere), leaves through 1 - F(1), and the stack
 * reflectance R is closed by the interface as nacre_optics_interface closes it. */
static double slab_closed_form(void)
{
    nacre_slab s = nacre_optics_km_slab(SLAB_SIGMA_A * 1e3, SLAB_SIGMA_S * 1e3, SLAB_G, SLAB_DEPTH_MM * 1e-3);
    double n = SLAB_IOR, re = nacre_optics_diffuse_fresnel(n), ri = 1 - (1 - re) / (n * n);
    return (1 - nacre_optics_fresnel(1, n)) * (1 - re) * s.R / (n * n * (1 - ri * s.R));
}

/* The mean of channel c over columns [x0, x1) of the image's middle rows. */
static double mean_cols(const nacre_image *img, int c, int x0, int x1)
{
    double sum = 0;
    int n = 0;
    for (int y = SIZE / 4; y < 3 * SIZE / 4; ++y)
        for (int x = x0; x < x1; ++x) sum += img->rgba[4 * ((size_t)y * SIZE + (size_t)x) + c], ++n;
    return sum / n;
}

static bool phys(const char *material, const char *extra, const char *out)
{
    char args[4096];
    snprintf(args, sizeof args,
             "phys '%s' --truth --size %dx%d --view 0,0 --light 0,90 --samples 16 --max-samples 64 --tolerance 0.004 "
             "-o '%s' --cache '%s' %s",
             cr_in_dir(material), SIZE, SIZE, cr_in_dir(out), cr_in_dir("cache"), extra);
    int rc = cr_run("", args);
    CHECK_MSG(rc == 0, "%s", cr_slurp("err"));
    return rc == 0;
}

/* (a) The slab against the closed form. --light 0,90 lies in the plane: the sky alone lights it. */
static void test_slab_closed_form(void)
{
    write_slab("slab", "\"opacity\": 0");
    nacre_image img = {0};
    if (!phys("slab.json", "", "slab.exr") || !cr_read_image("slab.exr", &img)) return;
    double want = slab_closed_form(), got = mean_cols(&img, 1, SIZE / 4, 3 * SIZE / 4);
    fprintf(stderr, "slab under n %.2g: Cycles %.4f, Kubelka-Munk closed by the interface %.4f (%+.1f%%)\n", SLAB_IOR,
            got, want, 100 * (got / want - 1));
    /* Two-flux theory against transport: measured 3.3% under it (docs/physics.md, section 12),
     * the mean's noise at 64 samples about 1%. 1024 bounces; 256 were 10% low, 64 40%. */
    CHECK_MSG(fabs(got / want - 1) < 0.06, "slab: Cycles %.4f, closed form %.4f", got, want);
    nacre_image_free(&img);
}

/* (b) A layer's texture is absorption at its depth: layer 0 grey (0.5 linear) on its left half,
 * white on its right, opaque. In the ground truth the white half is a clear film (the slab's
 * own glow) and the grey half takes about a half of what crosses it twice; the sheets' scene
 * would reflect the light there instead (brighter than the whole slab). */
static void test_texture_absorbs(void)
{
    nacre_image tex = {16, 16, calloc(16 * 16 * 4, sizeof(float))};
    for (int i = 0; i < 16 * 16; ++i) {
        float v = (i % 16) < 8 ? 0.5f : 1.0f; /* linear: PNG stores sRGB */
        tex.rgba[4 * i] = tex.rgba[4 * i + 1] = tex.rgba[4 * i + 2] = v, tex.rgba[4 * i + 3] = 1;
    }
    CHECK(nacre_image_write(cr_in_dir("half.png"), &tex, NULL) == NACRE_OK);
    nacre_image_free(&tex);
    write_slab("half", "\"base\": \"half.png\", \"opacity\": 1");
    nacre_image img = {0};
    if (!phys("half.json", "", "half.exr") || !cr_read_image("half.exr", &img)) return;
    /* Away from the edge by more than the medium's spread (a few transport lengths, 0.2 mm each,
     * on a 200 mm plane: far under a pixel). */
    double grey = mean_cols(&img, 1, 2, SIZE / 2 - 2), white = mean_cols(&img, 1, SIZE / 2 + 2, SIZE - 2);
    double slab = slab_closed_form();
    fprintf(stderr, "textured film: grey half %.4f, white half %.4f (slab %.4f)\n", grey, white, slab);
    CHECK_MSG(fabs(white / slab - 1) < 0.08, "white half %.4f, the slab's %.4f", white, slab);
    /* Through a film of round trip 0.5 (and its interreflections with the boundary, lower still). */
    CHECK_MSG(grey < 0.6 * white && grey > 0.25 * white, "grey half %.4f against white %.4f", grey, white);
    nacre_image_free(&img);
}

/* What the ground truth refuses, before Blender is needed. */
static void test_refusals(void)
{
    cr_write_file("noior.json", "{ \"nacre\": 1, \"name\": \"noior\", \"units\": \"mm\",\n"
                                "  \"layers\": [ { \"opacity\": 0 }, { \"depth\": 1, \"sigma_s\": 5 } ] }\n");
    cr_write_file("nomedium.json", "{ \"nacre\": 1, \"name\": \"nomedium\", \"units\": \"mm\", \"ior\": 1.4,\n"
                                   "  \"layers\": [ { \"opacity\": 0 }, { \"depth\": 1 } ] }\n");
    char args[4096];
    snprintf(args, sizeof args, "phys '%s' --truth --size 8x8 --blender /nonexistent -o '%s' --cache '%s'",
             cr_in_dir("noior.json"), cr_in_dir("x.exr"), cr_in_dir("cache"));
    CHECK(cr_run("", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "--truth puts the layers under a dielectric boundary");
    snprintf(args, sizeof args, "phys '%s' --truth --size 8x8 --blender /nonexistent -o '%s' --cache '%s'",
             cr_in_dir("nomedium.json"), cr_in_dir("x.exr"), cr_in_dir("cache"));
    CHECK(cr_run("", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "--truth needs a medium");
    /* --medium stands for the gaps' own where they have none. */
    snprintf(args, sizeof args, "phys '%s' --truth --medium 5,0.1 --size 8x8 --blender /nonexistent -o '%s' --cache '%s'",
             cr_in_dir("nomedium.json"), cr_in_dir("x.exr"), cr_in_dir("cache"));
    CHECK(cr_run("", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "Blender");
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_phys_truth");
    cr_init("phys_truth");
    NT_RUN(test_refusals);
    bool blender = cr_on_path("blender");
    if (blender) {
        NT_RUN(test_slab_closed_form);
        NT_RUN(test_texture_absorbs);
    } else {
        fprintf(stderr, "test_phys_truth: no blender on PATH: the renders skip (tools/setup.sh installs it)\n");
    }
    int rc = cr_finish("test_phys_truth", nt_finish("test_phys_truth"));
    return rc == 0 && !blender ? 77 : rc;
}
