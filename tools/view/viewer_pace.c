/* The viewer's pacing (viewer_pace.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "imgui_wrap.h"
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

void viewer_pace_drawn(view_state *v, const nacre_stats *s, float scale, bool interacting, double t0)
{
    char *ran = v->trace.now.passes;
    size_t len = 0, cap = sizeof v->trace.now.passes;
    for (uint32_t i = 0; i < s->pass_count && i < NACRE_STATS_MAX_PASSES; ++i) {
        if (!v->pass_ran[i]) continue;
        if (!strcmp(s->passes[i].name, "composite")) /* a picture drawn: timed */
            view_scale_note(&v->scale, (float)v->last_render_ms, scale);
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
