/* Light-map coverage on the device (engine/gpu/conservative.h, docs/technique.md "Light-map
 * coverage"): the context says "conservative" exactly where the device offers
 * VK_EXT_conservative_rasterization and nothing turned it off, the stats say what the context
 * says, and the conservative pipeline is built only then. On every device, the conservative
 * pass ($NACRE_CONSERVATIVE=test-draws: drawn with an exact raster) leaves the light maps of the
 * heart and of the sliver and sub-texel fixtures bit for bit as the skirts alone make them: its
 * fragments all fall on texels the exact draws wrote, and the depth test rejects them. nacre check and render's stats say what the
 * context says. Validation on, zero errors. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <vulkan/vulkan.h>

#include "nacre/vulkan.h"

#include "cli_run.h"
#include "render_util.h"
#include "testlib.h"

static bool offered(nacre_context *ctx)
{
    uint32_t n = 0;
    VkPhysicalDevice pd = nacre_vk_physical_device(ctx);
    vkEnumerateDeviceExtensionProperties(pd, NULL, &n, NULL);
    VkExtensionProperties *p = calloc(n ? n : 1, sizeof *p);
    bool found = false;
    if (p && vkEnumerateDeviceExtensionProperties(pd, NULL, &n, p) == VK_SUCCESS)
        for (uint32_t i = 0; i < n; ++i) found |= strcmp(p[i].extensionName, "VK_EXT_conservative_rasterization") == 0;
    free(p);
    return found;
}

static nacre_context *context(nacre_context *like, bool no_conservative)
{
    nacre_context *ctx = NULL;
    nacre_error err = {0};
    nacre_context_desc d = {.validate = nacre_context_validation_enabled(like),
                            .no_conservative_raster = no_conservative};
    CHECK_MSG(nacre_context_create(&d, &ctx, &err) == NACRE_OK, "%s", err.message);
    return ctx;
}

static bool uses_pipeline(const nacre_stats *s, const char *program)
{
    size_t n = strlen(program);
    for (uint32_t i = 0; i < s->pipeline_count; ++i)
        if (strncmp(s->pipelines[i], program, n) == 0 && s->pipelines[i][n] == ' ') return true;
    return false;
}

/* Renders `m` on `mesh` and reads light map 0 back; the renderer's stats checked against ctx. */
static bool render_lightmap(nacre_context *ctx, const nacre_material *m, const nacre_mesh *mesh, bool cons_pass,
                            nacre_image *lm)
{
    nacre_renderer *r = NULL;
    nacre_image img = {0};
    nacre_error err = {0};
    if (!rt_render(ctx, m, mesh, 64, 64, NACRE_PATH_AUTO, NULL, &img, &r)) return false;
    nacre_image_free(&img);
    const nacre_stats *s = nacre_renderer_stats(r);
    CHECK(s->object_count == 1);
    CHECK_MSG(strcmp(s->objects[0].lightmap_coverage, nacre_context_lightmap_coverage(ctx)) == 0, "stats \"%s\"",
              s->objects[0].lightmap_coverage);
    CHECK(uses_pipeline(s, "lightmap"));
    CHECK_MSG(uses_pipeline(s, "lightmap-conservative") == cons_pass, "conservative pass %d", cons_pass);
    bool ok = nacre_renderer_read_lightmap(r, 0, lm, &err) == NACRE_OK;
    CHECK_MSG(ok, "%s", err.message);
    nacre_renderer_destroy(r);
    return ok;
}

static void test_decision(nacre_context *ctx)
{
    const char *env = getenv("NACRE_CONSERVATIVE");
    bool off = env && (!strcmp(env, "0") || !strcmp(env, "off") || !strcmp(env, "no") || !strcmp(env, "false"));
    bool want = offered(ctx) && !off;
    const char *got = nacre_context_lightmap_coverage(ctx);
    printf("%s: light-map coverage %s (%s)\n", nacre_context_device_name(ctx), got,
           nacre_context_lightmap_coverage_reason(ctx));
    CHECK_MSG(strcmp(got, want ? "conservative" : "skirts") == 0, "%s, the extension %s", got,
              want ? "offered" : "not offered");
    if (!offered(ctx)) CHECK_STR_CONTAINS(nacre_context_lightmap_coverage_reason(ctx), "lacks");
    nacre_context *plain = context(ctx, true);
    if (!plain) return;
    CHECK(strcmp(nacre_context_lightmap_coverage(plain), "skirts") == 0);
    if (offered(ctx)) CHECK_STR_CONTAINS(nacre_context_lightmap_coverage_reason(plain), "no_conservative_raster");
    CHECK(nacre_context_validation_errors(plain) == 0);
    nacre_context_destroy(plain);
}

/* The heart, a sliver atlas and sub-texel islands, each drawn with and without the pass (under
 * test-draws its fragments, where the provoking vertex stands in, differ from the exact ones). */
static void test_pass_under_the_rest(nacre_context *ctx)
{
    nacre_material *m = NULL;
    nacre_mesh *heart = NULL;
    if (!rt_load("materials/heart.json", "heart", &m, &heart)) return;
    const char *files[] = {"tests/data/lm_slivers.gltf", "tests/data/lm_subtexel.gltf"};
    nacre_mesh *meshes[3] = {heart, NULL, NULL};
    nacre_error err = {0};
    for (int i = 0; i < 2; ++i)
        CHECK_MSG(nacre_mesh_load(files[i], &meshes[i + 1], &err) == NACRE_OK, "%s: %s", files[i], err.message);
    setenv("NACRE_CONSERVATIVE", "test-draws", 1);
    nacre_context *drawn = context(ctx, false);
    unsetenv("NACRE_CONSERVATIVE");
    nacre_context *plain = context(ctx, true);
    for (int i = 0; drawn && plain && i < 3; ++i) {
        if (!meshes[i]) continue;
        nacre_image a = {0}, b = {0};
        m->lightmap_size = 64; /* sub-texel islands and slivers at this size */
        if (render_lightmap(plain, m, meshes[i], false, &a) && render_lightmap(drawn, m, meshes[i], true, &b)) {
            double d = rt_max_diff(&a, &b);
            printf("mesh %d: light map %dx%d, largest difference with the pass %g\n", i, a.width, a.height, d);
            CHECK_MSG(d == 0.0, "mesh %d: the conservative pass changed a texel by %g", i, d);
        }
        nacre_image_free(&a), nacre_image_free(&b);
    }
    CHECK(!drawn || nacre_context_validation_errors(drawn) == 0);
    CHECK(!plain || nacre_context_validation_errors(plain) == 0);
    nacre_context_destroy(drawn);
    nacre_context_destroy(plain);
    for (int i = 0; i < 3; ++i) nacre_mesh_destroy(meshes[i]);
    nacre_material_destroy(m);
}

/* What nacre check prints for a mesh and a scene, and render's stats, say the same. */
static void test_cli(nacre_context *ctx)
{
    char line[512], json[64];
    snprintf(line, sizeof line, "light-map coverage on %s: %s (", nacre_context_device_name(ctx),
             nacre_context_lightmap_coverage(ctx));
    snprintf(json, sizeof json, "\"lightmap_coverage\": \"%s\"", nacre_context_lightmap_coverage(ctx));
    CHECK(cr_run("", "check materials/heart.json --mesh heart") == 0);
    CHECK_STR_CONTAINS(cr_slurp("out"), line);
    CHECK(cr_run("", "check tests/data/scenes/big_asset.json") == 0);
    CHECK_STR_CONTAINS(cr_slurp("out"), line);
    CHECK(cr_run("NACRE_CONSERVATIVE=0", "check materials/heart.json --mesh heart") == 0);
    CHECK_STR_CONTAINS(cr_slurp("out"), ": skirts (");
    CHECK(cr_run("", "check materials/alien.json --mesh heart") == 0); /* no light maps: no line */
    CHECK(!strstr(cr_slurp("out"), "light-map coverage"));
    char args[1024];
    snprintf(args, sizeof args, "render materials/heart.json --mesh heart --size 32x32 -o %s --stats %s",
             cr_in_dir("a.png"), cr_in_dir("s.json"));
    CHECK(cr_run("", args) == 0);
    CHECK_STR_CONTAINS(cr_slurp("s.json"), json);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "lightmap_coverage");
    cr_init("lightmap_coverage");
    nacre_context *ctx = rt_context_create();
    NT_RUN_WITH(test_decision, ctx);
    NT_RUN_WITH(test_pass_under_the_rest, ctx);
    NT_RUN_WITH(test_cli, ctx);
    rt_context_finish(ctx);
    return cr_finish("lightmap_coverage", nt_finish("lightmap_coverage"));
}
