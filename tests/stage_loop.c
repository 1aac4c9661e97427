/* The viewer's loop without a window, timed (docs/performance.md, "The viewer never blocks"):
 * a normal-taps preview renderer is made and drawn, the light-map materials are set on it
 * (nacre_renderer_set_material, as the viewer's refine does), then frames are drawn until the
 * light maps are complete. Prints each blocking call (create, set_material), the preview frame
 * (its first-use compiles included), and of the frames after set_material the longest: CPU wall
 * of render (record, submit, wait), its GPU timestamps, and the light-map passes' part of them.
 *
 *   stage_loop [--steps N] [--size WxH] [--mesh NAME] MATERIAL.json|SCENE.json
 *
 * --steps 0 is today's one-frame build; N > 0 stages it (nacre_renderer_desc.lightmap_steps). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nacre/nacre.h"
#include "nacre/scene.h"
#include "nacre/util.h"

static bool is_lightmap_pass(const char *name)
{
    return !strcmp(name, "lightmap") || !strcmp(name, "dilate") || !strncmp(name, "propagate-", 10) ||
           !strcmp(name, "lightmap-publish");
}

/* GPU ms of the light-map passes that ran since `runs` was taken (the totals' run counts). */
static double lightmap_ms(const nacre_stats *s, uint32_t *runs)
{
    double ms = 0;
    for (uint32_t i = 0; i < s->pass_count; ++i) {
        if (is_lightmap_pass(s->passes[i].name) && s->passes[i].runs != runs[i]) ms += s->passes[i].last_ms;
        runs[i] = s->passes[i].runs;
    }
    return ms;
}

static int fail(const char *what, const nacre_error *err)
{
    fprintf(stderr, "stage_loop: %s: %s\n", what, err ? err->message : "");
    return 1;
}

int main(int argc, char **argv)
{
    uint32_t steps = 0;
    int w = 640, h = 400;
    const char *mesh_name = "heart", *path = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--steps") && i + 1 < argc) steps = (uint32_t)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--size") && i + 1 < argc && sscanf(argv[i + 1], "%dx%d", &w, &h) == 2) ++i;
        else if (!strcmp(argv[i], "--mesh") && i + 1 < argc) mesh_name = argv[++i];
        else path = argv[i];
    }
    if (!path || w < 1 || h < 1) {
        fprintf(stderr, "usage: stage_loop [--steps N] [--size WxH] [--mesh NAME] MATERIAL.json|SCENE.json\n");
        return 2;
    }
    nacre_error err = {0};
    nacre_context *ctx = NULL;
    /* Validation as the tests run it ($NACRE_VALIDATE); off for timings. */
    const char *v = getenv("NACRE_VALIDATE");
    nacre_context_desc cd = {.validate = v && *v == '1'};
    if (nacre_context_create(&cd, &ctx, &err) != NACRE_OK) return fail("context", &err);
    nacre_scene *scene = NULL;
    nacre_material *mat = NULL, *preview = NULL;
    nacre_mesh *mesh = NULL;
    bool lm[256] = {0};
    uint32_t count = 1;
    int rc = 1;
    /* The preview's materials: the light-map ones in normal-taps (the viewer's apply.c and
     * viewer_scene.c do the same). */
    if (nacre_scene_load(path, &scene, &err) == NACRE_OK) {
        nacre_scene_fit_lightmaps(scene, w, h);
        count = scene->object_count;
        for (uint32_t i = 0; i < count && i < 256; ++i)
            if ((lm[i] = scene->objects[i].material->lighting == NACRE_LIGHTING_LIGHTMAP))
                scene->objects[i].material->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    } else {
        if (nacre_material_load(path, &mat, &err) != NACRE_OK) return fail(path, &err);
        if (nacre_mesh_create_builtin(mesh_name, &mesh, &err) != NACRE_OK &&
            nacre_mesh_load(mesh_name, &mesh, &err) != NACRE_OK)
            return fail(mesh_name, &err);
        if (nacre_material_clone(mat, &preview, &err) != NACRE_OK) return fail("clone", &err);
        lm[0] = mat->lighting == NACRE_LIGHTING_LIGHTMAP;
        if (lm[0]) preview->lighting = NACRE_LIGHTING_NORMAL_TAPS;
    }
    nacre_renderer_desc desc = {.width = w, .height = h, .lightmap_steps = steps};
    if (scene) desc.scene = scene;
    else desc.material = preview, desc.mesh = mesh;
    nacre_renderer *r = NULL;
    double t0 = nacre_now_ms();
    if (nacre_renderer_create(ctx, &desc, &r, &err) != NACRE_OK) {
        fail("create", &err);
        goto done;
    }
    double create_ms = nacre_now_ms() - t0;
    nacre_frame_desc frame = {0};
    if (scene) frame = scene->frame;
    double cpu_max = 0, gpu_max = 0, lm_max = 0, cpu_first = 0, start = nacre_now_ms(), set_ms = 0, refined_ms = 0;
    uint32_t runs[NACRE_STATS_MAX_PASSES] = {0};
    int frames = 0;
    bool set = false;
    for (; frames < 10000; ++frames) {
        double f0 = nacre_now_ms();
        if (nacre_renderer_render(r, &frame, &err) != NACRE_OK) {
            fail("render", &err);
            goto done;
        }
        double cpu = nacre_now_ms() - f0;
        const nacre_stats *s = nacre_renderer_stats(r);
        double gpu = s->frames > 0 && s->frames <= NACRE_STATS_MAX_FRAMES ? s->frame_ms[s->frames - 1] : 0;
        double lm_ms = lightmap_ms(s, runs);
        if (frames == 0) cpu_first = cpu;
        if (frames > 0 && cpu > cpu_max) cpu_max = cpu;
        if (frames > 0 && gpu > gpu_max) gpu_max = gpu;
        if (lm_ms > lm_max) lm_max = lm_ms;
        if (!set) { /* the preview is up: the light maps go in (viewer.c refine) */
            set = true;
            double s0 = nacre_now_ms();
            for (uint32_t i = 0; i < count; ++i) {
                if (!lm[i < 256 ? i : 255]) continue;
                nacre_material *m = scene ? scene->objects[i].material : mat;
                m->lighting = NACRE_LIGHTING_LIGHTMAP;
                if (nacre_renderer_set_material(r, i, m, &err) != NACRE_OK) {
                    fail("set_material", &err);
                    goto done;
                }
            }
            set_ms = nacre_now_ms() - s0;
            continue;
        }
        if (!nacre_renderer_refining(r, NULL, NULL)) {
            refined_ms = nacre_now_ms() - start;
            ++frames;
            break;
        }
    }
    printf("%s steps %u size %dx%d: create %.0f ms, preview frame %.0f ms, set_material %.0f ms; then %d frames, "
           "the longest %.0f ms CPU (submit+wait) / %.0f ms GPU, light-map passes at most %.0f ms GPU in one; "
           "refined after %.0f ms\n",
           path, steps, w, h, create_ms, cpu_first, set_ms, frames - 1, cpu_max, gpu_max, lm_max, refined_ms);
    rc = 0;
done:
    nacre_renderer_destroy(r);
    nacre_material_destroy(mat), nacre_material_destroy(preview);
    nacre_mesh_destroy(mesh);
    nacre_scene_destroy(scene);
    if (rc == 0 && nacre_context_validation_errors(ctx) > 0) {
        fprintf(stderr, "stage_loop: %u validation error(s)\n", nacre_context_validation_errors(ctx));
        rc = 1;
    }
    nacre_context_destroy(ctx);
    return rc;
}
