/* The viewer's frame loop: events, live reload, renderer (re)creation, the engine's frame, the
 * swapchain copy with the panel over it, and frame pacing (render on change; capped at 60 Hz
 * while something moves; an idle viewer sleeps in glfwWaitEventsTimeout). */
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/cli.h"
#include "imgui_wrap.h"
#include "view.h"

static const double POLL_S = 0.25;      /* material and texture mtimes, four times a second */
static const double FRAME_S = 1.0 / 60; /* the cap while animating or dragging */
static const double RESIZE_SETTLE_S = 0.15;
#define PANEL_NAME "panel edit"  /* what errors in the panel's edits are reported against */

/* Signals: Ctrl-C / SIGTERM quit cleanly, SIGUSR1 takes a screenshot (scripted tests). */
static volatile sig_atomic_t g_quit, g_shot;
static void on_quit(int sig) { (void)sig, g_quit = 1; }
static void on_usr1(int sig) { (void)sig, g_shot = 1; }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

void view_log(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("nacre view: ", stdout);
    vfprintf(stdout, fmt, ap);
    fputc('\n', stdout);
    fflush(stdout);
    va_end(ap);
}

static void copy_str(char *dst, size_t n, const char *src) { snprintf(dst, n, "%s", src ? src : ""); }

static void set_message(view_state *v, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void set_message(view_state *v, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(v->message, sizeof v->message, fmt, ap);
    va_end(ap);
    v->message_at = 0; /* the status line stamps it when first drawn */
}

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* ---- material ------------------------------------------------------------------------------ */

static void set_file_error(view_state *v, const char *msg)
{
    copy_str(v->file_error, sizeof v->file_error, msg);
    fprintf(stderr, "nacre: view: %s\n", msg);
    if (v->renderer) fprintf(stderr, "nacre: view: keeping the last good material on screen\n");
    fflush(stderr);
}

static void set_title(view_state *v)
{
    char t[VIEW_PATH_MAX + 64];
    snprintf(t, sizeof t, "nacre view - %s%s", base_name(v->material_path), v->edit_dirty ? " (edited)" : "");
    glfwSetWindowTitle(v->window, t);
}

/* Reads the material file; on success it replaces the edit (the file wins over panel edits). */
static bool load_material(view_state *v)
{
    nacre_error err = {0};
    nacre_material *m = NULL;
    if (nacre_material_load(v->material_path, &m, &err) != NACRE_OK) {
        set_file_error(v, err.message);
        /* Keep watching what we had, and the file itself (it may come back). */
        if (!v->edit) view_watch_set(&v->watch, v->material_path, NULL);
        return false;
    }
    if (v->edit_dirty) set_message(v, "%s changed on disk: it replaces the panel's unsaved edits", base_name(v->material_path));
    nacre_material_destroy(v->edit);
    v->edit = m;
    v->edit_dirty = false;
    v->panel_sync = true;
    v->file_error[0] = '\0';
    v->panel_error[0] = '\0';
    view_watch_set(&v->watch, v->material_path, m);
    if (v->show_lightmap >= m->layer_count) v->show_lightmap = -1;
    if (v->solo >= m->layer_count) v->solo = -1;
    v->want_renderer = true;
    v->want_origin = VIEW_FROM_FILE;
    if (v->window) set_title(v);
    return true;
}

/* A material dropped on the window replaces the one viewed (and watched). */
static void open_material(view_state *v, const char *path)
{
    char *dir = view_dirname(path);
    copy_str(v->material_path, sizeof v->material_path, path);
    copy_str(v->material_dir, sizeof v->material_dir, dir ? dir : ".");
    free(dir);
    memset(v->hidden, 0, sizeof v->hidden);
    v->solo = -1;
    if (load_material(v)) view_log("opened %s", path);
    else view_watch_set(&v->watch, v->material_path, NULL);
}

void view_material_changed(view_state *v)
{
    v->edit_dirty = true;
    v->want_renderer = true;
    v->want_origin = VIEW_FROM_PANEL;
    set_title(v);
}

/* What is drawn: the edit with the display-only solo/hide applied (never saved). */
static nacre_result shown_material(view_state *v, nacre_material **out, nacre_error *err)
{
    nacre_result r = nacre_material_copy(v->edit, v->material_dir, v->want_origin == VIEW_FROM_PANEL ? PANEL_NAME : v->material_path,
                                         out, err);
    if (r != NACRE_OK) return r;
    nacre_material *m = *out;
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        bool hide = v->hidden[k] || (v->solo >= 0 && k < v->solo);
        if (hide || (v->solo == k)) {
            free(l->opacity_path);
            l->opacity_path = NULL;
            l->opacity_source = NACRE_SOURCE_CONSTANT;
            l->opacity = hide ? 0.0f : 1.0f;
        }
        if (hide) l->tint[0] = l->tint[1] = l->tint[2] = 1.0f;
    }
    return NACRE_OK;
}

bool view_layer_insert(view_state *v, int at)
{
    nacre_material *m = v->edit;
    if (m->layer_count >= NACRE_MAX_LAYERS || at < 0 || at > m->layer_count) return false;
    nacre_material *d = nacre_material_create_default(1);
    if (!d) return false;
    memmove(&m->layers[at + 1], &m->layers[at], sizeof m->layers[0] * (size_t)(m->layer_count - at));
    memmove(&v->hidden[at + 1], &v->hidden[at], sizeof v->hidden[0] * (size_t)(m->layer_count - at));
    m->layers[at] = d->layers[0];
    memset(&d->layers[0], 0, sizeof d->layers[0]); /* its strings now belong to m */
    nacre_material_destroy(d);
    m->layers[at].depth_m = at > 0 ? (float)(m->unit_m > 0 ? m->unit_m : 0.001f) : 0.0f;
    if (at == 0 && m->layer_count > 0) m->layers[1].depth_m = (float)(m->unit_m > 0 ? m->unit_m : 0.001f);
    v->hidden[at] = false;
    m->layer_count++;
    v->solo = -1;
    v->panel_sync = true;
    view_material_changed(v);
    return true;
}

void view_layer_remove(view_state *v, int k)
{
    nacre_material *m = v->edit;
    if (m->layer_count <= 1 || k < 0 || k >= m->layer_count) return;
    nacre_layer *l = &m->layers[k];
    free(l->name), free(l->base_path), free(l->opacity_path), free(l->normal_path);
    memmove(&m->layers[k], &m->layers[k + 1], sizeof m->layers[0] * (size_t)(m->layer_count - k - 1));
    memmove(&v->hidden[k], &v->hidden[k + 1], sizeof v->hidden[0] * (size_t)(m->layer_count - k - 1));
    m->layer_count--;
    memset(&m->layers[m->layer_count], 0, sizeof m->layers[0]);
    v->hidden[m->layer_count] = false;
    m->layers[0].depth_m = 0;
    if (v->show_lightmap >= m->layer_count) v->show_lightmap = -1;
    v->solo = -1;
    v->panel_sync = true;
    view_material_changed(v);
}

bool view_save_as(view_state *v, const char *path)
{
    nacre_error err = {0};
    if (!path || !*path) {
        set_message(v, "save as: no file name");
        return false;
    }
    if (nacre_material_write(v->edit, path, &err) != NACRE_OK) {
        set_message(v, "save as failed: %s", err.message);
        fprintf(stderr, "nacre: view: %s\n", v->message);
        return false;
    }
    set_message(v, "saved %s", path);
    view_log("saved %s", path);
    /* Like an editor's save as: from now on the viewer follows the new file. */
    char *dir = view_dirname(path);
    copy_str(v->material_path, sizeof v->material_path, path);
    copy_str(v->material_dir, sizeof v->material_dir, dir ? dir : ".");
    free(dir);
    free(v->edit->path);
    v->edit->path = strdup(path);
    v->edit_dirty = false;
    v->panel_sync = true;
    view_watch_set(&v->watch, v->material_path, v->edit);
    if (v->window) set_title(v);
    return true;
}

/* ---- mesh ---------------------------------------------------------------------------------- */

bool view_set_mesh(view_state *v, const char *name)
{
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    nacre_result r = nacre_mesh_is_builtin(name) ? nacre_mesh_create_builtin(name, &mesh, &err)
                                                 : nacre_mesh_load(name, &mesh, &err);
    if (r != NACRE_OK) {
        set_message(v, "mesh: %s", err.message);
        fprintf(stderr, "nacre: view: %s\n", v->message);
        return false;
    }
    nacre_vertex *pulse = malloc(sizeof *pulse * mesh->vertex_count);
    if (!pulse) {
        nacre_mesh_destroy(mesh);
        set_message(v, "mesh: out of memory");
        return false;
    }
    nacre_mesh_destroy(v->mesh);
    free(v->pulse);
    v->mesh = mesh;
    v->pulse = pulse;
    copy_str(v->mesh_name, sizeof v->mesh_name, name);
    view_camera_fit(&v->cam, mesh);
    v->want_renderer = true;
    v->message[0] = '\0';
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

/* Builds a renderer for what should be on screen; the old one stays when that fails. */
static void rebuild_renderer(view_state *v)
{
    v->want_renderer = false;
    if (!v->edit || !v->mesh) return;
    nacre_error err = {0};
    nacre_material *m = NULL;
    double t0 = now_s();
    nacre_result r = shown_material(v, &m, &err);
    nacre_renderer *nr = NULL;
    if (r == NACRE_OK) {
        int w, h;
        render_size(v, &w, &h);
        nacre_renderer_desc d = {.material = m, .mesh = v->mesh, .width = w, .height = h};
        r = nacre_renderer_create(v->ctx, &d, &nr, &err);
    }
    nacre_material_destroy(m);
    if (r != NACRE_OK) {
        if (v->want_origin == VIEW_FROM_FILE) {
            set_file_error(v, err.message);
        } else {
            /* The panel's edit was checked as generated JSON, whose line:col mean nothing to the
             * user: keep the reason only. */
            const char *msg = err.message, *pre = PANEL_NAME ":";
            if (!strncmp(msg, pre, strlen(pre))) {
                const char *p = msg + strlen(pre);
                while ((*p >= '0' && *p <= '9') || *p == ':') ++p;
                msg = *p == ' ' ? p + 1 : msg;
            }
            copy_str(v->panel_error, sizeof v->panel_error, msg);
            fprintf(stderr, "nacre: view: panel edit: %s\n", msg);
        }
        return;
    }
    if (v->want_origin == VIEW_FROM_PANEL) v->panel_error[0] = '\0';
    nacre_renderer_destroy(v->renderer); /* waits for the device, so no copy still reads it */
    v->renderer = nr;
    v->create_ms = (now_s() - t0) * 1e3;
    memset(v->pass_runs, 0, sizeof v->pass_runs);
    if (v->beat) {
        view_pulse_apply(v->mesh, view_pulse_scale(now_s() - v->beat_t0), v->pulse);
        nacre_renderer_update_vertices(nr, v->pulse, v->mesh->vertex_count, NULL);
    }
    v->need_render = true;
    v->have_frame = false;
}

static bool engine_frame(view_state *v)
{
    if (!v->renderer) return false;
    nacre_frame_desc fd;
    view_camera_frame(&v->cam, &fd);
    nacre_error err = {0};
    double t0 = now_s();
    if (nacre_renderer_render(v->renderer, &fd, &err) != NACRE_OK) {
        fprintf(stderr, "nacre: view: %s\n", err.message);
        copy_str(v->panel_error, sizeof v->panel_error, err.message);
        return false;
    }
    v->last_render_ms = (now_s() - t0) * 1e3;
    /* Which passes ran this frame: their run counts moved. */
    const nacre_stats *s = nacre_renderer_stats(v->renderer);
    double gpu = 0;
    for (uint32_t i = 0; i < s->pass_count && i < NACRE_STATS_MAX_PASSES; ++i) {
        v->pass_ran[i] = s->passes[i].runs != v->pass_runs[i];
        v->pass_runs[i] = s->passes[i].runs;
        if (v->pass_ran[i]) gpu += s->passes[i].last_ms;
    }
    v->last_gpu_ms = gpu;
    v->need_render = false;
    v->have_frame = true;
    return true;
}

/* ---- UI -------------------------------------------------------------------------------------- */

static nacre_result ui_init(view_state *v, nacre_error *err)
{
    VkDescriptorPoolSize size = {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo pi = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                     .flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT, .maxSets = 4,
                                     .poolSizeCount = 1, .pPoolSizes = &size};
    VkDevice dev = nacre_vk_device(v->ctx);
    if (vkCreateDescriptorPool(dev, &pi, NULL, &v->ui_pool) != VK_SUCCESS) {
        snprintf(err->message, sizeof err->message, "vkCreateDescriptorPool failed for the panel");
        return err->code = NACRE_ERROR_VULKAN;
    }
    vg_vulkan vk = {.instance = nacre_vk_instance(v->ctx), .physical = nacre_vk_physical_device(v->ctx),
                    .device = dev, .queue_family = nacre_vk_queue_family(v->ctx), .queue = nacre_vk_queue(v->ctx),
                    .descriptor_pool = v->ui_pool, .render_pass = v->swap.pass,
                    .min_image_count = v->swap.min_image_count,
                    .image_count = v->swap.image_count > v->swap.min_image_count ? v->swap.image_count : v->swap.min_image_count,
                    .linear_target = v->swap.linear_ui};
    if (!vg_init(v->window, &vk)) {
        snprintf(err->message, sizeof err->message, "the ImGui Vulkan backend failed to start");
        return err->code = NACRE_ERROR_VULKAN;
    }
    v->ui = true;
    v->input.ui_ready = true;
    /* Fonts: one upload through the swapchain's command buffer. */
    VkCommandBuffer cmd = v->swap.cmd;
    VkCommandBufferBeginInfo bi = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    vkResetCommandBuffer(cmd, 0);
    vkBeginCommandBuffer(cmd, &bi);
    vg_upload_fonts(cmd);
    vkEndCommandBuffer(cmd);
    VkSubmitInfo si = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &cmd};
    if (vkQueueSubmit(v->swap.queue, 1, &si, v->swap.fence) != VK_SUCCESS ||
        vkWaitForFences(dev, 1, &v->swap.fence, VK_TRUE, UINT64_MAX) != VK_SUCCESS) {
        snprintf(err->message, sizeof err->message, "uploading the panel's font failed");
        return err->code = NACRE_ERROR_VULKAN;
    }
    vkResetFences(dev, 1, &v->swap.fence);
    vg_fonts_uploaded();
    return NACRE_OK;
}

static void draw_ui(VkCommandBuffer cmd, void *user)
{
    view_state *v = user;
    if (v->ui) vg_draw(cmd);
}

/* ---- keys ------------------------------------------------------------------------------------ */

static const char *const BUILTIN_MESHES[] = {"sphere", "plane", "cube", "heart"};

static void handle_keys(view_state *v)
{
    for (int i = 0; i < v->input.key_count; ++i) {
        int key = v->input.keys[i].key, mods = v->input.keys[i].mods;
        switch (key) {
        case GLFW_KEY_ESCAPE:
        case GLFW_KEY_Q: glfwSetWindowShouldClose(v->window, GLFW_TRUE); break;
        case GLFW_KEY_R: view_camera_reset(&v->cam), v->need_render = true; break;
        case GLFW_KEY_B:
            v->beat = !v->beat;
            v->beat_t0 = now_s();
            if (!v->beat && v->renderer) nacre_renderer_update_vertices(v->renderer, v->mesh->vertices, v->mesh->vertex_count, NULL);
            v->need_render = true;
            break;
        case GLFW_KEY_TAB:
        case GLFW_KEY_F1: v->panel_visible = !v->panel_visible; break;
        case GLFW_KEY_L:
            if (v->edit) v->show_lightmap = v->show_lightmap + 1 < v->edit->layer_count ? v->show_lightmap + 1 : -1;
            break;
        case GLFW_KEY_P:
        case GLFW_KEY_F12:
            if (mods & GLFW_MOD_SHIFT) v->window_shot = true;
            else v->shot = true;
            break;
        case GLFW_KEY_F5: load_material(v); break;
        case GLFW_KEY_M: {
            int next = 0;
            for (int k = 0; k < 4; ++k)
                if (!strcmp(v->mesh_name, BUILTIN_MESHES[k])) next = (k + 1) % 4;
            view_set_mesh(v, BUILTIN_MESHES[next]);
            break;
        }
        case GLFW_KEY_0: v->solo = -1, v->want_renderer = true; break;
        default:
            if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && v->edit && key - GLFW_KEY_1 < v->edit->layer_count) {
                int k = key - GLFW_KEY_1;
                v->solo = v->solo == k ? -1 : k;
                v->want_renderer = true;
                v->want_origin = VIEW_FROM_PANEL;
            }
            break;
        }
    }
}

/* ---- screenshots ---------------------------------------------------------------------------- */

static void engine_shot(view_state *v)
{
    char name[VIEW_PATH_MAX];
    const char *path = v->opts->screenshot;
    if (!path) {
        view_screenshot_default_name(v->edit ? v->edit->name : NULL, "view", name, sizeof name);
        path = name;
    }
    nacre_error err = {0};
    if (!v->renderer || !v->have_frame) set_message(v, "screenshot: nothing rendered yet");
    else if (view_screenshot_engine(v->renderer, path, &err) != NACRE_OK)
        set_message(v, "screenshot failed: %s", err.message);
    else {
        set_message(v, "screenshot %s", path);
        view_log("screenshot %s", path);
        return;
    }
    fprintf(stderr, "nacre: view: %s\n", v->message);
}

static void write_window_shot(view_state *v, nacre_image *img)
{
    char name[VIEW_PATH_MAX];
    const char *path = v->opts->window_shot;
    if (!path) {
        view_screenshot_default_name(v->edit ? v->edit->name : NULL, "window", name, sizeof name);
        path = name;
    }
    nacre_error err = {0};
    if (nacre_image_write(path, img, &err) != NACRE_OK) {
        set_message(v, "window screenshot failed: %s", err.message);
        fprintf(stderr, "nacre: view: %s\n", v->message);
    } else {
        set_message(v, "window screenshot %s", path);
        view_log("window screenshot %s", path);
    }
}

/* ---- the loop -------------------------------------------------------------------------------- */

static bool is_heart_sample(const view_state *v)
{
    return !strcmp(v->mesh_name, "heart") && !strcmp(base_name(v->material_path), "heart.json");
}

static void wait_events(view_state *v, bool busy)
{
    if (v->opts->frames) {
        glfwPollEvents();
        return;
    }
    double now = now_s();
    if (busy) {
        double next = v->last_present + FRAME_S;
        if (next > now) glfwWaitEventsTimeout(next - now);
        else glfwPollEvents();
    } else {
        double until_poll = v->next_poll - now;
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
        bool busy = v->beat || v->need_render || v->want_renderer || v->ui_frames > 0 || v->shot ||
                    v->window_shot || v->size_changed_at > 0 || (v->message[0] && now_s() - v->message_at > 6.5);
        wait_events(v, busy);
        if (g_quit || glfwWindowShouldClose(v->window)) break;
        double now = now_s();
        if (g_shot) g_shot = 0, v->shot = true;

        /* Live reload. */
        if (now >= v->next_poll) {
            v->next_poll = now + POLL_S;
            if (view_watch_poll(&v->watch)) {
                if (load_material(v)) {
                    v->reloads++;
                    view_log("reloaded %s", v->material_path);
                }
                v->ui_frames = 2;
            }
        }

        /* Input. */
        if (v->input.events) v->ui_frames = 3;
        int fw, fh;
        fb_size(v, &fw, &fh);
        if (view_camera_input(&v->cam, &v->input, fh)) v->need_render = true;
        handle_keys(v);
        if (v->input.dropped) {
            const char *d = v->input.dropped;
            size_t n = strlen(d);
            if (n > 5 && !strcmp(d + n - 5, ".json")) open_material(v, d);
            else view_set_mesh(v, d);
            free(v->input.dropped);
            v->input.dropped = NULL;
        }
        view_input_take(&v->input);

        /* Window size: swapchain now, renderer once the size settles. */
        /* Minimised (X11 keeps the size; others report 0): draw nothing, wait for events. */
        if (fw == 0 || fh == 0 || glfwGetWindowAttrib(v->window, GLFW_ICONIFIED)) {
            if (!o->frames) glfwWaitEventsTimeout(POLL_S);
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
        if (v->size_changed_at > 0 && (o->frames || now - v->size_changed_at > RESIZE_SETTLE_S)) {
            v->size_changed_at = 0;
            int rw, rh;
            render_size(v, &rw, &rh);
            const nacre_stats *s = v->renderer ? nacre_renderer_stats(v->renderer) : NULL;
            if (!s || s->width != rw || s->height != rh) v->want_renderer = true;
        }

        /* The panel first: its edits decide what the engine draws this frame. */
        if (v->ui) {
            vg_new_frame();
            if (v->panel_visible) view_panel(v);
            view_status_line(v, now);
            vg_render();
        }
        /* Panel drags rebuild at most half the time, so the panel stays responsive on slow
         * devices; reloads and scripted runs rebuild at once. */
        if (v->want_renderer && (v->want_origin == VIEW_FROM_FILE || o->frames || now >= v->next_rebuild)) {
            double t0 = now_s();
            rebuild_renderer(v);
            v->next_rebuild = now_s() + (now_s() - t0);
        }
        if (v->beat && v->renderer) {
            view_pulse_apply(v->mesh, view_pulse_scale(now - v->beat_t0), v->pulse);
            nacre_renderer_update_vertices(v->renderer, v->pulse, v->mesh->vertex_count, NULL);
            v->need_render = true;
        }
        if (v->need_render || !v->have_frame) engine_frame(v);

        /* Copy to the window, panel over it. */
        view_source src = {0};
        if (v->renderer && v->have_frame) {
            nacre_vk_image_info info = nacre_renderer_vk_color(v->renderer);
            uint32_t layer = 0;
            /* The renderer may be older than the edit (a rebuild pending or failed). */
            if (v->show_lightmap >= 0 && v->show_lightmap < nacre_renderer_stats(v->renderer)->layer_count) {
                nacre_vk_image_info lm = nacre_renderer_vk_lightmaps(v->renderer);
                if (lm.image) info = lm, layer = (uint32_t)v->show_lightmap;
            }
            src = (view_source){info.image, info.layout, info.format, info.width, info.height, layer};
        }
        bool last = o->frames && v->frames + 1 >= (unsigned)o->frames;
        bool want_shot = v->window_shot || (last && o->window_shot);
        nacre_image shot = {0};
        nacre_error err = {0};
        if (view_swap_frame(&v->swap, &src, draw_ui, v, want_shot ? &shot : NULL, &err) != NACRE_OK) {
            cli_error("view: %s", err.message);
            return CLI_FAIL;
        }
        if (!v->swap.presented) continue; /* out of date: recreate and draw again */
        if (shot.rgba) {
            write_window_shot(v, &shot);
            nacre_image_free(&shot);
            v->window_shot = false;
        }
        /* Frame time: the work of this frame (events, panel, rebuild, engine, copy, present),
         * not the idle wait before it. */
        double t = now_s();
        v->frame_ms[v->frame_i] = (float)((t - now) * 1e3);
        v->frame_i = (v->frame_i + 1) % VIEW_FRAME_HISTORY;
        v->last_present = t;
        if (v->ui_frames > 0) v->ui_frames--;
        v->frames++;
        if (!announced && v->have_frame) {
            announced = true;
            view_log("ready: %s on %s, %dx%d", v->material_path, nacre_context_device_name(v->ctx), fw, fh);
        }
        if (v->shot) v->shot = false, engine_shot(v);
        if (o->frames && v->frames >= (unsigned)o->frames) break;
    }
    return CLI_OK;
}

static void teardown(view_state *v)
{
    if (v->ctx) vkDeviceWaitIdle(nacre_vk_device(v->ctx));
    if (v->ui) vg_shutdown();
    if (v->ui_pool) vkDestroyDescriptorPool(nacre_vk_device(v->ctx), v->ui_pool, NULL);
    nacre_renderer_destroy(v->renderer);
    view_swap_destroy(&v->swap);
    nacre_context_destroy(v->ctx); /* destroys the surface too */
    view_window_destroy(v->window);
    nacre_mesh_destroy(v->mesh);
    free(v->pulse);
    nacre_material_destroy(v->edit);
    view_watch_free(&v->watch);
}

int view_run(const view_opts *o)
{
    view_state *v = calloc(1, sizeof *v);
    if (!v) {
        cli_error("view: out of memory");
        return CLI_FAIL;
    }
    v->opts = o;
    v->solo = -1;
    v->show_lightmap = -1;
    v->render_scale = 1;
    v->panel_visible = !o->no_panel;
    copy_str(v->material_path, sizeof v->material_path, o->material);
    char *dir = view_dirname(o->material);
    copy_str(v->material_dir, sizeof v->material_dir, dir);
    free(dir);
    view_camera_init(&v->cam, o->view, o->view_n, o->light);
    int rc = CLI_FAIL;

    struct sigaction sa = {0};
    sa.sa_handler = on_quit;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sa.sa_handler = on_usr1;
    sigaction(SIGUSR1, &sa, NULL);

    /* The material first: with --frames a broken file is an error; interactively the viewer
     * starts on a placeholder and waits for the file to be fixed. */
    if (!load_material(v)) {
        if (o->frames) goto done;
        v->edit = nacre_material_create_default(1);
        if (!v->edit) goto done;
        v->want_renderer = true;
        v->panel_sync = true;
    }
    if (!view_set_mesh(v, o->mesh)) goto done;
    v->beat = o->beat == 1 || (o->beat < 0 && is_heart_sample(v));
    v->beat_t0 = now_s();
    {
        char name[200];
        snprintf(name, sizeof name, "%s", v->edit->name && *v->edit->name ? v->edit->name : "material");
        if (strlen(v->material_dir) + strlen(name) + 16 < sizeof v->save_path)
            snprintf(v->save_path, sizeof v->save_path, "%.800s/%s-edited.json", v->material_dir, name);
    }

    nacre_error err = {0};
    char title[VIEW_PATH_MAX + 32];
    snprintf(title, sizeof title, "nacre view - %s", base_name(v->material_path));
    v->window = view_window_create(o->width, o->height, title, &v->input, &err);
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
    nacre_context_desc cd = {.device = o->device, .validate = o->validate, .log = cli_log,
                             .log_user = o->verbose ? (void *)o : NULL, .vulkan = &interop};
    if (nacre_context_create(&cd, &v->ctx, &err) != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    if (view_swap_create(&v->swap, v->ctx, o->frames > 0, &err) != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    /* Interactively, CPU devices (lavapipe) render at half the window size to stay responsive;
     * scripted runs render at full size, so screenshots match nacre render at --size. */
    if (o->render_scale) v->render_scale = o->render_scale;
    else if (!o->frames && !strcmp(nacre_context_device_type(v->ctx), "cpu")) v->render_scale = 2;
    if (ui_init(v, &err) != NACRE_OK) {
        cli_error("view: %s", err.message);
        goto done;
    }
    v->next_poll = now_s() + POLL_S;
    rc = frame_loop(v);
    if (rc == CLI_OK && o->frames && o->screenshot) {
        if (!v->renderer || !v->have_frame) {
            cli_error("view: no frame was rendered, so no screenshot");
            rc = CLI_FAIL;
        } else if (view_screenshot_engine(v->renderer, o->screenshot, &err) != NACRE_OK) {
            cli_error("view: %s", err.message);
            rc = CLI_FAIL;
        } else {
            view_log("screenshot %s", o->screenshot);
        }
    }
    if (rc == CLI_OK && o->save_as && !view_save_as(v, o->save_as)) {
        cli_error("view: %s", v->message);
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
