/* Staged light maps (nacre_renderer_desc.lightmap_steps): a light-map build split into its
 * steps (passes.c: raster, dilation, one propagation per deeper layer, the copy into the shown
 * maps; pass_band.c: with lightmap_texels, a large map's passes in bands of rows), at most
 * lightmap_steps of them recorded per frame, so that no frame waits for a whole
 * build. Until a build is complete every frame draws the last complete state: the object's
 * shown light maps lit by the lights they were built for, or, for an object replaced by
 * set_material (or made by nacre_renderer_create, which starts from a normal-taps preview),
 * the object it replaces. A build keeps the lights it started with; lights that change under
 * it start the next build once it is done, so a light dragged in the viewer refines in whole
 * builds, never in a mix of two. */
#include <stdlib.h>
#include <string.h>

#include "renderer.h"

static nacre_object *build_of(nacre_renderer *r, uint32_t i)
{
    return r->pending[i] ? &r->pending[i]->o : &r->objects[i];
}

static bool publishes(const nacre_renderer *r, const nacre_object *o)
{
    return o->building && o->stage_to == nacre_lightmap_step_count(r, o);
}

/* Starts a build when the shown light maps are not those of this frame's lights, shape and
 * material; a change of the light count (the pipelines follow it) builds at once. */
static void start(nacre_renderer *r, nacre_object *b, bool replacement)
{
    b->stage_from = b->stage_to = 0;
    b->stage_now = false;
    if (!b->use_lightmaps) return;
    /* Redrawn shadow maps (a neighbour moved) relight it: remembered until a build starts, as
     * one may be under way on the frame they change. */
    if (r->shadow.update && !replacement) b->shadows_stale = true;
    bool count = (b->has_shown && b->last_lit.light_count != b->frame.light_count) ||
                 (b->building && b->stage_lit.light_count != b->frame.light_count);
    bool stale = replacement ? !b->has_shown
                             : !b->lightmaps_valid || b->moved || b->shadows_stale ||
                                   !nacre_lights_equal(&b->frame, &b->last_lit);
    if (count || (!b->building && stale)) {
        b->building = true;
        b->stage_step = 0;
        b->stage_lit = b->frame;
        b->stage_now = count;
        /* Later changes of the material or shape start another build after this one. */
        b->lightmaps_valid = true;
        b->moved = false;
        b->shadows_stale = false;
    }
}

/* The composite's block: this frame's camera, the lights of the light maps it reads. */
static void write_blocks(nacre_renderer *r, nacre_object *o)
{
    struct FrameBlock blk = o->frame.block;
    const nacre_frame_params *lit = publishes(r, o) ? &o->stage_lit : o->has_shown ? &o->last_lit : NULL;
    if (lit) {
        memcpy(blk.lights, lit->block.lights, sizeof blk.lights);
        memcpy(blk.env_sh, lit->block.env_sh, sizeof blk.env_sh);
        memcpy(&blk.density_mean, &lit->block.density_mean, sizeof blk.density_mean);
    }
    char *ubo = o->frame_ubo.mapped;
    memcpy(ubo + r->slot * r->ubo_stride, &blk, sizeof blk);
    if (o->building) memcpy(ubo + (r->slots + r->slot) * r->ubo_stride, &o->stage_lit.block, sizeof blk);
}

nacre_result nacre_stage_prepare(nacre_renderer *r, const nacre_frame_desc *frame, int w, int h, nacre_error *err)
{
    nacre_frame_desc def = {0};
    if (!frame) frame = &def;
    for (uint32_t i = 0; i < r->object_count; ++i) nacre_params_frame(&r->objects[i].params, frame, w, h, &r->objects[i].frame);
    /* The shadow maps follow the frame's lights (pass_shadow.c); a build keeps the matrices of
     * the lights it started with, so a light moved mid-build is right again in the next build. */
    nacre_result sres = nacre_shadow_prepare(r, frame, &r->objects[0].frame.block, err);
    if (sres != NACRE_OK) return sres;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *o = &r->objects[i], *b = build_of(r, i);
        nacre_shadow_fill(r, &o->frame.block);
        nacre_result res = nacre_object_follow_frame(r, o, o->frame.light_count, err);
        if (res == NACRE_OK) res = nacre_object_follow_shadows(r, o, r->shadow.mask, err);
        if (res == NACRE_OK && b != o) {
            nacre_params_frame(&b->params, frame, w, h, &b->frame);
            nacre_shadow_fill(r, &b->frame.block);
            res = nacre_object_follow_frame(r, b, b->frame.light_count, err);
            if (res == NACRE_OK) res = nacre_object_follow_shadows(r, b, r->shadow.mask, err);
            o->building = false; /* its replacement's build is the one that counts */
            o->stage_from = o->stage_to = 0;
        }
        if (res != NACRE_OK) return res;
        o->update = false;
        start(r, b, b != o);
    }
    /* The budget, from the object after the one that last finished, so that one object whose
     * lights keep changing does not starve the others. */
    uint32_t budget = r->lightmap_steps, first = r->stage_cursor;
    for (uint32_t n = 0; n < r->object_count; ++n) {
        uint32_t i = (first + n) % r->object_count;
        nacre_object *b = build_of(r, i);
        if (!b->building) continue;
        uint32_t left = (uint32_t)(nacre_lightmap_step_count(r, b) - b->stage_step);
        uint32_t take = b->stage_now ? left : left < budget ? left : budget;
        if (!b->stage_now) budget -= take;
        b->stage_from = b->stage_step, b->stage_to = b->stage_step + (int)take;
        if (take == left) r->stage_cursor = (i + 1) % r->object_count;
    }
    /* A replacement whose build completes in this frame takes its object's place before
     * anything is recorded: the frame draws it, after its last step. */
    for (uint32_t i = 0; i < r->object_count; ++i)
        if (r->pending[i] && publishes(r, &r->pending[i]->o)) nacre_renderer_commit_pending(r, i);
    bool shown_changed = false;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        write_blocks(r, &r->objects[i]);
        shown_changed |= publishes(r, &r->objects[i]);
        if (r->pending[i]) write_blocks(r, &r->pending[i]->o);
    }
    /* The picture would be the last one: keep it (never into an application's images). */
    r->stage_keep_picture = !r->embedded && r->has_frame && !r->stage_dirty && !shown_changed &&
                            memcmp(frame, &r->stage_last_frame, sizeof *frame) == 0;
    r->stage_last_frame = *frame;
    r->stage_dirty = false;
    return NACRE_OK;
}

static bool record_steps(nacre_renderer *r, nacre_object *b)
{
    for (int s = b->stage_from; s < b->stage_to; ++s) nacre_record_lightmap_step(r, b, s);
    return b->stage_from < b->stage_to;
}

void nacre_stage_record(nacre_renderer *r)
{
    bool any = false;
    r->ubo_shift = r->slots; /* the build's block */
    for (uint32_t i = 0; i < r->object_count; ++i) any |= record_steps(r, build_of(r, i));
    r->ubo_shift = 0;
    if (any) nacre_record_lightmaps_done(r);
}

void nacre_stage_recorded(nacre_renderer *r)
{
    bool any = false;
    for (uint32_t i = 0; i < r->object_count; ++i) {
        nacre_object *b = build_of(r, i);
        if (b->stage_from == b->stage_to) continue;
        if (publishes(r, b)) {
            any = true;
            b->building = false;
            b->has_shown = true;
            b->last_lit = b->stage_lit;
            b->stats->lightmap_updates++;
        }
        b->stage_step = b->stage_to;
        b->stage_from = b->stage_to = 0;
    }
    if (any) r->stats.lightmap_updates++;
}

void nacre_stage_drop(nacre_renderer *r, uint32_t i)
{
    nacre_pending *p = r->pending ? r->pending[i] : NULL;
    if (!p) return;
    nacre_queue_wait_idle(r->ctx); /* its last steps may still run */
    nacre_object_destroy(r, &p->o);
    free(p);
    r->pending[i] = NULL;
}

bool nacre_renderer_refining(const nacre_renderer *r, uint32_t *done, uint32_t *total)
{
    uint32_t d = 0, t = 0;
    for (uint32_t i = 0; r && r->lightmap_steps && i < r->object_count; ++i) {
        const nacre_object *b = r->pending[i] ? &r->pending[i]->o : &r->objects[i];
        /* Under way, or due to start on the next frame: the last frame's lights, material or
         * shape are not those of the shown light maps. */
        bool due = b->use_lightmaps && (!b->has_shown || !b->lightmaps_valid || b->moved || b->shadows_stale ||
                                        !nacre_lights_equal(&b->frame, &b->last_lit));
        if (!b->building && !due) continue;
        d += b->building ? (uint32_t)b->stage_step : 0;
        t += (uint32_t)nacre_lightmap_step_count(r, b);
    }
    if (done) *done = d;
    if (total) *total = t;
    return t > 0;
}
