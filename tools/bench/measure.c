/* One point of the sweep on the GPU: the frame at the reference view (its image is compared
 * with the reference; its light-map passes are the cold, first-frame cost), warm-up, timed
 * frames with a fixed light and a camera that moves every frame, then frames with the light
 * moving every frame. Each frame's passes are read from the stats right after it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

enum { MAX_FRAMES = 512 };

typedef struct frame_passes {
    double raster, dilate, propagate, gbuffer, composite, total;
    bool lightmaps;
} frame_passes;

/* The passes that ran in the frame just rendered: those whose run count went up. */
static frame_passes take(const nacre_stats *s, uint32_t *prev_runs)
{
    frame_passes f;
    memset(&f, 0, sizeof f);
    for (uint32_t i = 0; i < s->pass_count; ++i) {
        const nacre_pass_stats *p = &s->passes[i];
        if (p->runs == prev_runs[i]) continue;
        prev_runs[i] = p->runs;
        double ms = p->last_ms;
        if (!strcmp(p->name, "lightmap")) f.raster += ms, f.lightmaps = true;
        else if (!strcmp(p->name, "dilate")) f.dilate += ms;
        else if (!strncmp(p->name, "propagate-", 10)) f.propagate += ms;
        else if (!strcmp(p->name, "gbuffer")) f.gbuffer += ms;
        else if (!strcmp(p->name, "composite")) f.composite += ms;
        f.total += ms;
    }
    return f;
}

/* The frame with the camera turned by cam_dyaw and the light by light_dyaw; sh: the environment's
 * SH terms for this frame (bench_env), NULL without one. */
static nacre_frame_desc frame_at(const bench_view *v, float cam_dyaw, float light_dyaw, const float (*sh)[3])
{
    nacre_frame_desc fd = {.camera = {.yaw_deg = v->yaw + cam_dyaw, .pitch_deg = v->pitch},
                           .light_count = 1,
                           .lights[0] = {.type = NACRE_LIGHT_DIRECTIONAL, .color = {1, 1, 1}, .intensity = 1}};
    nacre_light_direction(v->light_yaw + light_dyaw, v->light_pitch, fd.lights[0].direction);
    fd.lights[0].shadows = v->shadows;
    if (v->env && sh) {
        memcpy(fd.env_sh, sh, sizeof fd.env_sh);
        fd.env_specular = v->env->specular;
        fd.env_intensity = v->env->intensity;
        fd.env_rotation_deg = v->env->rotation_deg;
    }
    return fd;
}

/* The environment's SH terms at its rotation plus dyaw, from the prefiltered level 0. */
static nacre_result env_sh_at(const bench_env *e, float dyaw, float sh[NACRE_ENV_SH][3], nacre_error *err)
{
    nacre_image l0 = {e->specular->width, e->specular->height, e->specular->rgba[0]};
    return nacre_env_irradiance_sh(&l0, e->intensity, e->rotation_deg + dyaw, sh, err);
}

/* The bytes of the targets whose name starts with prefix. */
static uint64_t target_bytes_named(const nacre_stats *st, const char *prefix)
{
    uint64_t b = 0;
    for (uint32_t i = 0; i < st->target_count; ++i)
        if (!strncmp(st->targets[i].name, prefix, strlen(prefix))) b += st->targets[i].bytes;
    return b;
}

nacre_result bench_measure(nacre_context *ctx, nacre_material *m, const nacre_mesh *mesh, const bench_setting *s,
                           const bench_config *cfg, bench_point *out, nacre_image *image, nacre_error *err)
{
    nacre_lighting saved_lighting = m->lighting;
    int saved_taps = m->taps, saved_lm = m->lightmap_size;
    nacre_base_blur saved_blur = m->base_blur;
    m->base_blur = s->base_blur;
    m->lighting = s->lighting;
    m->taps = s->taps;
    if (s->lm_size > 0) m->lightmap_size = s->lm_size;
    nacre_renderer *r = NULL;
    nacre_renderer_desc rd = {.material = m, .mesh = mesh, .width = s->size, .height = s->size, .path = s->path,
                              .lightmap_precision = s->precision};
    nacre_result res = nacre_renderer_create(ctx, &rd, &r, err);
    const nacre_stats *st = r ? nacre_renderer_stats(r) : NULL;
    uint32_t runs[NACRE_STATS_MAX_PASSES] = {0};
    int timed = cfg->frames < MAX_FRAMES ? cfg->frames : MAX_FRAMES;
    int moving = s->lighting == NACRE_LIGHTING_LIGHTMAP ? cfg->moving_frames : 0;
    if (moving > MAX_FRAMES) moving = MAX_FRAMES;
    double *buf = calloc((size_t)(7 * MAX_FRAMES), sizeof *buf);
    if (!buf && res == NACRE_OK) res = bench_fail(err, NACRE_ERROR_OUT_OF_MEMORY, "out of memory");
    if (res != NACRE_OK) goto done;
    double *frame = buf, *comp = buf + MAX_FRAMES, *gbuf = buf + 2 * MAX_FRAMES, *lm = buf + 3 * MAX_FRAMES,
           *raster = buf + 4 * MAX_FRAMES, *dil = buf + 5 * MAX_FRAMES, *prop = buf + 6 * MAX_FRAMES;

    const bench_env *env = cfg->view.env;
    float sh[NACRE_ENV_SH][3];
    if (env && (res = env_sh_at(env, 0, sh, err)) != NACRE_OK) goto done;
    const float(*sh0)[3] = env ? (const float(*)[3])sh : NULL;

    /* Frame 0: the reference view; light maps computed (cold). */
    nacre_frame_desc fd = frame_at(&cfg->view, 0, 0, sh0);
    if ((res = nacre_renderer_render(r, &fd, err)) != NACRE_OK) goto done;
    frame_passes f0 = take(st, runs);
    out->lm_first_ms = f0.raster + f0.dilate + f0.propagate;
    if ((res = nacre_renderer_read_image(r, image, err)) != NACRE_OK) goto done;

    /* Warm-up (frame 0 is its first frame), then the timed frames: fixed light, the camera
     * stepping +-0.5 degrees, so every frame has a new view (and must not recompute light
     * maps) at the same cost. */
    out->steady_lm_updates = 0;
    int warm = cfg->warmup > 1 ? cfg->warmup : 1;
    for (int i = 1; i < warm + timed; ++i) {
        fd = frame_at(&cfg->view, i % 2 ? 0.5f : -0.5f, 0, sh0);
        if ((res = nacre_renderer_render(r, &fd, err)) != NACRE_OK) goto done;
        frame_passes f = take(st, runs);
        int t = i - warm;
        if (t < 0) continue;
        frame[t] = f.total, comp[t] = f.composite, gbuf[t] = f.gbuffer;
        out->steady_lm_updates += f.lightmaps;
    }
    int n = timed;
    out->frames = n;
    out->frame_ms = bench_median(frame, n);
    out->composite_ms = bench_median(comp, n);
    out->gbuffer_ms = bench_median(gbuf, n);

    /* The light moving every frame (light-map mode), or with env->turn the environment turning:
     * the warm light-map cost and its frame. */
    out->moving_frames = moving;
    if (moving > 0) {
        for (int i = 0; i < moving; ++i) {
            float step = 7.0f * (float)(i + 1);
            bool turn = env && env->turn;
            if (turn && (res = env_sh_at(env, step, sh, err)) != NACRE_OK) goto done;
            fd = frame_at(&cfg->view, 0, turn ? 0 : step, sh0);
            if (turn) fd.env_rotation_deg += step;
            if ((res = nacre_renderer_render(r, &fd, err)) != NACRE_OK) goto done;
            frame_passes f = take(st, runs);
            frame[i] = f.total, raster[i] = f.raster, dil[i] = f.dilate, prop[i] = f.propagate;
            lm[i] = f.raster + f.dilate + f.propagate;
        }
        out->moving_frame_ms = bench_median(frame, moving);
        out->lm_ms = bench_median(lm, moving);
        out->lm_raster_ms = bench_median(raster, moving);
        out->dilate_ms = bench_median(dil, moving);
        out->propagate_ms = bench_median(prop, moving);
    } else {
        out->moving_frame_ms = out->frame_ms; /* no light maps: a moving light costs nothing extra */
        out->lm_ms = out->lm_raster_ms = out->dilate_ms = out->propagate_ms = 0;
    }
    out->target_bytes = st->target_bytes;
    out->texture_bytes = st->texture_bytes;
    out->env_bytes = target_bytes_named(st, "env");
    out->shadow_bytes = target_bytes_named(st, "shadow");
    out->layers = st->layer_count;
    if (nacre_context_validation_enabled(ctx) && nacre_context_validation_errors(ctx) > 0)
        res = bench_fail(err, NACRE_ERROR_VULKAN, "%u validation error(s)", nacre_context_validation_errors(ctx));
done:
    free(buf);
    nacre_renderer_destroy(r);
    m->lighting = saved_lighting, m->taps = saved_taps, m->lightmap_size = saved_lm, m->base_blur = saved_blur;
    return res;
}
