/* The viewer's pacing (viewer_pace.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "imgui_wrap.h"
#include "console.h"
#include "nacre/util.h"
#include "viewer_pace.h"

/* A wheel's clicks and a drag's pauses count as one interaction. */
static const double INTERACT_HOLD_MS = 150;

bool viewer_pace_reduced(const view_state *v) { return v->drawn_scale > 0 && v->drawn_scale < 1; }

void viewer_pace_input(view_state *v, double now)
{
    const view_input *in = &v->input;
    if (in->down[0] || in->down[1] || in->down[2] || in->scroll != 0 || (v->ui.started && vg_any_active()))
        v->interact_until = now + INTERACT_HOLD_MS;
    /* Scripted (--orbit): a left drag of 2 degrees a frame once the picture is complete. */
    if (v->orbited < v->opts->orbit && v->have_frame && !v->refining && !v->staged) {
        v->cam.yaw += 2, v->orbited++;
        v->interact_until = now + INTERACT_HOLD_MS, v->need_render = true;
    }
    /* Interaction over: the full-resolution picture. */
    if (v->have_frame && viewer_pace_reduced(v) && now >= v->interact_until) v->need_render = true;
}

float viewer_pace_scale(view_state *v, bool *interacting)
{
    *interacting = nacre_now_ms() < v->interact_until;
    return view_scale_next(&v->scale, *interacting && !v->opts->fixed_scale, VIEW_INTERACTIVE_MS);
}

/* The share of the rows the last engine frame drew (1: all). */
static float band_share(const view_state *v)
{
    const view_trace_frame *f = &v->trace.now;
    return f->row_count && v->bands.drawn_h ? (float)f->row_count / (float)v->bands.drawn_h : 1.0f;
}

void viewer_pace_band(view_state *v, nacre_frame_desc *fd)
{
    /* Something besides the view changed the picture: a new request (not a build's next step). */
    bool changed = (v->need_render && !v->staged) || v->band_restart;
    bool whole = v->beat || v->play.playing; /* each frame a new pose */
    view_bands_plan(&v->bands, v->renderer, fd, nacre_renderer_vk_color(v->renderer).height, changed, whole);
    v->band_restart = false;
    v->trace.now.row_first = fd->row_first, v->trace.now.row_count = fd->row_count;
}

bool viewer_pace_banded(view_state *v, const nacre_frame_desc *fd)
{
    bool done = view_bands_drawn(&v->bands, fd, v->last_render_ms);
    if (done && fd->row_count && v->trace.on)
        view_log("trace: a full-resolution picture in %u bands, %.0f ms of engine frames", v->bands.bands,
                 v->bands.bands_ms);
    /* A build that published under the bands: the rows drawn before hold the older maps. */
    if (v->staged && !nacre_renderer_refining(v->renderer, NULL, NULL)) v->band_restart = v->bands.active;
    return done;
}

void viewer_pace_drawn(view_state *v, const nacre_stats *s, float scale, bool interacting, double t0)
{
    char *ran = v->trace.now.passes;
    size_t len = 0, cap = sizeof v->trace.now.passes;
    for (uint32_t i = 0; i < s->pass_count && i < NACRE_STATS_MAX_PASSES; ++i) {
        if (!v->pass_ran[i]) continue;
        if (!strcmp(s->passes[i].name, "composite")) /* a picture drawn: timed, a band as its share of rows */
            view_scale_note(&v->scale, (float)v->last_render_ms, scale * sqrtf(band_share(v)));
        int n = len < cap ? snprintf(ran + len, cap - len, "%s%s", len ? " " : "", s->passes[i].name) : 0;
        if (n > 0) len += (size_t)n;
    }
    v->drawn_scale = scale;
    v->trace.now.gpu_ms = (float)v->last_gpu_ms;
    v->trace.now.scale = scale, v->trace.now.interacting = interacting;
    view_trace_add(&v->trace, VIEW_PHASE_RENDER, nacre_now_ms() - t0);
}

void viewer_pace_source(const view_state *v, nacre_vk_image_info *info)
{
    /* A picture drawn at a lower scale fills the top-left of the image (nacre.h). */
    if (!viewer_pace_reduced(v) || info->image != nacre_renderer_vk_color(v->renderer).image) return;
    info->width = (uint32_t)ceil((double)v->drawn_scale * info->width);
    info->height = (uint32_t)ceil((double)v->drawn_scale * info->height);
}
