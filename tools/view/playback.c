/* A mesh file's animation in the viewer (playback.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "console.h"
#include "playback.h"

void view_playback_finish(view_playback *p)
{
    nacre_anim_destroy(p->anim);
    *p = (view_playback){.speed = 1};
}

void view_playback_sync(view_playback *p, view_doc *d, bool autoplay)
{
    if (p->for_mesh == d->mesh && !strcmp(p->for_name, d->mesh_name)) return;
    view_playback_finish(p);
    p->for_mesh = d->mesh;
    snprintf(p->for_name, sizeof p->for_name, "%s", d->mesh_name);
    if (!d->mesh || nacre_mesh_is_builtin(d->mesh_name)) return;
    nacre_error err = {0};
    if (nacre_anim_load(d->mesh_name, d->mesh, &p->anim, &err) != NACRE_OK) {
        view_log("%s: shown still: %s", d->mesh_name, err.message);
        return;
    }
    if (nacre_anim_clip_count(p->anim) == 0) {
        nacre_anim_destroy(p->anim);
        p->anim = NULL;
        return;
    }
    p->t = (float)nacre_anim_clip_start(p->anim, 0);
    p->playing = autoplay, p->pose = true, p->last_ms = -1;
    view_log("%s: %u animation(s); playing clip 0 (%s, %.3g s)", d->mesh_name, nacre_anim_clip_count(p->anim),
             nacre_anim_clip_name(p->anim, 0), nacre_anim_clip_end(p->anim, 0) - nacre_anim_clip_start(p->anim, 0));
}

bool view_playback_step(view_playback *p, view_doc *d, nacre_renderer *r, double now_ms)
{
    if (!p->anim || !r || p->for_mesh != d->mesh) return false;
    const double t0 = nacre_anim_clip_start(p->anim, (uint32_t)p->clip), t1 = nacre_anim_clip_end(p->anim, (uint32_t)p->clip);
    if (p->playing) {
        if (p->last_ms >= 0) {
            double t = p->t + (now_ms - p->last_ms) / 1e3 * p->speed;
            /* loops, either way round (a negative speed plays backwards) */
            p->t = (float)(t1 > t0 ? t0 + fmod(fmod(t - t0, t1 - t0) + (t1 - t0), t1 - t0) : t0);
            p->pose = true;
        }
        p->last_ms = now_ms;
    } else {
        p->last_ms = -1;
    }
    if (!p->pose) return false;
    p->pose = false;
    nacre_error err = {0};
    if (nacre_anim_pose(p->anim, (uint32_t)p->clip, p->t, d->mesh, &err) != NACRE_OK ||
        nacre_renderer_update_object_vertices(r, 0, d->mesh->vertices, d->mesh->vertex_count, &err) != NACRE_OK) {
        view_log("animation stopped: %s", err.message);
        p->playing = false;
        return false;
    }
    return true;
}
