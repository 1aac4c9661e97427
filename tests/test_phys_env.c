/* nacre phys --env (docs/physics.md, "Environment"): a made HDRI holding one bright spot, on
 * Cycles' world with the same rotation and intensity convention as nacre's. Turned by
 * --env-rotation, the spot lands in the same pixel in nacre render, the CPU reference and Cycles:
 * seen in the background (--background env) and as the highlight it makes on a glossy sphere.
 * Skips (77) without Blender. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "nacre/image.h"
#include "testlib.h"

#define PI 3.14159265358979323846
#define W 64
#define H 48

/* Two spots in a dim sky: one for the background (yaw 185, pitch 4: turned 12 degrees it is 17
 * degrees left of the view axis, clear of the sphere), one for the highlight (yaw 33: turned, 45,
 * to the camera's right, so the sphere mirrors it right of its centre). */
static bool write_spots(const char *path)
{
    const int w = 720, h = 360;
    nacre_image img = {w, h, calloc((size_t)w * h * 4, sizeof(float))};
    if (!img.rgba) return false;
    const double spots[2][2] = {{185, 4}, {33, 0}};
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            double d[3], v = 0.02;
            nacre_env_direction((i + 0.5) / w, (j + 0.5) / h, 0, d);
            for (int k = 0; k < 2; ++k) {
                double s[3];
                nacre_env_direction(0.5 - spots[k][0] / 360, 0.5 - spots[k][1] / 180, 0, s);
                if (d[0] * s[0] + d[1] * s[1] + d[2] * s[2] > cos((k ? 5 : 2) * PI / 180)) v = k ? 400 : 20;
            }
            float *p = img.rgba + ((size_t)j * w + (size_t)i) * 4;
            p[0] = p[1] = p[2] = (float)v, p[3] = 1;
        }
    bool ok = nacre_image_write(path, &img, NULL) == NACRE_OK;
    nacre_image_free(&img);
    return ok;
}

/* The centroid of the pixels above half the peak of green, among those that `mask` (an image
 * without background: alpha is coverage) covers, or does not. */
static bool centroid(const nacre_image *img, const nacre_image *mask, bool covered, double *cx, double *cy)
{
    double peak = 0, sx = 0, sy = 0, n = 0;
    for (int i = 0; i < img->width * img->height; ++i)
        if ((mask->rgba[i * 4 + 3] > 0.5f) == covered && img->rgba[i * 4 + 1] > peak) peak = img->rgba[i * 4 + 1];
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            size_t i = (size_t)y * img->width + (size_t)x;
            if ((mask->rgba[i * 4 + 3] > 0.5f) == covered && img->rgba[i * 4 + 1] > 0.5 * peak) sx += x, sy += y, n += 1;
        }
    if (!(n > 0)) return false;
    *cx = sx / n, *cy = sy / n;
    return true;
}

static void test_spot_convention(void)
{
    CHECK(write_spots(cr_in_dir("spots.exr")));
    /* Glossy and dark: the highlight is the spot's mirror image, not the diffuse light. */
    cr_write_file("gloss.json", "{ \"nacre\": 1, \"name\": \"gloss\", \"ambient\": 0, \"lighting\": \"normal-taps\",\n"
                                "  \"specular\": { \"strength\": 1, \"power\": 200 },\n"
                                "  \"layers\": [ { \"base\": [0.05, 0.05, 0.05] } ] }\n");
    const char *common = "--mesh sphere --size 64x48 --view 0,0 --light 0,-89 --env-rotation 12";
    char args[4096];
    snprintf(args, sizeof args, "render '%s' %s --env '%s' --env-intensity 0.5 --background env -o '%s'",
             cr_in_dir("gloss.json"), common, cr_in_dir("spots.exr"), cr_in_dir("n.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    snprintf(args, sizeof args, "render '%s' %s --env '%s' --env-intensity 0.5 -o '%s'", cr_in_dir("gloss.json"), common,
             cr_in_dir("spots.exr"), cr_in_dir("t.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    snprintf(args, sizeof args, "ref '%s' %s --env '%s' --env-intensity 0.5 --tolerance 1e-2 -o '%s'", cr_in_dir("gloss.json"),
             common, cr_in_dir("spots.exr"), cr_in_dir("r.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    snprintf(args, sizeof args,
             "phys '%s' %s --env '%s' --env-intensity 0.5 --background env --samples 32 --max-samples 32 -o '%s' --cache '%s'",
             cr_in_dir("gloss.json"), common, cr_in_dir("spots.exr"), cr_in_dir("p.exr"), cr_in_dir("cache"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    /* n and p show the background; t (nacre without it) says which pixels the sphere covers. */
    nacre_image n = {0}, t = {0}, r = {0}, p = {0};
    if (!cr_read_image("n.exr", &n) || !cr_read_image("t.exr", &t) || !cr_read_image("r.exr", &r) ||
        !cr_read_image("p.exr", &p)) {
        CHECK(false);
        return;
    }
    /* The background spot: where the camera's projection puts yaw 197, pitch 4. */
    double want_x = W / 2.0 - 0.5 - tan(17 * PI / 180) / (tan(17.5 * PI / 180) * W / H) * W / 2.0;
    double bx[2] = {0}, by[2] = {0};
    CHECK(centroid(&n, &t, false, &bx[0], &by[0]) && centroid(&p, &t, false, &bx[1], &by[1]));
    printf("background spot: nacre (%.1f, %.1f), Cycles (%.1f, %.1f); the camera puts yaw 197 at x = %.1f\n", bx[0], by[0],
           bx[1], by[1], want_x);
    CHECK(fabs(bx[0] - bx[1]) <= 1 && fabs(by[0] - by[1]) <= 1);
    CHECK(fabs(bx[0] - want_x) <= 1.5 && by[0] < H / 2.0 - 0.5);
    /* The highlight on the sphere: the same pixel in all three, right of the centre. */
    double hx[3] = {0}, hy[3] = {0};
    CHECK(centroid(&t, &t, true, &hx[0], &hy[0]) && centroid(&r, &t, true, &hx[1], &hy[1]) && centroid(&p, &t, true, &hx[2], &hy[2]));
    printf("highlight: nacre (%.1f, %.1f), reference (%.1f, %.1f), Cycles (%.1f, %.1f)\n", hx[0], hy[0], hx[1], hy[1], hx[2],
           hy[2]);
    for (int k = 1; k < 3; ++k) CHECK(fabs(hx[k] - hx[0]) <= 1 && fabs(hy[k] - hy[0]) <= 1);
    CHECK(hx[0] > W / 2.0 + 2);
    nacre_image_free(&n), nacre_image_free(&t), nacre_image_free(&r), nacre_image_free(&p);
    /* Refusals: a colour background, an env background without --env, a missing file. */
    snprintf(args, sizeof args, "phys '%s' --background 1,1,1 -o '%s'", cr_in_dir("gloss.json"), cr_in_dir("x.exr"));
    CHECK(cr_run("", args) == 2);
    snprintf(args, sizeof args, "phys '%s' --background env -o '%s'", cr_in_dir("gloss.json"), cr_in_dir("x.exr"));
    CHECK(cr_run("", args) == 2);
    snprintf(args, sizeof args, "phys '%s' --env '%s' -o '%s'", cr_in_dir("gloss.json"), cr_in_dir("none.exr"), cr_in_dir("x.exr"));
    CHECK(cr_run("", args) == 1);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_phys_env");
    cr_init("phys_env");
    bool blender = cr_on_path("blender");
    if (blender) NT_RUN(test_spot_convention);
    else fprintf(stderr, "test_phys_env: no blender on PATH: skipped (tools/setup.sh installs it)\n");
    int rc = cr_finish("test_phys_env", nt_finish("test_phys_env"));
    return rc == 0 && !blender ? 77 : rc;
}
