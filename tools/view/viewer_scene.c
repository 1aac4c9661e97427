/* The viewer on a scene file. One renderer draws every object; the document edits the picked
 * object's material file, and its edits reach the renderer through nacre_renderer_set_material,
 * which rebuilds that object alone. A change to any file of the scene (the scene file, a mesh, a
 * material, a texture) reloads the scene and builds a new renderer; a broken file keeps the last
 * good scene on screen with file:line:col in the panel. */
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "nacre/util.h"
#include "viewer_scene.h"
#include "apply.h"

static const float RAD = 180.0f / 3.14159265358979f;

/* A placed scene camera as the orbit's start: the same eye, looking at the same point. */
static void orbit_from_scene(view_camera *c, const nacre_scene *s)
{
    const nacre_camera *sc = &s->frame.camera;
    /* A distance the scene gives is the view's "fit": the panel widens it as it does a fit. */
    if (!sc->placed) {
        c->home[0] = c->yaw = sc->yaw_deg, c->home[1] = c->pitch = sc->pitch_deg;
        if (sc->distance > 0) c->fit_distance = sc->distance, c->fit_given = true;
        memcpy(c->target, sc->target, sizeof c->target);
        return;
    }
    float d[3], len = 0;
    for (int i = 0; i < 3; ++i) d[i] = sc->eye[i] - sc->at[i], len += d[i] * d[i];
    len = sqrtf(len);
    if (!(len > 0)) return;
    c->home[0] = c->yaw = atan2f(d[0], d[2]) * RAD;
    c->home[1] = c->pitch = asinf(d[1] / len) * RAD;
    c->fit_distance = len, c->fit_given = true;
    for (int i = 0; i < 3; ++i) c->target[i] = sc->at[i] - 0.5f * (s->bounds_min[i] + s->bounds_max[i]);
}

static void select_first(view_state *v)
{
    const nacre_scene *s = v->scene.scene;
    for (uint32_t i = 0; i < s->object_count; ++i)
        if (view_scene_editable(&v->scene, (int)i)) {
            viewer_scene_select(v, (int)i);
            return;
        }
    v->scene.selected = -1;
}

bool viewer_scene_start(view_state *v)
{
    view_scene_init(&v->scene, v->opts->material);
    if (!view_scene_load(&v->scene)) return false; /* printed */
    const nacre_scene *s = v->scene.scene;
    view_camera_fit_bounds(&v->cam, s->bounds_min, s->bounds_max);
    if (s->has_camera && !v->opts->view_set) orbit_from_scene(&v->cam, s);
    v->scene_lights = s->has_lights && !v->opts->light_set;
    view_look_seed_scene(&v->look, s); /* its "tonemap" and "exposure", unless given */
    select_first(v);
    if (s->notes[0]) view_log("%s", s->notes);
    return true;
}

/* A request for the worker: the scene (a shallow copy with an objects array of its own, for the
 * caller to change, when `copy`) at width x height, in this frame's light. False when out of memory. */
static bool scene_request(view_state *v, bool copy, int width, int height, view_build_request *req)
{
    nacre_scene *sc = v->scene.scene;
    nacre_scene *desc_scene = sc;
    if (copy) {
        req->scene = malloc(sizeof *req->scene);
        nacre_scene_object *objects = malloc(sc->object_count * sizeof *objects);
        if (!req->scene || !objects) {
            free(req->scene), free(objects);
            req->scene = NULL;
            return false;
        }
        *req->scene = *sc;
        memcpy(objects, sc->objects, sc->object_count * sizeof *objects);
        req->scene->objects = objects;
        desc_scene = req->scene;
    }
    req->desc = (nacre_renderer_desc){.scene = desc_scene, .width = width, .height = height,
                                      .samples = v->doc.samples, .lightmap_steps = VIEW_LIGHTMAP_STEPS,
                                      .lightmap_texels = VIEW_LIGHTMAP_TEXELS};
    viewer_frame_of(v, &req->frame);
    return true;
}

/* A renderer of the scene with m (taken) on object i, built on the worker; false when out of memory. */
static bool request_edit(view_state *v, int i, nacre_material *m)
{
    const nacre_stats *st = nacre_renderer_stats(v->renderer);
    view_build_request req = {.complete = true, .tag = BUILD_FINAL};
    if (!scene_request(v, true, (int)st->width, (int)st->height, &req)) return false;
    req.material = m;
    req.scene->objects[i].material = m;
    view_builder_request(&v->builder, &req);
    return true;
}

/* The document's material on the picked object (in normal-taps for a preview): in place, or a
 * new renderer from the worker when the object needs new resources or a build is under way. */
static void swap_in_edit(view_state *v, bool preview)
{
    view_doc *d = &v->doc;
    int i = v->scene.selected;
    if (!v->renderer || i < 0 || !d->edit) return;
    nacre_error err = {0};
    nacre_material *m = NULL;
    nacre_result r = view_doc_shown_material(d, &m, &err);
    if (r == NACRE_OK) {
        /* The scene sets each object's light-map size from its area; the edit keeps it. */
        m->lightmap_size = v->scene.scene->objects[i].material->lightmap_size;
        if (preview && m->lighting == NACRE_LIGHTING_LIGHTMAP) m->lighting = NACRE_LIGHTING_NORMAL_TAPS;
        bool idle = !view_builder_busy(&v->builder);
        if (!preview && (!idle || !nacre_renderer_takes_in_place(v->renderer, (uint32_t)i, m)) && request_edit(v, i, m))
            return; /* m is the request's */
        r = nacre_renderer_set_material(v->renderer, (uint32_t)i, m, &err);
    }
    nacre_material_destroy(m);
    if (r != NACRE_OK) view_doc_build_failed(d, err.message, true);
    else view_doc_build_ok(d);
}

void viewer_scene_rebuild(view_state *v, int width, int height)
{
    double t0 = nacre_now_ms();
    v->doc.want_renderer = false;
    const nacre_stats *st = v->renderer ? nacre_renderer_stats(v->renderer) : NULL;
    bool full = v->scene.want_renderer || !st || st->width != width || st->height != height;
    v->scene.want_renderer = false;
    if (full && v->scene.scene) {
        view_builder_cancel_wait(&v->builder); /* it reads the scene changed below */
        nacre_scene *sc = v->scene.scene;
        nacre_scene_fit_lightmaps(sc, width, height); /* the window's texel budget */
        /* The preview, on the worker: light-map objects in normal-taps, from copies of their
         * materials (the scene keeps its own for viewer_scene_refine). */
        view_build_request req = {.tag = BUILD_PREVIEW};
        req.materials = calloc(sc->object_count, sizeof *req.materials);
        bool ok = req.materials && scene_request(v, true, width, height, &req);
        for (uint32_t i = 0; ok && i < sc->object_count; ++i) {
            nacre_error err = {0};
            nacre_material *m = NULL;
            if (sc->objects[i].material->lighting != NACRE_LIGHTING_LIGHTMAP) continue;
            ok = nacre_material_clone(sc->objects[i].material, &m, &err) == NACRE_OK;
            if (ok) m->lighting = NACRE_LIGHTING_NORMAL_TAPS, req.materials[req.material_count++] = m;
            if (ok) req.scene->objects[i].material = m;
        }
        if (!ok) {
            view_warn("scene: out of memory");
            free(req.materials);
            if (req.scene) free(req.scene->objects);
            free(req.scene);
            return;
        }
        if (!req.material_count) req.tag = BUILD_FINAL, req.complete = true; /* nothing to refine */
        view_builder_request(&v->builder, &req);
        if (!v->renderer) view_doc_message(&v->doc, "loading %s...", v->scene.path);
        return;
    }
    swap_in_edit(v, v->refining);
    v->create_ms = nacre_now_ms() - t0;
    v->need_render = true;
}

/* The scene as it is, light maps and all, built on the worker while the preview stays on screen
 * (the scene is not changed meanwhile: its reloads wait, a rebuild drops the build first). */
void viewer_scene_refine(view_state *v)
{
    nacre_scene *sc = v->scene.scene;
    v->refining = false;
    if (!v->renderer || !sc) return;
    const nacre_stats *st = nacre_renderer_stats(v->renderer);
    view_build_request req = {.desc = {.scene = sc, .width = st->width, .height = st->height,
                                       .samples = v->doc.samples, .lightmap_steps = VIEW_LIGHTMAP_STEPS,
                                       .lightmap_texels = VIEW_LIGHTMAP_TEXELS},
                              .complete = true, .tag = BUILD_REFINE};
    viewer_frame_of(v, &req.frame);
    view_builder_request(&v->builder, &req);
}

void viewer_scene_taken(view_state *v, int tag, const char *error)
{
    if (error) {
        snprintf(v->scene.error, sizeof v->scene.error, "%s", error);
        view_warn("%s", error);
        return;
    }
    if (tag != BUILD_FINAL) swap_in_edit(v, tag == BUILD_PREVIEW); /* the document's edit on it */
    v->need_render = true;
}

bool viewer_scene_poll(view_state *v)
{
    if (view_builder_busy(&v->builder)) return false; /* a build reads the scene: reloaded after it */
    if (!view_scene_poll(&v->scene)) return false;
    /* The picked object may be gone or changed its material file. */
    int i = v->scene.selected;
    if (i < 0 || !view_scene_editable(&v->scene, i)) select_first(v);
    else viewer_scene_select(v, i);
    return true;
}

void viewer_scene_select(view_state *v, int i)
{
    if (!v->scene.scene || i < 0 || i >= (int)v->scene.scene->object_count) return;
    const nacre_scene_object *o = &v->scene.scene->objects[i];
    if (!view_scene_select(&v->scene, i, &v->doc, v->renderer != NULL)) {
        view_doc_message(&v->doc, "%s: made from its glTF material; bind a nacre material to it in %s to edit it",
                         o->name, view_doc_file_name(&v->doc));
        return;
    }
    view_doc_message(&v->doc, "picked %s (%s)", o->name, o->material->name ? o->material->name : "material");
    view_log("picked %s", o->name);
    v->doc.show_lightmap = -1;
    v->doc.want_renderer = true;
}

void viewer_scene_click(view_state *v, double x, double y)
{
    if (!v->scene.scene) return;
    int ww, wh, fw, fh;
    glfwGetWindowSize(v->window, &ww, &wh);
    glfwGetFramebufferSize(v->window, &fw, &fh);
    if (ww <= 0 || wh <= 0 || fw <= 0 || fh <= 0) return;
    nacre_frame_desc fd;
    viewer_scene_frame(v, &fd);
    /* Picking works in the framebuffer's pixels, the size the camera is set up for. */
    int i = nacre_scene_pick(v->scene.scene, &fd.camera, fw, fh, (float)(x * fw / ww), (float)(y * fh / wh));
    if (i >= 0) viewer_scene_select(v, i);
}

bool viewer_scene_frame_panel(view_state *v)
{
    int ww = 0, wh = 0;
    glfwGetWindowSize(v->window, &ww, &wh);
    if (ww <= 0 || wh <= 0) return false;
    float panel = v->panel_visible ? VIEW_PANEL_RIGHT : 0.0f;
    if (panel > 0.5f * (float)ww) panel = 0.5f * (float)ww; /* a narrow window: the panel covers it anyway */
    /* The free part's centre, in normalized device units; and a distance that fits the scene's
     * bounding sphere in its width where that is narrower than its height. */
    /* A scene's bounding sphere, unlike one mesh's, is mostly full: it must fit whole, within the
     * narrower of the two half-angles of the 35 degree lens (the engine's fit is 2.6 radii). */
    float shift = panel / (float)ww, aspect = ((float)ww - panel) / (float)wh;
    float half_v = 17.5f / RAD, half_h = atanf(aspect * tanf(half_v));
    float scale = 1.0f / sinf(half_h < half_v ? half_h : half_v) / 2.6f;
    /* A distance the scene chose frames the whole window: keep that framing in the free part. */
    if (v->cam.fit_given) scale = (float)ww / ((float)ww - panel);
    /* Without the panel, the view nacre render gives (its screenshots match). */
    if (!v->panel_visible) shift = 0, scale = 1;
    if (shift == v->cam.shift_x && scale == v->cam.fit_scale) return false;
    v->cam.shift_x = shift, v->cam.fit_scale = scale;
    return true;
}

void viewer_scene_frame(const view_state *v, nacre_frame_desc *fd)
{
    view_camera_frame(&v->cam, fd);
    if (v->scene_lights && v->scene.scene) {
        fd->light_count = v->scene.scene->frame.light_count;
        memcpy(fd->lights, v->scene.scene->frame.lights, sizeof fd->lights);
    }
}
