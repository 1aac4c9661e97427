/* A mesh file's animation in the viewer (playback.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "console.h"
#include "playback.h"
#include "nacre/util.h"

void view_playback_finish(view_playback *p)
{
    nacre_anim_destroy(p->anim);
    for (uint32_t i = 0; i < p->scene_count; i++) nacre_anim_destroy(p->scene_anim[i]);
    *p = (view_playback){.speed = 1};
}

/* Object `object` posed at t of `clip` by r's skin pass, attached on first use (a new renderer
 * has none), else on the CPU into `mesh` and uploaded. */
static nacre_result pose_object(view_playback *p, nacre_renderer *r, uint32_t object, nacre_anim *a, uint32_t clip,
                                double t, nacre_mesh *mesh, nacre_error *err)
{
    if (!p->cpu && nacre_renderer_pose_object(r, object, clip, t, err) == NACRE_OK) return NACRE_OK;
    if (!p->cpu && nacre_renderer_attach_anim(r, object, a, err) == NACRE_OK)
        return nacre_renderer_pose_object(r, object, clip, t, err);
    if (!p->cpu) view_log("posed on the CPU: %s", err->message), p->cpu = true;
    nacre_result res = nacre_anim_pose(a, clip, t, mesh, err);
    return res ? res : nacre_renderer_update_object_vertices(r, object, mesh->vertices, mesh->vertex_count, err);
}

/* t advanced by the wall time since the last step (looping over [t0, t1], either way round);
 * true when a pose is due. */
static bool advance(view_playback *p, double t0, double t1, double now_ms)
{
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
    return true;
}

void view_playback_scene_sync(view_playback *p, const nacre_scene *scene)
{
    if (p->for_scene == scene) return;
    view_playback_finish(p);
    p->for_scene = scene;
    for (uint32_t i = 0; scene && i < scene->object_count && p->scene_count < VIEW_PLAY_MAX_OBJECTS; i++) {
        const nacre_scene_object *o = &scene->objects[i];
        nacre_anim *a = NULL;
        nacre_error err = {0};
        if (!o->mesh_path) continue;
        if (nacre_anim_load_part(o->mesh_path, o->mesh, o->gltf_group, o->placement, &a, &err) != NACRE_OK) {
            view_log("%s: shown still: %s", o->name, err.message);
            continue;
        }
        if (nacre_anim_clip_count(a) == 0) {
            nacre_anim_destroy(a);
            continue;
        }
        p->span = fmax(p->span, nacre_anim_clip_end(a, 0) - nacre_anim_clip_start(a, 0));
        p->scene_object[p->scene_count] = i, p->scene_anim[p->scene_count++] = a;
    }
    if (p->scene_count) {
        p->playing = true, p->pose = true, p->last_ms = -1;
        view_log("%u animated object(s), the scene's clip %.3g s", p->scene_count, p->span);
    }
}

bool view_playback_scene_step(view_playback *p, nacre_renderer *r, double now_ms)
{
    if (!p->scene_count || !r || !p->for_scene || !advance(p, 0, p->span, now_ms)) return false;
    for (uint32_t i = 0; i < p->scene_count; i++) {
        nacre_anim *a = p->scene_anim[i];
        const double t0 = nacre_anim_clip_start(a, 0), t1 = nacre_anim_clip_end(a, 0);
        nacre_error err = {0};
        if (pose_object(p, r, p->scene_object[i], a, 0, t0 + (t1 > t0 ? fmod(p->t, t1 - t0) : 0),
                        p->for_scene->objects[p->scene_object[i]].mesh, &err) != NACRE_OK) {
            view_log("animation stopped: %s", err.message);
            p->playing = false;
            return false;
        }
    }
    return true;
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
    if (!advance(p, t0, t1, now_ms)) return false;
    nacre_error err = {0};
    if (pose_object(p, r, 0, p->anim, (uint32_t)p->clip, p->t, d->mesh, &err) != NACRE_OK) {
        view_log("animation stopped: %s", err.message);
        p->playing = false;
        return false;
    }
    return true;
}
