/* The viewer's "save as", nacre_material_write (engine/material/material_write.c): a nacre_material
 * written as a material file must be accepted by the parser (what `nacre check` runs) and
 * reproduce every field exactly: the sample materials unchanged, and a material after panel-like
 * edits (values, modes, a layer added, a map removed), saved into another directory so texture
 * paths are rewritten. Materials that do not validate, or that a file cannot hold, are not
 * written. Also the relative-path helper and the atomic write. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "nacre/util.h"
#include "testlib.h"
#include "nacre/material.h"

static char scratch[2048];

static bool same_file(const char *a, const char *b)
{
    if (!a || !b) return a == b;
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_ino == sb.st_ino && sa.st_dev == sb.st_dev;
}

static bool same_str(const char *a, const char *b) { return (!a && !b) || (a && b && !strcmp(a, b)); }

#define EQ(cond)                                          \
    do {                                                  \
        if (!(cond)) {                                    \
            snprintf(why, whylen, "%s (layer %d)", #cond, k); \
            return false;                                 \
        }                                                 \
    } while (0)

static bool materials_equal(const nacre_material *a, const nacre_material *b, char *why, size_t whylen)
{
    int k = -1;
    EQ(same_str(a->name, b->name));
    EQ(a->lighting == b->lighting);
    EQ(a->lightmap_size == b->lightmap_size);
    EQ(a->taps == b->taps);
    EQ(same_str(a->units, b->units));
    EQ(a->unit_m == b->unit_m);
    EQ(a->specular_strength == b->specular_strength);
    EQ(a->specular_power == b->specular_power);
    for (int i = 0; i < 3; ++i) EQ(a->ambient[i] == b->ambient[i]);
    EQ(a->view_falloff_m == b->view_falloff_m);
    EQ(a->interlayer_shadowing == b->interlayer_shadowing);
    for (int i = 0; i < 3; ++i) EQ(a->blur_per_depth[i] == b->blur_per_depth[i]);
    EQ(a->layer_count == b->layer_count);
    for (k = 0; k < a->layer_count; ++k) {
        const nacre_layer *x = &a->layers[k], *y = &b->layers[k];
        EQ(same_str(x->name, y->name));
        EQ(x->base_source == y->base_source);
        if (x->base_source == NACRE_SOURCE_CONSTANT)
            for (int i = 0; i < 3; ++i) EQ(x->base_color[i] == y->base_color[i]);
        else
            EQ(same_file(x->base_path, y->base_path));
        EQ(x->opacity_source == y->opacity_source);
        EQ(x->opacity == y->opacity);
        if (x->opacity_source == NACRE_SOURCE_MAP) EQ(same_file(x->opacity_path, y->opacity_path));
        EQ(same_file(x->normal_path, y->normal_path));
        if (x->normal_path) EQ(x->normal_strength == y->normal_strength);
        EQ(x->depth_m == y->depth_m);
        for (int i = 0; i < 3; ++i) EQ(x->tint[i] == y->tint[i]);
        for (int i = 0; i < 3; ++i) EQ(x->blur[i] == y->blur[i]);
    }
    return true;
}

/* Saves m to path, loads it back as `nacre check` would, compares. */
static void round_trip(const nacre_material *m, const char *path, const char *what)
{
    nacre_error err = {0};
    nacre_result r = nacre_material_write(m, path, &err);
    CHECK_MSG(r == NACRE_OK, "%s: save: %s", what, err.message);
    if (r != NACRE_OK) return;
    nacre_material *back = NULL;
    r = nacre_material_load(path, &back, &err);
    CHECK_MSG(r == NACRE_OK, "%s: the saved file does not load: %s", what, err.message);
    if (r != NACRE_OK) return;
    char why[256] = "";
    CHECK_MSG(materials_equal(m, back, why, sizeof why), "%s: differs after save + load: %s", what, why);
    nacre_material_destroy(back);
}

static bool tmp_left(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return false;
    bool found = false;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp")) found = true;
    closedir(d);
    return found;
}

static void test_samples(void)
{
    static const char *names[] = {"heart", "skin", "alien", "jelly", "deep32"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        char src[4096], dst[4096];
        snprintf(src, sizeof src, "%s/%s.json", nt_src("materials"), names[i]);
        snprintf(dst, sizeof dst, "%s/%s-copy.json", scratch, names[i]);
        nacre_material *m = NULL;
        nacre_error err = {0};
        if (nacre_material_load(src, &m, &err) != NACRE_OK) {
            CHECK_MSG(0, "%s: %s", src, err.message);
            continue;
        }
        round_trip(m, dst, names[i]);
        nacre_material_destroy(m);
    }
}

static float lin(float srgb) { return (float)nacre_srgb_decode(srgb); }

static void test_edits(void)
{
    nacre_material *m = NULL;
    nacre_error err = {0};
    char src[4096];
    snprintf(src, sizeof src, "%s/heart.json", nt_src("materials"));
    if (nacre_material_load(src, &m, &err) != NACRE_OK) {
        CHECK_MSG(0, "%s", err.message);
        return;
    }
    /* What the panel can do. */
    free(m->name);
    m->name = strdup("heart \"edited\" \\ v2");
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    m->taps = 32;
    m->lightmap_size = 256;
    m->specular_strength = 1.25f;
    m->specular_power = 17.3f;
    m->ambient[0] = 0.1f, m->ambient[1] = 0.2f, m->ambient[2] = 0.3f;
    m->view_falloff_m = 0.0042f;
    m->interlayer_shadowing = false;
    m->blur_per_depth[0] = m->blur_per_depth[1] = m->blur_per_depth[2] = 0.7f;
    m->layers[0].opacity = 0.7f; /* opacity scale of base.a */
    nacre_layer *l = &m->layers[1];
    l->depth_m = 0.0025f;
    l->tint[0] = lin(0.3f), l->tint[1] = 0.123456f, l->tint[2] = lin(1.0f);
    l->blur[0] = 2.75f, l->blur[1] = 1.1f, l->blur[2] = 0.3f; /* per channel: written as [r, g, b] */
    free(l->normal_path);
    l->normal_path = NULL;
    /* A third, constant layer (as "add layer below" makes it). */
    nacre_layer *n = &m->layers[2];
    memset(n, 0, sizeof *n);
    n->name = strdup("new");
    n->base_source = NACRE_SOURCE_CONSTANT;
    n->base_color[0] = lin(0.05f), n->base_color[1] = 0.5f, n->base_color[2] = lin(0.0f);
    n->opacity_source = NACRE_SOURCE_CONSTANT;
    n->opacity = 0.42f;
    n->normal_strength = 1;
    n->depth_m = 0.0011f;
    n->tint[0] = n->tint[1] = n->tint[2] = 1;
    n->blur[0] = n->blur[1] = n->blur[2] = 0;
    m->layer_count = 3;

    char dir[4096], dst[4200];
    snprintf(dir, sizeof dir, "%s/sub dir", scratch);
    mkdir(dir, 0755);
    snprintf(dst, sizeof dst, "%s/heart-edited.json", dir);
    round_trip(m, dst, "edited heart");
    /* The texture paths were rewritten relative to the new directory. */
    FILE *f = fopen(dst, "rb");
    char text[16384] = "";
    if (f) text[fread(text, 1, sizeof text - 1, f)] = '\0', fclose(f);
    CHECK_STR_CONTAINS(text, "materials/textures/heart_membrane.png\"");
    CHECK_STR_CONTAINS(text, "\"opacity\": \"base.a\"");
    CHECK_STR_CONTAINS(text, "\"lighting\": \"normal-taps\"");
    CHECK_STR_CONTAINS(text, "\"power\": 17.3}"); /* the shortest decimal, not 17.2999992 */
    CHECK_STR_CONTAINS(text, "\"depth\": 2.5,");  /* in the file's unit */
    CHECK(!strstr(text, "e+") && !strstr(text, "e-"));
    CHECK(!tmp_left(dir));

    /* Other units, extreme colours, and a copy through the parser. */
    free(m->units);
    m->units = strdup("um");
    m->unit_m = 1e-6f;
    m->layers[1].depth_m = 3.3e-6f;
    m->layers[2].depth_m = 1.0f; /* 1e6 um, the largest depth allowed */
    m->view_falloff_m = 0;
    m->layers[2].base_color[0] = 1.0f;
    round_trip(m, dst, "micrometres");
    nacre_material *copy = NULL;
    CHECK(nacre_material_copy(m, ".", "copy", &copy, &err) == NACRE_OK);
    char why[256] = "";
    if (copy) {
        CHECK_MSG(materials_equal(m, copy, why, sizeof why), "copy: %s", why);
        nacre_material_destroy(copy);
    }

    /* Failed writes report the path and leave nothing behind. */
    char bad[4200];
    snprintf(bad, sizeof bad, "%s/no/such/dir/x.json", scratch);
    CHECK(nacre_material_write(m, bad, &err) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(err.message, "no/such/dir/x.json");
    /* An invalid material (a missing texture, as a panel edit can make) is not written. */
    char gone[4200];
    snprintf(gone, sizeof gone, "%s/invalid.json", scratch);
    remove(gone);
    free(m->layers[0].base_path);
    m->layers[0].base_path = strdup("/no/such/texture.png");
    CHECK(nacre_material_write(m, gone, &err) == NACRE_ERROR_PARSE);
    CHECK_STR_CONTAINS(err.message, "not saved");
    CHECK_STR_CONTAINS(err.message, "cannot read texture");
    struct stat st;
    CHECK(stat(gone, &st) != 0);
    CHECK(!tmp_left(scratch));
    nacre_material_destroy(m);
}

static void test_default(void)
{
    nacre_material *m = nacre_material_create_default(2);
    m->layers[1].depth_m = 0.001f;
    char dst[4200];
    snprintf(dst, sizeof dst, "%s/default.json", scratch);
    round_trip(m, dst, "default");
    /* Saving over an existing file replaces it. */
    m->layers[1].blur[0] = m->layers[1].blur[1] = m->layers[1].blur[2] = 3;
    round_trip(m, dst, "default, replaced");
    CHECK(!tmp_left(scratch));
    nacre_material_destroy(m);
}

/* Materials the file format cannot hold are refused, naming the field, and nothing is written. */
static void refused(nacre_material *m, nacre_result want, const char *part, const char *what)
{
    char dst[4200];
    snprintf(dst, sizeof dst, "%s/refused.json", scratch);
    remove(dst);
    nacre_error err = {0};
    nacre_result r = nacre_material_write(m, dst, &err);
    CHECK_MSG(r == want, "%s: result %d, want %d (%s)", what, (int)r, (int)want, err.message);
    CHECK_MSG(strstr(err.message, "not saved") && strstr(err.message, part), "%s: \"%s\" lacks \"%s\"", what,
              err.message, part);
    struct stat st;
    CHECK_MSG(stat(dst, &st) != 0, "%s: written anyway", what);
    nacre_material *copy = NULL;
    CHECK_MSG(nacre_material_copy(m, scratch, "copy", &copy, &err) == want && !copy, "%s: copied", what);
    CHECK(!tmp_left(scratch));
    nacre_material_destroy(m);
}

static void test_refused(void)
{
    nacre_material *m = nacre_material_create_default(2);
    m->layers[0].opacity = 1.5f;
    refused(m, NACRE_ERROR_INVALID_ARGUMENT, "layer 0 opacity", "opacity 1.5");
    m = nacre_material_create_default(2);
    m->ambient[1] = NAN;
    refused(m, NACRE_ERROR_INVALID_ARGUMENT, "ambient (ambient[1])", "ambient NaN");
    /* 1e6 file units is the longest length: 1000 m in millimetres. */
    m = nacre_material_create_default(2);
    m->layers[1].depth_m = 1001.0f;
    refused(m, NACRE_ERROR_INVALID_ARGUMENT, "layer 1 depth (depth_m)", "depth 1001 m in mm");
    m = nacre_material_create_default(2);
    m->layers[0].depth_m = 0.001f;
    refused(m, NACRE_ERROR_INVALID_ARGUMENT, "layer 0 is the outer surface", "layer 0 depth");
    /* Valid through the API, but a file needs a power of two from 16. */
    m = nacre_material_create_default(1);
    m->lightmap_size = 100;
    refused(m, NACRE_ERROR_PARSE, "\"lightmap_size\" must be a power of two in [16, 4096], got 100", "lightmap 100");

    nacre_error err = {0};
    CHECK(nacre_material_write(NULL, "x.json", &err) == NACRE_ERROR_INVALID_ARGUMENT);
    m = nacre_material_create_default(1);
    CHECK(nacre_material_write(m, "", &err) == NACRE_ERROR_INVALID_ARGUMENT);
    CHECK(nacre_material_copy(m, ".", "copy", NULL, &err) == NACRE_ERROR_INVALID_ARGUMENT);
    nacre_material_destroy(m);
}

static void test_relative(void)
{
    char a[4096], b[4200], c[4096], file[4300];
    snprintf(a, sizeof a, "%s/rp/a", scratch);
    snprintf(b, sizeof b, "%s/b", a);
    snprintf(c, sizeof c, "%s/rp/c", scratch);
    char rp[4096];
    snprintf(rp, sizeof rp, "%s/rp", scratch);
    mkdir(rp, 0755), mkdir(a, 0755), mkdir(b, 0755), mkdir(c, 0755);
    snprintf(file, sizeof file, "%s/x.png", b);
    FILE *f = fopen(file, "wb");
    if (f) fclose(f);
    struct { const char *dir, *want; } cases[] = {{c, "../a/b/x.png"}, {a, "b/x.png"}, {b, "x.png"}, {"/", NULL}};
    char abs_file[4300];
    char *rfile = realpath(file, NULL);
    snprintf(abs_file, sizeof abs_file, "%s", rfile ? rfile : file);
    free(rfile);
    cases[3].want = abs_file + 1; /* from the root: relative, without the leading slash */
    for (int i = 0; i < 4; ++i) {
        char *r = nacre_material_relative_path(file, cases[i].dir);
        CHECK_MSG(r && !strcmp(r, cases[i].want), "relative(%s, %s) = %s, wanted %s", file, cases[i].dir, r ? r : "NULL",
                  cases[i].want);
        free(r);
    }
    /* Only the root in common: absolute. */
    char *r = nacre_material_relative_path(file, "/proc");
    CHECK_MSG(r && !strcmp(r, abs_file), "relative(%s, /proc) = %s", file, r ? r : "NULL");
    free(r);
    r = nacre_material_relative_path("/", "/");
    CHECK(r && !strcmp(r, ""));
    free(r);
    char *d = nacre_material_dir("a/b.json");
    CHECK(d && !strcmp(d, "a"));
    free(d);
    d = nacre_material_dir("b.json");
    CHECK(d && !strcmp(d, "."));
    free(d);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "view_save");
    const char *bin = getenv("NACRE_BINARY_DIR");
    snprintf(scratch, sizeof scratch, "%s/test-scratch", bin ? bin : "/tmp");
    mkdir(scratch, 0755);
    snprintf(scratch + strlen(scratch), sizeof scratch - strlen(scratch), "/view-save");
    mkdir(scratch, 0755);
    NT_RUN(test_samples);
    NT_RUN(test_edits);
    NT_RUN(test_default);
    NT_RUN(test_refused);
    NT_RUN(test_relative);
    return nt_finish("view_save");
}
