/* The physical reference's medium on the command line (tools/phys/medium.c): the forms it takes
 * (a number or R/G/B for scattering and absorption, an optional anisotropy; media top down
 * joined by ";", each but the last with "@thickness"), those it refuses, and its text, which the bench's options string carries, read back to the same medium;
 * and a material's own gap media (sigma_a, sigma_s, g) in the scene JSON. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "phys/phys.h"
#include "testlib.h"

static void test_medium(void)
{
    phys_medium m;
    CHECK(phys_medium_parse("1,0.05", &m) && m.count == 1 && m.slab[0].scatter[2] == 1 &&
          fabsf(m.slab[0].absorb[1] - 0.05f) < 1e-9f && m.slab[0].g == 0 && m.slab[0].thickness_mm == 0);
    CHECK(phys_medium_on(&m));
    CHECK(phys_medium_parse("0.74/0.88/1.01,0.032/0.17/0.48,0.8", &m));
    const phys_slab *l = &m.slab[0];
    CHECK(fabsf(l->scatter[0] - 0.74f) < 1e-7f && fabsf(l->scatter[2] - 1.01f) < 1e-7f &&
          fabsf(l->absorb[2] - 0.48f) < 1e-7f && fabsf(l->g - 0.8f) < 1e-7f);
    char text[PHYS_MEDIA_MAX * 120 + 8];
    phys_medium_text(&m, text, sizeof text);
    printf("text: %s\n", text);
    CHECK_STR_CONTAINS(text, "0.74/0.88/1.01,0.032/0.17/0.48,0.8");
    phys_medium back;
    CHECK(phys_medium_parse(text, &back) && !memcmp(&back, &m, sizeof m));
    CHECK(phys_medium_parse("0,0", &m) && !phys_medium_on(&m));
    /* Epidermis over dermis: the first 0.1 mm thick, the second to the deepest sheet. */
    CHECK(phys_medium_parse("0.74/0.88/1.01,0.85/1.5/3.1@0.1;0.74/0.88/1.01,0.032/0.17/0.48", &m));
    CHECK(m.count == 2 && fabsf(m.slab[0].thickness_mm - 0.1f) < 1e-7f && fabsf(m.slab[0].absorb[2] - 3.1f) < 1e-6f &&
          m.slab[1].thickness_mm == 0 && fabsf(m.slab[1].absorb[0] - 0.032f) < 1e-7f && phys_medium_on(&m));
    phys_medium_text(&m, text, sizeof text);
    printf("text: %s\n", text);
    CHECK_STR_CONTAINS(text, "0.74/0.88/1.01,0.85/1.5/3.1,0@0.1;0.74/0.88/1.01,0.032/0.17/0.48,0");
    CHECK(phys_medium_parse(text, &back) && !memcmp(&back, &m, sizeof m));
    /* A clear medium over an absorbing one is on. */
    CHECK(phys_medium_parse("0,0@1;0,1", &m) && phys_medium_on(&m));
    CHECK(phys_medium_parse("1,1@1;1,1@1;1,1@1;1,1", &m) && m.count == PHYS_MEDIA_MAX);
    static const char *const bad[] = {"", "1", "1,", ",1", "1/2,0", "1/2/3/4,0", "-1,0", "1,0,1", "1,0,-1",
                                      "1,0,0.5,2", "a,b", "1,nan", "1,0,", "1//2,0",
                                      /* thicknesses: the last has none, the others must */
                                      "1,0@1", "1,0;1,0", "1,0@0;1,0", "1,0@-1;1,0", "1,0@x;1,0", "1,0@;1,0",
                                      "1,0@1;", ";1,0", "1,0@1;1,0@1;1,0@1;1,0@1;1,0", "1,0@nan;1,0"};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; ++i) {
        memset(&m, 0x55, sizeof m);
        phys_medium keep = m;
        bool ok = phys_medium_parse(bad[i], &m);
        CHECK_MSG(!ok && !memcmp(&m, &keep, sizeof m), "\"%s\" %s", bad[i], ok ? "accepted" : "changed the output");
    }
}

/* Three sheets 1 mm apart on the plane; false when either cannot be made. */
static bool three_sheets(nacre_material **m, nacre_mesh **mesh)
{
    nacre_error err = {0};
    *m = nacre_material_create_default(3);
    CHECK(*m && nacre_mesh_create_builtin("plane", mesh, &err) == NACRE_OK);
    if (!*m || !*mesh) return false;
    (*m)->layers[1].depth_m = (*m)->layers[2].depth_m = 1e-3f;
    return true;
}

/* A material's own gap media in the scene JSON: an absorbing gap as before (no scattering, g
 * 0: its scene and cache key unchanged), a scattering gap with its sigma_s and g, and either
 * refused beside --medium (a gap's medium is never counted twice). */
static void test_material_media(void)
{
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    if (!three_sheets(&m, &mesh)) goto done;
    for (int c = 0; c < 3; ++c) m->layers[1].sigma_a[c] = 100, m->layers[2].sigma_a[c] = 30, m->layers[2].sigma_s[c] = 2e4f;
    m->layers[2].scatter_g = 0.75f;
    nacre_frame_desc fd = {0};
    phys_settings ps = {.width = 8, .height = 8, .start_samples = 16, .max_samples = 64, .tolerance = 0.002};
    char *json = phys_scene_json(m, mesh, &fd, &ps, &err);
    CHECK_MSG(json != NULL, "%s", err.message);
    if (json) {
        CHECK_STR_CONTAINS(json, "\"scatter_per_m\": [0, 0, 0], \"absorb_per_m\": [100, 100, 100], \"g\": 0}");
        CHECK_STR_CONTAINS(json, "\"scatter_per_m\": [20000, 20000, 20000], \"absorb_per_m\": [30, 30, 30], \"g\": 0.75}");
    }
    free(json);
    /* Scattering alone is a medium too. */
    for (int c = 0; c < 3; ++c) m->layers[1].sigma_a[c] = m->layers[2].sigma_a[c] = 0;
    CHECK(phys_medium_parse("1,0.05", &ps.medium));
    json = phys_scene_json(m, mesh, &fd, &ps, &err);
    CHECK(json == NULL);
    CHECK_STR_CONTAINS(err.message, "gives its gaps a medium (sigma_a, sigma_s) and --medium fills them too");
    free(json);
done:
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
}

/* --medium stands for what the sheets' tints stood for (issue 23: absorption counted twice): in
 * its scene every sheet above the deepest is clear in its transparent part, while bases,
 * opacities and the deepest sheet's tint stay the file's; without --medium the tints stay. */
static void test_medium_replaces_tints(void)
{
    nacre_material *m = NULL;
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    if (!three_sheets(&m, &mesh)) goto done;
    static const float tint[3][3] = {{0.5f, 0.25f, 0.125f}, {0.75f, 0.375f, 0.0625f}, {0.875f, 0.4375f, 0.3125f}};
    for (int k = 0; k < 3; ++k) memcpy(m->layers[k].tint, tint[k], sizeof tint[k]), m->layers[k].opacity = 0.25f;
    nacre_frame_desc fd = {0};
    phys_settings ps = {.width = 8, .height = 8, .start_samples = 16, .max_samples = 64, .tolerance = 0.002};
    for (int with = 0; with <= 1; ++with) {
        if (with) CHECK(phys_medium_parse("1,0.5/0.25/0.125", &ps.medium));
        char *json = phys_scene_json(m, mesh, &fd, &ps, &err);
        CHECK_MSG(json != NULL, "%s", err.message);
        if (!json) continue;
        int clear = 0;
        for (const char *p = json; (p = strstr(p, "\"tint\": [1, 1, 1]")); ++p) ++clear;
        printf("%s --medium: %d clear tints\n", with ? "with" : "without", clear);
        CHECK_MSG(clear == (with ? 2 : 0), "%s --medium: %d sheets clear", with ? "with" : "without", clear);
        /* The deepest sheet has no gap below it; the others' tints are the file's without --medium. */
        CHECK_STR_CONTAINS(json, "\"tint\": [0.875, 0.4375, 0.3125]");
        CHECK(with == (strstr(json, "\"tint\": [0.5, 0.25, 0.125]") == NULL));
        CHECK(with == (strstr(json, "\"tint\": [0.75, 0.375, 0.0625]") == NULL));
        CHECK_STR_CONTAINS(json, "\"opacity\": 0.25");
        if (with) CHECK_STR_CONTAINS(json, "\"absorb_per_m\": [500, 250, 125]");
        free(json);
    }
done:
    nacre_mesh_destroy(mesh);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_phys_medium");
    NT_RUN(test_medium);
    NT_RUN(test_material_media);
    NT_RUN(test_medium_replaces_tints);
    return nt_finish("test_phys_medium");
}
