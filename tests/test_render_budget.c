/* Light-map sizes that follow the picture (engine/scene/scene_texels.c; the sizes themselves are
 * checked on the CPU by test_texel_density), and the printed measurement of issue 21: the first
 * picture's light maps of the built-in heart, the 3 m asset (tests/data/scenes/big_asset.json)
 * and, with --corpus, 2CylinderEngine of the real-asset corpus, at the sizes the old budget gave
 * them (one texel per output pixel over all light maps, from the area at 1400 texels a metre)
 * and at the sizes the default view asks now (the built-in heart's too, as nacre render sizes
 * it), in one run. Times are printed, never asserted.
 * --reps N takes the median of N first pictures each. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/scene.h"
#include "render_util.h"
#include "testlib.h"

static nacre_scene *load(const char *rel)
{
    nacre_scene *s = NULL;
    nacre_error err = {0};
    CHECK_MSG(nacre_scene_load(nt_src(rel), &s, &err) == NACRE_OK, "%s", err.message);
    return s;
}

static void test_sides(void)
{
    CHECK(nacre_lightmap_side(0.125, 1400) == 512); /* the built-in sphere: sqrt(0.125) * 1400 = 495 */
    CHECK(nacre_lightmap_side(0.125, 350) == 128);
    CHECK(nacre_lightmap_side(100, 1400) == NACRE_SCENE_LIGHTMAP_MAX);
    CHECK(nacre_lightmap_side(0, 1400) == NACRE_SCENE_LIGHTMAP_MIN);
}

/* Light-map GPU ms of a renderer's first frame, and the wall seconds from creation to it. */
static bool first_picture(nacre_context *ctx, const nacre_renderer_desc *rd, const nacre_frame_desc *fd, double *lm_ms,
                          double *wall_s)
{
    nacre_error err = {0};
    nacre_renderer *r = NULL;
    double t0 = nt_now_s();
    nacre_result res = nacre_renderer_create(ctx, rd, &r, &err);
    if (!res) res = nacre_renderer_render(r, fd, &err);
    *wall_s = nt_now_s() - t0;
    CHECK_MSG(res == NACRE_OK, "%s", err.message);
    *lm_ms = 0;
    if (!res) {
        const nacre_stats *s = nacre_renderer_stats(r);
        for (uint32_t i = 0; i < s->pass_count; ++i)
            if (strcmp(s->passes[i].name, "composite") && strcmp(s->passes[i].name, "gbuffer"))
                *lm_ms += s->passes[i].last_ms;
    }
    nacre_renderer_destroy(r);
    return res == NACRE_OK;
}

static int g_reps = 1;

static int by_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median over g_reps first pictures of the light maps' GPU ms (and wall seconds) at `side`. */
static bool median_picture(nacre_context *ctx, nacre_renderer_desc rd, nacre_material *m, int side, double *lm_ms,
                           double *wall_s)
{
    double ms[16], s[16];
    int n = g_reps < 16 ? g_reps : 16;
    if (m) m->lightmap_size = side;
    else rd.scene->objects[0].material->lightmap_size = side;
    nacre_frame_desc fd = {.light_count = 1, .lights[0] = rt_dir_light(35, 40, 1, 1, 1, 1)};
    for (int i = 0; i < n; i++)
        if (!first_picture(ctx, &rd, &fd, &ms[i], &s[i])) return false;
    qsort(ms, (size_t)n, sizeof *ms, by_double);
    qsort(s, (size_t)n, sizeof *s, by_double);
    *lm_ms = ms[n / 2], *wall_s = s[n / 2];
    return true;
}

typedef struct row {
    const char *what;
    int before, after;
    double before_ms, before_s, after_ms, after_s;
} row;

static void print_row(const row *r, const row *heart)
{
    printf("  %-22s before %4d^2: %7.1f ms GPU (%4.1fx the heart's), %.2f s | now %4d^2: %7.1f ms GPU (%4.1fx the "
           "heart's), %.2f s\n",
           r->what, r->before, r->before_ms, r->before_ms / heart->before_ms, r->before_s, r->after, r->after_ms,
           r->after_ms / heart->after_ms, r->after_s);
}

static void measure(nacre_context *ctx, bool corpus)
{
    nacre_material *m = NULL;
    nacre_mesh *heart = NULL, *engine = NULL;
    nacre_error err = {0};
    nacre_scene *s = load("tests/data/scenes/big_asset.json");
    CHECK(nacre_material_load(nt_src("tests/data/materials/two_layer.json"), &m, &err) == NACRE_OK);
    CHECK(nacre_mesh_create_builtin("heart", &heart, &err) == NACRE_OK);
    if (corpus) {
        const char *env = getenv("NACRE_CORPUS_DIR"), *home = getenv("HOME");
        char path[4096];
        snprintf(path, sizeof path, "%s/assimp-testmodels/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/"
                 "2CylinderEngine.glb", env && *env ? env : "");
        if (!(env && *env))
            snprintf(path, sizeof path, "%s/.cache/nacre/corpus/assimp-testmodels/usr/share/assimp/models/glTF2/"
                     "2CylinderEngine-glTF-Binary/2CylinderEngine.glb", home ? home : ".");
        if (nacre_mesh_load(path, &engine, &err) != NACRE_OK) printf("  2CylinderEngine not loaded: %s\n", err.message);
    }
    if (!s || !m || !heart) goto done;
    nacre_renderer_desc hd = {.material = m, .mesh = heart, .width = 512, .height = 512};
    nacre_renderer_desc sd = {.scene = s, .width = 512, .height = 512};
    nacre_renderer_desc ed = {.material = m, .mesh = engine, .width = 512, .height = 512};
    double ms, sec;
    /* Once to warm the pipelines and the driver, so the first measured picture pays no more than
     * the others. */
    if (!median_picture(ctx, hd, m, 512, &ms, &sec)) goto done;
    /* The old budget gave the heart its material's 512^2, the 3 m asset 512^2 and 2CylinderEngine
     * 512^2 in a 512x512 picture. */
    row h = {.what = "heart", .before = 512, .after = nacre_mesh_fit_lightmap(heart, m->layer_count, 512, 512).side};
    nacre_lightmap_fit af = nacre_scene_fit_lightmaps(s, 512, 512);
    row a = {.what = "3 m asset (atlas)", .before = 512, .after = af.side};
    row same = {.what = "heart at the asset's", .before = 512, .after = af.side};
    row e = {.what = "2CylinderEngine", .before = 512,
             .after = engine ? nacre_mesh_fit_lightmap(engine, m->layer_count, 512, 512).side : 0};
    bool ok = median_picture(ctx, hd, m, h.before, &h.before_ms, &h.before_s) &&
              median_picture(ctx, hd, m, h.after, &h.after_ms, &h.after_s) &&
              median_picture(ctx, sd, NULL, a.before, &a.before_ms, &a.before_s) &&
              median_picture(ctx, sd, NULL, a.after, &a.after_ms, &a.after_s) &&
              median_picture(ctx, hd, m, same.before, &same.before_ms, &same.before_s) &&
              median_picture(ctx, hd, m, same.after, &same.after_ms, &same.after_s);
    if (ok && engine)
        ok = median_picture(ctx, ed, m, e.before, &e.before_ms, &e.before_s) &&
             median_picture(ctx, ed, m, e.after, &e.after_ms, &e.after_s);
    if (!ok) goto done;
    printf("  first picture at 512x512, two_layer.json; light maps (GPU ms, median of %d) and wall seconds:\n", g_reps);
    print_row(&h, &h);
    print_row(&a, &h);
    if (engine) print_row(&e, &h);
    print_row(&same, &h);
    printf("  3 m asset against the heart (issue: at most 4x): before %.2fx (512^2 each); now %.2fx (the heart at "
           "the %d^2 its view asks, as render sizes it); atlas against UV0 at the same size (at most 2x): before "
           "%.2fx, now %.2fx\n",
           a.before_ms / h.before_ms, a.after_ms / h.after_ms, h.after, a.before_ms / same.before_ms,
           a.after_ms / same.after_ms);
done:
    nacre_scene_destroy(s);
    nacre_material_destroy(m);
    nacre_mesh_destroy(heart);
    nacre_mesh_destroy(engine);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "test_render_budget");
    bool corpus = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--corpus")) corpus = true;
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) g_reps = atoi(argv[++i]);
    }
    if (g_reps < 1) g_reps = 1;
    NT_RUN(test_sides);
    nacre_context *ctx = rt_context_create();
    if (ctx) NT_RUN_WITH(measure, ctx, corpus);
    rt_context_finish(ctx);
    return nt_finish("test_render_budget");
}
