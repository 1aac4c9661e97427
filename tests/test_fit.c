/* nacre fit (docs/physics.md, "Fitting") end to end through the CLI.
 *  (a) A deliberately mis-set material improves on views and lights held out of the fit: two
 *      sheets in vacuum, whose physical scene has no view falloff (the sheets do not fade at
 *      grazing views), given a view falloff of a tenth of their depth. The fit must raise it,
 *      cut the held-out error, keep the absorption it is also offered near none (vacuum absorbs
 *      nothing), and write a material that loads and renders as the fit measured.
 *  (b) Bad input: an unknown or repeated parameter, a one-layer material, --view, a missing
 *      Blender: each a clear message and a non-zero exit, and nothing written over.
 * The cases that need Blender skip (77) without it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_run.h"
#include "nacre/nacre.h"
#include "testlib.h"

#define FIT_ARGS "--size 32x32 --samples 8 --max-samples 256 --tolerance 0.004"

static const char *MIS =
    "{ \"nacre\": 1, \"name\": \"mis\", \"units\": \"mm\", \"ambient\": 0, \"view_falloff\": 0.2,\n"
    "  \"layers\": [ { \"base\": [0.8, 0.3, 0.3], \"opacity\": 0.5 },\n"
    "              { \"base\": [0.9, 0.9, 0.9], \"depth\": 2, \"tint\": [1, 1, 1] } ] }\n";

/* The number after `key` in text, NAN when absent. */
static double after(const char *text, const char *key)
{
    const char *p = strstr(text, key);
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

static void test_improves(void)
{
    cr_write_file("mis.json", MIS);
    char args[4096];
    snprintf(args, sizeof args, "fit '%s' --free view_falloff,tint --evals 50 " FIT_ARGS " --cache '%s' -o '%s'",
             cr_in_dir("mis.json"), cr_in_dir("cache"), cr_in_dir("fit.json"));
    int rc = cr_run("", args);
    CHECK_MSG(rc == 0, "exit %d: %s", rc, cr_slurp("err"));
    char out[65536];
    snprintf(out, sizeof out, "%s", cr_slurp("out"));
    printf("%s", out);
    double fit0 = after(out, "fitted pairs:    RMS error "), held0 = after(out, "held-out pairs:  RMS error ");
    const char *arrow = strstr(out, "held-out pairs:  RMS error ");
    double held1 = arrow && (arrow = strstr(arrow, "-> ")) ? strtod(arrow + 3, NULL) : NAN;
    printf("held-out RMS error %.5f -> %.5f (fitted pairs from %.5f)\n", held0, held1, fit0);
    CHECK_MSG(held1 < 0.7 * held0, "held-out error %.5f -> %.5f", held0, held1);
    CHECK(strstr(cr_slurp("err"), "held-out error rose") == NULL);

    nacre_material *m = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_material_load(cr_in_dir("fit.json"), &m, &err) == NACRE_OK, "%s", err.message);
    if (!m) return;
    /* Vacuum: no falloff and no absorption are the truth the fit should head for. */
    printf("fitted view_falloff %.4g mm, tint [%.4f %.4f %.4f]\n", m->view_falloff_m * 1e3, m->layers[0].tint[0],
           m->layers[0].tint[1], m->layers[0].tint[2]);
    CHECK_MSG(m->view_falloff_m > 5 * 0.2e-3, "view_falloff %.4g mm", m->view_falloff_m * 1e3);
    for (int c = 0; c < 3; ++c) CHECK_MSG(m->layers[0].tint[c] > 0.9f, "tint %d: %.4f", c, m->layers[0].tint[c]);
    /* What was not fitted is as it was. */
    CHECK(m->layer_count == 2 && m->layers[0].opacity == 0.5f && fabsf(m->layers[1].depth_m - 2e-3f) < 1e-9f);
    nacre_material_destroy(m);
    /* The fitted file renders (nacre check and render take it). */
    snprintf(args, sizeof args, "render '%s' --mesh plane --size 32x32 -o '%s'", cr_in_dir("fit.json"),
             cr_in_dir("fit.png"));
    CHECK_MSG(cr_run("", args) == 0, "%s", cr_slurp("err"));
}

static void expect_fail(const char *env, const char *args, int code, const char *message)
{
    CHECK_MSG(cr_run(env, args) == code, "%s: exit code, want %d: %s", args, code, cr_slurp("err"));
    CHECK_STR_CONTAINS(cr_slurp("err"), message);
}

static void test_errors(void)
{
    cr_write_file("mis.json", MIS);
    cr_write_file("one.json", "{ \"nacre\": 1, \"layers\": [ { \"base\": [1, 1, 1] } ] }\n");
    cr_write_file("keep.json", "not overwritten\n");
    char args[4096];
    snprintf(args, sizeof args, "fit '%s' --free blur_per_depth,colour -o '%s'", cr_in_dir("mis.json"),
             cr_in_dir("keep.json"));
    expect_fail("", args, 2, "nacre: fit: --free: \"colour\" is not a fitted parameter");
    snprintf(args, sizeof args, "fit '%s' --free tint,tint -o '%s'", cr_in_dir("mis.json"), cr_in_dir("keep.json"));
    expect_fail("", args, 2, "nacre: fit: --free: \"tint\" is given twice");
    snprintf(args, sizeof args, "fit '%s' -o '%s'", cr_in_dir("one.json"), cr_in_dir("keep.json"));
    expect_fail("", args, 2, "a one-layer material has no depth");
    snprintf(args, sizeof args, "fit '%s' --view 0,0", cr_in_dir("mis.json"));
    expect_fail("", args, 2, "nacre: fit: --view: a fit takes several, give --views");
    snprintf(args, sizeof args, "fit '%s' --views '0,0;zz' ", cr_in_dir("mis.json"));
    expect_fail("", args, 2, "nacre: fit: --views wants 1 to 8 of YAW,PITCH[,DIST]");
    snprintf(args, sizeof args, "fit '%s' --size 16x16 --cache '%s' -o '%s'", cr_in_dir("mis.json"),
             cr_in_dir("cache-empty"), cr_in_dir("keep.json"));
    expect_fail("NACRE_BLENDER= PATH=/nonexistent", args, 1, "nacre: fit: Blender not found");
    CHECK_STR_CONTAINS(cr_slurp("keep.json"), "not overwritten");
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_fit");
    cr_init("fit");
    NT_RUN(test_errors);
    bool blender = cr_on_path("blender");
    if (blender) NT_RUN(test_improves);
    else fprintf(stderr, "test_fit: no blender on PATH: the fit skips (tools/setup.sh installs it)\n");
    int rc = cr_finish("test_fit", nt_finish("test_fit"));
    return rc == 0 && !blender ? 77 : rc;
}
