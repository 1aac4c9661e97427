/* nacre phys (docs/physics.md) end to end through the CLI: the camera matches nacre render's
 * pixel for pixel, a Lambertian plane gives its closed form in both renderers, the samples
 * double until the change is under the tolerance and a second run comes from the cache, and a
 * missing or failing Blender is a clear error, and interreflection on matches Cycles' two white
 * sheets where off is low; on the sphere the camera and the Lambertian match too, a medium is a
 * shell, the cube's sheets are smaller closed cubes and a depth past the fold limit is refused;
 * --compare prints the metrics of nacre's image against the reference (gains, sRGB PSNR, CIEDE2000).
 * The cases that need Blender skip (77) without it; those about its absence run everywhere. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "nacre/nacre.h"
#include "nacre/util.h"
#include "cli_run.h"
#include "testlib.h"

static bool covered(const nacre_image *m, int x, int y) { return m->rgba[4 * ((size_t)y * m->width + x) + 3] > 0.5f; }

/* A pixel on the silhouette: a 4-neighbour differs in coverage. */
static bool on_edge(const nacre_image *m, int x, int y)
{
    static const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int i = 0; i < 4; ++i) {
        int u = x + d[i][0], v = y + d[i][1];
        if (u >= 0 && v >= 0 && u < m->width && v < m->height && covered(m, u, v) != covered(m, x, y)) return true;
    }
    return false;
}

/* A quadrant texture (red, green / blue, white from the top left): a flipped or mirrored UV in
 * the physical scene swaps colours, a shifted camera moves the seams. */
static void write_quadrants(void)
{
    enum { S = 64 };
    static float px[S * S * 4];
    for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) {
            float *p = px + 4 * (y * S + x);
            bool r = x >= S / 2, b = y >= S / 2;
            p[0] = !b ? (r ? 0.0f : 0.8f) : (r ? 0.8f : 0.0f);
            p[1] = !b ? (r ? 0.8f : 0.0f) : (r ? 0.8f : 0.0f);
            p[2] = b ? 0.8f : 0.0f;
            p[3] = 1;
        }
    nacre_image img = {S, S, px};
    nacre_error err = {0};
    CHECK_MSG(nacre_image_write(cr_in_dir("quadrants.png"), &img, &err) == NACRE_OK, "%s", err.message);
}

/* nacre's image n against Cycles' p: pixels covered by n, those whose coverage differs (and of
 * them those off n's silhouette); over the pixels both cover off the silhouette, those whose
 * colour differs by more than tol in a channel, the RMS over RGB and the range of p's red. */
typedef struct match {
    int inside, differ, off_edge, bad, count;
    double rms, lo, hi;
} match;

static match compare(const nacre_image *n, const nacre_image *p, float tol)
{
    match m = {0, 0, 0, 0, 0, INFINITY, INFINITY, -INFINITY};
    double sum = 0;
    for (int y = 0; y < n->height; ++y)
        for (int x = 0; x < n->width; ++x) {
            m.inside += covered(n, x, y);
            if (covered(n, x, y) != covered(p, x, y)) {
                ++m.differ;
                m.off_edge += !on_edge(n, x, y);
                continue;
            }
            if (!covered(n, x, y) || on_edge(n, x, y)) continue;
            const float *a = n->rgba + 4 * ((size_t)y * n->width + x), *b = p->rgba + 4 * ((size_t)y * p->width + x);
            float d = fmaxf(fabsf(a[0] - b[0]), fmaxf(fabsf(a[1] - b[1]), fabsf(a[2] - b[2])));
            m.bad += d > tol;
            for (int c = 0; c < 3; ++c) sum += (a[c] - b[c]) * (a[c] - b[c]);
            m.lo = fmin(m.lo, b[0]), m.hi = fmax(m.hi, b[0]);
            ++m.count;
        }
    if (m.count) m.rms = sqrt(sum / (3.0 * m.count));
    return m;
}

/* (a) The same silhouette pixel for pixel, except a thin edge; the same colours inside it. */
static void test_camera_match(void)
{
    write_quadrants();
    cr_write_file("quad.json", "{ \"nacre\": 1, \"name\": \"quad\", \"ambient\": 0,\n"
                            "  \"layers\": [ { \"base\": \"quadrants.png\" } ] }\n");
    /* From the front only: nacre culls back faces, the physical sheets have two sides. */
    static const char *const views[] = {"0,0", "30,20", "-50,35,0.5", "10,-60"};
    for (int v = 0; v < 4; ++v) {
        char args[4096];
        snprintf(args, sizeof args, "render '%s' --mesh plane --size 64x48 --view %s --light 0,0 -o '%s'",
                 cr_in_dir("quad.json"), views[v], cr_in_dir("n.exr"));
        CHECK(cr_run("", args) == 0);
        snprintf(args, sizeof args, "phys '%s' --size 64x48 --view %s --light 0,0 --filter point --samples 4 --max-samples 4 -o '%s' --cache '%s'",
                 cr_in_dir("quad.json"), views[v], cr_in_dir("p.exr"), cr_in_dir("cache"));
        CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
        nacre_image n = {0}, p = {0};
        if (!cr_read_image("n.exr", &n) || !cr_read_image("p.exr", &p)) continue;
        /* Inside: the texture's colour; seams between quadrants may differ by a texel. */
        match mt = compare(&n, &p, 0.05f);
        int inside = mt.inside, differ = mt.differ, off_edge = mt.off_edge, colour_bad = mt.bad, colour_n = mt.count;
        fprintf(stderr, "view %s: %d covered, %d differ in coverage (%d off the edge), %d of %d inner colours differ\n",
                views[v], inside, differ, off_edge, colour_bad, colour_n);
        CHECK(inside > 100);
        /* Only silhouette pixels may differ (their centres within a hair of the edge: Cycles' pixel
         * filter is 0.01 px wide), and few: 0 or 1 were seen of the 100 to 180 on the edge. */
        CHECK_MSG(off_edge == 0 && differ <= 3, "view %s: %d differ, %d off the edge", views[v], differ, off_edge);
        /* The quadrant seams are two lines of pixels at most: any flip would be half the plane. */
        CHECK_MSG(colour_n > 0 && colour_bad <= colour_n / 10, "view %s: %d of %d inner colours differ", views[v],
                  colour_bad, colour_n);
        nacre_image_free(&n);
        nacre_image_free(&p);
    }
}

/* The pixels well inside the silhouette of both (no edge pixel): their mean and extremes. */
static void interior(const nacre_image *n, const nacre_image *p, const nacre_image *img, int c, double *mean,
                     double *lo, double *hi, int *count)
{
    double s = 0;
    *lo = INFINITY, *hi = -INFINITY, *count = 0;
    for (int y = 1; y < img->height - 1; ++y)
        for (int x = 1; x < img->width - 1; ++x) {
            if (!covered(n, x, y) || !covered(p, x, y) || on_edge(n, x, y) || on_edge(p, x, y)) continue;
            double v = img->rgba[4 * ((size_t)y * img->width + x) + c];
            s += v, *lo = fmin(*lo, v), *hi = fmax(*hi, v), ++*count;
        }
    *mean = *count ? s / *count : NAN;
}

/* (b) An opaque Lambertian plane (no specular, ambient 0) under a directional light of intensity
 * 1: radiance albedo x N.L in nacre's units, where a white plane facing the light shows 1; Cycles
 * gets the same from a sun of irradiance pi (its 1/pi is the Lambertian BRDF's). */
static void test_known_answer(void)
{
    static const double srgb[3] = {0.8, 0.6, 0.3};
    double albedo[3];
    for (int c = 0; c < 3; ++c) albedo[c] = nacre_srgb_decode(srgb[c]);
    cr_write_file("lambert.json", "{ \"nacre\": 1, \"name\": \"lambert\", \"ambient\": 0, \"specular\": 0,\n"
                               "  \"layers\": [ { \"base\": [0.8, 0.6, 0.3] } ] }\n");
    cr_write_file("white.json", "{ \"nacre\": 1, \"name\": \"white\", \"ambient\": 0,\n"
                             "  \"layers\": [ { \"base\": [1, 1, 1] } ] }\n");
    /* Light yaw, pitch: N.L = cos(pitch) cos(yaw) for the plane's normal +Z. */
    static const struct { const char *mat, *light; double yaw, pitch; } cases[] = {
        {"white.json", "0,0", 0, 0}, {"lambert.json", "35,40", 35, 40}, {"lambert.json", "-60,10", -60, 10}};
    const double DEG = 3.14159265358979323846 / 180;
    for (int k = 0; k < 3; ++k) {
        bool white = cases[k].mat[0] == 'w';
        double nl = cos(cases[k].pitch * DEG) * cos(cases[k].yaw * DEG);
        char args[4096];
        snprintf(args, sizeof args, "render '%s' --mesh plane --size 48x48 --view 20,15 --light %s -o '%s'",
                 cr_in_dir(cases[k].mat), cases[k].light, cr_in_dir("n.exr"));
        CHECK(cr_run("", args) == 0);
        snprintf(args, sizeof args, "phys '%s' --size 48x48 --view 20,15 --light %s --filter point --samples 4 --max-samples 16 -o '%s' --cache '%s'",
                 cr_in_dir(cases[k].mat), cases[k].light, cr_in_dir("p.exr"), cr_in_dir("cache"));
        CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
        nacre_image n = {0}, p = {0};
        if (!cr_read_image("n.exr", &n) || !cr_read_image("p.exr", &p)) continue;
        for (int c = 0; c < 3; ++c) {
            double want = (white ? 1.0 : albedo[c]) * nl, mean, lo, hi;
            int count;
            /* nacre: half-float light maps and image (relative 2^-11), exact otherwise on a plane. */
            interior(&n, &p, &n, c, &mean, &lo, &hi, &count);
            fprintf(stderr, "%s light %s channel %d: want %.5f, nacre %.5f [%.5f, %.5f]", cases[k].mat,
                    cases[k].light, c, want, mean, lo, hi);
            CHECK(count > 200);
            CHECK_MSG(fabs(lo - want) <= 2e-3 * want + 1e-4 && fabs(hi - want) <= 2e-3 * want + 1e-4,
                      "nacre %s channel %d in [%.6f, %.6f], want %.6f", cases[k].mat, c, lo, hi, want);
            /* Cycles: the direct light of a sun on a lone plane has no noise; bounces leave to a
             * black sky. The image is half float too. */
            interior(&n, &p, &p, c, &mean, &lo, &hi, &count);
            fprintf(stderr, ", Cycles %.5f [%.5f, %.5f]\n", mean, lo, hi);
            CHECK_MSG(fabs(lo - want) <= 2e-3 * want + 1e-4 && fabs(hi - want) <= 2e-3 * want + 1e-4,
                      "Cycles %s channel %d in [%.6f, %.6f], want %.6f", cases[k].mat, c, lo, hi, want);
        }
        nacre_image_free(&n);
        nacre_image_free(&p);
    }
}

/* (d) Interreflection (docs/physics.md, "Model changes measured"): two white sheets of opacity
 * 0.5 with the view falloff out of the way, as Cycles sees them at 2/3 (the adding equations);
 * nacre with `interreflection` on matches, off is 1/24 low (single scattering), at two views. */
static void test_interreflection(void)
{
    static const char *const views[] = {"0,0", "45,0"};
    for (int v = 0; v < 2; ++v) {
        char args[4096];
        snprintf(args, sizeof args, "phys tests/data/model/interrefl_white2_on_vacuum.json --mesh plane --size 32x32 --view %s "
                 "--light 0,0 --filter point --samples 16 --max-samples 512 --tolerance 0.004 -o '%s' --cache '%s'",
                 views[v], cr_in_dir("p.exr"), cr_in_dir("cache"));
        CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
        nacre_image p = {0};
        if (!cr_read_image("p.exr", &p)) continue;
        for (int on = 0; on <= 1; ++on) {
            snprintf(args, sizeof args, "render tests/data/model/interrefl_white2_%s_vacuum.json --mesh plane --size 32x32 "
                     "--view %s --light 0,0 -o '%s'", on ? "on" : "off", views[v], cr_in_dir("n.exr"));
            CHECK(cr_run("", args) == 0);
            nacre_image n = {0};
            if (!cr_read_image("n.exr", &n)) continue;
            double sum = 0, mn = 0, mp = 0;
            int count = 0;
            for (int y = 1; y < n.height - 1; ++y)
                for (int x = 1; x < n.width - 1; ++x) {
                    if (!covered(&n, x, y) || !covered(&p, x, y) || on_edge(&n, x, y) || on_edge(&p, x, y)) continue;
                    for (int c = 0; c < 3; ++c) {
                        double a = n.rgba[4 * ((size_t)y * n.width + x) + c], b = p.rgba[4 * ((size_t)y * p.width + x) + c];
                        sum += (a - b) * (a - b), mn += a, mp += b;
                    }
                    ++count;
                }
            double rms = count ? sqrt(sum / (3.0 * count)) : INFINITY;
            mn /= 3.0 * count, mp /= 3.0 * count;
            fprintf(stderr, "interreflection %s, view %s: nacre %.4f, Cycles %.4f, RMS %.4f over %d px\n", on ? "on" : "off",
                    views[v], mn, mp, rms, count);
            CHECK(count > 100);
            CHECK_MSG(fabs(mp - 2.0 / 3.0) < 0.01, "Cycles %.4f, the adding equations 2/3", mp);
            /* Measured: on 0.0052 and 0.0053 (Cycles' noise at this tolerance), off 0.0418. */
            if (on) CHECK_MSG(rms < 0.012, "interreflection on: RMS %.4f against Cycles", rms);
            else CHECK_MSG(rms > 0.03 && mn < mp - 0.03, "interreflection off: RMS %.4f, nacre %.4f, Cycles %.4f", rms, mn, mp);
            nacre_image_free(&n);
        }
        nacre_image_free(&p);
    }
}

/* Unpolarized reflectance of a smooth dielectric of index n at cosine c, from outside. */
static double fresnel(double c, double n)
{
    double g = sqrt(n * n - 1 + c * c), a = (g - c) / (g + c), b = (c * (g + c) - 1) / (c * (g - c) + 1);
    return 0.5 * a * a * (1 + b * b);
}

/* (b') The interface ("ior"): an opaque Lambertian of albedo rho just under a smooth boundary of
 * index n, light and view along the normal. Light path theory gives (1 - F_0)^2 rho / (n^2 (1 -
 * rho r_i)): the boundary lets 1 - F_0 in and out, the radiance leaving is 1 / n^2 of that inside,
 * and r_i = 1 - (1 - r_e) / n^2 of the diffuse light is sent back down (r_e: F over the cosine-
 * weighted hemisphere). nacre with "fresnel" closes its stack so (shaders/interface.glsl): both
 * give the same closed form. */
static void test_interface_known(void)
{
    const double n = 1.5, rho = nacre_srgb_decode(0.735);
    cr_write_file("glass.json", "{ \"nacre\": 1, \"name\": \"glass\", \"ambient\": 0, \"ior\": 1.5, \"fresnel\": true,\n"
                             "  \"layers\": [ { \"base\": [0.735, 0.735, 0.735] } ] }\n");
    double re = 0;
    const int steps = 20000;
    for (int i = 0; i < steps; ++i) {
        double t = (i + 0.5) / steps * 1.5707963267948966;
        re += fresnel(cos(t), n) * 2 * cos(t) * sin(t) * (1.5707963267948966 / steps);
    }
    const double ri = 1 - (1 - re) / (n * n), f0 = fresnel(1, n);
    const double want_phys = (1 - f0) * (1 - f0) * rho / (n * n * (1 - rho * ri)), want_nacre = want_phys;
    char args[4096];
    snprintf(args, sizeof args, "render '%s' --mesh plane --size 32x32 --view 0,0 --light 0,0 -o '%s'", cr_in_dir("glass.json"),
             cr_in_dir("gn.exr"));
    CHECK(cr_run("", args) == 0);
    snprintf(args, sizeof args, "phys '%s' --size 32x32 --view 0,0 --light 0,0 --filter point --samples 16 --max-samples 64 -o '%s' --cache '%s'",
             cr_in_dir("glass.json"), cr_in_dir("gp.exr"), cr_in_dir("cache"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    nacre_image a = {0}, b = {0};
    if (!cr_read_image("gn.exr", &a) || !cr_read_image("gp.exr", &b)) return;
    double mean, lo, hi;
    int count;
    interior(&a, &b, &a, 1, &mean, &lo, &hi, &count);
    fprintf(stderr, "interface n %.2g rho %.4f: nacre %.5f (want %.5f)", n, rho, mean, want_nacre);
    CHECK(count > 200);
    /* The corners see the boundary 20 degrees off the normal, where F is 4e-4 higher. */
    CHECK_MSG(fabs(mean - want_nacre) <= 2e-3, "nacre with fresnel: %.5f, want %.5f", mean, want_nacre);
    interior(&a, &b, &b, 1, &mean, &lo, &hi, &count);
    fprintf(stderr, ", Cycles %.5f (want %.5f)\n", mean, want_phys);
    /* Path traced, 64 samples: the mean of some 700 pixels is good to well under 1 %. */
    CHECK_MSG(fabs(mean - want_phys) <= 0.02 * want_phys, "Cycles under the interface: %.5f, want %.5f", mean, want_phys);
    nacre_image_free(&a);
    nacre_image_free(&b);
}

/* "phys: N samples, change C" lines of dir/err, in order. */
static int rounds(int *samples, double *change, int max)
{
    char *e = cr_slurp("err"), *line = e;
    int n = 0;
    while (line && *line && n < max) {
        if (sscanf(line, "phys: %d samples, change %lf", &samples[n], &change[n]) == 2 ||
            (sscanf(line, "phys: %d samples, change inf", &samples[n]) == 1 && (change[n] = INFINITY, 1))) {
            ++n;
        }
        line = strchr(line, '\n');
        if (line) ++line;
    }
    return n;
}

static bool same_bytes(const char *a, const char *b)
{
    FILE *fa = fopen(cr_in_dir(a), "rb"), *fb = fopen(cr_in_dir(b), "rb");
    bool same = fa && fb;
    for (int ca = 0, cb = 0; same && ca != EOF;) {
        ca = fgetc(fa), cb = fgetc(fb);
        same = ca == cb;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* `nacre phys MAT --medium MEDIUM` face on at 32 x 32 into OUT: each channel's mean over the 8 x 8
 * pixels at the centre into mean; false when it failed. */
static bool medium_centre(const char *mat, const char *medium, const char *out, double mean[3])
{
    char args[4096];
    snprintf(args, sizeof args, "phys '%s' --size 32x32 --view 0,0 --light 0,0 --medium '%s' --samples 8 "
             "--max-samples 64 --tolerance 0.004 -o '%s' --cache '%s'", cr_in_dir(mat), medium, cr_in_dir(out),
             cr_in_dir("cache"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    nacre_image p = {0};
    if (!cr_read_image(out, &p)) return false;
    for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int y = 12; y < 20; ++y)
            for (int x = 12; x < 20; ++x) sum += p.rgba[4 * ((size_t)y * p.width + x) + c];
        mean[c] = sum / 64;
    }
    nacre_image_free(&p);
    return true;
}

/* (c) A small noisy scene (a half-clear sheet over a coloured one, under a sky): the samples
 * double from --samples until a doubling changes the image by less than the tolerance; a second
 * run is a cache hit without Blender, byte for byte the same image; another light renders anew. */
/* (f) A medium per channel (--medium S,A with A as R/G/B): a clear surface over a white floor
 * 1 mm down, the gap absorbing 0.2, 0.5 and 1.2 per mm and scattering nothing; light and view
 * along the normal, so the floor shows exp(-2 mm x A) per channel (near the image centre, where
 * the view is within 5 degrees of the normal: paths longer by under 0.4%). */
static void test_medium_channels(void)
{
    cr_write_file("absorb.json", "{ \"nacre\": 1, \"name\": \"absorb\", \"ambient\": 0, \"units\": \"mm\",\n"
                                 "  \"layers\": [ { \"base\": [0, 0, 0], \"opacity\": 0 },\n"
                                 "              { \"base\": [1, 1, 1], \"depth\": 1 } ] }\n");
    /* The same with the clear surface tinted as a material standing for that gap's absorption
     * would be (tint 0.3 sRGB: 0.073 linear both ways): --medium stands for it, so the floor
     * shows exp(-2 mm x A) alone, where counting both would leave 0.073 of it (issue 23). */
    cr_write_file("absorb_tinted.json", "{ \"nacre\": 1, \"name\": \"absorb\", \"ambient\": 0, \"units\": \"mm\",\n"
                                        "  \"layers\": [ { \"base\": [0, 0, 0], \"opacity\": 0, \"tint\": [0.3, 0.3, 0.3] },\n"
                                        "              { \"base\": [1, 1, 1], \"depth\": 1 } ] }\n");
    static const double A[3] = {0.2, 0.5, 1.2};
    for (int tinted = 0; tinted <= 1; ++tinted) {
        double mean[3];
        if (!medium_centre(tinted ? "absorb_tinted.json" : "absorb.json", "0,0.2/0.5/1.2", "a.exr", mean)) return;
        for (int c = 0; c < 3; ++c) {
            double want = exp(-2 * A[c]);
            fprintf(stderr, "medium%s channel %d: Cycles %.4f, exp(-2 mm x %.1f) = %.4f\n", tinted ? ", tinted sheet," : "",
                    c, mean[c], A[c], want);
            CHECK_MSG(fabs(mean[c] / want - 1) < 0.02, "%s channel %d: %.4f, want %.4f", tinted ? "tinted (counted twice?)" : "",
                      c, mean[c], want);
        }
    }
    /* Two media top down (epidermis over dermis, in form): 0.4 mm absorbing A1 over 0.6 mm
     * absorbing A2, so the floor shows exp(-2 (0.4 A1 + 0.6 A2)) per channel. */
    double mean[3];
    if (!medium_centre("absorb.json", "0,1/0.2/0@0.4;0,0/0.5/1", "a2.exr", mean)) return;
    static const double A1[3] = {1, 0.2, 0}, A2[3] = {0, 0.5, 1};
    for (int c = 0; c < 3; ++c) {
        double want = exp(-2 * (0.4 * A1[c] + 0.6 * A2[c]));
        fprintf(stderr, "two media, channel %d: Cycles %.4f, want %.4f\n", c, mean[c], want);
        CHECK_MSG(fabs(mean[c] / want - 1) < 0.02, "two media, channel %d: %.4f, want %.4f", c, mean[c], want);
    }
    char args[4096];
    /* Media above the last that fill the depth leave it no room: refused, saying so. */
    snprintf(args, sizeof args, "phys '%s' --medium '0,1@1;0,1' --cache '%s' -o '%s'", cr_in_dir("absorb.json"),
             cr_in_dir("cache"), cr_in_dir("a3.exr"));
    CHECK(cr_run("", args) != 0);
    CHECK_STR_CONTAINS(cr_slurp("err"), "the last medium would have no room");
    /* The syntax, refused with the form it wants. */
    snprintf(args, sizeof args, "phys '%s' --medium 1/2,0", cr_in_dir("absorb.json"));
    CHECK(cr_run("", args) == 2);
    CHECK_STR_CONTAINS(cr_slurp("err"), "--medium wants SCATTER,ABSORB[,G][@THICKNESS];...: per mm, each a number or R/G/B");
}

static void test_convergence(void)
{
    cr_write_file("two.json", "{ \"nacre\": 1, \"name\": \"two\", \"ambient\": 0.5,\n"
                           "  \"layers\": [ { \"base\": [0.9, 0.9, 0.9], \"opacity\": 0.5 },\n"
                           "              { \"base\": [0.8, 0.2, 0.1], \"depth\": 2 } ] }\n");
    char args[4096];
    const double tol = 4e-3;
    snprintf(args, sizeof args, "phys '%s' --size 32x32 --view 0,30 --samples 2 --tolerance %g -o '%s' --cache '%s'",
             cr_in_dir("two.json"), tol, cr_in_dir("c1.png"), cr_in_dir("cache"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    int s[32];
    double ch[32];
    int n = rounds(s, ch, 32);
    fprintf(stderr, "%s", cr_slurp("err"));
    CHECK_MSG(n >= 3, "%d rounds", n);
    for (int i = 0; i < n; ++i) {
        CHECK_MSG(s[i] == 2 << i, "round %d: %d samples", i, s[i]);
        /* Every round but the last was over the tolerance; the last is under it. */
        CHECK_MSG(i == n - 1 ? ch[i] < tol : ch[i] >= tol, "round %d: change %g", i, ch[i]);
    }
    char want[64];
    snprintf(want, sizeof want, "Cycles %d samples", n ? s[n - 1] : -1);
    CHECK_STR_CONTAINS(cr_slurp("out"), want);
    CHECK(strstr(cr_slurp("out"), "from the cache") == NULL);

    double t0 = nt_now_s();
    snprintf(args, sizeof args, "phys '%s' --size 32x32 --view 0,30 --samples 2 --tolerance %g -o '%s' --cache '%s'",
             cr_in_dir("two.json"), tol, cr_in_dir("c2.png"), cr_in_dir("cache"));
    /* The cache answers without Blender: PATH has none now. */
    CHECK_MSG(cr_run("PATH=/nonexistent", args) == 0, "%s", cr_slurp("err"));
    double hit_s = nt_now_s() - t0;
    CHECK_STR_CONTAINS(cr_slurp("out"), "from the cache");
    CHECK_STR_CONTAINS(cr_slurp("out"), want);
    /* Blender could not have run (no PATH): the time is printed, not asserted (a loaded machine). */
    fprintf(stderr, "a cache hit took %.2f s\n", hit_s);
    /* PNG: the EXR writer stamps the time of writing into its header. */
    CHECK(same_bytes("c1.png", "c2.png"));

    snprintf(args, sizeof args, "phys '%s' --size 32x32 --view 0,30 --light 10,60 --samples 2 --tolerance %g -o '%s' --cache '%s'",
             cr_in_dir("two.json"), tol, cr_in_dir("c3.png"), cr_in_dir("cache"));
    CHECK_MSG(cr_run("PATH=/nonexistent", args) == 1, "another light came from the cache");
}

/* (d) No Blender: a clear error, exit 1, no image; a failing one: its last lines quoted. These
 * need no Blender. */
static void test_blender_missing(void)
{
    cr_write_file("m.json", "{ \"nacre\": 1, \"name\": \"m\", \"layers\": [ { \"base\": [1, 1, 1] } ] }\n");
    char args[4096];
    snprintf(args, sizeof args, "phys '%s' --size 16x16 -o '%s' --cache '%s'", cr_in_dir("m.json"), cr_in_dir("m.png"),
             cr_in_dir("cache-missing"));
    CHECK(cr_run("NACRE_BLENDER= PATH=/nonexistent", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "nacre: phys: Blender not found: no \"blender\" on PATH");
    CHECK_STR_CONTAINS(cr_slurp("err"), "apt-get install blender");
    CHECK(access(cr_in_dir("m.png"), F_OK) != 0);

    cr_write_file("fake-blender", "#!/bin/sh\necho 'Blender 0.0 (fake)'\necho 'Error: out of cheese' >&2\nexit 3\n");
    chmod(cr_in_dir("fake-blender"), 0755);
    snprintf(args, sizeof args, "phys '%s' --size 16x16 -o '%s' --cache '%s' --blender '%s'", cr_in_dir("m.json"),
             cr_in_dir("m.png"), cr_in_dir("cache-missing"), cr_in_dir("fake-blender"));
    CHECK(cr_run("", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "Blender failed (");
    CHECK_STR_CONTAINS(cr_slurp("err"), "exit status 3); its last lines:");
    CHECK_STR_CONTAINS(cr_slurp("err"), "  | Error: out of cheese");
    CHECK(access(cr_in_dir("m.png"), F_OK) != 0);
    /* A depth the sphere's curvature cannot hold (its radius is 100 mm, the sheets would fold)
     * is refused before any rendering. */
    cr_write_file("deep.json", "{ \"nacre\": 1, \"name\": \"deep\", \"units\": \"mm\", \"layers\": [ { \"base\": [1, 1, 1], "
                               "\"opacity\": 0.5 }, { \"base\": [1, 1, 1], \"depth\": 60 } ] }\n");
    snprintf(args, sizeof args, "phys '%s' --mesh sphere -o '%s' --cache '%s' --blender '%s'", cr_in_dir("deep.json"),
             cr_in_dir("m.png"), cr_in_dir("cache-missing"), cr_in_dir("fake-blender"));
    CHECK(cr_run("", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "mesh \"sphere\": the deepest layer, 60 mm down, is more than 0.5 of the mesh's "
                                        "smallest radius of curvature, 100 mm");
    CHECK_STR_CONTAINS(cr_slurp("err"), "the physical scene stops at 50 mm here");
    CHECK(access(cr_in_dir("m.png"), F_OK) != 0);
}

/* (g) The sphere (docs/physics.md, section 1: curved meshes): the quadrant texture on one opaque
 * layer gives nacre's silhouette pixel for pixel and its colours; an opaque Lambertian under a
 * light of intensity 1 gives nacre's albedo x N.L pixel by pixel (the sheets are shaded by the
 * mesh's own normals, not its facets), where N.L spans most of [0, 1] over the sphere; and so
 * do the cube and the heart. */
static void test_sphere(void)
{
    write_quadrants();
    cr_write_file("quad.json", "{ \"nacre\": 1, \"name\": \"quad\", \"ambient\": 0,\n"
                            "  \"layers\": [ { \"base\": \"quadrants.png\" } ] }\n");
    cr_write_file("lambert.json", "{ \"nacre\": 1, \"name\": \"lambert\", \"ambient\": 0, \"specular\": 0,\n"
                               "  \"layers\": [ { \"base\": [0.8, 0.6, 0.3] } ] }\n");
    /* The cube and the heart once each, Lambertian: per-face normals across the UV seams, and a
     * surface of changing curvature. */
    static const char *const views[] = {"0,0", "30,20", "-50,-35", "30,20", "0,0"};
    static const char *const meshes[] = {"sphere", "sphere", "sphere", "cube", "heart"};
    for (int v = 0; v < 5; ++v) {
        for (int lambert = v < 3 ? 0 : 1; lambert <= 1; ++lambert) {
            const char *mat = lambert ? "lambert.json" : "quad.json", *light = lambert ? (v == 4 ? "10,20" : "35,40") : "0,0";
            char args[4096];
            snprintf(args, sizeof args, "render '%s' --mesh %s --size 40x40 --view %s --light %s -o '%s'", cr_in_dir(mat),
                     meshes[v], views[v], light, cr_in_dir("n.exr"));
            CHECK(cr_run("", args) == 0);
            snprintf(args, sizeof args, "phys '%s' --mesh %s --size 40x40 --view %s --light %s --filter point --samples 4 --max-samples 4 "
                     "-o '%s' --cache '%s'", cr_in_dir(mat), meshes[v], views[v], light, cr_in_dir("p.exr"), cr_in_dir("cache"));
            CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
            nacre_image n = {0}, p = {0};
            if (!cr_read_image("n.exr", &n) || !cr_read_image("p.exr", &p)) continue;
            match mt = compare(&n, &p, lambert ? 0.01f : 0.05f);
            int inside = mt.inside, differ = mt.differ, off_edge = mt.off_edge, bad = mt.bad, count = mt.count;
            double rms = mt.rms, lo = mt.lo, hi = mt.hi;
            fprintf(stderr, "%s %s view %s: %d covered, %d differ in coverage (%d off the edge); inside %d px, RMS %.5f, "
                    "%d differ, Cycles red in [%.3f, %.3f]\n", meshes[v], mat, views[v], inside, differ, off_edge, count, rms, bad, lo, hi);
            CHECK(inside > 400);
            /* Silhouette pixels only, and few: 0 to 2 were seen of some 100 on the edge. */
            CHECK_MSG(off_edge == 0 && differ <= 4, "view %s: %d differ, %d off the edge", views[v], differ, off_edge);
            if (lambert) {
                /* Measured: RMS 0.0001 to 0.0006 (half-float light maps and images); on the cube one
                 * pixel whose centre lies on a crease, where each renderer may pick the other face;
                 * on the heart 0.0029 with 3 pixels over 0.01, all just inside the silhouette where
                 * it is seen grazing (0.0003 without the 2-pixel band that phys_diff leaves out). */
                bool heart = v == 4;
                CHECK_MSG(rms < (heart ? 5e-3 : 2e-3) && bad <= (heart ? count / 100 : v == 3),
                          "Lambertian %s, view %s: RMS %.5f, %d pixels off by over 0.01", meshes[v], views[v], rms, bad);
                /* The cube's three faces are three shades; the curved meshes' shading spans them. */
                CHECK_MSG(v == 3 || hi - lo > 0.3, "the %s's shading spans [%.3f, %.3f] only", meshes[v], lo, hi);
            } else {
                /* The quadrant seams cross the sphere's face (up to 9% of its pixels were seen to
                 * differ, all on them); a flipped or shifted UV would swap half the colours. */
                CHECK_MSG(count > 0 && bad <= count / 5, "view %s: %d of %d inner colours differ", views[v], bad, count);
            }
            nacre_image_free(&n);
            nacre_image_free(&p);
        }
    }
}

/* (i) The cube's sheets stay closed at its creases (docs/physics.md, section 1): a clear outer
 * sheet over an opaque one 8 mm in is a smaller cube, 144 mm on a side where the mesh is 160.
 * Face on, 360 mm from the centre, its front face is then 0.9 x 280 / 288 of the mesh's across,
 * 0.766 of its area; from (30, 20) every row of it is without a gap. Faces moved along their
 * own normals would cross at the edges and keep the mesh's silhouette there. */
static void test_cube_sheets(void)
{
    cr_write_file("outer.json", "{ \"nacre\": 1, \"name\": \"outer\", \"layers\": [ { \"base\": [0.5, 0.5, 0.5] } ] }\n");
    cr_write_file("inner.json", "{ \"nacre\": 1, \"name\": \"inner\", \"units\": \"mm\", \"layers\": [ { \"base\": [0, 0, 0], "
                                "\"opacity\": 0 }, { \"base\": [0.5, 0.5, 0.5], \"depth\": 8 } ] }\n");
    static const char *const views[] = {"0,0", "30,20"};
    for (int v = 0; v < 2; ++v) {
        int cover[2] = {0, 0}, gaps = 0;
        for (int k = 0; k < 2; ++k) {
            char args[4096];
            snprintf(args, sizeof args, "phys '%s' --mesh cube --size 40x40 --view %s --filter point --samples 4 --max-samples 4 -o '%s' "
                     "--cache '%s'", cr_in_dir(k ? "inner.json" : "outer.json"), views[v], cr_in_dir("c.exr"), cr_in_dir("cache"));
            CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
            nacre_image p = {0};
            if (!cr_read_image("c.exr", &p)) return;
            for (int y = 0; y < p.height; ++y) {
                int first = -1, last = -1, row = 0;
                for (int x = 0; x < p.width; ++x)
                    if (covered(&p, x, y)) row++, last = x, first = first < 0 ? x : first;
                cover[k] += row;
                gaps += row > 0 && last - first + 1 != row;
            }
            nacre_image_free(&p);
        }
        double ratio = cover[0] ? (double)cover[1] / cover[0] : 0;
        fprintf(stderr, "cube, view %s: the sheet 8 mm in covers %d px, the mesh %d: %.3f; %d rows with a gap\n", views[v],
                cover[1], cover[0], ratio, gaps);
        CHECK(cover[0] > 800);
        CHECK_MSG(gaps == 0, "view %s: %d rows of the cubes' silhouettes have gaps", views[v], gaps);
        /* Measured face on 0.790 (32 pixels across against 36; 31.5 expected), from (30, 20)
         * 0.848. Faces that kept their size would cover 0.945 face on. */
        if (v == 0) CHECK_MSG(ratio > 0.70 && ratio < 0.83, "face on, the inner cube covers %.3f of the outer's", ratio);
        else CHECK_MSG(ratio < 0.9, "view %s: the inner cube covers %.3f of the outer's", views[v], ratio);
    }
}

/* (h) The medium on a closed mesh is a shell between the sheets (docs/physics.md, section 1): a
 * clear outer sheet over a white one 1 mm in, the gap absorbing 0.2, 0.5 and 1.2 per mm, seen and
 * lit along the normal at the sphere's centre, shows exp(-2 mm x A) per channel against the same
 * scene without the medium (the four pixels within 4 degrees of the centre's normal: the paths
 * are longer by under 0.3%). A shell turned inside out, left open or missing would absorb all
 * or nothing. The material's own gap medium (layer key sigma_a) gives the same, and it with
 * --medium as well is refused. */
static void test_sphere_medium(void)
{
    cr_write_file("absorb.json", "{ \"nacre\": 1, \"name\": \"absorb\", \"ambient\": 0, \"units\": \"mm\",\n"
                                 "  \"layers\": [ { \"base\": [0, 0, 0], \"opacity\": 0 },\n"
                                 "              { \"base\": [1, 1, 1], \"depth\": 1 } ] }\n");
    /* The same absorption as the material's own gap medium (sigma_a per mm), the third render. */
    cr_write_file("absorb_gap.json", "{ \"nacre\": 1, \"name\": \"absorb\", \"ambient\": 0, \"units\": \"mm\",\n"
                                     "  \"layers\": [ { \"base\": [0, 0, 0], \"opacity\": 0 },\n"
                                     "              { \"base\": [1, 1, 1], \"depth\": 1, \"sigma_a\": [0.2, 0.5, 1.2] } ] }\n");
    nacre_image p[3] = {{0}, {0}, {0}};
    for (int k = 0; k < 3; ++k) {
        char args[4096];
        snprintf(args, sizeof args, "phys '%s' --mesh sphere --size 32x32 --view 0,0 --light 0,0 %s --samples 8 "
                 "--max-samples 64 --tolerance 0.004 -o '%s' --cache '%s'", cr_in_dir(k == 2 ? "absorb_gap.json" : "absorb.json"),
                 k == 1 ? "--medium 0,0.2/0.5/1.2" : "", cr_in_dir("s.exr"), cr_in_dir("cache"));
        CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
        if (!cr_read_image("s.exr", &p[k])) return;
    }
    static const double A[3] = {0.2, 0.5, 1.2};
    for (int c = 0; c < 3; ++c) {
        double sum[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k)
            for (int y = 15; y < 17; ++y)
                for (int x = 15; x < 17; ++x) sum[k] += p[k].rgba[4 * ((size_t)y * p[k].width + x) + c];
        double want = exp(-2 * A[c]);
        fprintf(stderr, "sphere medium channel %d: Cycles %.4f (--medium), %.4f (sigma_a) of the clear scene's %.4f, "
                "exp(-2 mm x %.1f) = %.4f\n", c, sum[1] / sum[0], sum[2] / sum[0], sum[0] / 4, A[c], want);
        CHECK(sum[0] / 4 > 0.9);
        CHECK_MSG(fabs(sum[1] / sum[0] / want - 1) < 0.01, "channel %d: %.4f, want %.4f", c, sum[1] / sum[0], want);
        CHECK_MSG(fabs(sum[2] / sum[0] / want - 1) < 0.01, "sigma_a channel %d: %.4f, want %.4f", c, sum[2] / sum[0], want);
    }
    for (int k = 0; k < 3; ++k) nacre_image_free(&p[k]);
    /* Both media in one gap: refused, nothing rendered. */
    char args[4096];
    snprintf(args, sizeof args, "phys '%s' --mesh sphere --size 32x32 --medium 0,1 -o '%s' --cache '%s'",
             cr_in_dir("absorb_gap.json"), cr_in_dir("both.exr"), cr_in_dir("cache"));
    CHECK(cr_run("", args) != 0);
    CHECK_STR_CONTAINS(cr_slurp("err"), "gives its gaps a medium (sigma_a, sigma_s) and --medium fills them too");
}

/* An RGBA base map under a constant opacity: its colour is the sheet's colour whatever its
 * alpha (nacre reads base and alpha apart; Cycles premultiplied them until the script said
 * otherwise: grey 200 at alpha 64 gave 0.032). Face on, light along the normal, ambient 0: the
 * plane shows the map's colour, decoded. */
static void test_base_alpha(void)
{
    enum { S = 8 };
    static float px[S * S * 4];
    const double grey = nacre_srgb_decode(200 / 255.0);
    for (int i = 0; i < S * S; ++i) px[4 * i] = px[4 * i + 1] = px[4 * i + 2] = (float)grey, px[4 * i + 3] = 64 / 255.0f;
    nacre_image img = {S, S, px};
    nacre_error err = {0};
    CHECK_MSG(nacre_image_write(cr_in_dir("grey_a64.png"), &img, &err) == NACRE_OK, "%s", err.message);
    cr_write_file("rgba.json", "{ \"nacre\": 1, \"name\": \"rgba\", \"ambient\": 0,\n"
                               "  \"layers\": [ { \"base\": \"grey_a64.png\", \"opacity\": 1 } ] }\n");
    char args[4096];
    snprintf(args, sizeof args, "phys '%s' --size 16x16 --view 0,0 --light 0,0 --samples 16 --max-samples 64 -o '%s' --cache '%s'",
             cr_in_dir("rgba.json"), cr_in_dir("rgba.exr"), cr_in_dir("cache"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    nacre_image p = {0};
    if (!cr_read_image("rgba.exr", &p)) return;
    const float *c = p.rgba + 4 * (8 * 16 + 8);
    printf("RGBA base map, constant opacity: Cycles %.4f %.4f %.4f, the map's colour %.4f\n", c[0], c[1], c[2], grey);
    for (int k = 0; k < 3; ++k) CHECK_MSG(fabs(c[k] / grey - 1) < 0.02, "channel %d: %.4f, want %.4f", k, c[k], grey);
    nacre_image_free(&p);
}

/* --compare: nacre's image of one Lambertian against the reference of another of a different
 * colour. Both are exact on the plane (test_known_answer), so each channel's gain is the ratio of
 * the albedos and nothing is left after it; the display metrics see the difference. */
static void test_compare(void)
{
    cr_write_file("warm.json", "{ \"nacre\": 1, \"name\": \"warm\", \"ambient\": 0, \"layers\": [ { \"base\": [0.8, 0.6, 0.3] } ] }\n");
    cr_write_file("grey.json", "{ \"nacre\": 1, \"name\": \"grey\", \"ambient\": 0, \"layers\": [ { \"base\": [0.6, 0.6, 0.6] } ] }\n");
    char args[4096];
    snprintf(args, sizeof args, "render '%s' --mesh plane --size 24x24 --view 0,0 --light 0,0 -o '%s'", cr_in_dir("warm.json"),
             cr_in_dir("warm.exr"));
    CHECK(cr_run("", args) == 0);
    snprintf(args, sizeof args, "phys '%s' --size 24x24 --view 0,0 --light 0,0 --filter point --samples 16 --max-samples 64 -o '%s' --cache '%s' --compare '%s'",
             cr_in_dir("grey.json"), cr_in_dir("grey.exr"), cr_in_dir("cache"), cr_in_dir("warm.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    const char *out = cr_slurp("out"), *at = strstr(out, "against the reference: RMSE ");
    double rmse = 0, psnr = 0, clean = 0, noise = 1, g[3] = {0}, left = 1, spsnr = 0, de = 0;
    CHECK_MSG(at && sscanf(at, "against the reference: RMSE %lf (PSNR %lf dB), less the reference's noise %lf (noise %lf), "
                               "gains [%lf %lf %lf], RMSE after them %lf, sRGB PSNR %lf dB, CIEDE2000 %lf",
                           &rmse, &psnr, &clean, &noise, &g[0], &g[1], &g[2], &left, &spsnr, &de) == 10,
              "%s", out);
    /* The reference's noise (a few 1e-4 here) comes out in quadrature: just under the RMSE. */
    CHECK_MSG(noise < 0.01 && clean <= rmse && clean > sqrt(fmax(rmse * rmse - noise * noise, 0)) - 1e-4,
              "RMSE %.5f, less the noise %.5f (noise %.5f)", rmse, clean, noise);
    const double warm[3] = {0.8, 0.6, 0.3};
    for (int c = 0; c < 3; ++c) {
        double want = nacre_srgb_decode(0.6) / nacre_srgb_decode(warm[c]);
        CHECK_MSG(fabs(g[c] / want - 1) < 0.01, "channel %d: gain %.4f, the albedos' ratio %.4f", c, g[c], want);
    }
    printf("--compare: RMSE %.4f, after the gains %.5f, sRGB PSNR %.2f dB, CIEDE2000 %.2f\n", rmse, left, spsnr, de);
    CHECK(rmse > 0.1 && left < 0.005 && de > 5);
    /* A missing image is a clear failure. */
    snprintf(args, sizeof args, "phys '%s' --size 24x24 --view 0,0 --light 0,0 --filter point --samples 16 --max-samples 64 -o '%s' --cache '%s' --compare '%s'",
             cr_in_dir("grey.json"), cr_in_dir("grey.exr"), cr_in_dir("cache"), cr_in_dir("none.exr"));
    CHECK(cr_run("", args) == 1);
    CHECK_STR_CONTAINS(cr_slurp("err"), "phys: --compare:");
}

/* The RMSE `nacre phys ARGS --compare IMAGE` printed; NAN when it printed none. */
static double compare_rmse(const char *phys_args, const char *image)
{
    char args[16384];
    snprintf(args, sizeof args, "phys %s --cache '%s' -o '%s' --compare '%s'", phys_args, cr_in_dir("cache"),
             cr_in_dir("ref.exr"), cr_in_dir(image));
    if (cr_run("", args) != 0) {
        fprintf(stderr, "%s", cr_slurp("err"));
        return NAN;
    }
    const char *at = strstr(cr_slurp("out"), "against the reference: RMSE ");
    double rmse = NAN;
    if (!at || sscanf(at, "against the reference: RMSE %lf", &rmse) != 1) return NAN;
    return rmse;
}

/* (j) The pixel filter (docs/physics.md, section 5). The near-exact material of issue 23
 * (heart's textures in vacuum, no blur, no view falloff, interreflection on, no specular) on the
 * plane at 48 x 48: Cycles' box filter against nacre at --aa 16, the same one-pixel footprint,
 * within RMS 0.015. The point-sampled reference against nacre at one sample per pixel (which
 * filters its textures through mip maps where Cycles samples them at the pixel centre) has a
 * floor of its own several times that. nacre fit measures the same at either filter. */
static void test_near_exact(void)
{
    const char *mat = "tests/data/model/heart_exact.json";
    char args[4096];
    for (int box = 0; box <= 1; ++box) {
        snprintf(args, sizeof args, "render %s --mesh plane --size 48x48 --aa %d -o '%s'", mat, box ? 16 : 1,
                 cr_in_dir("n.exr"));
        CHECK(cr_run("", args) == 0);
        snprintf(args, sizeof args, "%s --size 48x48 --filter %s --samples 32 --max-samples 512 --tolerance 0.003", mat,
                 box ? "box" : "point");
        double rmse = compare_rmse(args, "n.exr");
        printf("near-exact heart, 48x48, %s: RMSE %.5f\n", box ? "box filter, nacre --aa 16" : "point-sampled, nacre --aa 1",
               rmse);
        /* Measured: box 0.0117 (64 samples), point 0.0489 (the issue saw 0.051). */
        if (box) CHECK_MSG(rmse <= 0.015, "box filter: RMSE %.5f, want <= 0.015", rmse);
        else CHECK_MSG(rmse > 0.03, "point-sampled: RMSE %.5f, the floor the filter removes is gone?", rmse);
        /* nacre fit renders nacre at its references' filter itself: the same error, from the same
         * cached reference (its scene is phys's), measured without fitting. */
        snprintf(args, sizeof args, "fit %s --size 48x48 --views 0,15 --lights 35,40 --check-views 0,15 --check-lights 35,40 "
                 "--filter %s --samples 32 --max-samples 512 --tolerance 0.003 --evals 0 --cache '%s'", mat,
                 box ? "box" : "point", cr_in_dir("cache"));
        CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
        const char *at = strstr(cr_slurp("out"), "fitted pairs:    RMS error ");
        double fit = NAN;
        CHECK_MSG(at && sscanf(at, "fitted pairs:    RMS error %lf", &fit) == 1, "%s", cr_slurp("out"));
        printf("  nacre fit --evals 0 at the same filter: RMS %.5f\n", fit);
        CHECK_MSG(fabs(fit - rmse) < 1e-4, "fit measured %.5f, phys --compare %.5f", fit, rmse);
    }
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_phys");
    cr_init("phys");
    NT_RUN(test_blender_missing);
    bool blender = cr_on_path("blender");
    if (blender) {
        NT_RUN(test_camera_match);
        NT_RUN(test_known_answer);
        NT_RUN(test_compare);
        NT_RUN(test_base_alpha);
        NT_RUN(test_interface_known);
        NT_RUN(test_convergence);
        NT_RUN(test_interreflection);
        NT_RUN(test_medium_channels);
        NT_RUN(test_sphere);
        NT_RUN(test_sphere_medium);
        NT_RUN(test_cube_sheets);
        NT_RUN(test_near_exact);
    } else {
        fprintf(stderr, "test_phys: no blender on PATH: the cases that render skip (tools/setup.sh installs it)\n");
    }
    int rc = cr_finish("test_phys", nt_finish("test_phys"));
    return rc == 0 && !blender ? 77 : rc;
}
