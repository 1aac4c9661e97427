/* nacre phys --ground and --scene-out (docs/physics.md, "Ground"): a sphere over a level
 * Lambertian floor, lit from the right and above. In Cycles (--ground) and in nacre's scene of
 * the same physical scene (--scene-out, rendered by nacre render with its shadow maps) the floor
 * is there (covered pixels where the object alone leaves the film clear), shows its albedo times
 * the light's cosine where lit, and is darker on the shadow's side, left of the sphere. Without
 * --ground neither has a floor. nacre's side runs everywhere (the scene file is written before
 * Blender is looked for); Cycles' skips (77) without Blender. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "nacre/image.h"
#include "testlib.h"

#define SIZE 48
/* Light from +X (yaw 90), 60 degrees up: the floor's lit radiance is albedo x sin 60 (nacre's
 * light has no 1/pi: docs/physics.md, units), and the sphere's shadow falls to its left. */
#define VIEW "--mesh sphere --size 48x48 --view 0,45 --light 90,60"
static const double LIT = 0.5 * 0.86602540378;

/* The floor's pixels: covered in `with`, not in `without` (the object alone). Their mean green
 * left and right of the image's centre, and the median on the right (lit, away from the shadow). */
typedef struct floor_stats {
    int left_n, right_n;
    double left, right, right_median;
} floor_stats;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static floor_stats floor_of(const nacre_image *with, const nacre_image *without)
{
    floor_stats s = {0};
    double right[SIZE * SIZE];
    for (int y = 0; y < SIZE; ++y)
        for (int x = 0; x < SIZE; ++x) {
            size_t i = 4 * ((size_t)y * SIZE + (size_t)x);
            if (!(with->rgba[i + 3] > 0.99f) || without->rgba[i + 3] > 0.01f) continue;
            double g = with->rgba[i + 1];
            if (x < SIZE / 2) s.left += g, ++s.left_n;
            else s.right += g, right[s.right_n++] = g;
        }
    if (s.left_n) s.left /= s.left_n;
    if (s.right_n) {
        s.right /= s.right_n;
        qsort(right, (size_t)s.right_n, sizeof right[0], cmp_double);
        s.right_median = right[s.right_n / 2];
    }
    return s;
}

static int covered(const nacre_image *img)
{
    int n = 0;
    for (int i = 0; i < SIZE * SIZE; ++i) n += img->rgba[4 * i + 3] > 0.5f;
    return n;
}

/* The checks on one renderer's pair of images. */
static void check_floor(const char *who, const char *with_name, const char *without_name)
{
    nacre_image with = {0}, without = {0};
    if (!cr_read_image(with_name, &with) || !cr_read_image(without_name, &without)) {
        CHECK(false);
        return;
    }
    CHECK(with.width == SIZE && without.width == SIZE);
    floor_stats s = floor_of(&with, &without);
    printf("%s: %d px covered without the ground, %d with; floor left of centre %.4f (%d px), right %.4f (%d px, median "
           "%.4f; albedo x cos %.4f)\n",
           who, covered(&without), covered(&with), s.left, s.left_n, s.right, s.right_n, s.right_median, LIT);
    /* The floor fills most of what the sphere leaves. */
    CHECK_MSG(s.left_n + s.right_n > SIZE * SIZE / 2, "%s: %d floor pixels", who, s.left_n + s.right_n);
    CHECK_MSG(fabs(s.right_median / LIT - 1) < 0.08, "%s: lit floor %.4f, want %.4f", who, s.right_median, LIT);
    /* The shadow: the left half darker on average by a good part of it. */
    CHECK_MSG(s.left < 0.85 * s.right, "%s: floor left %.4f, right %.4f: no shadow", who, s.left, s.right);
    nacre_image_free(&with), nacre_image_free(&without);
}

static void write_grey(void)
{
    /* No ambient: the sun alone lights the floor (the ground's material takes the object's). */
    cr_write_file("grey.json", "{ \"nacre\": 1, \"name\": \"grey\", \"ambient\": 0,\n"
                               "  \"layers\": [ { \"base\": [0.8, 0.8, 0.8] } ] }\n");
}

/* nacre's side: the scene files written (also when Blender is missing), rendered by nacre.
 * Written into a subdirectory with paths relative to the scratch directory and rendered from
 * elsewhere: the files they name are found from the scene file. */
static void test_nacre_scene(void)
{
    write_grey();
    char args[4096], cd[4200];
    snprintf(cd, sizeof cd, "cd '%s' && mkdir -p sub &&", cr_in_dir("."));
    const char *scenes[2][2] = {{"--ground", "sub/g.json"}, {"", "sub/o.json"}};
    for (int k = 0; k < 2; ++k) {
        snprintf(args, sizeof args, "phys grey.json " VIEW " %s --scene-out %s --blender /nonexistent -o x.exr --cache cache",
                 scenes[k][0], scenes[k][1]);
        CHECK(cr_run(cd, args) == 1);
        CHECK_STR_CONTAINS(cr_slurp("err"), "Blender");
    }
    /* 0.5 linear, sRGB-encoded as a material file holds its base. */
    CHECK_STR_CONTAINS(cr_slurp("sub/g-ground.json"), "\"base\": [0.735356");
    CHECK_STR_CONTAINS(cr_slurp("sub/g.json"), "\"mesh\": \"plane\"");
    CHECK(!strstr(cr_slurp("sub/o.json"), "plane"));
    snprintf(args, sizeof args, "render '%s' --size 48x48 -o '%s'", cr_in_dir("sub/g.json"), cr_in_dir("ng.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    snprintf(args, sizeof args, "render '%s' --size 48x48 -o '%s'", cr_in_dir("sub/o.json"), cr_in_dir("no.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    /* The object alone is framed as nacre render frames the mesh: the same camera as phys's. */
    snprintf(args, sizeof args, "render '%s' " VIEW " -o '%s'", cr_in_dir("grey.json"), cr_in_dir("m.exr"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    nacre_image a = {0}, b = {0};
    if (cr_read_image("no.exr", &a) && cr_read_image("m.exr", &b)) {
        int differ = 0;
        for (int i = 0; i < SIZE * SIZE; ++i) differ += (a.rgba[4 * i + 3] > 0.5f) != (b.rgba[4 * i + 3] > 0.5f);
        CHECK_MSG(differ <= 2, "the scene's silhouette differs from nacre render --mesh sphere's in %d px", differ);
    } else {
        CHECK(false);
    }
    nacre_image_free(&a), nacre_image_free(&b);
    check_floor("nacre", "ng.exr", "no.exr");
    /* Refused: a scene file not named .json. */
    snprintf(args, sizeof args, "phys '%s' --scene-out '%s' -o '%s'", cr_in_dir("grey.json"), cr_in_dir("s.txt"),
             cr_in_dir("x.exr"));
    CHECK(cr_run("", args) == 2);
}

/* Cycles' side: the floor under the same sun, the sphere's shadow on it. */
static void test_cycles_ground(void)
{
    write_grey();
    char args[4096];
    const char *runs[2][2] = {{"--ground", "cg.exr"}, {"", "co.exr"}};
    for (int k = 0; k < 2; ++k) {
        snprintf(args, sizeof args, "phys '%s' " VIEW " %s --samples 16 --max-samples 16 -o '%s' --cache '%s'",
                 cr_in_dir("grey.json"), runs[k][0], cr_in_dir(runs[k][1]), cr_in_dir("cache"));
        CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
    }
    check_floor("Cycles", "cg.exr", "co.exr");
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_phys_ground");
    cr_init("phys_ground");
    NT_RUN(test_nacre_scene);
    bool blender = cr_on_path("blender");
    if (blender) NT_RUN(test_cycles_ground);
    else fprintf(stderr, "test_phys_ground: no blender on PATH: Cycles' side skipped (tools/setup.sh installs it)\n");
    int rc = cr_finish("test_phys_ground", nt_finish("test_phys_ground"));
    return rc == 0 && !blender ? 77 : rc;
}
