/* The slab's diffuse reflectance against the light's angle (docs/physics.md section 10): a clear
 * film over 3 mm of the heart's myocardium given by its coefficients (materials/optics/heart.json)
 * on a black floor, under an interface of index 1.4 with nacre's fresnel, on the plane, seen
 * face on, lit by the directional light at several angles from the normal. At each angle the
 * mean radiance of the image's middle over the light's cos(theta) (nacre's light of intensity 1
 * lights a white Lambertian to cos(theta): section 4) is the slab's reflectance into the view:
 * nacre's (the derived glow, times the interface's closure at the light's own cosine) against
 * Cycles' random walk through the medium under its dielectric boundary (nacre phys --truth), and
 * the closed form the derived module uses (nacre_optics_interface with cos_l). The test holds
 * nacre to the closed form it renders, and, per channel, nacre over Cycles at normal incidence,
 * how that ratio falls toward grazing and Cycles' rise from 0 to 50 degrees, and Cycles under a
 * uniform sky against the diffuse closed form, each within a band around what was measured, so
 * a change of either side shows. The renders skip (77) without
 * Blender. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli_run.h"
#include "nacre/image.h"
#include "nacre/optics.h"
#include "testlib.h"

#define SIZE 24
#define IOR 1.4
#define DEPTH_MM 3.0
#define G 0.9
#define ANGLES 5

static double cos_deg(double deg) { return cos(deg * acos(-1.0) / 180); }

static const double sigma_a[3] = {0.0354, 0.290, 0.511}; /* per mm, the myocardium's */
static const double sigma_s[3] = {13.5, 16.7, 21.6};
static const double angle_deg[ANGLES] = {0, 30, 50, 70, 80};
#define AT_50 2 /* angle_deg[AT_50] is 50 */
/* What was measured (docs/physics.md section 10, Cycles at 1024 samples): nacre over Cycles at
 * normal incidence 1.28 / 1.62 / 1.76 (R / G / B: the two-flux reflectance is diffuse light's, and
 * a collimated beam enters deeper), falling toward grazing to 1.10 / 1.19 / 1.27 at 80 degrees
 * (0.86 / 0.73 / 0.72 of it), since Cycles' reflectance per unit irradiance first rises
 * (1.04 / 1.13 / 1.17 times at 50 degrees) where nacre's follows 1 - F(light) alone (0.98). The
 * means' noise is 2-3% (1024 against 2048 samples at 30 degrees). */
#define RATIO0_LO 1.15 /* nacre over Cycles at 0 degrees, each channel */
#define RATIO0_HI 1.95
#define FALL_LO 0.65 /* that ratio at 80 degrees over at 0 */
#define FALL_HI 0.95
#define RISE_MIN 1.01 /* Cycles' reflectance at 50 degrees over at 0 */
/* nacre against the closed form it renders (measured within 0.6%): its half-float light map and
 * the pixels' slant under the perspective camera. */
#define CLOSED_TOL 0.03

static void write_slab(const char *file, double ambient)
{
    char text[2048];
    snprintf(
        text, sizeof text,
        "{ \"nacre\": 1, \"name\": \"angle\", \"units\": \"mm\", \"ambient\": %g, \"ior\": %g, \"fresnel\": true,\n"
        "  \"specular\": { \"strength\": 0 },\n"
        "  \"layers\": [ { \"opacity\": 0, \"depth\": 0 },\n"
        "    { \"base\": [0, 0, 0], \"opacity\": 1, \"depth\": %g, \"sigma_a\": [%g, %g, %g], "
        "\"sigma_s\": [%g, %g, %g], \"g\": %g } ] }\n",
        ambient, IOR, DEPTH_MM, sigma_a[0], sigma_a[1], sigma_a[2], sigma_s[0], sigma_s[1], sigma_s[2], G);
    cr_write_file(file, text);
}

/* Each channel's mean over the image's middle half, in both directions. */
static void mean_middle(const nacre_image *img, double out[3])
{
    for (int c = 0; c < 3; ++c) {
        double sum = 0;
        int n = 0;
        for (int y = SIZE / 4; y < 3 * SIZE / 4; ++y)
            for (int x = SIZE / 4; x < 3 * SIZE / 4; ++x) sum += img->rgba[4 * ((size_t)y * SIZE + (size_t)x) + c], ++n;
        out[c] = sum / n;
    }
}

#define CYCLES "phys --truth --samples 256 --max-samples 1024 --tolerance 0.002"

/* Renders `material` on the plane seen face on, lit from `light` (YAW,PITCH), with `cmd` (render
 * or CYCLES) and returns each channel's mean radiance over the image's middle. */
static bool mean_radiance(const char *cmd, const char *material, const char *light, double out[3])
{
    char args[4096];
    snprintf(args, sizeof args, "%s '%s' --mesh plane --size %dx%d --view 0,0 --light %s -o '%s'", cmd,
             cr_in_dir(material), SIZE, SIZE, light, cr_in_dir("out.exr"));
    int rc = cr_run("", args);
    CHECK_MSG(rc == 0, "%s of %s lit from %s: %s", cmd, material, light, cr_slurp("err"));
    nacre_image img = {0};
    if (rc || !cr_read_image("out.exr", &img)) return false;
    mean_middle(&img, out);
    nacre_image_free(&img);
    return true;
}

/* The slab lit from `deg` off the normal: each channel's reflectance, the mean radiance over
 * cos(theta). */
static bool reflectance(const char *cmd, double deg, double out[3])
{
    char light[64];
    snprintf(light, sizeof light, "%g,0", deg);
    if (!mean_radiance(cmd, "angle.json", light, out)) return false;
    for (int c = 0; c < 3; ++c) out[c] /= cos_deg(deg);
    return true;
}

/* The two-flux reflectance of the slab's medium in channel c, on its black floor. */
static double slab_R(int c) { return nacre_optics_km_slab(sigma_a[c] * 1e3, sigma_s[c] * 1e3, G, DEPTH_MM * 1e-3).R; }

/* The same slab under a uniform sky of radiance 1 (the light in the plane lights nothing):
 * diffuse light, for which the two-flux closed form is written, so the level's error without the
 * beam's. Measured: Cycles 0.87 / 0.77 / 0.75 of the closed form (the mapping's own excess,
 * docs/physics.md 13.3, grown by the interface). */
#define SKY_LO 0.65
#define SKY_HI 0.95
static void test_sky(void)
{
    write_slab("sky.json", 1);
    double cy[3];
    if (!mean_radiance(CYCLES, "sky.json", "0,90", cy)) return;
    const double n = IOR, re = nacre_optics_diffuse_fresnel(n), ri = 1 - (1 - re) / (n * n);
    for (int c = 0; c < 3; ++c) {
        const double R = slab_R(c), want = (1 - nacre_optics_fresnel(1, n)) * (1 - re) * R / (n * n * (1 - ri * R));
        fprintf(stderr, "sky, channel %d: Cycles %.4f, closed form %.4f (%.3f)\n", c, cy[c], want, cy[c] / want);
        CHECK_MSG(cy[c] > SKY_LO * want && cy[c] < SKY_HI * want, "sky, channel %d: Cycles %.4f, closed form %.4f", c,
                  cy[c], want);
    }
}

static void test_angles(void)
{
    write_slab("angle.json", 0);
    double na[ANGLES][3], cy[ANGLES][3];
    for (int i = 0; i < ANGLES; ++i) {
        const double deg = angle_deg[i];
        double cf[3];
        /* Cycles' per-pixel change stays above the tolerance at 1024 samples; the means of 144
         * pixels are what counts (the shared cache keeps them). */
        if (!reflectance("render --aa 4", deg, na[i]) || !reflectance(CYCLES, deg, cy[i])) return;
        for (int c = 0; c < 3; ++c) cf[c] = nacre_optics_interface(slab_R(c), IOR, 1, cos_deg(deg));
        const double *n = na[i], *y = cy[i];
        fprintf(stderr,
                "angle %2.0f: nacre [%.4f %.4f %.4f], Cycles [%.4f %.4f %.4f], closed form [%.4f %.4f %.4f], "
                "nacre / Cycles [%.3f %.3f %.3f]\n",
                deg, n[0], n[1], n[2], y[0], y[1], y[2], cf[0], cf[1], cf[2], n[0] / y[0], n[1] / y[1], n[2] / y[2]);
        for (int c = 0; c < 3; ++c) {
            CHECK_MSG(y[c] > 0, "%g degrees, channel %d: Cycles %.4f", deg, c, y[c]);
            CHECK_MSG(fabs(n[c] / cf[c] - 1) < CLOSED_TOL, "%g degrees, channel %d: nacre %.4f, closed form %.4f", deg,
                      c, n[c], cf[c]);
        }
    }
    for (int c = 0; c < 3; ++c) {
        const double r0 = na[0][c] / cy[0][c], fall = na[ANGLES - 1][c] / cy[ANGLES - 1][c] / r0;
        const double rise = cy[AT_50][c] / cy[0][c];
        CHECK_MSG(r0 > RATIO0_LO && r0 < RATIO0_HI, "channel %d: nacre over Cycles %.3f at 0 degrees", c, r0);
        CHECK_MSG(fall > FALL_LO && fall < FALL_HI, "channel %d: the ratio at 80 degrees is %.3f of that at 0", c,
                  fall);
        CHECK_MSG(rise > RISE_MIN, "channel %d: Cycles at 50 degrees %.3f of at 0", c, rise);
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_angle_cycles");
    cr_init("angle_cycles");
    bool blender = cr_on_path("blender");
    if (blender) {
        NT_RUN(test_angles);
        NT_RUN(test_sky);
    } else {
        fprintf(stderr, "test_angle_cycles: no blender on PATH: skipped (tools/setup.sh installs it)\n");
    }
    int rc = cr_finish("test_angle_cycles", nt_finish("test_angle_cycles"));
    return rc == 0 && !blender ? 77 : rc;
}
