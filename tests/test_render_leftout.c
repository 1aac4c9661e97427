/* What a material does not use is never created, and light maps are recomputed only when the
 * lights change. Checked through nacre_renderer_stats: render targets, passes and their run
 * counts, textures; and the stats JSON. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define JSMN_STATIC
#include <jsmn.h>

#include "render_util.h"
#include "testlib.h"

static const nacre_target_stats *find_target(const nacre_stats *s, const char *name)
{
    for (uint32_t i = 0; i < s->target_count; ++i)
        if (strcmp(s->targets[i].name, name) == 0) return &s->targets[i];
    return NULL;
}

static const nacre_pass_stats *find_pass(const nacre_stats *s, const char *name)
{
    for (uint32_t i = 0; i < s->pass_count; ++i)
        if (strcmp(s->passes[i].name, name) == 0) return &s->passes[i];
    return NULL;
}

static bool is_lightmap_target(const char *name)
{
    return strcmp(name, "lightmaps") == 0 || strcmp(name, "lightmap-raster") == 0 || strncmp(name, "stretch", 7) == 0 ||
           strcmp(name, "propagation-temp") == 0 || strcmp(name, "propagation-pyramid") == 0;
}

static bool is_lightmap_pass(const char *name)
{
    return strcmp(name, "lightmap") == 0 || strcmp(name, "dilate") == 0 || strncmp(name, "propagate-", 10) == 0;
}

static void print_stats(const char *label, const nacre_stats *s)
{
    printf("%s: path %s, %u targets (", label, s->path, s->target_count);
    for (uint32_t i = 0; i < s->target_count; ++i) printf("%s%s", i ? " " : "", s->targets[i].name);
    printf("), passes (");
    for (uint32_t i = 0; i < s->pass_count; ++i) printf("%s%s x%u", i ? " " : "", s->passes[i].name, s->passes[i].runs);
    printf("), %u textures, %llu texture bytes, %u lightmap updates\n", s->texture_count,
           (unsigned long long)s->texture_bytes, s->lightmap_updates);
}

static nacre_renderer *make(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh,
                            nacre_shading_path path)
{
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_renderer_create(
        ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = 64, .height = 64, .path = path}, &r, &err);
    CHECK_MSG(res == NACRE_OK, "nacre_renderer_create: %s", err.message);
    return res == NACRE_OK ? r : NULL;
}

static bool render(nacre_renderer *r, const nacre_frame_desc *f)
{
    nacre_error err = {0};
    nacre_result res = nacre_renderer_render(r, f, &err);
    CHECK_MSG(res == NACRE_OK, "nacre_renderer_render: %s", err.message);
    return res == NACRE_OK;
}

/* Pipelines of program `prog` (the stats' pipeline lines start with its name and a space). */
static int pipelines_of(const nacre_stats *s, const char *prog)
{
    int n = 0;
    size_t len = strlen(prog);
    for (uint32_t i = 0; i < s->pipeline_count; ++i)
        n += !strncmp(s->pipelines[i], prog, len) && s->pipelines[i][len] == ' ';
    return n;
}

/* Light-map resources exist in lightmap mode only; the stretch map only where the UV density
 * varies (sphere), never on the plane or the cube; the Gaussian propagation's temporary and its
 * pipelines only with propagation "gaussian" (and light maps), the pyramid and its pipelines
 * only with "pyramid", the disc's pipeline only with "disc". */
static void test_targets(nacre_context *ctx, nacre_mesh *const *meshes, int mesh_count)
{
    nacre_material *m = nacre_material_create_default(3);
    m->layers[1].depth_m = 0.001f;
    m->layers[2].depth_m = 0.002f;
    m->layers[0].opacity = 0.5f;
    m->layers[1].opacity = 0.5f;
    m->lightmap_size = 64;
    for (int mi = 0; mi < mesh_count; ++mi) {
        const nacre_mesh *mesh = meshes[mi];
        for (int mode = 0; mode < NACRE_LIGHTING_COUNT * NACRE_PROPAGATION_COUNT; ++mode) {
            m->lighting = (nacre_lighting)(mode % NACRE_LIGHTING_COUNT);
            m->propagation = (nacre_propagation)(mode / NACRE_LIGHTING_COUNT);
            const bool gauss = m->propagation == NACRE_PROPAGATION_GAUSSIAN;
            const bool pyr = m->propagation == NACRE_PROPAGATION_PYRAMID;
            const char *prop = gauss ? "gaussian" : pyr ? "pyramid" : "disc";
            for (int p = NACRE_PATH_FRAGMENT; p <= NACRE_PATH_COMPUTE; ++p) {
                nacre_renderer *r = make(ctx, m, mesh, (nacre_shading_path)p);
                if (!r || !render(r, NULL)) {
                    nacre_renderer_destroy(r);
                    continue;
                }
                const nacre_stats *s = nacre_renderer_stats(r);
                char label[96];
                snprintf(label, sizeof label, "%-6s %-14s %-8s", mesh->name, nacre_lighting_name(m->lighting), prop);
                print_stats(label, s);
                CHECK_STR_CONTAINS(s->path, p == NACRE_PATH_COMPUTE ? "compute" : "fragment");
                bool lm = m->lighting == NACRE_LIGHTING_LIGHTMAP;
                int lm_targets = 0, lm_passes = 0;
                for (uint32_t i = 0; i < s->target_count; ++i) lm_targets += is_lightmap_target(s->targets[i].name);
                for (uint32_t i = 0; i < s->pass_count; ++i) lm_passes += is_lightmap_pass(s->passes[i].name);
                if (!lm) {
                    CHECK(pipelines_of(s, "propagate-gauss-u") + pipelines_of(s, "propagate-gauss-v") == 0 &&
                          pipelines_of(s, "propagate") == 0);
                    CHECK(pipelines_of(s, "propagate-pyr-shadow") + pipelines_of(s, "propagate-pyr-down") +
                              pipelines_of(s, "propagate-pyr-read") ==
                          0);
                    CHECK_MSG(lm_targets == 0, "%s: %d light-map targets in %s mode", mesh->name, lm_targets,
                              nacre_lighting_name(m->lighting));
                    CHECK_MSG(lm_passes == 0, "%s: %d light-map passes in %s mode", mesh->name, lm_passes,
                              nacre_lighting_name(m->lighting));
                    CHECK(s->lightmap_updates == 0);
                    nacre_image img;
                    CHECK(nacre_renderer_read_lightmap(r, 0, &img, NULL) == NACRE_ERROR_INVALID_ARGUMENT);
                } else {
                    const nacre_target_stats *lmt = find_target(s, "lightmaps");
                    CHECK_MSG(lmt != NULL, "%s: no \"lightmaps\" target in lightmap mode", mesh->name);
                    if (lmt) {
                        CHECK(lmt->layers == (uint32_t)m->layer_count);
                        CHECK(lmt->width == (uint32_t)m->lightmap_size && lmt->height == (uint32_t)m->lightmap_size);
                        CHECK(lmt->bytes > 0);
                    }
                    CHECK(find_target(s, "lightmap-raster") != NULL);
                    CHECK(find_pass(s, "lightmap") != NULL && find_pass(s, "dilate") != NULL);
                    CHECK(find_pass(s, "propagate-1") != NULL && find_pass(s, "propagate-2") != NULL);
                    CHECK(find_pass(s, "propagate-3") == NULL);
                    CHECK(s->lightmap_updates == 1);
                    const nacre_target_stats *tmp = find_target(s, "propagation-temp");
                    CHECK_MSG((tmp != NULL) == gauss, "%s: propagation %s %s a temporary", mesh->name, prop,
                              tmp ? "has" : "lacks");
                    if (tmp) CHECK(tmp->width == (uint32_t)m->lightmap_size && tmp->layers == 1);
                    const nacre_target_stats *pt = find_target(s, "propagation-pyramid");
                    CHECK_MSG((pt != NULL) == pyr, "%s: propagation %s %s a pyramid", mesh->name, prop,
                              pt ? "has" : "lacks");
                    int gu = pipelines_of(s, "propagate-gauss-u"), gv = pipelines_of(s, "propagate-gauss-v");
                    int ps = pipelines_of(s, "propagate-pyr-shadow"), pr = pipelines_of(s, "propagate-pyr-read");
                    CHECK_MSG(gu == (gauss ? 1 : 0) && gv == gu && ps == (pyr ? 1 : 0) && pr == ps &&
                                  pipelines_of(s, "propagate") == (gauss || pyr ? 0 : 1),
                              "%s: propagation %s: %d+%d Gaussian, %d+%d pyramid and %d disc pipelines", mesh->name,
                              prop, gu, gv, ps, pr, pipelines_of(s, "propagate"));
                    bool want_stretch = !mesh->uv_density_uniform;
                    bool has_stretch = find_target(s, "stretch") != NULL || find_target(s, "stretch-raster") != NULL;
                    CHECK_MSG(has_stretch == want_stretch, "%s: stretch map %s, UV density %s", mesh->name,
                              has_stretch ? "present" : "absent", mesh->uv_density_uniform ? "uniform" : "varying");
                }
                /* The G-buffer belongs to the compute path alone. */
                bool gbuf = find_target(s, "gbuffer-uv-density") != NULL;
                CHECK_MSG(gbuf == (p == NACRE_PATH_COMPUTE), "%s path %s a G-buffer", s->path, gbuf ? "has" : "lacks");
                CHECK((find_pass(s, "gbuffer") != NULL) == (p == NACRE_PATH_COMPUTE));
                CHECK(find_pass(s, "composite") != NULL);
                /* Constant layers: no textures at all. */
                CHECK_MSG(s->texture_count == 0 && s->texture_bytes == 0, "constant material loaded %u textures (%llu B)",
                          s->texture_count, (unsigned long long)s->texture_bytes);
                nacre_renderer_destroy(r);
            }
        }
    }
    nacre_material_destroy(m);
}

/* One layer in light-map mode: the outer layer is lit per pixel in every mode, so it reads no
 * light map and none is made, dilated or propagated; the picture is the normal-taps one. */
static void test_one_layer(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_material *m = nacre_material_create_default(1);
    m->specular_strength = 0.4f;
    nacre_image img[2] = {{0}, {0}};
    for (int i = 0; i < 2; ++i) {
        m->lighting = i ? NACRE_LIGHTING_NORMAL_TAPS : NACRE_LIGHTING_LIGHTMAP;
        nacre_renderer *r = make(ctx, m, mesh, NACRE_PATH_FRAGMENT);
        if (!r || !render(r, NULL)) {
            nacre_renderer_destroy(r);
            continue;
        }
        const nacre_stats *s = nacre_renderer_stats(r);
        print_stats(i ? "one layer, normal-taps" : "one layer, lightmap", s);
        int lm_targets = 0, lm_passes = 0;
        for (uint32_t k = 0; k < s->target_count; ++k) lm_targets += is_lightmap_target(s->targets[k].name);
        for (uint32_t k = 0; k < s->pass_count; ++k) lm_passes += is_lightmap_pass(s->passes[k].name);
        CHECK_MSG(lm_targets == 0 && lm_passes == 0 && s->lightmap_updates == 0,
                  "one layer: %d light-map targets, %d passes, %u updates", lm_targets, lm_passes, s->lightmap_updates);
        CHECK(nacre_renderer_read_image(r, &img[i], NULL) == NACRE_OK);
        nacre_renderer_destroy(r);
    }
    nacre_image_diff d;
    if (img[0].rgba && img[1].rgba && nacre_image_compare(&img[0], &img[1], &d, NULL) == NACRE_OK) {
        printf("one layer: lightmap against normal-taps, max abs %.2e\n", d.max_abs);
        CHECK_MSG(d.max_abs <= 1e-6, "one layer: the modes differ by %g", d.max_abs);
    } else {
        CHECK(false);
    }
    nacre_image_free(&img[0]);
    nacre_image_free(&img[1]);
    nacre_material_destroy(m);
}

static void flat_texel(double u, double v, const void *user, float p[4])
{
    (void)user;
    p[0] = (float)u, p[1] = (float)v, p[2] = 0.5f, p[3] = 1.0f;
}

/* Textures: a file several layers share is loaded once; a map nobody references is not loaded. */
/* The pyramid holds the levels its largest step needs and no more (nacre/pyramid.h): on the
 * plane (0.2 m per UV) at 64 texels, steps of sigma 1.5 and 0.5 texels need levels 0..2 (level
 * 1's variance 1.25 is under 1.5^2, level 2's 6.25 over it); every radius 0 needs level 0 alone
 * and no level pipeline; a radius past the map, every level to 1x1. */
static void test_pyramid_levels(nacre_context *ctx, const nacre_mesh *plane)
{
    static const struct { double sigma[2]; uint32_t mips; } CASES[] = {{{1.5, 0.5}, 3}, {{0, 0}, 1}, {{400, 1}, 7}};
    const double size = 64, plane_m = 0.2, b = 1000;
    for (size_t c = 0; c < sizeof CASES / sizeof CASES[0]; ++c) {
        nacre_material *m = nacre_material_create_default(3);
        m->lighting = NACRE_LIGHTING_LIGHTMAP;
        m->propagation = NACRE_PROPAGATION_PYRAMID;
        m->lightmap_size = (int)size;
        for (int i = 0; i < 3; ++i) m->blur_per_depth[i] = (float)b;
        for (int k = 1; k < 3; ++k) /* sigma = r/2 texels, r = b d */
            m->layers[k].depth_m = (float)(2 * CASES[c].sigma[k - 1] / size * plane_m / b);
        nacre_renderer *r = make(ctx, m, plane, NACRE_PATH_FRAGMENT);
        if (r && render(r, NULL)) {
            const nacre_stats *s = nacre_renderer_stats(r);
            const nacre_target_stats *pt = find_target(s, "propagation-pyramid");
            printf("sigma %g, %g texels: pyramid of %u levels (want %u)\n", CASES[c].sigma[0], CASES[c].sigma[1],
                   pt ? pt->mips : 0, CASES[c].mips);
            CHECK_MSG(pt && pt->mips == CASES[c].mips && pt->layers == 1 && pt->width == (uint32_t)size,
                      "sigma %g: %u levels, want %u", CASES[c].sigma[0], pt ? pt->mips : 0, CASES[c].mips);
            CHECK(pipelines_of(s, "propagate-pyr-down") == (CASES[c].mips > 1 ? 1 : 0));
            CHECK(pipelines_of(s, "propagate-pyr-shadow") == 1 && pipelines_of(s, "propagate-pyr-read") == 1);
        }
        nacre_renderer_destroy(r);
        nacre_material_destroy(m);
    }
}

static void test_textures(nacre_context *ctx, const nacre_mesh *mesh)
{
    char path[2048];
    rt_scratch(path, sizeof path, "leftout_base.png");
    CHECK(rt_write_texture(path, 32, 32, false, flat_texel, NULL));
    nacre_material *m = nacre_material_create_default(3);
    m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    for (int k = 0; k < 2; ++k) {
        m->layers[k].base_source = NACRE_SOURCE_MAP;
        m->layers[k].base_path = rt_strdup(path);
        m->layers[k].opacity = 0.5f;
    }
    m->layers[1].depth_m = m->layers[2].depth_m = 0.001f;
    nacre_renderer *r = make(ctx, m, mesh, NACRE_PATH_FRAGMENT);
    if (r && render(r, NULL)) {
        const nacre_stats *s = nacre_renderer_stats(r);
        print_stats("shared base map", s);
        CHECK_MSG(s->texture_count == 1, "one file shared by two layers loaded %u times", s->texture_count);
        /* 32x32 RGBA8 with a full mip chain: at least the top level. */
        CHECK_MSG(s->texture_bytes >= 32 * 32 * 4, "texture bytes %llu", (unsigned long long)s->texture_bytes);
        if (s->texture_count == 1) CHECK_STR_CONTAINS(s->textures[0], "leftout_base.png");
    }
    nacre_renderer_destroy(r);
    nacre_material_destroy(m);
}

/* Light maps follow the lights, not the camera. */
static void test_lightmap_updates(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_material *m = nacre_material_create_default(2);
    m->layers[1].depth_m = 0.002f;
    m->layers[0].opacity = 0.4f;
    m->lightmap_size = 64;
    for (int change = 0; change < 2; ++change) {
        nacre_renderer *r = make(ctx, m, mesh, NACRE_PATH_AUTO);
        if (!r) continue;
        for (int i = 0; i < 10; ++i) {
            nacre_frame_desc f = {.camera = {.yaw_deg = 36.0f * i, .pitch_deg = 10.0f + 3.0f * i}, .light_count = 1};
            f.lights[0] = rt_dir_light(change && i >= 5 ? 80.0f : 30.0f, 45, 1, 1, 1, 1);
            render(r, &f);
        }
        const nacre_stats *s = nacre_renderer_stats(r);
        print_stats(change ? "orbit, light moved on frame 5" : "orbit, fixed light", s);
        uint32_t want = change ? 2 : 1;
        const nacre_pass_stats *lm = find_pass(s, "lightmap"), *comp = find_pass(s, "composite"),
                               *prop = find_pass(s, "propagate-1");
        CHECK(s->frames == 10);
        CHECK_MSG(s->lightmap_updates == want, "lightmap_updates %u, want %u", s->lightmap_updates, want);
        CHECK_MSG(lm && lm->runs == want, "\"lightmap\" ran %u times, want %u", lm ? lm->runs : 0, want);
        CHECK_MSG(prop && prop->runs == want, "\"propagate-1\" ran %u times, want %u", prop ? prop->runs : 0, want);
        CHECK_MSG(comp && comp->runs == 10, "\"composite\" ran %u times, want 10", comp ? comp->runs : 0);
        if (!change) {
            char json[2048];
            rt_scratch(json, sizeof json, "leftout_stats.json");
            nacre_error err = {0};
            CHECK_MSG(nacre_stats_write_json(s, json, &err) == NACRE_OK, "%s", err.message);
            FILE *fp = fopen(json, "rb");
            CHECK(fp != NULL);
            if (fp) {
                static char text[1 << 18];
                size_t n = fread(text, 1, sizeof text - 1, fp);
                fclose(fp);
                text[n] = 0;
                CHECK_STR_CONTAINS(text, "\"passes\"");
                CHECK_STR_CONTAINS(text, "\"render_targets\"");
                CHECK_STR_CONTAINS(text, "\"composite\"");
                CHECK_STR_CONTAINS(text, "\"lightmaps\"");
                /* It must be JSON, not just contain the words. */
                jsmn_parser p;
                jsmn_init(&p);
                int tokens = jsmn_parse(&p, text, n, NULL, 0);
                CHECK_MSG(tokens > 0, "stats JSON does not parse (jsmn %d)", tokens);
                printf("stats JSON: %zu bytes, %d tokens\n", n, tokens);
            }
        }
        nacre_renderer_destroy(r);
    }
    /* In the optimized modes nothing is ever recomputed. */
    m->lighting = NACRE_LIGHTING_BLURRED_NORMAL;
    nacre_renderer *r = make(ctx, m, mesh, NACRE_PATH_AUTO);
    if (r) {
        for (int i = 0; i < 3; ++i) {
            nacre_frame_desc f = {.light_count = 1};
            f.lights[0] = rt_dir_light(20.0f * i, 45, 1, 1, 1, 1);
            render(r, &f);
        }
        const nacre_stats *s = nacre_renderer_stats(r);
        CHECK(s->lightmap_updates == 0 && find_pass(s, "lightmap") == NULL);
        CHECK(find_pass(s, "composite") && find_pass(s, "composite")->runs == 3);
    }
    nacre_renderer_destroy(r);
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_leftout");
    nacre_context *ctx = rt_context_create();
    const char *names[3] = {"plane", "cube", "sphere"};
    nacre_mesh *meshes[3] = {0};
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
        nacre_error err = {0};
        ok = nacre_mesh_create_builtin(names[i], &meshes[i], &err) == NACRE_OK && ok;
    }
    CHECK(ok);
    if (ok) {
        /* The premise of the stretch checks. */
        CHECK(meshes[0]->uv_density_uniform && meshes[1]->uv_density_uniform && !meshes[2]->uv_density_uniform);
        NT_RUN_WITH(test_targets, ctx, meshes, 3);
        NT_RUN_WITH(test_textures, ctx, meshes[0]);
        NT_RUN_WITH(test_one_layer, ctx, meshes[0]);
        NT_RUN_WITH(test_pyramid_levels, ctx, meshes[0]);
        NT_RUN_WITH(test_lightmap_updates, ctx, meshes[2]);
    }
    for (int i = 0; i < 3; ++i) nacre_mesh_destroy(meshes[i]);
    rt_context_finish(ctx);
    return nt_finish("test_render_leftout");
}
