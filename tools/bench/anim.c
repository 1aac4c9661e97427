/* The animated case (bench.h, bench_animated): one material on a mesh whose clip plays, and the
 * same material on the same mesh held still, on one renderer: GPU ms per frame held still (light
 * maps reused), with the light moving every frame (light maps recomputed: "a still frame plus one
 * light change"), and with the mesh posed every frame at the clip's times (the light maps follow:
 * recomputed every frame), first by the CPU (the pose and upload timed apart), then by the GPU's
 * skin pass (the palette's CPU time and the pass's GPU time apart). A frame's GPU ms is the stats'. */
#include <math.h>
#include <string.h>

#include "bench.h"

static double last_frame_ms(const nacre_renderer *r)
{
    const nacre_stats *s = nacre_renderer_stats(r);
    return s->frames > 0 && s->frames <= NACRE_STATS_MAX_FRAMES ? s->frame_ms[s->frames - 1] : NAN;
}

nacre_result bench_animated(nacre_context *ctx, nacre_material *m, nacre_mesh *mesh, nacre_anim *a, uint32_t clip,
                            int size, int frames, bench_anim_row *out, nacre_error *err)
{
    memset(out, 0, sizeof *out);
    snprintf(out->material, sizeof out->material, "%s", m->name && *m->name ? m->name : "?");
    out->layers = m->layer_count, out->size = size;
    if (frames > BENCH_ANIM_MAX_FRAMES) frames = BENCH_ANIM_MAX_FRAMES;
    out->frames = frames;
    const double t0 = nacre_anim_clip_start(a, clip), t1 = nacre_anim_clip_end(a, clip);
    nacre_result res = nacre_anim_pose(a, clip, t0, mesh, err);
    if (res != NACRE_OK) return res;
    nacre_renderer *r = NULL;
    res = nacre_renderer_create(ctx, &(nacre_renderer_desc){.material = m, .mesh = mesh, .width = size, .height = size},
                                &r, err);
    if (res != NACRE_OK) return res;
    nacre_frame_desc fd = {.camera = {.yaw_deg = 0, .pitch_deg = 15}, .light_count = 1,
                           .lights[0] = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1}};
    double still[BENCH_ANIM_MAX_FRAMES], light[BENCH_ANIM_MAX_FRAMES], pose[BENCH_ANIM_MAX_FRAMES];
    double cpu_moving[BENCH_ANIM_MAX_FRAMES], skin[BENCH_ANIM_MAX_FRAMES], palette[BENCH_ANIM_MAX_FRAMES];
    /* Warm-up: lavapipe compiles the pipelines on their first use (light maps included). */
    for (int i = 0; i < 3 && res == NACRE_OK; ++i) {
        nacre_light_direction(35.0f + (float)i, 40, fd.lights[0].direction);
        res = nacre_renderer_render(r, &fd, err);
    }
    nacre_light_direction(35, 40, fd.lights[0].direction);
    for (int i = 0; i < frames && res == NACRE_OK; ++i) {
        fd.camera.yaw_deg = (i % 2) ? 0.5f : -0.5f; /* the camera alone: no light-map work */
        res = nacre_renderer_render(r, &fd, err);
        still[i] = last_frame_ms(r);
    }
    fd.camera.yaw_deg = 0;
    for (int i = 0; i < frames && res == NACRE_OK; ++i) {
        nacre_light_direction(35.0f + 0.5f * (float)(i + 1), 40, fd.lights[0].direction);
        res = nacre_renderer_render(r, &fd, err);
        light[i] = last_frame_ms(r);
    }
    nacre_light_direction(35, 40, fd.lights[0].direction);
    for (int i = 0; i < frames && res == NACRE_OK; ++i) {
        out->t[i] = t0 + (t1 - t0) * (double)i / (double)frames;
        const double start = bench_now_s();
        res = nacre_anim_pose(a, clip, out->t[i], mesh, err);
        if (res == NACRE_OK) res = nacre_renderer_update_object_vertices(r, 0, mesh->vertices, mesh->vertex_count, err);
        pose[i] = 1000.0 * (bench_now_s() - start);
        if (res == NACRE_OK) res = nacre_renderer_render(r, &fd, err);
        cpu_moving[i] = last_frame_ms(r);
    }
    /* The skin pass: its first dispatch compiles (lavapipe), so one warm-up pose first. */
    if (res == NACRE_OK) res = nacre_renderer_attach_anim(r, 0, a, err);
    if (res == NACRE_OK) res = nacre_renderer_pose_object(r, 0, clip, t0, err);
    if (res == NACRE_OK) res = nacre_renderer_render(r, &fd, err);
    for (int i = 0; i < frames && res == NACRE_OK; ++i) {
        const double start = bench_now_s();
        res = nacre_renderer_pose_object(r, 0, clip, out->t[i], err);
        palette[i] = 1000.0 * (bench_now_s() - start);
        if (res == NACRE_OK) res = nacre_renderer_render(r, &fd, err);
        out->frame_ms[i] = last_frame_ms(r);
        skin[i] = NAN;
        const nacre_object_stats *os = &nacre_renderer_stats(r)->objects[0];
        for (uint32_t p = 0; p < os->pass_count; p++)
            if (!strcmp(os->passes[p].name, "skin")) skin[i] = os->passes[p].last_ms;
    }
    const nacre_stats *s = nacre_renderer_stats(r);
    out->lightmap_updates = s->lightmap_updates;
    nacre_renderer_destroy(r);
    if (res != NACRE_OK) return res;
    double moving[BENCH_ANIM_MAX_FRAMES];
    memcpy(moving, out->frame_ms, sizeof(double) * (size_t)frames);
    out->still_ms = bench_median(still, frames);
    out->light_ms = bench_median(light, frames);
    out->moving_ms = bench_median(moving, frames);
    out->pose_ms = bench_median(pose, frames);
    out->moving_cpu_ms = bench_median(cpu_moving, frames);
    out->skin_ms = bench_median(skin, frames);
    out->gpu_pose_ms = bench_median(palette, frames);
    return NACRE_OK;
}
