/* nacre_renderer_set_material tells numbers from resources (heart.json on the heart): a change of
 * numbers reads no texture file, keeps the pipelines and targets, and draws what a new renderer
 * of that material draws; a composite-only number (specular) leaves the light maps; a
 * new texture path, or a file changed on disk, reads that file alone (all of its kind when the
 * kind's array changes size); a variant change fetches
 * new pipelines; a light-map size change rebuilds the light maps; a failure changes nothing.
 * On the fragment path and the compute path. Prints (asserts nothing about) the time of each kind of change against a new renderer. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/material.h"
#include "nacre/mesh.h"
#include "nacre/util.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 96

/* The path every renderer here takes: the fragment path, then the compute path's cases. */
static nacre_shading_path g_path = NACRE_PATH_FRAGMENT;

static nacre_material *heart(void)
{
    nacre_material *m = NULL;
    nacre_error err = {0};
    if (nacre_material_load(nt_src("materials/heart.json"), &m, &err) != NACRE_OK) {
        fprintf(stderr, "heart.json: %s\n", err.message);
        exit(1);
    }
    return m;
}

static void set_path(char **slot, const char *path)
{
    free(*slot);
    *slot = rt_strdup(path);
}

static bool frame(nacre_renderer *r, nacre_image *out)
{
    nacre_error err = {0};
    nacre_image_free(out);
    if (nacre_renderer_render(r, NULL, &err) == NACRE_OK && nacre_renderer_read_image(r, out, &err) == NACRE_OK)
        return true;
    fprintf(stderr, "frame: %s\n", err.message);
    return false;
}

/* The renderer's image equals a new renderer's of the same material, exactly. */
static void check_as_fresh(nacre_context *ctx, const nacre_image *img, const nacre_material *m, const nacre_mesh *mesh,
                           const char *what)
{
    nacre_image fresh = {0};
    CHECK(rt_render(ctx, m, mesh, SIZE, SIZE, g_path, NULL, &fresh, NULL));
    double d = rt_max_diff(img, &fresh);
    CHECK_MSG(d == 0, "%s: differs from a new renderer of the material by %.3g", what, d);
    nacre_image_free(&fresh);
}

typedef struct rig {
    nacre_context *ctx;
    nacre_mesh *mesh;
    nacre_renderer *r;
    nacre_image img;
    const nacre_stats *s;
} rig;

static bool rig_start(rig *g, nacre_context *ctx, nacre_mesh *mesh, const nacre_material *m)
{
    memset(g, 0, sizeof *g);
    g->ctx = ctx, g->mesh = mesh;
    if (!rt_render(ctx, m, mesh, SIZE, SIZE, g_path, NULL, &g->img, &g->r)) return false;
    g->s = nacre_renderer_stats(g->r);
    return true;
}

static void rig_stop(rig *g)
{
    nacre_image_free(&g->img);
    nacre_renderer_destroy(g->r);
}

/* set_material, then a frame: the reads and pipelines it took. */
static bool apply(rig *g, const nacre_material *m, uint32_t *reads, uint32_t *pipelines, uint32_t *lit)
{
    uint32_t r0 = g->s->texture_reads, p0 = g->s->pipeline_count, l0 = g->s->lightmap_updates;
    nacre_error err = {0};
    nacre_result res = nacre_renderer_set_material(g->r, 0, m, &err);
    CHECK_MSG(res == NACRE_OK, "set_material: %s", err.message);
    if (res != NACRE_OK || !frame(g->r, &g->img)) return false;
    *reads = g->s->texture_reads - r0, *pipelines = g->s->pipeline_count - p0, *lit = g->s->lightmap_updates - l0;
    return true;
}

static void test_numbers(nacre_context *ctx, nacre_mesh *mesh)
{
    nacre_material *m = heart();
    rig g;
    if (!rig_start(&g, ctx, mesh, m)) return;
    CHECK_MSG(g.s->texture_reads == 4, "heart.json has 4 maps; %u reads", g.s->texture_reads);
    nacre_image first = g.img;
    g.img = (nacre_image){0};
    uint32_t targets = g.s->target_count;

    /* Depth and tint: the layer block, and light maps recomputed from it. */
    m->layers[1].depth_m *= 2;
    m->layers[0].tint[1] = 0.5f;
    uint32_t reads, pipes, lit;
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK_MSG(reads == 0, "a change of numbers read %u files", reads);
        CHECK_MSG(pipes == 0, "a change of numbers fetched %u pipelines", pipes);
        CHECK(lit == 1 && g.s->target_count == targets);
        CHECK_MSG(rt_max_diff(&first, &g.img) > 0.02, "depth and tint changed nothing on screen");
        check_as_fresh(ctx, &g.img, m, mesh, "depth and tint");
    }
    /* Specular reaches the composite alone: the light maps stay. */
    m->specular_strength = 0.9f;
    m->specular_power = 20;
    nacre_image before = g.img;
    g.img = (nacre_image){0};
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK(reads == 0 && pipes == 0);
        CHECK_MSG(lit == 0, "a specular change recomputed the light maps");
        CHECK(rt_max_diff(&before, &g.img) > 0.001);
        check_as_fresh(ctx, &g.img, m, mesh, "specular");
    }
    /* The ambient light is in the light maps. */
    m->ambient[0] *= 3;
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK(reads == 0 && pipes == 0 && lit == 1);
        check_as_fresh(ctx, &g.img, m, mesh, "ambient");
    }
    nacre_image_free(&before);
    nacre_image_free(&first);
    rig_stop(&g);
    nacre_material_destroy(m);
}

static void solid(double u, double v, const void *user, float rgba[4])
{
    (void)user;
    bool on = ((int)(u * 8) + (int)(v * 8)) & 1;
    rgba[0] = on ? 0.8f : 0.1f, rgba[1] = 0.3f, rgba[2] = on ? 0.1f : 0.7f, rgba[3] = 1;
}

static void test_textures(nacre_context *ctx, nacre_mesh *mesh)
{
    nacre_material *m = heart();
    /* A clear gap, so the muscle's map is on screen: 3 mm of the myocardium's medium return
     * nearly all the light before the floor (docs/physics.md 9). */
    for (int c = 0; c < 3; ++c) m->layers[1].sigma_s[c] = m->layers[1].sigma_a[c] = 0;
    rig g;
    if (!rig_start(&g, ctx, mesh, m)) return;
    char copy[2048];
    rt_scratch(copy, sizeof copy, "reload_muscle.png");
    CHECK(rt_copy_file(m->layers[1].base_path, copy));
    /* The same pixels under another name: that file alone is read, the membrane is copied on
     * the GPU into the new array (the same size: the membrane's 1024x512). */
    set_path(&m->layers[1].base_path, copy);
    uint32_t reads, pipes, lit;
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK_MSG(reads == 1, "a new path read %u files", reads);
        CHECK(pipes == 0 && lit == 1);
        check_as_fresh(ctx, &g.img, m, mesh, "new base path");
    }
    /* The file changes on disk: the same material reads it again, and it alone. */
    nacre_image before = g.img;
    g.img = (nacre_image){0};
    CHECK(rt_write_texture(copy, 256, 256, false, solid, NULL));
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK_MSG(reads == 1, "a changed file read %u files", reads);

        CHECK_MSG(rt_max_diff(&before, &g.img) > 0.02, "the new texture is not on screen");
        check_as_fresh(ctx, &g.img, m, mesh, "changed file");
    }
    /* A file wider than the array (1024x512): every base map is read again at the new size. */
    CHECK(rt_write_texture(copy, 2048, 256, false, solid, NULL));
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK_MSG(reads == 2, "a wider file: %u reads, wanted the two base maps", reads);
        check_as_fresh(ctx, &g.img, m, mesh, "wider file");
        nacre_renderer *fresh = NULL;
        nacre_image tmp = {0};
        if (rt_render(ctx, m, mesh, SIZE, SIZE, g_path, NULL, &tmp, &fresh))
            CHECK_MSG(nacre_renderer_stats(fresh)->texture_bytes == g.s->texture_bytes, "texture bytes %llu, new: %llu",
                      (unsigned long long)g.s->texture_bytes,
                      (unsigned long long)nacre_renderer_stats(fresh)->texture_bytes);
        nacre_image_free(&tmp);
        nacre_renderer_destroy(fresh);
    }
    /* Nothing changed: nothing read. */
    if (apply(&g, m, &reads, &pipes, &lit)) CHECK(reads == 0 && pipes == 0 && lit == 0);
    /* A map that cannot be read: an error, and the object as it was. */
    nacre_material *bad = heart();
    set_path(&bad->layers[1].normal_path, "/nonexistent/normal.png");
    nacre_error err = {0};
    CHECK(nacre_renderer_set_material(g.r, 0, bad, &err) == NACRE_ERROR_IO);
    CHECK_STR_CONTAINS(err.message, "/nonexistent/normal.png");
    nacre_image again = {0};
    if (frame(g.r, &again)) CHECK_MSG(rt_max_diff(&again, &g.img) == 0, "a refused material changed the image");
    nacre_image_free(&again);
    nacre_image_free(&before);
    nacre_material_destroy(bad);
    rig_stop(&g);
    nacre_material_destroy(m);
}

static bool lists(const nacre_object_stats *os, const char *needle)
{
    for (uint32_t i = 0; i < os->pipeline_count; ++i)
        if (strstr(os->pipelines[i], needle)) return true;
    return false;
}

static void test_variant_and_size(nacre_context *ctx, nacre_mesh *mesh)
{
    nacre_material *m = heart();
    rig g;
    if (!rig_start(&g, ctx, mesh, m)) return;
    /* taps is a specialization constant: new pipelines, no file. */
    m->taps = 4;
    uint32_t reads, pipes, lit;
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK(reads == 0 && lit == 1);
        CHECK_MSG(pipes > 0, "a taps change fetched no pipeline");
        CHECK_MSG(lists(&g.s->objects[0], "taps=4") && !lists(&g.s->objects[0], "taps=12"),
                  "the object's pipelines should be those of taps 4");
        check_as_fresh(ctx, &g.img, m, mesh, "taps 4");
    }
    /* Pyramids for blurred maps: the muscle's base (layer 1 blurs it) is read again to build its
     * pyramid, the membrane's is copied; a new variant too (BASE_PYRAMID). */
    m->base_blur = NACRE_BASE_BLUR_PYRAMID;
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK_MSG(reads == 1, "base_blur pyramid read %u files", reads);
        CHECK(pipes > 0 && g.s->pyramid_count == 1);
        check_as_fresh(ctx, &g.img, m, mesh, "base_blur pyramid");
    }
    /* The light-map size: other targets, still no file read. */
    m->lightmap_size = 256;
    if (apply(&g, m, &reads, &pipes, &lit)) {
        CHECK(reads == 0 && lit == 1);
        CHECK(g.s->objects[0].lightmap_size == 256);
        bool found = false;
        for (uint32_t i = 0; i < g.s->target_count; ++i)
            if (!strcmp(g.s->targets[i].name, "lightmaps")) found = g.s->targets[i].width == 256;
        CHECK_MSG(found, "no 256x256 light maps among the targets");
        check_as_fresh(ctx, &g.img, m, mesh, "lightmap_size 256");
    }
    rig_stop(&g);
    nacre_material_destroy(m);
}

static double ms_of(nacre_renderer *r, const nacre_material *m, bool with_frame)
{
    double t0 = nacre_now_ms();
    nacre_error err = {0};
    if (nacre_renderer_set_material(r, 0, m, &err) != NACRE_OK) fprintf(stderr, "set_material: %s\n", err.message);
    if (with_frame) nacre_renderer_render(r, NULL, &err);
    return nacre_now_ms() - t0;
}

/* Printed, not asserted: a slider's set_material against one that reads every map again (what
 * each call cost before numbers were told from resources) and a new renderer. */
static void test_times(nacre_context *ctx, nacre_mesh *mesh)
{
    nacre_material *m = heart();
    char dir[2048], path[2200];
    rt_scratch(dir, sizeof dir, "");
    const char *names[4] = {"t_membrane.png", "t_membrane_n.png", "t_muscle.png", "t_muscle_n.png"};
    char **slots[4] = {&m->layers[0].base_path, &m->layers[0].normal_path, &m->layers[1].base_path,
                       &m->layers[1].normal_path};
    for (int i = 0; i < 4; ++i) {
        snprintf(path, sizeof path, "%s%s", dir, names[i]);
        CHECK(rt_copy_file(*slots[i], path));
        set_path(slots[i], path);
    }
    int sizes[3] = {256, 512, 1024};
    for (int s = 0; s < 3; ++s) {
        nacre_renderer *r = NULL;
        nacre_error err = {0};
        double t0 = nacre_now_ms();
        nacre_renderer_desc d = {.material = m, .mesh = mesh, .width = sizes[s], .height = sizes[s], .path = g_path};
        if (nacre_renderer_create(ctx, &d, &r, &err) != NACRE_OK || nacre_renderer_render(r, NULL, &err) != NACRE_OK) {
            fprintf(stderr, "times: %s\n", err.message);
            nacre_renderer_destroy(r);
            break;
        }
        double create = nacre_now_ms() - t0;
        double num = 1e30, num_f = 1e30, all = 1e30, all_f = 1e30;
        for (int rep = 0; rep < 2; ++rep) {
            m->layers[1].depth_m *= rep & 1 ? 0.5f : 2.0f;
            num = fmin(num, ms_of(r, m, false));
            m->layers[1].depth_m *= rep & 1 ? 2.0f : 0.5f;
            num_f = fmin(num_f, ms_of(r, m, true));
            for (int i = 0; i < 4; ++i) { /* a new file under each name: every map read again */
                char tmp[2300];
                snprintf(tmp, sizeof tmp, "%s.new", *slots[i]);
                rt_copy_file(*slots[i], tmp);
                rename(tmp, *slots[i]);
            }
            all = fmin(all, ms_of(r, m, false));
            for (int i = 0; i < 4; ++i) {
                char tmp[2300];
                snprintf(tmp, sizeof tmp, "%s.new", *slots[i]);
                rt_copy_file(*slots[i], tmp);
                rename(tmp, *slots[i]);
            }
            all_f = fmin(all_f, ms_of(r, m, true));
        }
        printf("heart %4dx%-4d set_material: numbers %7.2f ms (%7.2f with the next frame), every map read %7.2f ms "
               "(%7.2f), new renderer and frame %7.2f ms\n",
               sizes[s], sizes[s], num, num_f, all, all_f, create);
        nacre_renderer_destroy(r);
    }
    nacre_material_destroy(m);
}

int main(int argc, char **argv)
{
    argc = nt_init(argc, argv, "render_reload");
    (void)argc;
    nacre_context *ctx = rt_context_create();
    nacre_mesh *mesh = NULL;
    nacre_error err = {0};
    if (nacre_mesh_create_builtin("heart", &mesh, &err) != NACRE_OK) {
        fprintf(stderr, "heart mesh: %s\n", err.message);
        return 1;
    }
    NT_RUN_WITH(test_numbers, ctx, mesh);
    NT_RUN_WITH(test_textures, ctx, mesh);
    NT_RUN_WITH(test_variant_and_size, ctx, mesh);
    g_path = NACRE_PATH_COMPUTE; /* other sets: the G-buffer and the compute composite's */
    NT_CASE("test_numbers_compute", test_numbers(ctx, mesh));
    NT_CASE("test_textures_compute", test_textures(ctx, mesh));
    g_path = NACRE_PATH_AUTO;
    NT_RUN_WITH(test_times, ctx, mesh);
    nacre_mesh_destroy(mesh);
    rt_context_finish(ctx);
    return nt_finish("render_reload");
}
