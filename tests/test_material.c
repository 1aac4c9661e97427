/* Material files: valid files read as documented (defaults, units, sRGB, paths), and every class
 * of error reported at its exact file:line:col.
 *
 * Most error cases mark the expected position with '@' in the text: the test counts the marker's
 * line and column itself, removes it, and compares the whole message. A few cases spell the
 * numbers out, so a shared off-by-one in both counts would still show. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io.h"
#include "json.h"
#include "material_schema.h"
#include "nacre/material.h"
#include "nacre/util.h"
#include "testlib.h"

#define NAME "t.json"

static nacre_material *parse_ok_(const char *text, size_t len, const char *name,
                                 const char *base_dir, int line)
{
    nacre_material *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_material_parse(text, len, name, base_dir, &m, &err);
    CHECK_MSG(r == NACRE_OK && m, "line %d: parse failed: %s", line, err.message);
    return m;
}
#define PARSE_OK(text) parse_ok_((text), strlen(text), NAME, NULL, __LINE__)

/* '@' marks where the error must be; expect exactly "t.json:LINE:COL: msg". */
static void expect_err_(const char *marked, size_t len, const char *msg, int line)
{
    char *text = malloc(len + 1);
    size_t n = 0;
    int l = 1, c = 1, el = 0, ec = 0;
    for (size_t i = 0; i < len; i++) {
        if (marked[i] == '@' && !el) {
            el = l;
            ec = c;
            continue;
        }
        text[n++] = marked[i];
        if (marked[i] == '\n') {
            l++;
            c = 1;
        } else {
            c++;
        }
    }
    CHECK_MSG(el > 0, "line %d: no '@' marker in the test text", line);
    char want[1200];
    snprintf(want, sizeof want, "%s:%d:%d: %s", NAME, el, ec, msg);
    nacre_material *m = (nacre_material *)1;
    nacre_error err = {0};
    nacre_result r = nacre_material_parse(text, n, NAME, NULL, &m, &err);
    CHECK_MSG(r == NACRE_ERROR_PARSE, "line %d: result %d, want parse error", line, (int)r);
    CHECK_MSG(m == NULL, "line %d: *out not NULL after an error", line);
    CHECK_MSG(!strcmp(err.message, want), "line %d:\n   got \"%s\"\n  want \"%s\"", line,
              err.message, want);
    free(text);
}
#define EXPECT_ERR(marked, msg) expect_err_((marked), strlen(marked), (msg), __LINE__)
/* For texts holding NUL bytes. */
#define EXPECT_ERR_N(marked, msg) expect_err_((marked), sizeof(marked) - 1, (msg), __LINE__)

/* Expects a message that starts with `prefix` (compared whole) and contains `part`. */
static void expect_prefix_(nacre_result r, const nacre_error *err, nacre_result want_r,
                           const char *prefix, const char *part, int line)
{
    CHECK_MSG(r == want_r, "line %d: result %d, want %d (%s)", line, (int)r, (int)want_r,
              err->message);
    CHECK_MSG(!strncmp(err->message, prefix, strlen(prefix)),
              "line %d:\n   got \"%s\"\n  want prefix \"%s\"", line, err->message, prefix);
    if (part) CHECK_MSG(strstr(err->message, part), "line %d: \"%s\" lacks \"%s\"", line,
                        err->message, part);
}
#define EXPECT_PREFIX(r, err, want_r, prefix, part) \
    expect_prefix_((r), &(err), (want_r), (prefix), (part), __LINE__)

/* The sRGB EOTF for the expected values (test_srgb pins the curve itself to known numbers). */
static double eotf(double c) { return nacre_srgb_decode(c); }

/* ------------------------------------------------------------------ scratch files */

static char scratch[3000];

static void make_scratch(void)
{
    const char *bin = getenv("NACRE_BINARY_DIR");
    char dir[2048];
    snprintf(dir, sizeof dir, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(dir, 0755);
    snprintf(scratch, sizeof scratch, "%s/material", dir);
    mkdir(scratch, 0755);
    char sub[3100];
    snprintf(sub, sizeof sub, "%s/tex", scratch);
    mkdir(sub, 0755);
}

static const char *scratch_path(const char *rel)
{
    static char buf[4][3200];
    static int next;
    char *b = buf[next++ & 3];
    snprintf(b, sizeof buf[0], "%s/%s", scratch, rel);
    return b;
}

static void write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    CHECK_MSG(f != NULL, "cannot write %s", path);
    if (!f) return;
    fwrite(data, 1, n, f);
    fclose(f);
}

static bool write_png(const char *rel)
{
    float px[4 * 4 * 4];
    for (int i = 0; i < 16; i++) {
        px[i * 4 + 0] = 0.5f;
        px[i * 4 + 1] = 0.25f;
        px[i * 4 + 2] = 1.0f;
        px[i * 4 + 3] = (float)i / 15.0f;
    }
    char why[512] = "";
    int r = nacre_io_image_write_rgbaf(scratch_path(rel), 4, 4, px, why, sizeof why);
    CHECK_MSG(r == 0, "writing %s: %s", rel, why);
    return r == 0;
}

/* ------------------------------------------------------------------ valid files */

static void test_defaults(void)
{
    nacre_material *m = parse_ok_("{\"nacre\": 1, \"layers\": [{}, {\"depth\": 2}]}", 42,
                                  "some/dir/heart.json", NULL, __LINE__);
    if (!m) return;
    CHECK(!strcmp(m->name, "heart"));
    CHECK(m->path == NULL);
    CHECK(m->version == 1);
    CHECK(m->lighting == NACRE_LIGHTING_LIGHTMAP);
    CHECK(m->lightmap_size == 512);
    CHECK(m->taps == 12);
    CHECK(!strcmp(m->units, "mm"));
    CHECK_NEAR(m->unit_m, 0.001, 1e-9);
    CHECK(m->specular_strength == 0.0f);
    CHECK(m->specular_power == 64.0f);
    for (int i = 0; i < 3; i++) CHECK_NEAR(m->ambient[i], 0.03, 1e-7);
    CHECK(m->view_falloff_m == 0.0f);
    CHECK(m->interlayer_shadowing);
    for (int i = 0; i < 3; i++) CHECK(m->blur_per_depth[i] == 1.0f);
    CHECK(m->layer_count == 2);
    for (int l = 0; l < 2; l++) {
        const nacre_layer *L = &m->layers[l];
        CHECK(L->name == NULL);
        CHECK(L->base_source == NACRE_SOURCE_CONSTANT && L->base_path == NULL);
        for (int i = 0; i < 3; i++) CHECK_NEAR(L->base_color[i], eotf(0.8), 1e-6);
        CHECK(L->opacity_source == NACRE_SOURCE_CONSTANT && L->opacity == 1.0f);
        CHECK(L->opacity_path == NULL && L->normal_path == NULL);
        CHECK(L->normal_strength == 1.0f);
        for (int i = 0; i < 3; i++) CHECK(L->tint[i] == 1.0f);
        for (int i = 0; i < 3; i++) CHECK(L->blur[i] == 1.0f);
    }
    CHECK(m->layers[0].depth_m == 0.0f);
    CHECK_NEAR(m->layers[1].depth_m, 0.002, 1e-9);
    CHECK_NEAR(nacre_material_total_depth(m), 0.002, 1e-9);
    nacre_material_destroy(m);

    /* The default name drops only the last extension; a NULL name still parses. */
    m = parse_ok_("{\"nacre\":1,\"layers\":[{}]}", 25, "a.b.json", NULL, __LINE__);
    if (m) CHECK(!strcmp(m->name, "a.b"));
    nacre_material_destroy(m);
    m = parse_ok_("{\"nacre\":1,\"layers\":[{}]}", 25, NULL, NULL, __LINE__);
    if (m) CHECK(m->name && m->name[0]);
    nacre_material_destroy(m);
}

static void test_units(void)
{
    static const struct {
        const char *units;
        double metres;
    } cases[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"um", 1e-6}};
    for (int i = 0; i < 4; i++) {
        char text[256];
        snprintf(text, sizeof text,
                 "{\"layers\": [{}, {\"depth\": 3.5}, {\"depth\": 1}], \"view_falloff\": 4,"
                 " \"units\": \"%s\", \"nacre\": 1}",
                 cases[i].units);
        nacre_material *m = PARSE_OK(text);
        if (!m) continue;
        CHECK(!strcmp(m->units, cases[i].units));
        CHECK_NEAR(m->unit_m, cases[i].metres, cases[i].metres * 1e-6);
        CHECK_NEAR(m->layers[1].depth_m, 3.5 * cases[i].metres, cases[i].metres * 1e-6);
        CHECK_NEAR(m->layers[2].depth_m, 1.0 * cases[i].metres, cases[i].metres * 1e-6);
        CHECK_NEAR(m->view_falloff_m, 4.0 * cases[i].metres, cases[i].metres * 1e-6);
        CHECK_NEAR(nacre_material_total_depth(m), 4.5 * cases[i].metres, cases[i].metres * 1e-6);
        nacre_material_destroy(m);
    }
}

static void test_srgb(void)
{
    nacre_material *m = PARSE_OK(
        "{\"nacre\": 1, \"layers\": [{\"base\": [0.5, 0.04, 1], \"tint\": [0, 0.8, 0.04045]}],"
        " \"ambient\": [0.5, 2, 0]}");
    if (!m) return;
    const nacre_layer *L = &m->layers[0];
    /* Worked values of the sRGB EOTF, not just the formula again. */
    CHECK_NEAR(L->base_color[0], 0.214041140, 1e-6);
    CHECK_NEAR(L->base_color[1], 0.04 / 12.92, 1e-7);
    CHECK_NEAR(L->base_color[2], 1.0, 1e-6);
    CHECK_NEAR(L->tint[0], 0.0, 1e-9);
    CHECK_NEAR(L->tint[1], 0.603827339, 1e-6);
    CHECK_NEAR(L->tint[2], 0.04045 / 12.92, 1e-7);
    /* Ambient is linear already. */
    CHECK_NEAR(m->ambient[0], 0.5, 1e-7);
    CHECK_NEAR(m->ambient[1], 2.0, 1e-7);
    CHECK_NEAR(m->ambient[2], 0.0, 1e-7);
    nacre_material_destroy(m);

    m = PARSE_OK("{\"nacre\": 1, \"layers\": [{}], \"ambient\": 0.25}");
    if (m) for (int i = 0; i < 3; i++) CHECK_NEAR(m->ambient[i], 0.25, 1e-7);
    nacre_material_destroy(m);
}

static void test_strings(void)
{
    /* Escapes decode to UTF-8; raw UTF-8 passes through; a byte-order mark is skipped. */
    nacre_material *m = PARSE_OK("\xEF\xBB\xBF{\"nacre\": 1, \"name\": \"caf\\u00e9 \\ud83d\\ude00"
                                 " \\\"q\\\" \\\\ \\/ \\t\", \"layers\": [{\"name\": \"\xC3\xA9t\xC3\xA9\"}]}");
    if (!m) return;
    CHECK_MSG(!strcmp(m->name, "caf\xC3\xA9 \xF0\x9F\x98\x80 \"q\" \\ / \t"), "name \"%s\"", m->name);
    CHECK(!strcmp(m->layers[0].name, "\xC3\xA9t\xC3\xA9"));
    nacre_material_destroy(m);
    /* An escaped key is the same key. */
    m = PARSE_OK("{\"n\\u0061cre\": 1, \"layers\": [{}]}");
    nacre_material_destroy(m);
}

static void test_comments_file(void)
{
    nacre_material *m = NULL;
    nacre_error err = {0};
    const char *path = nt_src("tests/data/materials/commented.json");
    nacre_result r = nacre_material_load(path, &m, &err);
    CHECK_MSG(r == NACRE_OK, "%s", err.message);
    if (!m) return;
    CHECK(!strcmp(m->name, "a // not a comment /* nor this */"));
    CHECK(m->path && !strcmp(m->path, path));
    CHECK(!strcmp(m->units, "cm"));
    CHECK(m->layer_count == 2);
    CHECK(!strcmp(m->layers[0].name, "top"));
    CHECK(!strcmp(m->layers[1].name, "under"));
    CHECK_NEAR(m->layers[1].depth_m, 0.0025, 1e-9);
    nacre_material_destroy(m);

    /* Comments keep line and column counts: the error after them is where it is. */
    EXPECT_ERR("// one\n/* two\n three */ {\"nacre\": 1, \"layers\": [{\"blur\": @-1}]}",
               "\"blur\" must be in [0, 1000], got -1");
    EXPECT_ERR("{\"nacre\": 1, /* \" */ \"layers\": [{\"depth\": 0, // \"\n  @\"depth\": 1}]}",
               "duplicate key \"depth\" (first at 1:34)");
}

/* Every key, with textures written for the occasion, loaded by path. */
static void test_full(void)
{
    if (!write_png("tex/base.png") || !write_png("tex/opacity.png") ||
        !write_png("tex/normal.png"))
        return;
    const char *text =
        "{\n"
        "  \"nacre\": 1,\n"
        "  \"name\": \"full\",\n"
        "  \"lighting\": \"normal-taps\",\n"
        "  \"lightmap_size\": 1024,\n"
        "  \"taps\": 32,\n"
        "  \"units\": \"cm\",\n"
        "  \"ambient\": [0.1, 0.2, 0.3],\n"
        "  \"specular\": {\"strength\": 0.4, \"power\": 32},\n"
        "  \"view_falloff\": 0.5,\n"
        "  \"interlayer_shadowing\": false,\n"
        "  \"blur_per_depth\": 2.5,\n"
        "  \"layers\": [\n"
        "    {\"name\": \"surface\", \"base\": \"tex/base.png\", \"opacity\": \"base.a\",\n"
        "     \"opacity_scale\": 0.5, \"normal\": \"tex/normal.png\", \"normal_strength\": 2,\n"
        "     \"depth\": 0, \"tint\": [1, 0.5, 1], \"blur\": 0},\n"
        "    {\"name\": \"muscle\", \"base\": [0.62, 0.1, 0.08], \"opacity\": 0.75, \"depth\": 0.2},\n"
        "    {\"opacity\": \"tex/opacity.png\", \"depth\": 0.3, \"blur\": [3, 2, 0.5]}\n"
        "  ]\n"
        "}\n";
    const char *path = scratch_path("full.json");
    write_file(path, text, strlen(text));
    nacre_material *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_material_load(path, &m, &err);
    CHECK_MSG(r == NACRE_OK, "%s", err.message);
    if (!m) return;
    CHECK(!strcmp(m->name, "full"));
    CHECK(m->lighting == NACRE_LIGHTING_NORMAL_TAPS);
    CHECK(m->lightmap_size == 1024);
    CHECK(m->taps == 32);
    CHECK_NEAR(m->unit_m, 0.01, 1e-9);
    CHECK_NEAR(m->ambient[0], 0.1, 1e-7);
    CHECK_NEAR(m->ambient[1], 0.2, 1e-7);
    CHECK_NEAR(m->ambient[2], 0.3, 1e-7);
    CHECK_NEAR(m->specular_strength, 0.4, 1e-7);
    CHECK_NEAR(m->specular_power, 32, 1e-7);
    CHECK_NEAR(m->view_falloff_m, 0.005, 1e-9);
    CHECK(!m->interlayer_shadowing);
    for (int i = 0; i < 3; i++) CHECK_NEAR(m->blur_per_depth[i], 2.5, 1e-7); /* a number: all three */
    CHECK(m->layer_count == 3);

    const nacre_layer *L = &m->layers[0];
    CHECK(!strcmp(L->name, "surface"));
    CHECK(L->base_source == NACRE_SOURCE_MAP);
    CHECK_MSG(L->base_path && !strcmp(L->base_path, scratch_path("tex/base.png")), "%s",
              L->base_path);
    CHECK(L->base_loc.line == 14 && L->base_loc.col == 33);
    CHECK(L->opacity_source == NACRE_SOURCE_BASE_ALPHA && L->opacity_path == NULL);
    CHECK_NEAR(L->opacity, 0.5, 1e-7);
    CHECK(L->opacity_loc.line == 14 && L->opacity_loc.col == 60);
    CHECK(L->normal_path && !strcmp(L->normal_path, scratch_path("tex/normal.png")));
    CHECK(L->normal_loc.line == 15 && L->normal_loc.col == 38);
    CHECK_NEAR(L->normal_strength, 2, 1e-7);
    CHECK(L->depth_m == 0.0f);
    CHECK_NEAR(L->tint[1], eotf(0.5), 1e-6);
    CHECK(L->blur[0] == 0.0f && L->blur[1] == 0.0f && L->blur[2] == 0.0f);

    L = &m->layers[1];
    CHECK(!strcmp(L->name, "muscle"));
    CHECK(L->base_source == NACRE_SOURCE_CONSTANT && !L->base_path);
    CHECK_NEAR(L->base_color[0], eotf(0.62), 1e-6);
    CHECK_NEAR(L->base_color[1], eotf(0.1), 1e-6);
    CHECK_NEAR(L->base_color[2], eotf(0.08), 1e-6);
    CHECK(L->opacity_source == NACRE_SOURCE_CONSTANT);
    CHECK_NEAR(L->opacity, 0.75, 1e-7);
    CHECK_NEAR(L->depth_m, 0.002, 1e-9);

    L = &m->layers[2];
    CHECK(L->name == NULL);
    CHECK(L->opacity_source == NACRE_SOURCE_MAP);
    CHECK(L->opacity_path && !strcmp(L->opacity_path, scratch_path("tex/opacity.png")));
    CHECK(L->opacity == 1.0f);
    CHECK_NEAR(L->depth_m, 0.003, 1e-9);
    CHECK(L->blur[0] == 3.0f && L->blur[1] == 2.0f && L->blur[2] == 0.5f); /* [r, g, b]: per channel */
    CHECK_NEAR(nacre_material_total_depth(m), 0.005, 1e-8);

    char sum[4096];
    int n = nacre_material_summary(m, sum, sizeof sum);
    CHECK(n > 0 && (size_t)n == strlen(sum));
    CHECK_STR_CONTAINS(sum, "material \"full\" (format 1), 3 layers, lighting normal-taps, taps 32,"
                            " light map 1024x1024, units cm\n");
    CHECK_STR_CONTAINS(sum, "  specular 0.4 (power 32), ambient 0.1 0.2 0.3, shadowing off");
    CHECK_STR_CONTAINS(sum, "depth 0.2 cm (total 0.2 cm)  base [0.62 0.1 0.08]  opacity 0.75");
    CHECK_STR_CONTAINS(sum, "depth 0.3 cm (total 0.5 cm)");
    CHECK_STR_CONTAINS(sum, "opacity base.a x0.5");
    CHECK_STR_CONTAINS(sum, "tex/normal.png x2");
    CHECK_STR_CONTAINS(sum, "  textures: 3\n");
    /* snprintf-style: the length without room, and a cut buffer stays terminated. */
    CHECK(nacre_material_summary(m, NULL, 0) == n);
    char small[10];
    CHECK(nacre_material_summary(m, small, sizeof small) == n);
    CHECK(strlen(small) == sizeof small - 1);
    nacre_material_destroy(m);

    /* Texture errors carry OpenImageIO's reason, at the path string. */
    const char *missing = "{\"nacre\": 1,\n \"layers\": [{\"normal\": \"tex/missing.png\"}]}";
    path = scratch_path("missing.json");
    write_file(path, missing, strlen(missing));
    r = nacre_material_load(path, &m, &err);
    char prefix[3300];
    snprintf(prefix, sizeof prefix, "%s:2:24: cannot read texture \"tex/missing.png\": ", path);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);
    CHECK_MSG(strlen(err.message) > strlen(prefix) + 3, "no reason given: %s", err.message);
    CHECK(m == NULL);

    write_file(scratch_path("tex/garbage.png"), "this is not a png at all", 24);
    const char *garbage = "{\"nacre\": 1, \"layers\": [{\"base\": \"tex/garbage.png\"}]}";
    path = scratch_path("garbage.json");
    write_file(path, garbage, strlen(garbage));
    r = nacre_material_load(path, &m, &err);
    snprintf(prefix, sizeof prefix, "%s:1:34: cannot read texture \"tex/garbage.png\": ", path);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);
    CHECK_MSG(strlen(err.message) > strlen(prefix) + 3, "no reason given: %s", err.message);

    /* A base map with no alpha channel cannot give "base.a" (a 3-channel PPM). */
    static const char ppm[] = "P6\n2 2\n255\n\x10\x20\x30\x10\x20\x30\x10\x20\x30\x10\x20\x30";
    write_file(scratch_path("tex/rgb.ppm"), ppm, sizeof ppm - 1);
    const char *rgb = "{\"nacre\": 1, \"layers\": [{\"opacity\": \"base.a\", \"base\": \"tex/rgb.ppm\"}]}";
    path = scratch_path("rgb.json");
    write_file(path, rgb, strlen(rgb));
    r = nacre_material_load(path, &m, &err);
    snprintf(prefix, sizeof prefix,
             "%s:1:37: \"opacity\": \"base.a\" but the base texture has no alpha channel (3 channels)",
             path);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);

    /* Resolution through nacre_material_parse's base_dir: joined with one '/', absolute kept. */
    const char *rel = "{\"nacre\": 1, \"layers\": [{\"base\": \"tex/base.png\"}]}";
    char with_slash[3100];
    snprintf(with_slash, sizeof with_slash, "%s/", scratch);
    m = parse_ok_(rel, strlen(rel), NAME, with_slash, __LINE__);
    if (m) CHECK(!strcmp(m->layers[0].base_path, scratch_path("tex/base.png")));
    nacre_material_destroy(m);
    char absolute[3400];
    snprintf(absolute, sizeof absolute, "{\"nacre\": 1, \"layers\": [{\"base\": \"%s\"}]}",
             scratch_path("tex/base.png"));
    m = parse_ok_(absolute, strlen(absolute), NAME, "/nonexistent", __LINE__);
    if (m) CHECK(!strcmp(m->layers[0].base_path, scratch_path("tex/base.png")));
    nacre_material_destroy(m);
    /* Without base_dir a relative path stays as written (relative to the working directory). */
    r = nacre_material_parse(rel, strlen(rel), NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, "t.json:1:34: cannot read texture \"tex/base.png\": ",
                  NULL);
}

static void test_create_default(void)
{
    nacre_material *m = nacre_material_create_default(5);
    CHECK(m != NULL);
    if (!m) return;
    CHECK(!strcmp(m->name, "default"));
    CHECK(m->layer_count == 5);
    CHECK(!strcmp(m->units, "mm") && m->unit_m == 0.001f);
    CHECK(m->taps == 12 && m->lightmap_size == 512 && m->specular_power == 64.0f);
    for (int l = 0; l < 5; l++) {
        CHECK(m->layers[l].depth_m == 0.0f && m->layers[l].opacity == 1.0f);
        CHECK_NEAR(m->layers[l].base_color[0], eotf(0.8), 1e-6);
        CHECK(m->layers[l].blur[1] == 1.0f && m->layers[l].normal_strength == 1.0f);
    }
    m->layers[1].depth_m = 0.001f;
    m->layers[4].depth_m = 0.002f;
    CHECK_NEAR(nacre_material_total_depth(m), 0.003, 1e-9);
    char sum[2048];
    nacre_material_summary(m, sum, sizeof sum);
    CHECK_STR_CONTAINS(sum, "material \"default\" (format 1), 5 layers, lighting lightmap, taps 12,"
                            " light map 512x512, units mm\n");
    CHECK_STR_CONTAINS(sum, "  specular off, ambient 0.03 0.03 0.03, shadowing on");
    CHECK_STR_CONTAINS(sum, "    4 -  depth 2 mm (total 3 mm)  base [0.8 0.8 0.8]  opacity 1  blur 1\n");
    CHECK_STR_CONTAINS(sum, "  textures: 0\n");
    nacre_material_destroy(m);
    CHECK(nacre_material_create_default(0) == NULL);
    CHECK(nacre_material_create_default(NACRE_MAX_LAYERS + 1) == NULL);
    m = nacre_material_create_default(NACRE_MAX_LAYERS);
    CHECK(m && m->layer_count == NACRE_MAX_LAYERS);
    nacre_material_destroy(m);
    nacre_material_destroy(NULL);
    CHECK(nacre_material_total_depth(NULL) == 0.0);
}

static void test_lighting_names(void)
{
    const char *names[] = {"lightmap", "normal-taps", "blurred-normal"};
    for (int i = 0; i < NACRE_LIGHTING_COUNT; i++) {
        nacre_lighting l = NACRE_LIGHTING_COUNT;
        CHECK(!strcmp(nacre_lighting_name((nacre_lighting)i), names[i]));
        CHECK(nacre_lighting_from_name(names[i], &l) && l == (nacre_lighting)i);
        char text[128];
        snprintf(text, sizeof text, "{\"nacre\": 1, \"lighting\": \"%s\", \"layers\": [{}]}",
                 names[i]);
        nacre_material *m = PARSE_OK(text);
        if (m) CHECK(m->lighting == (nacre_lighting)i);
        nacre_material_destroy(m);
    }
    nacre_lighting l = NACRE_LIGHTING_BLURRED_NORMAL;
    CHECK(!nacre_lighting_from_name("Lightmap", &l) && l == NACRE_LIGHTING_BLURRED_NORMAL);
    CHECK(!nacre_lighting_from_name("normal_taps", &l));
    CHECK(!nacre_lighting_from_name(NULL, &l));
}

/* ------------------------------------------------------------------ errors: syntax */

static void test_syntax_errors(void)
{
    /* Spelled out, not marked: line 3, column 24. */
    nacre_material *m = NULL;
    nacre_error err = {0};
    const char *t = "{\n  \"nacre\": 1,\n  \"layers\": [{\"depth\" -1}]\n}\n";
    nacre_result r = nacre_material_parse(t, strlen(t), NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, "t.json:3:23: ", "expected ':' after the key, got '-'");

    EXPECT_ERR("{\"nacre\": 1 @\"layers\": [{}]}", "expected ',' or '}', got '\"'");
    EXPECT_ERR("{\"nacre\" @1, \"layers\": [{}]}", "expected ':' after the key, got '1'");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}],@}", "expected a key string, got '}' (trailing comma?)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{},@]}", "expected a value, got ']' (trailing comma?)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{} @{}]}", "expected ',' or ']', got '{'");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}@}}", "expected ',' or ']', got '}'");
    EXPECT_ERR("{@nacre: 1}", "expected a key string or '}', got 'n'");
    EXPECT_ERR("{\"nacre\": @}", "expected a value, got '}'");
    EXPECT_ERR("{\"nacre\": 1, \"name\": @'x'}", "strings must be in double quotes, not single quotes");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @tru}]}", "invalid literal \"tru\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @01}]}", "invalid number \"01\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @1.}]}", "invalid number \"1.\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @+1}]}", "invalid literal \"+1\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @.5}]}", "invalid literal \".5\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @0x10}]}", "invalid number \"0x10\"");
    EXPECT_ERR("{\"nacre\": 1,\n \"layers\": [{\"blur\": @NaN}]}",
               "invalid literal \"NaN\" (JSON has no NaN or Infinity)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @Infinity}]}",
               "invalid literal \"Infinity\" (JSON has no NaN or Infinity)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @-Infinity}]}",
               "invalid number \"-Infinity\" (JSON has no NaN or Infinity)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @-inf}]}",
               "invalid number \"-inf\" (JSON has no NaN or Infinity)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @1e400}]}", "number out of range: 1e400");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"depth\": 0}, {\"depth\": @-1e400}]}",
               "number out of range: -1e400");
    EXPECT_ERR("{\"nacre\": @1e999999999999, \"layers\": [{}]}", "number out of range: 1e999999999999");

    /* Strings: escapes, control characters, UTF-8. */
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"a@\\q\"}", "invalid escape: backslash followed by 'q'");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"a@\\u12\"}", "invalid \\u escape (expected 4 hex digits)");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"a@\\u12G4\"}", "invalid \\u escape (expected 4 hex digits)");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"@\\ud800x\"}", "invalid \\u escape: unpaired surrogate");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"@\\ud800\\u0041\"}", "invalid \\u escape: unpaired surrogate");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"x@\\udc00\"}", "invalid \\u escape: unpaired surrogate");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"x@\\u0000\"}", "\\u0000 is not allowed in strings");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"a@\tb\"}", "control character 0x09 in string");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"ab@\n\", \"layers\": [{}]}",
               "newline in string (missing closing quote?)");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"caf@\xE9\", \"layers\": [{}]}",
               "invalid UTF-8 in string (byte 0xe9)");
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"@\xC0\xAF\", \"layers\": [{}]}",
               "invalid UTF-8 in string (byte 0xc0)"); /* overlong '/' */
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"@\xED\xA0\x80\", \"layers\": [{}]}",
               "invalid UTF-8 in string (byte 0xed)"); /* an encoded surrogate */
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"ok \xE2\x82\xAC @\xE2\x82\", \"layers\": [{}]}",
               "invalid UTF-8 in string (byte 0xe2)"); /* a cut sequence */
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"@\xF4\x90\x80\x80\", \"layers\": [{}]}",
               "invalid UTF-8 in string (byte 0xf4)"); /* past U+10FFFF */
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"name\": \"x\"}], \"@\xFF\": 1}",
               "invalid UTF-8 in string (byte 0xff)"); /* in a key */
    EXPECT_ERR("{@\xC3\xA9: 1}", "expected a key string or '}', got byte 0xc3");
    EXPECT_ERR_N("{\"nacre\": 1,@\0 \"layers\": [{}]}", "expected a key string, got byte 0x00");
    EXPECT_ERR_N("{\"nacre\": 1, \"name\": \"a@\0\"}", "control character 0x00 in string");

    /* Comments. */
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}]} @/* not closed\n ...", "unterminated block comment");
    EXPECT_ERR("{\"nacre\": 1, @/*/ \"layers\": [{}]}", "unterminated block comment");
    EXPECT_ERR("{\"nacre\": 1, @/ \"layers\": [{}]}", "unexpected '/' (comments are // ... or /* ... */)");
    /* An error before an unterminated comment is reported first. */
    EXPECT_ERR("{\"nacre\": 1 @\"layers\": [{}]} /* not closed", "expected ',' or '}', got '\"'");

    /* End of file: at the end, naming what is still open. */
    t = "{\"nacre\": 1, \"layers\": [{";
    r = nacre_material_parse(t, strlen(t), NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE,
                  "t.json:1:26: unexpected end of file (the '{' at 1:25 is not closed)", NULL);
    t = "{\"nacre\": 1,\n \"name\": \"abc";
    r = nacre_material_parse(t, strlen(t), NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE,
                  "t.json:2:14: unexpected end of file (the string at 2:10 is not closed)", NULL);
    EXPECT_ERR("{\"nacre\": 1, \"name\": \"abc\\@", "unexpected end of file (the string at 1:22 is not closed)");
    EXPECT_ERR("{\"nacre\": 1, \"name\"@", "unexpected end of file (the '{' at 1:1 is not closed)");
    EXPECT_ERR("  \n // only a comment\n @", "unexpected end of file");

    /* After the value. */
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}]}\n  @x", "trailing characters after the top-level value");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}]} @{}", "trailing characters after the top-level value");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}]}@]", "trailing characters after the top-level value");
    /* Comments and whitespace after it are fine. */
    m = PARSE_OK("{\"nacre\": 1, \"layers\": [{}]}  // end\n\r\n\t/* done */ ");
    nacre_material_destroy(m);

    /* CRLF line ends: the column restarts after the LF. */
    EXPECT_ERR("{\r\n  \"nacre\": 1,\r\n  \"layers\": [{\"blur\": @true}]\r\n}",
               "expected a number or an [r, g, b] array, got a boolean");
}

static void test_deep_nesting(void)
{
    /* 100000 '[' inside a layer value: stopped at the first level past the limit (128),
     * counting the object, the layers array and the layer object (levels 1-3). */
    const char *head = "{\"nacre\": 1, \"layers\": [{\"depth\": ";
    size_t hn = strlen(head), deep = 100000;
    char *t = malloc(hn + 2 * deep + 8);
    memcpy(t, head, hn);
    memset(t + hn, '[', deep);
    memset(t + hn + deep, ']', deep);
    memcpy(t + hn + 2 * deep, "}]}", 4);
    nacre_material *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_material_parse(t, strlen(t), NAME, NULL, &m, &err);
    char want[128];
    snprintf(want, sizeof want, "t.json:1:%zu: nesting too deep (the limit is 128 levels)",
             hn + 1 + 125);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, want, NULL);
    CHECK(!strcmp(err.message, want));
    /* Unclosed, too. */
    r = nacre_material_parse(t, hn + deep, NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, want, NULL);
    free(t);

    /* Within the limit the walker still only looks where the schema allows. */
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"depth\": @[[[[[[[[[[1]]]]]]]]]]}]}",
               "expected a number, got an array");
    /* Deep values under a key that is unknown are rejected at the key, unvisited. */
    EXPECT_ERR("{\"nacre\": 1, @\"extra\": [[[[[[[[[[[[{}]]]]]]]]]]]], \"layers\": [{}]}",
               "unknown key \"extra\"");
}

static void test_million_layers(void)
{
    const char *head = "{\"nacre\": 1,\n  \"layers\": [";
    size_t hn = strlen(head), count = 1000000;
    char *t = malloc(hn + 3 * count + 8);
    memcpy(t, head, hn);
    size_t n = hn;
    for (size_t i = 0; i < count; i++) {
        memcpy(t + n, "{},", 3);
        n += 3;
    }
    memcpy(t + n - 1, "]}", 3);
    n += 1;
    clock_t t0 = clock();
    nacre_material *m = NULL;
    nacre_error err = {0};
    nacre_result r = nacre_material_parse(t, n, NAME, NULL, &m, &err);
    double secs = (double)(clock() - t0) / CLOCKS_PER_SEC;
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, "t.json:2:13: too many layers: 1000000 (the maximum is 64)",
                  NULL);
    printf("a million layers rejected in %.3f s\n", secs);
    free(t);

    /* 65 is one too many; 64 is fine. */
    char buf[1024];
    n = (size_t)snprintf(buf, sizeof buf, "{\"nacre\": 1, \"layers\": [");
    for (int i = 0; i < 64; i++) n += (size_t)snprintf(buf + n, sizeof buf - n, "{},");
    buf[n - 1] = ']';
    snprintf(buf + n, sizeof buf - n, "}");
    m = PARSE_OK(buf);
    if (m) CHECK(m->layer_count == 64);
    nacre_material_destroy(m);
    char marked[1100];
    snprintf(marked, sizeof marked, "{\"nacre\": 1, \"layers\": @[{},%s", buf + 24);
    EXPECT_ERR(marked, "too many layers: 65 (the maximum is 64)");
}

/* ------------------------------------------------------------------ errors: schema */

static void test_schema_errors(void)
{
    EXPECT_ERR("@[1]", "the top level must be an object, got an array");
    EXPECT_ERR(" @\"nacre\"", "the top level must be an object, got a string");
    EXPECT_ERR("\n@{\"layers\": [{}]}", "missing required key \"nacre\"");
    EXPECT_ERR("  @{\"nacre\": 1}", "missing required key \"layers\"");
    EXPECT_ERR("{\"layers\": [{}], \"nacre\": @3}", "unsupported format version 3 (this build reads versions 1 to 2)");
    EXPECT_ERR("{\"layers\": [{}], \"nacre\": @0}", "unsupported format version 0 (this build reads versions 1 to 2)");
    EXPECT_ERR("{\"nacre\": @\"1\", \"layers\": [{}]}", "expected a number, got a string");
    EXPECT_ERR("{\"nacre\": @1.5, \"layers\": [{}]}", "\"nacre\" must be an integer, got 1.5");
    /* The version is checked before anything else in the object. */
    EXPECT_ERR("{\"colour\": 1, \"nacre\": @3}", "unsupported format version 3 (this build reads versions 1 to 2)");
    nacre_material *m = PARSE_OK("{\"nacre\": 1.0, \"layers\": [{}]}");
    nacre_material_destroy(m);

    /* Keys. */
    EXPECT_ERR("{\"nacre\": 1, @\"colour\": 1, \"layers\": [{}]}", "unknown key \"colour\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"depth\": 0}, {@\"thickness\": 1}]}", "unknown layer key \"thickness\"");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": {\"power\": 8, @\"shine\": 1}, \"layers\": [{}]}",
               "unknown specular key \"shine\"");
    EXPECT_ERR("{\"nacre\": 1, @\"Name\": \"x\", \"layers\": [{}]}", "unknown key \"Name\"");
    EXPECT_ERR("{\"nacre\": 1, @\"a\\nb\": \"x\", \"layers\": [{}]}", "unknown key \"a\\x0ab\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}],\n  @\"layers\": [{}]}", "duplicate key \"layers\" (first at 1:14)");
    EXPECT_ERR("{\"nacre\": 1, @\"nacre\": 1, \"layers\": [{}]}", "duplicate key \"nacre\" (first at 1:2)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": 1, @\"blur\": 2}]}", "duplicate key \"blur\" (first at 1:26)");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": {\"power\": 8, @\"power\": 9}, \"layers\": [{}]}",
               "duplicate key \"power\" (first at 1:27)");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": 1, @\"bl\\u0075r\": 2}]}", "duplicate key \"blur\" (first at 1:26)");

    /* Types. */
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @\"1\"}]}", "expected a number or an [r, g, b] array, got a string");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": [1, 2, @1001]}]}", "\"blur\" components must be in [0, 1000], got 1001");
    EXPECT_ERR("{\"nacre\": 1, \"blur_per_depth\": [1, @-2, 1], \"layers\": [{}]}",
               "\"blur_per_depth\" components must be in [0, 1000], got -2");
    EXPECT_ERR("{\"nacre\": 1, \"name\": @3, \"layers\": [{}]}", "expected a string, got a number");
    EXPECT_ERR("{\"nacre\": 1, \"name\": @null, \"layers\": [{}]}", "expected a string, got null");
    EXPECT_ERR("{\"nacre\": 1, \"interlayer_shadowing\": @1, \"layers\": [{}]}", "expected true or false, got a number");
    EXPECT_ERR("{\"nacre\": 1, \"interlayer_shadowing\": @\"true\", \"layers\": [{}]}",
               "expected true or false, got a string");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": @{}}", "expected an array of layers, got an object");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}, @[]]}", "expected a layer object, got an array");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [@1]}", "expected a layer object, got a number");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"base\": @true}]}",
               "expected a texture path or an [r, g, b] array, got a boolean");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"base\": @[0.5, 0.5]}]}", "expected 3 numbers [r, g, b], got 2");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"base\": @[0.5, 0.5, 0.5, 1]}]}", "expected 3 numbers [r, g, b], got 4");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"base\": [0.5, @\"x\", 0.5]}]}", "expected a number, got a string");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"base\": [0.5, @[1], 0.5]}]}", "expected a number, got an array");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"opacity\": @null}]}",
               "expected a number, a texture path or \"base.a\", got null");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"normal\": @1}]}", "expected a texture path, got a number");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"tint\": @\"red\"}]}", "expected an [r, g, b] array, got a string");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"name\": @{}}]}", "expected a string, got an object");
    EXPECT_ERR("{\"nacre\": 1, \"ambient\": @\"grey\", \"layers\": [{}]}",
               "expected a number or an [r, g, b] array, got a string");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": @[1], \"layers\": [{}]}", "expected a number or an object, got an array");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": {\"power\": @false}, \"layers\": [{}]}", "expected a number, got a boolean");
    EXPECT_ERR("{\"nacre\": 1, \"lighting\": @0, \"layers\": [{}]}", "expected a string, got a number");
    EXPECT_ERR("{\"nacre\": 1, \"units\": @[], \"layers\": [{}]}", "expected a string, got an array");
    EXPECT_ERR("{\"nacre\": 1, \"taps\": @\"12\", \"layers\": [{}]}", "expected a number, got a string");

    /* Ranges and choices. */
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}, {\"depth\": @-1}]}", "\"depth\" must be in [0, 1000000], got -1");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{}, {\"depth\": @2e6}]}", "\"depth\" must be in [0, 1000000], got 2e6");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"depth\": @2}]}",
               "layer 0 is the outer surface; its \"depth\" must be 0, got 2");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"depth\": @1e-300}]}",
               "layer 0 is the outer surface; its \"depth\" must be 0, got 1e-300");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"depth\": @-1}]}", "\"depth\" must be in [0, 1000000], got -1");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"opacity\": @1.5}]}", "\"opacity\" must be in [0, 1], got 1.5");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"opacity\": @-0.01}]}", "\"opacity\" must be in [0, 1], got -0.01");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"opacity\": 0.5, @\"opacity_scale\": 0.5}]}",
               "\"opacity_scale\" needs \"opacity\" to be a texture or \"base.a\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{@\"opacity_scale\": 0.5}]}",
               "\"opacity_scale\" needs \"opacity\" to be a texture or \"base.a\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"opacity\": \"base.a\", \"opacity_scale\": @2}]}",
               "\"opacity_scale\" must be in [0, 1], got 2");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"opacity\": @\"base.a\", \"base\": [1, 1, 1]}]}",
               "\"opacity\": \"base.a\" needs \"base\" to be a texture");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"tint\": [1, @1.2, 1]}]}", "\"tint\" components must be in [0, 1], got 1.2");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"base\": [@-0.1, 1, 1]}]}", "\"base\" components must be in [0, 1], got -0.1");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"normal_strength\": @11}]}", "\"normal_strength\" must be in [0, 10], got 11");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"blur\": @1001}]}", "\"blur\" must be in [0, 1000], got 1001");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": [{\"normal\": @\"\"}]}", "empty texture path");
    EXPECT_ERR("{\"nacre\": 1, \"ambient\": @-0.1, \"layers\": [{}]}", "\"ambient\" must be in [0, 1000], got -0.1");
    EXPECT_ERR("{\"nacre\": 1, \"ambient\": [1, 2, @1001], \"layers\": [{}]}",
               "\"ambient\" components must be in [0, 1000], got 1001");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": @-1, \"layers\": [{}]}", "\"specular\" must be in [0, 1000], got -1");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": {\"strength\": @1e4}, \"layers\": [{}]}",
               "\"strength\" must be in [0, 1000], got 1e4");
    EXPECT_ERR("{\"nacre\": 1, \"specular\": {\"power\": @0.5}, \"layers\": [{}]}", "\"power\" must be in [1, 10000], got 0.5");
    EXPECT_ERR("{\"nacre\": 1, \"view_falloff\": @-2, \"layers\": [{}]}", "\"view_falloff\" must be in [0, 1000000], got -2");
    EXPECT_ERR("{\"nacre\": 1, \"blur_per_depth\": @-1, \"layers\": [{}]}", "\"blur_per_depth\" must be in [0, 1000], got -1");
    EXPECT_ERR("{\"nacre\": 1, \"lightmap_size\": @500, \"layers\": [{}]}",
               "\"lightmap_size\" must be a power of two in [16, 4096], got 500");
    EXPECT_ERR("{\"nacre\": 1, \"lightmap_size\": @8192, \"layers\": [{}]}",
               "\"lightmap_size\" must be a power of two in [16, 4096], got 8192");
    EXPECT_ERR("{\"nacre\": 1, \"lightmap_size\": @8, \"layers\": [{}]}",
               "\"lightmap_size\" must be a power of two in [16, 4096], got 8");
    EXPECT_ERR("{\"nacre\": 1, \"lightmap_size\": @-2147483648, \"layers\": [{}]}",
               "\"lightmap_size\" must be a power of two in [16, 4096], got -2147483648");
    EXPECT_ERR("{\"nacre\": 1, \"lightmap_size\": @512.5, \"layers\": [{}]}",
               "\"lightmap_size\" must be an integer, got 512.5");
    EXPECT_ERR("{\"nacre\": 1, \"taps\": @10, \"layers\": [{}]}", "\"taps\" must be one of 1, 4, 8, 12, 16, 32, 64, got 10");
    EXPECT_ERR("{\"nacre\": 1, \"taps\": @0, \"layers\": [{}]}", "\"taps\" must be one of 1, 4, 8, 12, 16, 32, 64, got 0");
    EXPECT_ERR("{\"nacre\": 1, \"units\": @\"km\", \"layers\": [{}]}",
               "\"units\" must be one of \"m\", \"cm\", \"mm\", \"um\", got \"km\"");
    EXPECT_ERR("{\"nacre\": 1, \"lighting\": @\"raytraced\", \"layers\": [{}]}",
               "\"lighting\" must be one of \"lightmap\", \"normal-taps\", \"blurred-normal\", got \"raytraced\"");
    EXPECT_ERR("{\"nacre\": 1, \"layers\": @[]}", "\"layers\" is empty (at least 1 layer is required)");

    /* Accepted edges. */
    m = PARSE_OK("{\"nacre\": 1, \"taps\": 64, \"lightmap_size\": 4096, \"layers\": [{\"depth\": -0,"
                 " \"opacity\": 0}, {\"depth\": 1000000, \"opacity\": 1}], \"ambient\": 1000,"
                 " \"specular\": {\"power\": 1}, \"blur_per_depth\": 0}");
    if (m) {
        CHECK(m->taps == 64 && m->lightmap_size == 4096);
        CHECK(m->layers[0].opacity == 0.0f && !signbit(m->layers[0].depth_m));
        CHECK_NEAR(m->layers[1].depth_m, 1000.0, 1e-3);
        CHECK(m->specular_power == 1.0f && m->specular_strength == 0.0f);
    }
    nacre_material_destroy(m);
    m = PARSE_OK("{\"nacre\": 1, \"lightmap_size\": 16, \"taps\": 1, \"specular\": 0.5, \"layers\": [{}]}");
    if (m) CHECK(m->lightmap_size == 16 && m->taps == 1 && m->specular_strength == 0.5f &&
                 m->specular_power == 64.0f);
    nacre_material_destroy(m);
}

/* ------------------------------------------------------------------ errors: files */

static void test_file_errors(void)
{
    nacre_material *m = (nacre_material *)1;
    nacre_error err = {0};
    char prefix[3300];

    const char *missing = scratch_path("no-such-file.json");
    nacre_result r = nacre_material_load(missing, &m, &err);
    snprintf(prefix, sizeof prefix, "%s: cannot read: No such file or directory", missing);
    EXPECT_PREFIX(r, err, NACRE_ERROR_IO, prefix, NULL);
    CHECK(m == NULL);

    r = nacre_material_load(scratch, &m, &err);
    snprintf(prefix, sizeof prefix, "%s: cannot read: Is a directory", scratch);
    EXPECT_PREFIX(r, err, NACRE_ERROR_IO, prefix, NULL);
    CHECK(!strcmp(err.message, prefix));

    const char *empty = scratch_path("empty.json");
    write_file(empty, "", 0);
    r = nacre_material_load(empty, &m, &err);
    snprintf(prefix, sizeof prefix, "%s:1:1: empty file", empty);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);
    CHECK(!strcmp(err.message, prefix));
    r = nacre_material_parse("", 0, NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, "t.json:1:1: empty file", NULL);

    const char *cut = scratch_path("truncated.json");
    const char *cut_text = "{\"nacre\": 1,\n \"layers\": [{\"depth\": 0}, {\"depth\": 1";
    write_file(cut, cut_text, strlen(cut_text));
    r = nacre_material_load(cut, &m, &err);
    snprintf(prefix, sizeof prefix, "%s:2:38: unexpected end of file (the '{' at 2:27 is not closed)",
             cut);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);

    /* Too large, in memory and on disk (a sparse file). */
    size_t big = ((size_t)16 << 20) + 1;
    char *huge = malloc(big);
    memset(huge, ' ', big);
    r = nacre_material_parse(huge, big, NAME, NULL, &m, &err);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE,
                  "t.json:1:1: file too large: 16777217 bytes (the limit is 16 MiB)", NULL);
    free(huge);
    const char *large = scratch_path("large.json");
    FILE *f = fopen(large, "wb");
    if (f) {
        fseek(f, (long)big - 1, SEEK_SET);
        fputc(' ', f);
        fclose(f);
        r = nacre_material_load(large, &m, &err);
        snprintf(prefix, sizeof prefix, "%s:1:1: file too large: 16777217 bytes (the limit is 16 MiB)",
                 large);
        EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);
        remove(large);
    }

    /* Errors in a loaded file are named by the path as given. */
    const char *bad = scratch_path("bad.json");
    const char *bad_text = "{\n  \"nacre\": 1,\n  \"layers\": [{\"opacity\": 2}]\n}\n";
    write_file(bad, bad_text, strlen(bad_text));
    r = nacre_material_load(bad, &m, &err);
    snprintf(prefix, sizeof prefix, "%s:3:26: \"opacity\" must be in [0, 1], got 2", bad);
    EXPECT_PREFIX(r, err, NACRE_ERROR_PARSE, prefix, NULL);
    CHECK(!strcmp(err.message, prefix));

    /* Caller mistakes. */
    CHECK(nacre_material_parse("{}", 2, NAME, NULL, NULL, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_material_load(NULL, &m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_material_parse(NULL, 5, NAME, NULL, &m, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    /* A NULL error record is allowed. */
    CHECK(nacre_material_parse("[", 1, NAME, NULL, &m, NULL) == NACRE_ERROR_PARSE && m == NULL);
}

/* ------------------------------------------------------------------ the key table and validation */

/* The table is well formed, and create_default holds its defaults. */
static void test_table(void)
{
    int count;
    const schema_key *all = schema_keys(&count);
    CHECK(count > 0);
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return;
    for (int g = 0; g < SCHEMA_GROUP_COUNT; g++) {
        int n;
        const schema_key *k = schema_group_keys((schema_group)g, &n);
        CHECK_MSG(n > 0 && n <= JSON_MAX_KEYS, "group %d has %d keys", g, n);
        for (int i = 0; i < n; i++, k++) {
            CHECK_MSG(schema_find((schema_group)g, k->key) == k, "\"%s\" twice in group %d", k->key, g);
            CHECK(k->field && k->doc && k >= all && k < all + count);
            void *base = g == SCHEMA_LAYER ? (void *)&m->layers[1] : (void *)m;
            const void *f = schema_field_c(k, base);
            double lo = k->lo, hi = k->hi, metres = schema_unit_metres(schema_unit_index(m->units));
            switch (k->type) {
            case SCHEMA_INT:
                CHECK_MSG(*(const int *)f == (int)k->def[0], "%s default", k->key);
                break;
            case SCHEMA_NUMBER:
            case SCHEMA_OPACITY:
                CHECK_MSG((k->def[0] >= lo && k->def[0] <= hi) || ((k->flags & SCHEMA_OR_ZERO) && k->def[0] == 0),
                          "%s default outside its range", k->key);
                CHECK_MSG(*(const float *)f == schema_to_stored(k, k->def[0], metres), "%s default", k->key);
                break;
            case SCHEMA_GREY_RGB:
            case SCHEMA_RGB:
            case SCHEMA_COLOUR_MAP:
                for (int c = 0; c < 3; c++) {
                    CHECK_MSG(k->def[c] >= lo && k->def[c] <= hi, "%s default outside its range", k->key);
                    CHECK_MSG(((const float *)f)[c] == schema_to_stored(k, k->def[c], metres), "%s default", k->key);
                }
                break;
            case SCHEMA_BOOL: CHECK_MSG(*(const bool *)f == (k->def[0] != 0), "%s default", k->key); break;
            case SCHEMA_ENUM: CHECK_MSG(*(const int *)f == (int)k->def[0], "%s default", k->key); break;
            case SCHEMA_UNITS:
                CHECK(!strcmp(m->units, k->names[(int)k->def[0]]) && m->unit_m == (float)k->metres[(int)k->def[0]]);
                break;
            default: break;
            }
        }
    }
    nacre_material_destroy(m);
}

static void expect_invalid_(nacre_material *m, const char *part, int line)
{
    nacre_error err = {0};
    nacre_result r = nacre_material_validate(m, &err);
    CHECK_MSG(r == NACRE_ERROR_INVALID_ARGUMENT, "line %d: validated (%d)", line, (int)r);
    CHECK_MSG(!strncmp(err.message, "material: ", 10) && strstr(err.message, part), "line %d: \"%s\" lacks \"%s\"",
              line, err.message, part);
}
#define EXPECT_INVALID(m, part) expect_invalid_((m), (part), __LINE__)

static bool valid(const nacre_material *m) { return nacre_material_validate(m, NULL) == NACRE_OK; }

/* Every float the table ranges, at its edges and one float past them, through the API. */
static void test_validate_ranges(void)
{
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return;
    CHECK(valid(m));
    for (int g = 0; g < SCHEMA_GROUP_COUNT; g++) {
        int n;
        const schema_key *k = schema_group_keys((schema_group)g, &n);
        for (int i = 0; i < n; i++, k++) {
            int comps = k->type == SCHEMA_GREY_RGB || k->type == SCHEMA_RGB || k->type == SCHEMA_COLOUR_MAP ? 3
                        : k->type == SCHEMA_NUMBER || k->type == SCHEMA_OPACITY                               ? 1
                                                                                                               : 0;
            for (int c = 0; c < comps; c++) {
                /* Layer 1: layer 0's depth must be 0. */
                float *f = (float *)schema_field(k, g == SCHEMA_LAYER ? (void *)&m->layers[1] : (void *)m) + c;
                double metres = schema_unit_metres(schema_unit_index(m->units));
                float keep = *f, lo = schema_to_stored(k, k->lo, metres), hi = schema_to_stored(k, k->hi, metres);
                char part[128];
                snprintf(part, sizeof part, "%s%s%s", g == SCHEMA_SPECULAR ? "specular " : "", k->key,
                         strcmp(k->key, k->field) || comps == 3 ? " (" : " is");
                *f = lo;
                CHECK_MSG(valid(m), "%s at its lowest, %g", k->key, lo);
                *f = hi;
                CHECK_MSG(valid(m), "%s at its highest, %g", k->key, hi);
                *f = nextafterf(hi, INFINITY);
                EXPECT_INVALID(m, part);
                EXPECT_INVALID(m, k->field);
                *f = nextafterf(lo, -INFINITY);
                EXPECT_INVALID(m, part);
                *f = NAN;
                EXPECT_INVALID(m, part);
                *f = keep;
            }
        }
    }
    CHECK(valid(m));
    nacre_material_destroy(m);
}

/* Choices, counts, units and sources; the light-map size's API range. */
static void test_validate_rules(void)
{
    nacre_material *m = nacre_material_create_default(2);
    if (!m) return;
    static const int taps[] = {1, 4, 8, 12, 16, 32, 64};
    for (int i = 0; i < 7; i++) {
        m->taps = taps[i];
        CHECK(valid(m));
    }
    m->taps = 3;
    EXPECT_INVALID(m, "taps is 3; it must be one of 1, 4, 8, 12, 16, 32, 64");
    m->taps = 12;
    /* Any light-map size from 1 through the API (the device's limit is the renderer's). */
    for (int s = 1; s <= 5000; s += 111) {
        m->lightmap_size = s;
        CHECK_MSG(valid(m), "lightmap_size %d", s);
    }
    m->lightmap_size = 0;
    EXPECT_INVALID(m, "lightmap_size is 0; it must be at least 1 (in files a power of two in [16, 4096])");
    m->lightmap_size = 512;
    m->lighting = NACRE_LIGHTING_COUNT;
    EXPECT_INVALID(m, "lighting mode 3 is not one of 0..2 (lightmap, normal-taps, blurred-normal)");
    m->lighting = NACRE_LIGHTING_LIGHTMAP;
    m->version = 3;
    EXPECT_INVALID(m, "version is 3; this build reads versions 1 to 2");
    m->version = 2;
    CHECK(valid(m));
    m->version = 1;

    /* Units: a known name whose metres unit_m holds; lengths limited in that unit. */
    free(m->units);
    m->units = strdup("km");
    EXPECT_INVALID(m, "units is \"km\"; it must be one of \"m\", \"cm\", \"mm\", \"um\"");
    free(m->units);
    m->units = NULL;
    EXPECT_INVALID(m, "units is NULL");
    m->units = strdup("um");
    EXPECT_INVALID(m, "unit_m is 0.001, but units \"um\" is 1e-06 m");
    m->unit_m = 1e-6f;
    CHECK(valid(m));
    m->layers[1].depth_m = 1.0f; /* 1e6 um */
    CHECK(valid(m));
    m->layers[1].depth_m = 1.001f;
    EXPECT_INVALID(m, "layer 1 depth (depth_m) is 1.001 m, outside [0, 1] m ([0, 1000000] um)");
    m->layers[1].depth_m = 0.001f;
    m->layers[0].depth_m = 0.001f;
    EXPECT_INVALID(m, "layer 0 is the outer surface; its depth_m must be 0, got 0.001");
    m->layers[0].depth_m = 0;

    /* Sources and their paths. */
    m->layers[1].base_source = NACRE_SOURCE_MAP;
    EXPECT_INVALID(m, "layer 1 base is a map without a base_path");
    m->layers[1].base_source = NACRE_SOURCE_BASE_ALPHA;
    EXPECT_INVALID(m, "layer 1 base_source 2 is not a constant or a map");
    m->layers[1].base_source = NACRE_SOURCE_CONSTANT;
    m->layers[1].opacity_source = NACRE_SOURCE_BASE_ALPHA;
    EXPECT_INVALID(m, "layer 1 opacity is the base's alpha, but base is not a map");
    m->layers[1].opacity_source = NACRE_SOURCE_MAP;
    EXPECT_INVALID(m, "layer 1 opacity is a map without an opacity_path");
    m->layers[1].opacity_source = (nacre_source)7;
    EXPECT_INVALID(m, "layer 1 opacity_source 7 is not one of 0..2");
    m->layers[1].opacity_source = NACRE_SOURCE_CONSTANT;
    CHECK(valid(m));

    m->layer_count = 0;
    EXPECT_INVALID(m, "layer_count is 0; it must be in [1, 64]");
    m->layer_count = NACRE_MAX_LAYERS + 1;
    EXPECT_INVALID(m, "layer_count is 65; it must be in [1, 64]");
    m->layer_count = 2;
    CHECK(valid(m));
    nacre_error err = {0};
    CHECK(nacre_material_validate(NULL, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_material_destroy(m);
}

/* The longest lengths in every unit parse, and the parsed material validates at that edge. */
static void test_length_limits(void)
{
    static const char *units[] = {"m", "cm", "mm", "um"};
    for (int i = 0; i < 4; i++) {
        char text[256];
        snprintf(text, sizeof text,
                 "{\"nacre\": 1, \"units\": \"%s\", \"view_falloff\": 1000000,"
                 " \"layers\": [{}, {\"depth\": 1000000}, {\"depth\": 999999.99999}]}",
                 units[i]);
        nacre_material *m = PARSE_OK(text);
        if (m) CHECK(valid(m));
        nacre_material_destroy(m);
    }
}

/* The complete example in docs/materials.md parses, and its summary is the one printed there. */
static void test_doc_example(void)
{
    FILE *f = fopen(nt_src("docs/materials.md"), "rb");
    CHECK(f != NULL);
    if (!f) return;
    static char doc[65536];
    size_t n = fread(doc, 1, sizeof doc - 1, f);
    fclose(f);
    doc[n] = '\0';
    char *json = strstr(doc, "```jsonc\n");
    char *json_end = json ? strstr(json + 9, "\n```\n") : NULL;
    char *sum = json_end ? strstr(json_end, "```\nmaterial \"") : NULL;
    char *sum_end = sum ? strstr(sum + 4, "```\n") : NULL;
    CHECK_MSG(json && json_end && sum && sum_end, "example blocks not found in docs/materials.md");
    if (!sum_end) return;
    json += 9;
    json_end[1] = '\0';
    sum += 4;
    *sum_end = '\0';

    /* Its textures, in a scratch directory that is the working directory for the parse, so
     * the summary shows the paths as written. */
    if (!write_png("tex/heart_base.png") || !write_png("tex/heart_normal.png")) return;
    char cwd[4096];
    if (!getcwd(cwd, sizeof cwd) || chdir(scratch) != 0) {
        CHECK_MSG(0, "cannot change to %s", scratch);
        return;
    }
    nacre_material *m = parse_ok_(json, strlen(json), "heart.json", NULL, __LINE__);
    CHECK(chdir(cwd) == 0);
    if (!m) return;
    char got[4096];
    nacre_material_summary(m, got, sizeof got);
    CHECK_MSG(!strcmp(got, sum), "summary differs from the docs:\n%s---- docs:\n%s", got, sum);
    CHECK(m->layer_count == 2 && m->layers[0].opacity_source == NACRE_SOURCE_BASE_ALPHA);
    CHECK_NEAR(m->layers[1].depth_m, 0.002, 1e-9);
    nacre_material_destroy(m);
}

/* ior: 0 (off) or [1, 3]; fresnel needs it, in files (at the key) and through the API. */
static void test_optics_keys(void)
{
    nacre_material *m = PARSE_OK("{\"nacre\": 1, \"layers\": [{}]}");
    if (m) CHECK(m->ior == 0 && !m->fresnel);
    nacre_material_destroy(m);
    m = PARSE_OK("{\"nacre\": 1, \"fresnel\": true, \"ior\": 1.5, \"layers\": [{}]}");
    if (m) CHECK(m->ior == 1.5f && m->fresnel);
    nacre_material_destroy(m);
    m = PARSE_OK("{\"nacre\": 1, \"ior\": 0, \"fresnel\": false, \"layers\": [{}]}");
    if (m) CHECK(m->ior == 0 && !m->fresnel);
    nacre_material_destroy(m);
    EXPECT_ERR("{\"nacre\": 1, \"ior\": @0.5, \"layers\": [{}]}", "\"ior\" must be 0 (off) or in [1, 3], got 0.5");
    EXPECT_ERR("{\"nacre\": 1, \"ior\": @3.01, \"layers\": [{}]}", "\"ior\" must be 0 (off) or in [1, 3], got 3.01");
    EXPECT_ERR("{\"nacre\": 1, \"ior\": @\"1.5\", \"layers\": [{}]}", "expected a number, got a string");
    EXPECT_ERR("{\"nacre\": 1,\n @\"fresnel\": true, \"layers\": [{}]}", "\"fresnel\": true needs \"ior\" (a number in [1, 3])");
    EXPECT_ERR("{\"nacre\": 1, \"ior\": 0, @\"fresnel\": true, \"layers\": [{}]}",
               "\"fresnel\": true needs \"ior\" (a number in [1, 3])");
    /* Written only when on (a material without them saves as before), and read back equal. */
    m = nacre_material_create_default(1);
    if (!m) return;
    const char *path = nt_write_temp("optics.json", "");
    nacre_error err = {0};
    for (int on = 0; on < 2; ++on) {
        m->ior = on ? 1.33f : 0.0f, m->fresnel = on;
        CHECK_MSG(nacre_material_write(m, path, &err) == NACRE_OK, "%s", err.message);
        FILE *f = fopen(path, "rb");
        char text[4096] = {0};
        if (f) {
            size_t got = fread(text, 1, sizeof text - 1, f);
            text[got] = '\0';
            fclose(f);
        }
        CHECK_MSG(!strstr(text, "\"ior\"") == !on && !strstr(text, "\"fresnel\"") == !on, "on %d:\n%s", on, text);
        nacre_material *back = NULL;
        CHECK(nacre_material_load(path, &back, &err) == NACRE_OK);
        if (back) CHECK(back->ior == m->ior && back->fresnel == m->fresnel);
        nacre_material_destroy(back);
    }
    nacre_material_destroy(m);
    m = nacre_material_create_default(1);
    if (!m) return;
    m->fresnel = true;
    EXPECT_INVALID(m, "fresnel is true, which needs ior");
    m->ior = 1.33f;
    CHECK(valid(m));
    m->ior = 0.5f;
    EXPECT_INVALID(m, "ior is 0.5");
    nacre_material_destroy(m);
}

/* nacre_material_clone: an equal material (the same summary, every string its own copy) that
 * outlives the original. */
static void test_clone(void)
{
    nacre_error err = {0};
    nacre_material *m = NULL, *c = NULL;
    CHECK(nacre_material_load(nt_src("materials/heart.json"), &m, &err) == NACRE_OK);
    if (!m) return;
    m->layers[1].depth_m = 0.0031f;
    m->layers[0].tint[2] = 0.25f;
    CHECK(nacre_material_clone(m, &c, &err) == NACRE_OK);
    if (!c) {
        nacre_material_destroy(m);
        return;
    }
    char a[4096], b[4096];
    nacre_material_summary(m, a, sizeof a);
    nacre_material_summary(c, b, sizeof b);
    CHECK_MSG(!strcmp(a, b), "clone's summary differs:\n%s\n%s", a, b);
    CHECK(c->name != m->name && !strcmp(c->name, m->name));
    for (int k = 0; k < m->layer_count; ++k) {
        CHECK(!m->layers[k].base_path || (c->layers[k].base_path != m->layers[k].base_path &&
                                          !strcmp(c->layers[k].base_path, m->layers[k].base_path)));
        CHECK(!m->layers[k].normal_path || c->layers[k].normal_path != m->layers[k].normal_path);
    }
    nacre_material_destroy(m);
    CHECK(nacre_material_validate(c, &err) == NACRE_OK);
    CHECK_NEAR(c->layers[1].depth_m, 0.0031, 1e-9);
    nacre_material_destroy(c);
    CHECK(nacre_material_clone(NULL, &c, &err) == NACRE_ERROR_INVALID_ARGUMENT && c == NULL);
}

/* Format 2's defaults (material_schema.h): an interface of 1.4 with fresnel where the file says
 * nothing; format 1 as always; every combination written and read back as itself, the text
 * naming "ior" and "fresnel" only where they differ from their version's default. */
static void test_format2_defaults(void)
{
    static const struct {
        const char *keys;
        int version;
        float ior;
        bool fresnel;
        const char *written; /* the written text has it, or (with '!' first) has not */
    } cases[] = {
        {"", 1, 0, false, "!\"ior\""},
        {"", 2, 1.4f, true, "!\"ior\""},
        {"\"ior\": 0, ", 2, 0, false, "\"ior\": 0"},
        {"\"fresnel\": false, ", 2, 1.4f, false, "\"fresnel\": false"},
        {"\"ior\": 1.33, ", 2, 1.33f, true, "!\"fresnel\""},
        {"\"ior\": 1.33, ", 1, 1.33f, false, "!\"fresnel\""},
        {"\"fresnel\": true, ", 2, 1.4f, true, "!\"ior\""},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char text[256];
        snprintf(text, sizeof text, "{\"nacre\": %d, %s\"layers\": [{}]}", cases[i].version, cases[i].keys);
        nacre_material *m = PARSE_OK(text);
        if (!m) continue;
        CHECK_MSG(m->version == cases[i].version && m->ior == cases[i].ior && m->fresnel == cases[i].fresnel,
                  "%s: version %d ior %g fresnel %d", text, m->version, m->ior, m->fresnel);
        const char *path = "test_material_format2.json";
        nacre_error err = {0};
        CHECK_MSG(nacre_material_write(m, path, &err) == NACRE_OK, "%s: %s", text, err.message);
        FILE *f = fopen(path, "rb");
        char back[4096] = "";
        size_t n = f ? fread(back, 1, sizeof back - 1, f) : 0;
        back[n] = '\0';
        if (f) fclose(f);
        const char *want = cases[i].written;
        bool negate = want[0] == '!';
        CHECK_MSG((strstr(back, want + negate) != NULL) != negate, "%s written as:\n%s\n(%s)", text, back, want);
        nacre_material *r = NULL;
        CHECK_MSG(nacre_material_load(path, &r, &err) == NACRE_OK, "%s", err.message);
        CHECK(r && r->ior == m->ior && r->fresnel == m->fresnel && r->version == m->version);
        nacre_material_destroy(r);
        remove(path);
        nacre_material_destroy(m);
    }
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_material");
    make_scratch();
    NT_RUN(test_defaults);
    NT_RUN(test_units);
    NT_RUN(test_srgb);
    NT_RUN(test_strings);
    NT_RUN(test_comments_file);
    NT_RUN(test_full);
    NT_RUN(test_create_default);
    NT_RUN(test_lighting_names);
    NT_RUN(test_syntax_errors);
    NT_RUN(test_deep_nesting);
    NT_RUN(test_million_layers);
    NT_RUN(test_schema_errors);
    NT_RUN(test_file_errors);
    NT_RUN(test_doc_example);
    NT_RUN(test_table);
    NT_RUN(test_validate_ranges);
    NT_RUN(test_validate_rules);
    NT_RUN(test_length_limits);
    NT_RUN(test_optics_keys);
    NT_RUN(test_clone);
    NT_RUN(test_format2_defaults);
    return nt_finish("test_material");
}
