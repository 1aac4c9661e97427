/* The viewer's frame loop: events, live reload, renderer (re)creation, the engine's frame, the
 * swapchain copy with the panel over it, and frame pacing (render on change; capped at 60 Hz
 * while something moves; an idle viewer sleeps in glfwWaitEventsTimeout). What is viewed and
 * edited is the document (document.c); the panel (panel.c) edits it and hands back the rest.
 * Over 600 lines because the loop reads best in one place, in the order of a frame; what can
 * stand alone is in viewer_scene.c (scenes), viewer_pace.c (the adaptive scale) and trace.c. */
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "apply.h"
#include "camera.h"
#include "console.h"
#include "document.h"
#include "env_panel.h"
#include "look.h"
#include "imgui_wrap.h"
#include "nacre/util.h"
#include "panel.h"
#include "pulse.h"
#include "screenshot.h"
#include "swapchain.h"
#include "trace.h"
#include "viewer_pace.h"
#include "ui_setup.h"
#include "viewer.h"
#include "viewer_scene.h"
#include "view_state.h"
#include "window.h"

/* Times in milliseconds (nacre_now_ms). */
static const double POLL_MS = 250;       /* material and texture mtimes, four times a second */
static const double FRAME_MS = 1000.0 / 60; /* the cap while animating or dragging */
static const double RESIZE_SETTLE_MS = 150;

/* Signals: Ctrl-C / SIGTERM quit cleanly, SIGUSR1 takes a screenshot (scripted tests). */
static volatile sig_atomic_t g_quit, g_shot;
static void on_quit(int sig) { (void)sig, g_quit = 1; }
static void on_usr1(int sig) { (void)sig, g_shot = 1; }


/* The window's title follows the file and its unsaved edits. */
static void update_title(view_state *v)
{
    char t[sizeof v->title];
    if (v->scene_mode) {
        const char *f = strrchr(v->scene.path, '/');
        int i = v->scene.selected;
        snprintf(t, sizeof t, "nacre view - %s%s%s%s", f ? f + 1 : v->scene.path, i >= 0 ? " - " : "",
                 i >= 0 ? view_doc_file_name(&v->doc) : "", v->doc.dirty ? " (edited)" : "");
    } else {
        snprintf(t, sizeof t, "nacre view - %s%s", view_doc_file_name(&v->doc), v->doc.dirty ? " (edited)" : "");
    }
    if (!strcmp(t, v->title)) return;
    memcpy(v->title, t, sizeof t);
    glfwSetWindowTitle(v->window, t);
}

/* A new mesh in the document, and the camera fitted to it. A build under way reads the old
 * mesh: it ends first (dropped; the new mesh's is requested next). */
static bool set_mesh(view_state *v, const char *name)
{
    view_builder_cancel_wait(&v->builder);
    if (!view_doc_set_mesh(&v->doc, name)) return false;
    view_camera_fit(&v->cam, v->doc.mesh);
    return true;
}

/* ---- renderer ------------------------------------------------------------------------------ */

static void fb_size(const view_state *v, int *w, int *h)
{
    glfwGetFramebufferSize(v->window, w, h);
}

static void render_size(const view_state *v, int *w, int *h)
{
    fb_size(v, w, h);
    int s = v->render_scale > 0 ? v->render_scale : 1;
    *w = *w / s > 0 ? *w / s : 1;
    *h = *h / s > 0 ? *h / s : 1;
}

/* The heart beat's pose at now_ms, into renderer r. */
static void pose(view_state *v, nacre_renderer *r, double now_ms)
{
    const view_doc *d = &v->doc;
    view_pulse_apply(d->mesh, view_pulse_scale((now_ms - v->beat_t0) / 1e3), d->posed);
    nacre_renderer_update_vertices(r, d->posed, d->mesh->vertex_count, NULL);
}


/* The document onto the renderer: in place now when the renderer takes it, else a new renderer
 * requested from the worker (a normal-taps preview for a new mesh or size, light maps complete
 * otherwise); the picture on screen stays until it is taken (take_built). */
static void apply_doc(view_state *v, bool preview, int tag)
{
    view_doc *d = &v->doc;
    int w, h;
    render_size(v, &w, &h);
    view_build_request req = {0};
    bool previewed;
    bool idle = !view_builder_busy(&v->builder);
    view_apply_step st = view_apply_plan(v->renderer, d, w, h, preview, idle, &req.desc, &req.material, &previewed);
    if (st == VIEW_APPLY_DONE) v->need_render = true;
    if (st != VIEW_APPLY_BUILD) return;
    req.complete = !previewed;
    req.tag = previewed ? BUILD_PREVIEW : tag;
    viewer_frame_of(v, &req.frame);
    view_builder_request(&v->builder, &req);
    if (!v->renderer) view_doc_message(d, "loading %s...", view_doc_file_name(d));
}

/* Puts what should be on screen onto the renderer (a new one for a new mesh or size); the old
 * one stays when that fails. */
static void rebuild_renderer(view_state *v)
{
    if (v->scene_mode) {
        int w, h;
        render_size(v, &w, &h);
        double t0 = nacre_now_ms();
        viewer_scene_rebuild(v, w, h);
        v->create_ms = nacre_now_ms() - t0;
        return;
    }
    apply_doc(v, true, BUILD_FINAL);
}

/* The preview is on screen: its light-map renderer is built, light maps and all, on the worker. */
static void refine(view_state *v)
{
    v->refined_at = nacre_now_ms();
    v->refining = false;
    if (v->scene_mode) {
        viewer_scene_refine(v);
        return;
    }
    apply_doc(v, false, BUILD_REFINE);
}

/* A renderer from the worker goes on screen (the old one destroyed), or its failure is said. */
static void take_built(view_state *v)
{
    nacre_renderer *nr = NULL;
    nacre_error err = {0};
    int tag;
    double ms;
    unsigned frames;
    if (!view_builder_take(&v->builder, &nr, &err, &tag, &ms, &frames)) return;
    view_doc *d = &v->doc;
    if (!strncmp(d->message, "loading ", 8)) d->message[0] = '\0';
    if (v->scene_mode && !nr) viewer_scene_taken(v, tag, err.message);
    else view_apply_built(d, nr != NULL, err.message, v->renderer != NULL);
    if (!nr) return;
    nacre_renderer_destroy(v->renderer);
    v->renderer = nr;
    v->create_ms = ms;
    v->builds++;
    if (ms > v->build_ms_max) v->build_ms_max = ms;
    memset(v->pass_runs, 0, sizeof v->pass_runs);
    if (v->beat) pose(v, v->renderer, nacre_now_ms());
    v->have_frame = false;
    v->need_render = true;
    v->refining = tag == BUILD_PREVIEW;
    v->preview_frame = v->frames;
    if (v->scene_mode) viewer_scene_taken(v, tag, NULL);
    if (tag == BUILD_REFINE && v->refined_at > 0) {
        view_log("refined: light maps in %.0f ms after the preview (%u frames, built on the worker)",
                 nacre_now_ms() - v->refined_at, frames);
        v->refined_at = 0;
    }
}

void viewer_frame_of(view_state *v, nacre_frame_desc *fd)
{
    if (v->scene_mode) viewer_scene_frame(v, fd);
    else view_camera_frame(&v->cam, fd);
    view_look_frame(&v->look, fd); /* the shadows checkbox */
    /* The panel's (or --env's, or a dropped) environment, else a scene file's own. */
    if (v->env.path[0]) view_env_frame(&v->env, fd);
    else if (v->scene_mode && v->scene.scene) {
        const nacre_frame_desc *sf = &v->scene.scene->frame;
        memcpy(fd->env_sh, sf->env_sh, sizeof fd->env_sh);
        fd->env_specular = sf->env_specular, fd->env_intensity = sf->env_intensity, fd->env_rotation_deg = sf->env_rotation_deg;
    }
}

static bool engine_frame(view_state *v)
{
    if (!v->renderer) return false;
    nacre_frame_desc fd;
    viewer_frame_of(v, &fd);
    nacre_error err = {0};
    bool interacting; /* fewer pixels meanwhile, so a heavy composite keeps answering */
    fd.pixel_scale = viewer_pace_scale(v, &interacting);
    viewer_pace_band(v, &fd);
    double t0 = nacre_now_ms();
    if (nacre_renderer_render(v->renderer, &fd, &err) != NACRE_OK) {
        view_doc_render_failed(&v->doc, err.message);
        return false;
    }
    v->last_render_ms = nacre_now_ms() - t0;
    bool complete = viewer_pace_banded(v, &fd);
    /* Which passes ran this frame: their run counts moved. */
    const nacre_stats *s = nacre_renderer_stats(v->renderer);
    double gpu = 0;
    for (uint32_t i = 0; i < s->pass_count && i < NACRE_STATS_MAX_PASSES; ++i) {
        v->pass_ran[i] = s->passes[i].runs != v->pass_runs[i];
        v->pass_runs[i] = s->passes[i].runs;
        if (v->pass_ran[i]) gpu += s->passes[i].last_ms;
    }
    v->last_gpu_ms = gpu;
    viewer_pace_drawn(v, s, fd.pixel_scale, interacting, t0);
    v->have_frame |= complete;
    /* A build under way: the next frames go on with it. */
    v->staged = nacre_renderer_refining(v->renderer, &v->lm_done, &v->lm_total);
    v->need_render = v->staged;
    return true;
}

/* The beat was switched (v->beat is the new state): off puts the mesh back at rest. */
static void beat_toggled(view_state *v)
{
    if (!v->beat && v->renderer)
        nacre_renderer_update_vertices(v->renderer, v->doc.mesh->vertices, v->doc.mesh->vertex_count, NULL);
    v->need_render = true;
}

/* ---- UI -------------------------------------------------------------------------------------- */

static void draw_ui(VkCommandBuffer cmd, void *user)
{
    view_state *v = user;
    if (v->ui.started) vg_draw(cmd);
}

/* The panel for this frame, then what it asked for, in the order of its widgets. */
static void panel_frame(view_state *v)
{
    view_panel_io io = {.height = (float)v->swap.extent.height,
                        .stats = v->renderer ? nacre_renderer_stats(v->renderer) : NULL,
                        .frame_ms = v->frame_ms, .frame_count = FRAME_HISTORY, .frame_i = v->frame_i,
                        .gpu_ms = v->last_gpu_ms, .cpu_ms = v->last_render_ms, .create_ms = v->create_ms,
                        .refining = v->refining || view_builder_busy(&v->builder), .lm_done = v->lm_done, .lm_total = v->staged ? v->lm_total : 0,
                        .pass_ran = v->pass_ran,
                        .beat = v->beat, .render_scale = v->render_scale,
                        .light_yaw = v->cam.light_yaw, .light_pitch = v->cam.light_pitch,
                        .scene = v->scene_mode ? &v->scene : NULL, .pick = -1,
                        .play = v->scene_mode ? NULL : &v->play};
    view_panel_build(&v->panel, &v->doc, &io);
    if (view_env_panel(&v->env)) v->need_render = true;
    bool relight;
    if (view_look_panel(&v->look, &relight) && relight) v->need_render = true;
    if (io.pick >= 0) viewer_scene_select(v, io.pick);
    if (io.mesh) set_mesh(v, io.mesh);
    if (io.beat_changed) v->beat = io.beat, beat_toggled(v);
    if (io.scale_changed) v->render_scale = io.render_scale, v->doc.want_renderer = true;
    v->cam.light_yaw = io.light_yaw, v->cam.light_pitch = io.light_pitch;
    if (io.light_changed) v->need_render = true, v->scene_lights = false;
    if (io.reset_view) view_camera_reset(&v->cam), v->need_render = true;
    if (io.shot) v->shot = true;
    if (io.window_shot) v->window_shot = true;
}

/* ---- keys ------------------------------------------------------------------------------------ */

static const char *const BUILTIN_MESHES[] = {"sphere", "plane", "cube", "heart"};

static void handle_keys(view_state *v)
{
    view_doc *d = &v->doc;
    for (int i = 0; i < v->input.key_count; ++i) {
        int key = v->input.keys[i].key, mods = v->input.keys[i].mods;
        switch (key) {
        case GLFW_KEY_ESCAPE:
        case GLFW_KEY_Q: glfwSetWindowShouldClose(v->window, GLFW_TRUE); break;
        case GLFW_KEY_R: view_camera_reset(&v->cam), v->need_render = true; break;
        case GLFW_KEY_B:
            if (v->scene_mode) break; /* the beat poses one mesh: not a scene's */
            v->beat = !v->beat;
            v->beat_t0 = nacre_now_ms();
            beat_toggled(v);
            break;
        case GLFW_KEY_SPACE: v->play.playing = !v->play.playing; break; /* a mesh file's animation */
        case GLFW_KEY_TAB:
        case GLFW_KEY_F1: v->panel_visible = !v->panel_visible; break;
        case GLFW_KEY_L:
            if (d->edit) d->show_lightmap = d->show_lightmap + 1 < d->edit->layer_count ? d->show_lightmap + 1 : -1;
            break;
        case GLFW_KEY_P:
        case GLFW_KEY_F12:
            if (mods & GLFW_MOD_SHIFT) v->window_shot = true;
            else v->shot = true;
            break;
        case GLFW_KEY_F5:
            if (v->scene_mode) view_builder_cancel_wait(&v->builder), view_scene_load(&v->scene); /* a build reads it */
            view_doc_load(d, v->renderer != NULL);
            break;
        case GLFW_KEY_M: {
            if (v->scene_mode) break; /* a scene names its meshes */
            int next = 0;
            for (int k = 0; k < 4; ++k)
                if (!strcmp(d->mesh_name, BUILTIN_MESHES[k])) next = (k + 1) % 4;
            set_mesh(v, BUILTIN_MESHES[next]);
            break;
        }
        case GLFW_KEY_0: d->solo = -1, d->want_renderer = true; break;
        default:
            if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && d->edit && key - GLFW_KEY_1 < d->edit->layer_count) {
                int k = key - GLFW_KEY_1;
                d->solo = d->solo == k ? -1 : k;
                view_doc_display_changed(d);
            }
            break;
        }
    }
}

/* ---- screenshots ---------------------------------------------------------------------------- */

static void engine_shot(view_state *v)
{
    view_doc *d = &v->doc;
    char name[VIEW_PATH_MAX];
    const char *path = v->opts->screenshot;
    if (!path) {
        view_screenshot_default_name(d->edit ? d->edit->name : NULL, "view", name, sizeof name);
        path = name;
    }
    nacre_error err = {0};
    if (!v->renderer || !v->have_frame) view_doc_message(d, "screenshot: nothing rendered yet");
    else if (view_screenshot_engine(v->renderer, path, &v->look, &err) != NACRE_OK)
        view_doc_message(d, "screenshot failed: %s", err.message);
    else {
        view_doc_message(d, "screenshot %s", path);
        view_log("screenshot %s", path);
        return;
    }
    view_warn("%s", d->message);
}

static void write_window_shot(view_state *v, nacre_image *img)
{
    view_doc *d = &v->doc;
    char name[VIEW_PATH_MAX];
    const char *path = v->opts->window_shot;
    if (!path) {
        view_screenshot_default_name(d->edit ? d->edit->name : NULL, "window", name, sizeof name);
        path = name;
    }
    nacre_error err = {0};
    if (nacre_image_write(path, img, &err) != NACRE_OK) {
        view_doc_message(d, "window screenshot failed: %s", err.message);
        view_warn("%s", d->message);
    } else {
        view_doc_message(d, "window screenshot %s", path);
        view_log("window screenshot %s", path);
    }
}

/* ---- the loop -------------------------------------------------------------------------------- */

/* The engine's messages as the CLI prints them, except that a pipeline cache ignored or not
 * written is always said (the rest of the warnings need --verbose). */
static void view_engine_log(void *user, nacre_log_level level, const char *msg)
{
    if (level == NACRE_LOG_WARNING && !strncmp(msg, "pipeline cache", 14)) view_warn("%s", msg);
    else cli_log(user, level, msg);
}

static bool is_heart_sample(const view_state *v)
{
    return !strcmp(v->doc.mesh_name, "heart") && !strcmp(view_doc_file_name(&v->doc), "heart.json");
}

static void wait_events(view_state *v, bool busy)
{
    if (v->opts->frames) {
        glfwPollEvents();
        return;
    }
    double now = nacre_now_ms();
    if (busy) {
        double next = v->last_present + FRAME_MS;
        if (next > now) glfwWaitEventsTimeout((next - now) / 1e3);
        else glfwPollEvents();
    } else {
        double until_poll = (v->next_poll - now) / 1e3;
        glfwWaitEventsTimeout(until_poll > 0.01 ? until_poll : 0.01);
    }
}

static int frame_loop(view_state *v)
{
    const view_opts *o = v->opts;
    bool swap_ok = false;
    int last_w = -1, last_h = -1;
    bool announced = false;
    for (;;) {
        bool building = view_builder_busy(&v->builder);
        bool busy = v->beat || v->play.playing || v->need_render || v->bands.active || v->refining || v->staged || building || v->doc.want_renderer || v->scene.want_renderer ||
                    v->ui_frames > 0 || v->shot || v->window_shot ||
                    v->size_changed_at > 0 || viewer_pace_reduced(v) || (v->doc.message[0] && nacre_now_ms() - v->doc.message_at > 6500);
        wait_events(v, busy);
        if (g_quit || glfwWindowShouldClose(v->window)) break;
        double now = nacre_now_ms();
        if (g_shot) g_shot = 0, v->shot = true;

        /* Live reload. */
        if (now >= v->next_poll) {
            v->next_poll = now + POLL_MS;
            if (v->scene_mode && viewer_scene_poll(v)) v->ui_frames = 2;
            if (view_doc_poll(&v->doc, v->renderer != NULL)) v->ui_frames = 2;
        }

        /* Input. */
        if (v->input.events) v->ui_frames = 3;
        viewer_pace_input(v, now);
        int fw, fh;
        fb_size(v, &fw, &fh);
        if (v->scene_mode && viewer_scene_frame_panel(v)) v->need_render = true;
        float light_before[2] = {v->cam.light_yaw, v->cam.light_pitch};
        if (view_camera_input(&v->cam, &v->input, fh)) v->need_render = true;
        if (light_before[0] != v->cam.light_yaw || light_before[1] != v->cam.light_pitch) v->scene_lights = false;
        if (v->input.clicked && v->scene_mode) viewer_scene_click(v, v->input.click_x, v->input.click_y);
        if (o->pick_set && v->scene_mode && v->have_frame && !v->picked) {
            v->picked = true; /* scripted: one click, once the first frame is up */
            viewer_scene_click(v, o->pick[0], o->pick[1]);
        }
        handle_keys(v);
        if (v->input.dropped) {
            const char *d = v->input.dropped;
            size_t n = strlen(d);
            if (view_env_is_image(d)) {
                if (view_env_load(&v->env, d)) v->need_render = true;
                else view_doc_message(&v->doc, "%s", v->env.error);
            } else if (v->scene_mode) view_doc_message(&v->doc, "a scene names its meshes and materials: edit %s", v->scene.path);
            else if (n > 5 && !strcmp(d + n - 5, ".json")) view_doc_open(&v->doc, d, v->renderer != NULL);
            else set_mesh(v, d);
            free(v->input.dropped);
            v->input.dropped = NULL;
        }
        view_input_take(&v->input);
        update_title(v);

        /* Window size: swapchain now, renderer once the size settles. */
        /* Minimised (X11 keeps the size; others report 0): draw nothing, wait for events. */
        if (fw == 0 || fh == 0 || glfwGetWindowAttrib(v->window, GLFW_ICONIFIED)) {
            if (!o->frames) glfwWaitEventsTimeout(POLL_MS / 1e3);
            continue;
        }
        if (fw != last_w || fh != last_h || v->swap.stale || !swap_ok) { /* also the first frame */
            nacre_error err = {0};
            if (view_swap_resize(&v->swap, (uint32_t)fw, (uint32_t)fh, &swap_ok, &err) != NACRE_OK) {
                cli_error("view: %s", err.message);
                return CLI_FAIL;
            }
            if (!swap_ok) continue;
            if (last_w >= 0) v->size_changed_at = now;
            last_w = fw, last_h = fh;
            v->ui_frames = 2;
        }
        if (v->size_changed_at > 0 && (o->frames || now - v->size_changed_at > RESIZE_SETTLE_MS)) {
            v->size_changed_at = 0;
            int rw, rh;
            render_size(v, &rw, &rh);
            const nacre_stats *s = v->renderer ? nacre_renderer_stats(v->renderer) : NULL;
            if (!s || s->width != rw || s->height != rh) v->doc.want_renderer = true;
        }

        /* The panel first: its edits decide what the engine draws this frame. */
        if (v->ui.started) {
            vg_new_frame();
            if (v->panel_visible) panel_frame(v);
            view_status_line(&v->doc, (float)v->swap.extent.height, now);
            vg_render();
        }
        update_title(v);
        take_built(v); /* a renderer the worker finished goes on screen */
        /* Panel drags rebuild at most half the time, so the panel stays responsive on slow
         * devices; reloads and scripted runs rebuild at once. */
        if ((v->doc.want_renderer || v->scene.want_renderer) &&
            (v->doc.want_origin == VIEW_FROM_FILE || v->scene.want_renderer || o->frames || now >= v->next_rebuild)) {
            double t0 = nacre_now_ms();
            rebuild_renderer(v);
            view_trace_add(&v->trace, VIEW_PHASE_CREATE, nacre_now_ms() - t0);
            v->next_rebuild = nacre_now_ms() + (nacre_now_ms() - t0);
        }
        if (v->beat && v->renderer) {
            pose(v, v->renderer, now);
            v->need_render = true;
        }
        if (!v->scene_mode) {
            view_playback_sync(&v->play, &v->doc, true);
            if (view_playback_step(&v->play, &v->doc, v->renderer, now)) v->need_render = true;
        } else { /* a scene's animated objects (playback.c) */
            view_playback_scene_sync(&v->play, v->scene.scene);
            if (view_playback_scene_step(&v->play, v->renderer, now)) v->need_render = true;
        }
        /* The preview has been presented: now the light maps (never in the same frame). */
        if (v->refining && v->have_frame && v->frames > v->preview_frame) {
            double t0 = nacre_now_ms();
            refine(v);
            view_trace_add(&v->trace, VIEW_PHASE_REFINE, nacre_now_ms() - t0);
        }
        if (v->need_render || !v->have_frame || v->bands.active) engine_frame(v); /* the light maps' refine: take_built */

        /* Copy to the window, panel over it. */
        view_source src = {0};
        if (v->renderer && (v->have_frame || v->bands.active)) {
            nacre_vk_image_info info = nacre_renderer_vk_color(v->renderer);
            uint32_t layer = 0;
            /* The renderer may be older than the edit (a rebuild pending or failed). */
            int show = v->doc.show_lightmap;
            uint32_t obj = v->scene_mode && v->scene.selected >= 0 ? (uint32_t)v->scene.selected : 0;
            const nacre_stats *st = nacre_renderer_stats(v->renderer);
            int layers = obj < st->object_count ? st->objects[obj].layer_count : st->layer_count;
            if (show >= 0 && show < layers) {
                nacre_vk_image_info lm = nacre_renderer_vk_object_lightmaps(v->renderer, obj);
                if (lm.image) info = lm, layer = (uint32_t)show;
            }
            viewer_pace_source(v, &info);
            src = (view_source){info.image, info.layout, info.format, info.width, info.height, layer, false};
            src.held = v->bands.active && show < 0; /* the bands' picture is shown once complete */
        }
        bool last = o->frames && v->frames + 1 >= (unsigned)o->frames;
        /* Shots (the window's and the engine's) and --frames wait for the light maps to be complete; a playing animation rebuilds
         * them every frame (each pose), so there the frame as shown is the one. */
        const bool settled = !v->refining && !view_builder_busy(&v->builder) && (!v->staged || v->play.playing) && !viewer_pace_reduced(v) &&
                             !v->bands.active;
        bool want_shot = v->window_shot || (last && o->window_shot && settled);
        nacre_image shot = {0};
        nacre_error err = {0};
        v->tone.op = v->look.tonemap, v->tone.exposure = v->look.exposure;
        double present0 = nacre_now_ms();
        if (view_swap_frame(&v->swap, &src, draw_ui, v, want_shot ? &shot : NULL, &err) != NACRE_OK) {
            cli_error("view: %s", err.message);
            return CLI_FAIL;
        }
        view_trace_add(&v->trace, VIEW_PHASE_PRESENT, nacre_now_ms() - present0);
        if (!v->swap.presented) continue; /* out of date: recreate and draw again */
        if (shot.rgba) {
            write_window_shot(v, &shot);
            nacre_image_free(&shot);
            v->window_shot = false;
        }
        /* Frame time: the work of this frame (events, panel, rebuild, engine, copy, present),
         * not the idle wait before it. */
        double t = nacre_now_ms();
        v->frame_ms[v->frame_i] = (float)(t - now);
        view_trace_end_frame(&v->trace, t - now);
        v->frame_i = (v->frame_i + 1) % FRAME_HISTORY;
        v->last_present = t;
        if (building) v->build_frames++;
        if (v->ui_frames > 0) v->ui_frames--;
        v->frames++;
        if (!announced && v->have_frame) {
            announced = true;
            view_log("ready: %s on %s, %dx%d%s", v->scene_mode ? v->scene.path : v->doc.path,
                     nacre_context_device_name(v->ctx), fw, fh, v->refining ? " (normal-taps preview, refining)" : "");
        }
        /* A screenshot waits for the light maps; a scripted run ends refined. */
        if (v->shot && settled) v->shot = false, engine_shot(v);
        if (o->frames && v->frames >= (unsigned)o->frames && settled && v->orbited >= o->orbit) break;
    }
    return CLI_OK;
}

static void teardown(view_state *v)
{
    view_builder_stop(&v->builder); /* before the device waits: its thread submits too */
    if (v->ctx) vkDeviceWaitIdle(nacre_vk_device(v->ctx));
    view_ui_stop(&v->ui, v->ctx);
    nacre_renderer_destroy(v->renderer);
    view_tone_destroy(&v->tone);
    view_swap_destroy(&v->swap);
    nacre_context_destroy(v->ctx); /* destroys the surface too */
    view_window_destroy(v->window);
    view_playback_finish(&v->play); /* before its mesh goes */
    view_doc_free(&v->doc);
    view_scene_free(&v->scene);
    view_env_free(&v->env);
    view_trace_free(&v->trace);
}

int view_run(const view_opts *o)
{
    view_state *v = calloc(1, sizeof *v);
    if (!v) {
        cli_error("view: out of memory");
        return CLI_FAIL;
    }
    v->opts = o;
    v->trace.on = o->trace;
    double start_ms = nacre_now_ms();
    view_doc_init(&v->doc, o->material);
    v->play.speed = 1;
    v->render_scale = 1;
    v->panel_visible = !o->no_panel;
    view_camera_init(&v->cam, o->view, o->view_n, o->light);
    int rc = CLI_FAIL;
    view_env_init(&v->env, NULL);
    v->env.intensity = o->env_intensity, v->env.rotation = o->env_rotation;
    view_look_init(&v->look, o->shadows);
    v->look.tonemap = o->tonemap_set ? o->tonemap : v->look.tonemap, v->look.tonemap_set = o->tonemap_set;
    v->look.exposure = o->exposure, v->look.exposure_set = o->exposure_set;
    if (o->env_path && !view_env_load(&v->env, o->env_path)) {
        cli_error("view: %s", v->env.error);
        goto done;
    }

    struct sigaction sa = {0};
    sa.sa_handler = on_quit;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sa.sa_handler = on_usr1;
    sigaction(SIGUSR1, &sa, NULL);

    /* The material first: with --frames a broken file is an error; interactively the viewer
     * starts on a placeholder and waits for the file to be fixed. A scene must load. */
    v->scene_mode = o->scene;
    if (v->scene_mode) {
        if (!viewer_scene_start(v)) goto done;
    } else {
        if (!view_doc_load(&v->doc, false)) {
            if (o->frames || !view_doc_placeholder(&v->doc)) goto done;
        }
        if (!set_mesh(v, o->mesh)) goto done;
        v->beat = o->beat == 1 || (o->beat < 0 && is_heart_sample(v));
    }
    v->beat_t0 = nacre_now_ms();
    if (v->doc.edit) view_doc_default_save_path(&v->doc);

    nacre_error err = {0};
    snprintf(v->title, sizeof v->title, "nacre view - %s", v->scene_mode ? v->scene.path : view_doc_file_name(&v->doc));
    v->window = view_window_create(o->width, o->height, v->title, &v->input, &err);
    if (!v->window) {
        cli_error("view: %s", err.message);
        goto done;
    }
    uint32_t ext_count = 0;
    const char *const *exts = view_window_instance_extensions(&ext_count);
    const char *dev_exts[] = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    nacre_vulkan_interop interop = {.instance_extensions = exts, .instance_extension_count = ext_count,
                                    .device_extensions = dev_exts, .device_extension_count = 1,
                                    .create_surface = view_window_create_surface, .user = v->window};
    char cache_dir[VIEW_PATH_MAX];
    nacre_context_desc cd = {.device = o->device, .validate = o->validate, .log = view_engine_log,
                             .log_user = o->verbose ? (void *)o : NULL, .vulkan = &interop,
                             .pipeline_cache_dir = view_cache_dir(o->pipeline_cache, cache_dir, sizeof cache_dir)};
    if (nacre_context_create(&cd, &v->ctx, &err) != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    if (!view_builder_start(&v->builder, v->ctx, &err)) {
        cli_error("view: %s", err.message);
        goto done;
    }
    if (view_swap_create(&v->swap, v->ctx, o->frames > 0, &err) != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    if (view_tone_create(&v->tone, &v->swap, &err) != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    v->swap.tone = &v->tone;
    /* Interactively, CPU devices (lavapipe) render at half the window size to stay responsive;
     * scripted runs render at full size, so screenshots match nacre render at --size. */
    if (o->render_scale) v->render_scale = o->render_scale;
    else if (!o->frames && !strcmp(nacre_context_device_type(v->ctx), "cpu")) v->render_scale = 2;
    /* Anti-aliased where a GPU affords 4 samples; CPU devices already render at half size. */
    v->doc.samples = o->samples ? o->samples : !o->frames && strcmp(nacre_context_device_type(v->ctx), "cpu") ? 4 : 1;
    nacre_result ui = view_ui_start(&v->ui, v->ctx, v->window, &v->swap, &err);
    v->input.ui_ready = v->ui.started;
    if (ui != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    v->next_poll = nacre_now_ms() + POLL_MS;
    v->trace.startup_ms = nacre_now_ms() - start_ms;
    rc = frame_loop(v);
    view_trace_report(&v->trace, stdout);
    if (o->trace)
        printf("view: trace: %u frames presented while renderers were built on the worker (%u swapped in, the longest "
               "build %.0f ms)\n", v->build_frames, v->builds, v->build_ms_max);
    if (rc == CLI_OK && o->frames && o->screenshot) {
        if (!v->renderer || !v->have_frame) {
            cli_error("view: no frame was rendered, so no screenshot");
            rc = CLI_FAIL;
        } else if (view_screenshot_engine(v->renderer, o->screenshot, &v->look, &err) != NACRE_OK) {
            cli_error("view: %s", err.message);
            rc = CLI_FAIL;
        } else {
            view_log("screenshot %s", o->screenshot);
        }
    }
    if (rc == CLI_OK && o->save_as && !view_doc_save_as(&v->doc, o->save_as)) {
        cli_error("view: %s", v->doc.message);
        rc = CLI_FAIL;
    }
done:
    if (v->ctx && nacre_context_validation_enabled(v->ctx) && nacre_context_validation_errors(v->ctx) > 0) {
        cli_error("view: %u validation error(s)", nacre_context_validation_errors(v->ctx));
        rc = CLI_FAIL;
    }
    teardown(v);
    free(v);
    return rc;
}
