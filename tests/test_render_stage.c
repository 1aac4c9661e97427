/* Staged light maps (nacre_renderer_desc.lightmap_steps, in bands with lightmap_texels): a build spread over frames ends in
 * exactly the picture of a one-frame build (bit for bit: the same passes on the same data, the
 * copy into the shown maps exact); while it is under way each frame is a complete earlier state
 * (the normal-taps preview, or the last finished build with its own lights), never a partial
 * light map; a frame records at most lightmap_steps light-map passes. Validation, with
 * synchronization validation, is on (tests/CMakeLists.txt). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/scene.h"
#include "render_util.h"
#include "testlib.h"

#define SIZE 64

static nacre_mesh *sphere_at(float dx)
{
    nacre_mesh *m = NULL;
    nacre_error err = {0};
    if (nacre_mesh_create_builtin("sphere", &m, &err) != NACRE_OK) {
        fprintf(stderr, "sphere: %s\n", err.message);
        exit(1);
    }
    for (uint32_t i = 0; i < m->vertex_count; ++i) m->vertices[i].position[0] += dx;
    m->bounds_min[0] += dx, m->bounds_max[0] += dx;
    return m;
}

/* `layers` constant layers, a colour each, thin gaps: every layer's light map shows. */
static nacre_material *material(int layers, nacre_lighting mode, nacre_propagation prop)
{
    nacre_material *m = nacre_material_create_default(layers);
    m->lighting = mode;
    m->propagation = prop;
    m->lightmap_size = 64;
    for (int k = 0; k < layers; ++k) {
        m->layers[k].base_color[0] = 0.3f + 0.15f * (float)(k % 4);
        m->layers[k].base_color[1] = 0.8f - 0.1f * (float)k;
        m->layers[k].base_color[2] = 0.2f + 0.2f * (float)(k % 3);
        m->layers[k].opacity = k + 1 == layers ? 1.0f : 0.5f;
        if (k > 0) m->layers[k].depth_m = 0.002f;
    }
    return m;
}

static nacre_frame_desc lit(float yaw)
{
    nacre_frame_desc f = {.camera = {.yaw_deg = 20, .pitch_deg = 10}, .light_count = 1};
    f.lights[0] = rt_dir_light(yaw, 35, 1, 1, 1, 1);
    return f;
}

static bool is_lightmap_pass(const char *name)
{
    return !strcmp(name, "lightmap") || !strcmp(name, "dilate") || !strncmp(name, "propagate-", 10) ||
           !strcmp(name, "lightmap-publish");
}

/* Light-map passes run so far (the totals' run counts). */
static uint32_t lightmap_runs(const nacre_renderer *r)
{
    const nacre_stats *s = nacre_renderer_stats(r);
    uint32_t n = 0;
    for (uint32_t i = 0; i < s->pass_count; ++i)
        if (is_lightmap_pass(s->passes[i].name)) n += s->passes[i].runs;
    return n;
}

/* Frames that drew the objects (the composite's runs). */
static uint32_t composite_runs(const nacre_renderer *r)
{
    const nacre_stats *s = nacre_renderer_stats(r);
    for (uint32_t i = 0; i < s->pass_count; ++i)
        if (!strcmp(s->passes[i].name, "composite")) return s->passes[i].runs;
    return 0;
}

static int bits(unsigned x)
{
    int n = 0;
    for (; x; x &= x - 1) ++n;
    return n;
}

static nacre_renderer *make(nacre_context *ctx, const nacre_renderer_desc *base, uint32_t steps)
{
    nacre_renderer_desc d = *base;
    d.width = d.height = SIZE;
    d.lightmap_steps = steps;
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    nacre_result res = nacre_renderer_create(ctx, &d, &r, &err);
    CHECK_MSG(res == NACRE_OK, "nacre_renderer_create: %s", err.message);
    return res == NACRE_OK ? r : NULL;
}

static bool frame(nacre_renderer *r, const nacre_frame_desc *f, nacre_image *out)
{
    nacre_error err = {0};
    nacre_result res = nacre_renderer_render(r, f, &err);
    if (res == NACRE_OK) res = nacre_renderer_read_image(r, out, &err);
    CHECK_MSG(res == NACRE_OK, "render: %s", err.message);
    return res == NACRE_OK;
}

/* One frame of a fresh renderer of `d` with `steps` (0: unstaged), read back. */
static bool picture(nacre_context *ctx, const nacre_renderer_desc *d, uint32_t steps, const nacre_frame_desc *f,
                    nacre_image *out)
{
    nacre_renderer *r = make(ctx, d, steps);
    bool ok = r && frame(r, f, out);
    nacre_renderer_destroy(r);
    return ok;
}

/* Frames of staged renderer r at frame f until it is done refining (at most `limit`; a
 * negative limit: exactly -limit frames, done or not): each image one of `allowed` (the first
 * `n`; its index into *seen as a bit), each frame's light-map passes at most `steps`. Returns
 * the frames drawn, the last image in *last. */
static int refine(nacre_renderer *r, const nacre_frame_desc *f, uint32_t steps, const nacre_image *allowed, int n,
                  unsigned *seen, nacre_image *last, int limit)
{
    bool exact = limit < 0;
    if (exact) limit = -limit;
    int frames = 0;
    for (; frames < limit; ++frames) {
        uint32_t before = lightmap_runs(r);
        nacre_image img = {0};
        if (!frame(r, f, &img)) return -1;
        uint32_t ran = lightmap_runs(r) - before;
        CHECK_MSG(ran <= steps, "frame %d recorded %u light-map passes, more than %u", frames, ran, steps);
        int match = -1;
        for (int i = 0; i < n && match < 0; ++i)
            if (rt_max_diff(&img, &allowed[i]) == 0) match = i;
        CHECK_MSG(match >= 0, "frame %d is none of the complete states (nearest differs by %g)", frames,
                  rt_max_diff(&img, &allowed[n - 1]));
        if (match >= 0) *seen |= 1u << match;
        nacre_image_free(last);
        *last = img;
        if (!exact && !nacre_renderer_refining(r, NULL, NULL)) return frames + 1;
    }
    CHECK_MSG(exact, "still refining after %d frames", limit);
    return frames;
}

/* From the preview to the one-frame picture: `d` staged at `steps` against the one-frame
 * pictures of states[0..n-1]: states[0] the normal-taps preview, states[n-1] `d` itself, and
 * between them (a scene) each mix of objects finished and not. */
static void check_build(nacre_context *ctx, const char *label, const nacre_renderer_desc *d,
                        const nacre_renderer_desc *states, int n, uint32_t steps, int expect_frames)
{
    nacre_frame_desc f = lit(35);
    nacre_image want[4] = {{0}}, last = {0};
    nacre_renderer *r = NULL;
    for (int i = 0; i < n; ++i)
        if (!picture(ctx, &states[i], 0, &f, &want[i])) goto done;
    CHECK_MSG(rt_max_diff(&want[0], &want[n - 1]) > 1e-3, "%s: the preview differs from the light maps", label);
    if (!(r = make(ctx, d, steps))) goto done;
    uint32_t done_steps = 0, total = 0;
    CHECK(nacre_renderer_refining(r, &done_steps, &total) && done_steps == 0 && total > steps); /* due */
    unsigned seen = 0;
    nacre_image first = {0};
    CHECK(frame(r, &f, &first));
    CHECK_MSG(rt_max_diff(&first, &want[0]) == 0, "%s: the first frame is the normal-taps preview", label);
    CHECK(nacre_renderer_refining(r, &done_steps, &total) && done_steps == steps && total > steps);
    nacre_image_free(&first);
    uint32_t drawn = composite_runs(r);
    int frames = refine(r, &f, steps, want, n, &seen, &last, 200);
    /* A still view draws only when the picture changes: once per object finished. */
    CHECK_MSG(composite_runs(r) - drawn == (uint32_t)bits(seen) - 1, "%s: %u frames drew, %d states", label,
              composite_runs(r) - drawn, bits(seen));
    printf("%s: %d more frames at %u steps; light-map updates %u; states seen %x\n", label, frames, steps,
           nacre_renderer_stats(r)->lightmap_updates, seen);
    CHECK_MSG(frames + 1 == expect_frames, "%s: %d frames, expected %d", label, frames + 1, expect_frames);
    CHECK_MSG(rt_max_diff(&last, &want[n - 1]) == 0, "%s: the final picture is the one-frame build's (diff %g)",
              label, rt_max_diff(&last, &want[n - 1]));
    /* Complete: the next frames build nothing more. */
    uint32_t before = lightmap_runs(r);
    nacre_image again = {0};
    CHECK(frame(r, &f, &again) && rt_max_diff(&again, &want[n - 1]) == 0 && lightmap_runs(r) == before);
    nacre_image_free(&again);
done:
    nacre_renderer_destroy(r);
    for (int i = 0; i < n; ++i) nacre_image_free(&want[i]);
    nacre_image_free(&last);
}

static void test_layers(nacre_context *ctx, const nacre_mesh *mesh)
{
    static const nacre_propagation props[] = {NACRE_PROPAGATION_DISC, NACRE_PROPAGATION_GAUSSIAN,
                                              NACRE_PROPAGATION_PYRAMID};
    static const char *names[] = {"disc", "gaussian", "pyramid"};
    for (int i = 0; i < 3; ++i) {
        nacre_material *m = material(5, NACRE_LIGHTING_LIGHTMAP, props[i]);
        nacre_material *p = material(5, NACRE_LIGHTING_NORMAL_TAPS, props[i]);
        char label[64];
        snprintf(label, sizeof label, "5 layers, %s", names[i]);
        /* raster, dilation, 4 propagations, the copy: 7 passes, 1 a frame */
        nacre_renderer_desc states[2] = {{.material = p, .mesh = mesh}, {.material = m, .mesh = mesh}};
        check_build(ctx, label, &states[1], states, 2, 1, 7);
        nacre_material_destroy(m), nacre_material_destroy(p);
    }
}

/* Passes in bands (lightmap_texels): a 64^2 light map at 64 x 24 texels a step is three bands
 * of rows (24, 24, 16: the last one short), every pass split, a propagation's sweeps one after
 * the other (the Gaussian's u then v, the pyramid's level 0, its levels, its read), and the
 * picture still the one-frame build's bit for bit (check_build). */
static void test_bands(nacre_context *ctx, const nacre_mesh *mesh)
{
    static const nacre_propagation props[] = {NACRE_PROPAGATION_DISC, NACRE_PROPAGATION_GAUSSIAN,
                                              NACRE_PROPAGATION_PYRAMID};
    static const char *names[] = {"disc", "gaussian", "pyramid"};
    /* raster 3, dilation 3, 3 propagations of 3 (disc), 6 (u, v) or 7 (level 0, levels, read)
     * steps, the copy 1 */
    static const int steps[] = {3 + 3 + 3 * 3 + 1, 3 + 3 + 3 * 6 + 1, 3 + 3 + 3 * 7 + 1};
    for (int i = 0; i < 3; ++i) {
        nacre_material *m = material(4, NACRE_LIGHTING_LIGHTMAP, props[i]);
        nacre_material *p = material(4, NACRE_LIGHTING_NORMAL_TAPS, props[i]);
        char label[64];
        snprintf(label, sizeof label, "4 layers in bands, %s", names[i]);
        nacre_renderer_desc states[2] = {{.material = p, .mesh = mesh},
                                         {.material = m, .mesh = mesh, .lightmap_texels = 64 * 24}};
        check_build(ctx, label, &states[1], states, 2, 1, steps[i]);
        /* Three steps a frame: the bands go three at a time, the same picture. */
        check_build(ctx, label, &states[1], states, 2, 3, (steps[i] + 2) / 3);
        nacre_material_destroy(m), nacre_material_destroy(p);
    }
}

typedef struct three {
    nacre_mesh *mesh[3];
    nacre_material *mat[3], *pre[3];
    nacre_scene_object obj[4][3]; /* by state: bit 0 object 0 finished, bit 1 object 2 */
    nacre_scene scene[4];
} three;

/* Three spheres: 3 layers in light maps, one in normal-taps, 4 layers in light maps. */
static void make_three(three *t)
{
    memset(t, 0, sizeof *t);
    const int layers[3] = {3, 2, 4};
    for (int i = 0; i < 3; ++i) {
        t->mesh[i] = sphere_at(0.07f * (float)(i - 1));
        t->mat[i] = material(layers[i], i == 1 ? NACRE_LIGHTING_NORMAL_TAPS : NACRE_LIGHTING_LIGHTMAP,
                             NACRE_PROPAGATION_DISC);
        t->pre[i] = material(layers[i], NACRE_LIGHTING_NORMAL_TAPS, NACRE_PROPAGATION_DISC);
    }
    for (int s = 0; s < 4; ++s) {
        for (int i = 0; i < 3; ++i) {
            bool done = i == 1 || (i == 0 && (s & 1)) || (i == 2 && (s & 2));
            t->obj[s][i] = (nacre_scene_object){.mesh = t->mesh[i], .material = done ? t->mat[i] : t->pre[i],
                                                .name = (char *)"sphere"};
        }
        t->scene[s] = (nacre_scene){.objects = t->obj[s], .object_count = 3};
    }
}

static void free_three(three *t)
{
    for (int i = 0; i < 3; ++i)
        nacre_mesh_destroy(t->mesh[i]), nacre_material_destroy(t->mat[i]), nacre_material_destroy(t->pre[i]);
}

static void test_scene(nacre_context *ctx)
{
    three t;
    make_three(&t);
    /* 3 + 1 and 4 + 1 passes plus a copy each: 11 at 2 a frame */
    nacre_renderer_desc states[4];
    for (int s = 0; s < 4; ++s) states[s] = (nacre_renderer_desc){.scene = &t.scene[s]};
    check_build(ctx, "scene of three", &states[3], states, 4, 2, 6);
    free_three(&t);
}

/* Lights that change under a build: the build finishes with its own lights (a complete picture
 * lit by them), then the next one starts; never the new lights on the old light maps. */
static void test_light_change(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_material *m = material(4, NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    nacre_material *p = material(4, NACRE_LIGHTING_NORMAL_TAPS, NACRE_PROPAGATION_DISC);
    nacre_renderer_desc d = {.material = m, .mesh = mesh}, pd = {.material = p, .mesh = mesh};
    nacre_frame_desc a = lit(35), b = lit(-80), c = lit(150);
    /* preview A, preview B, built A, built B, built C */
    nacre_image want[5] = {{0}}, last = {0};
    nacre_renderer *r = NULL;
    if (!picture(ctx, &pd, 0, &a, &want[0]) || !picture(ctx, &pd, 0, &b, &want[1]) ||
        !picture(ctx, &d, 0, &a, &want[2]) || !picture(ctx, &d, 0, &b, &want[3]) || !picture(ctx, &d, 0, &c, &want[4]))
        goto done;
    CHECK(rt_max_diff(&want[2], &want[3]) > 1e-3 && rt_max_diff(&want[3], &want[4]) > 1e-3);
    if (!(r = make(ctx, &d, 1))) goto done;
    unsigned seen = 0;
    /* From the preview: two steps lit by A, then B until done. */
    CHECK(refine(r, &a, 1, want, 4, &seen, &last, -2) == 2);
    int frames = refine(r, &b, 1, want, 4, &seen, &last, 100);
    CHECK_MSG(seen == 0xf, "preview A, preview B, A's build and B's build all shown (seen %x)", seen);
    CHECK_MSG(rt_max_diff(&last, &want[3]) == 0, "ends with B's one-frame picture");
    printf("light change from the preview: %d frames after the change, states seen %x\n", frames, seen);
    /* From complete light maps: the old picture with its own lights until C's are complete. */
    seen = 0;
    frames = refine(r, &c, 1, want + 3, 2, &seen, &last, 100);
    CHECK_MSG(seen == 3 && frames == 6, "B's picture, then C's after its 6 passes (seen %x, %d frames)", seen, frames);
    CHECK_MSG(rt_max_diff(&last, &want[4]) == 0, "ends with C's one-frame picture");
    CHECK(nacre_renderer_stats(r)->lightmap_updates == 3);
done:
    nacre_renderer_destroy(r);
    for (int i = 0; i < 5; ++i) nacre_image_free(&want[i]);
    nacre_image_free(&last);
    nacre_material_destroy(m), nacre_material_destroy(p);
}

/* A view that moves while a build is under way is drawn each frame (the preview at the new
 * camera); a still one keeps its picture until the light maps are complete. */
static void test_moving_view(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_material *m = material(4, NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    nacre_material *p = material(4, NACRE_LIGHTING_NORMAL_TAPS, NACRE_PROPAGATION_DISC);
    nacre_renderer_desc d = {.material = m, .mesh = mesh}, pd = {.material = p, .mesh = mesh};
    nacre_frame_desc f[3] = {lit(35), lit(35), lit(35)};
    f[1].camera.yaw_deg = 70, f[2].camera.yaw_deg = -40;
    nacre_image pre[3] = {{0}}, done = {0}, img = {0};
    nacre_renderer *r = NULL;
    for (int i = 0; i < 3; ++i)
        if (!picture(ctx, &pd, 0, &f[i], &pre[i])) goto out;
    if (!picture(ctx, &d, 0, &f[2], &done) || !(r = make(ctx, &d, 1))) goto out;
    for (int i = 0; i < 3; ++i) {
        uint32_t drawn = composite_runs(r);
        CHECK(frame(r, &f[i], &img) && rt_max_diff(&img, &pre[i]) == 0 && composite_runs(r) == drawn + 1);
        nacre_image_free(&img);
    }
    unsigned seen = 0;
    CHECK(refine(r, &f[2], 1, (nacre_image[]){pre[2], done}, 2, &seen, &img, 20) == 3 && seen == 3);
    CHECK(rt_max_diff(&img, &done) == 0);
out:
    nacre_renderer_destroy(r);
    for (int i = 0; i < 3; ++i) nacre_image_free(&pre[i]);
    nacre_image_free(&done), nacre_image_free(&img);
    nacre_material_destroy(m), nacre_material_destroy(p);
}

/* set_material with new resources (another layer count): the old object stays on screen until
 * the new one's light maps are complete; the light maps read back are the shown ones. */
static void test_set_material(nacre_context *ctx, const nacre_mesh *mesh)
{
    nacre_material *m3 = material(3, NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    nacre_material *m5 = material(5, NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    nacre_material *p3 = material(3, NACRE_LIGHTING_NORMAL_TAPS, NACRE_PROPAGATION_DISC);
    nacre_frame_desc f = lit(35);
    /* the 3-layer preview, the 3-layer picture, the 5-layer one */
    nacre_image all[3] = {{0}}, *want = all + 1, last = {0}, lm = {0}, lm_want = {0};
    nacre_renderer *r = NULL, *u = NULL;
    if (!picture(ctx, &(nacre_renderer_desc){.material = p3, .mesh = mesh}, 0, &f, &all[0])) goto done;
    if (!picture(ctx, &(nacre_renderer_desc){.material = m3, .mesh = mesh}, 0, &f, &want[0])) goto done;
    if (!(u = make(ctx, &(nacre_renderer_desc){.material = m5, .mesh = mesh}, 0)) || !frame(u, &f, &want[1])) goto done;
    if (!(r = make(ctx, &(nacre_renderer_desc){.material = m3, .mesh = mesh}, 3))) goto done;
    unsigned seen = 0;
    CHECK(refine(r, &f, 3, all, 3, &seen, &last, 20) == 2 && seen == 3); /* 5 passes at 3 a frame */
    nacre_error err = {0};
    CHECK_MSG(nacre_renderer_set_material(r, 0, m5, &err) == NACRE_OK, "set_material: %s", err.message);
    CHECK(nacre_renderer_read_lightmap(r, 2, &lm, &err) == NACRE_OK); /* the old object's, still shown */
    nacre_image_free(&lm);
    /* A material refused while the replacement is built leaves that build going. */
    nacre_material *bad = material(5, NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    bad->layers[2].depth_m = -1;
    CHECK(nacre_renderer_set_material(r, 0, bad, &err) != NACRE_OK && nacre_renderer_refining(r, NULL, NULL));
    nacre_material_destroy(bad);
    /* The object on screen did not change: a still view keeps its picture, no composite drawn. */
    uint32_t drawn = composite_runs(r);
    nacre_image kept = {0};
    CHECK(frame(r, &f, &kept) && rt_max_diff(&kept, &want[0]) == 0);
    CHECK_MSG(composite_runs(r) == drawn, "the frame after a staged set_material keeps the picture (%u composites)",
              composite_runs(r) - drawn);
    nacre_image_free(&kept);
    seen = 0;
    int frames = refine(r, &f, 3, want, 2, &seen, &last, 20);
    CHECK_MSG(seen == 3 && frames == 2, "the 3-layer picture, then the 5-layer one (seen %x, %d frames)", seen, frames);
    CHECK(rt_max_diff(&last, &want[1]) == 0);
    CHECK(nacre_renderer_stats(r)->objects[0].layer_count == 5);
    CHECK(nacre_renderer_read_lightmap(r, 4, &lm, &err) == NACRE_OK &&
          nacre_renderer_read_lightmap(u, 4, &lm_want, &err) == NACRE_OK && rt_max_diff(&lm, &lm_want) == 0);
done:
    nacre_renderer_destroy(r), nacre_renderer_destroy(u);
    for (int i = 0; i < 3; ++i) nacre_image_free(&all[i]);
    nacre_image_free(&last), nacre_image_free(&lm), nacre_image_free(&lm_want);
    nacre_material_destroy(m3), nacre_material_destroy(m5), nacre_material_destroy(p3);
}

int main(int argc, char **argv)
{
    nt_init(argc, argv, "test_render_stage");
    nacre_context *ctx = rt_context_create();
    nacre_mesh *sphere = sphere_at(0);
    NT_RUN_WITH(test_layers, ctx, sphere);
    NT_RUN_WITH(test_bands, ctx, sphere);
    NT_RUN_WITH(test_scene, ctx);
    NT_RUN_WITH(test_light_change, ctx, sphere);
    NT_RUN_WITH(test_moving_view, ctx, sphere);
    NT_RUN_WITH(test_set_material, ctx, sphere);
    /* Not into an application's frames: refused with the reason. */
    nacre_material *m = material(2, NACRE_LIGHTING_LIGHTMAP, NACRE_PROPAGATION_DISC);
    nacre_renderer *r = NULL;
    nacre_error err = {0};
    CHECK(nacre_renderer_create(ctx,
                                &(nacre_renderer_desc){.material = m, .mesh = sphere, .lightmap_steps = 2,
                                                       .frames_in_flight = 2},
                                &r, &err) == NACRE_ERROR_UNSUPPORTED &&
          !r && strstr(err.message, "frames_in_flight"));
    nacre_material_destroy(m);
    nacre_mesh_destroy(sphere);
    rt_context_finish(ctx);
    return nt_finish("test_render_stage");
}
