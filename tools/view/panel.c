/* The panel: view settings, the material's global and per-layer values, save as, and the
 * per-pass GPU times. Edits change v->edit (a nacre_material) and ask for a new renderer; colours
 * are edited as the file writes them (sRGB), lengths in the file's units. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "imgui_wrap.h"
#include "view.h"

static const float ERR_R = 1.0f, ERR_G = 0.45f, ERR_B = 0.4f;

static float srgb_encode(float l) { return l <= 0.0031308f ? l * 12.92f : 1.055f * powf(l, 1.0f / 2.4f) - 0.055f; }
static float srgb_decode(float c) { return c <= 0.04045f ? c / 12.92f : powf((c + 0.055f) / 1.055f, 2.4f); }

/* An sRGB colour picker over a linear value; true when edited. */
static bool color_srgb(const char *label, float lin[3])
{
    float c[3] = {srgb_encode(lin[0]), srgb_encode(lin[1]), srgb_encode(lin[2])};
    if (!vg_color3(label, c)) return false;
    for (int i = 0; i < 3; ++i) lin[i] = srgb_decode(c[i] < 0 ? 0 : c[i] > 1 ? 1 : c[i]);
    return true;
}

static double unit_of(const nacre_material *m) { return m->unit_m > 0 ? m->unit_m : 0.001; }

/* A length in metres edited in the file's units. */
static bool length_slider(const char *label, float *metres, const nacre_material *m, float hi_units)
{
    double u = unit_of(m);
    float v = (float)(*metres / u);
    char fmt[32];
    snprintf(fmt, sizeof fmt, "%%.3f %s", m->units ? m->units : "mm");
    float hi = v > hi_units ? v : hi_units;
    if (!vg_slider_float(label, &v, 0.0f, hi, fmt, false)) return false;
    *metres = (float)(v * u);
    return true;
}

static void path_fields_from(view_state *v)
{
    const nacre_material *m = v->edit;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        const char *src[3] = {l->base_source == NACRE_SOURCE_MAP ? l->base_path : NULL,
                              l->opacity_source == NACRE_SOURCE_MAP ? l->opacity_path
                              : l->opacity_source == NACRE_SOURCE_BASE_ALPHA ? "base.a" : NULL,
                              l->normal_path};
        for (int i = 0; i < 3; ++i) {
            char *rel = src[i] && strcmp(src[i], "base.a") ? view_relative_path(src[i], v->material_dir) : NULL;
            snprintf(v->path_bufs[k][i], sizeof v->path_bufs[k][i], "%s", rel ? rel : src[i] ? src[i] : "");
            free(rel);
        }
    }
    v->panel_sync = false;
}

static char *resolve(const view_state *v, const char *typed)
{
    if (typed[0] == '/') return strdup(typed);
    size_t n = strlen(v->material_dir) + strlen(typed) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", v->material_dir, typed);
    return p;
}

/* A texture path typed into the panel (Enter applies; empty means none). */
static void apply_path(view_state *v, int k, int kind)
{
    nacre_layer *l = &v->edit->layers[k];
    const char *t = v->path_bufs[k][kind];
    char *p = *t && !(kind == 1 && !strcmp(t, "base.a")) ? resolve(v, t) : NULL;
    if (kind == 0) {
        free(l->base_path);
        l->base_path = p;
        l->base_source = p ? NACRE_SOURCE_MAP : NACRE_SOURCE_CONSTANT;
    } else if (kind == 1) {
        free(l->opacity_path);
        l->opacity_path = p;
        bool base_a = !strcmp(t, "base.a");
        l->opacity_source = base_a ? NACRE_SOURCE_BASE_ALPHA : p ? NACRE_SOURCE_MAP : NACRE_SOURCE_CONSTANT;
    } else {
        free(l->normal_path);
        l->normal_path = p;
    }
    view_material_changed(v);
}

static void status_section(view_state *v)
{
    vg_text_wrapped("%s", v->material_path);
    vg_text_disabled("live: reloaded %u time%s", v->reloads, v->reloads == 1 ? "" : "s");
    if (v->file_error[0]) {
        vg_text_colored(ERR_R, ERR_G, ERR_B, "%s", v->file_error);
        vg_text_disabled("(showing the last good material)");
    }
    if (v->panel_error[0]) vg_text_colored(ERR_R, ERR_G, ERR_B, "panel: %s", v->panel_error);
}

/* Passing messages (screenshot written, saved, mesh errors) in a status line at the bottom, so
 * they never move the panel's widgets under the cursor. */
void view_status_line(view_state *v, double now)
{
    if (!v->message[0]) return;
    if (v->message_at == 0) v->message_at = now;
    if (now - v->message_at > 6.0) {
        v->message[0] = '\0';
        v->message_at = 0;
        return;
    }
    float h = v->swap.extent.height ? (float)v->swap.extent.height : 720.0f;
    if (vg_begin_overlay("##status", 8, h - 8, 0.75f)) vg_text("%s", v->message);
    vg_end();
}

static void view_section(view_state *v)
{
    if (!vg_header("View", true)) return;
    static const char *const meshes[] = {"sphere", "plane", "cube", "heart", "(file)"};
    int cur = 4;
    for (int i = 0; i < 4; ++i)
        if (!strcmp(v->mesh_name, meshes[i])) cur = i;
    if (vg_combo("mesh", &cur, meshes, cur == 4 ? 5 : 4) && cur < 4) view_set_mesh(v, meshes[cur]);
    vg_tooltip("M cycles the built-in meshes; drop a .gltf/.glb (or a material .json) on the window");
    if (vg_checkbox("heart beat (B)", &v->beat)) {
        if (!v->beat && v->renderer) nacre_renderer_update_vertices(v->renderer, v->mesh->vertices, v->mesh->vertex_count, NULL);
        v->need_render = true;
    }
    char items[NACRE_MAX_LAYERS + 1][64];
    const char *ptrs[NACRE_MAX_LAYERS + 1];
    int n = 1;
    snprintf(items[0], sizeof items[0], "colour");
    if (v->edit->lighting == NACRE_LIGHTING_LIGHTMAP)
        for (int k = 0; k < v->edit->layer_count; ++k, ++n)
            snprintf(items[n], sizeof items[n], "light map %d %s", k, v->edit->layers[k].name ? v->edit->layers[k].name : "");
    for (int i = 0; i < n; ++i) ptrs[i] = items[i];
    int show = v->show_lightmap + 1 < n ? v->show_lightmap + 1 : 0;
    if (vg_combo("show (L)", &show, ptrs, n)) v->show_lightmap = show - 1;
    static const char *const scales[] = {"full", "1/2", "1/4"};
    int sc = v->render_scale == 4 ? 2 : v->render_scale == 2 ? 1 : 0;
    if (vg_combo("resolution", &sc, scales, 3)) {
        v->render_scale = 1 << sc;
        v->want_renderer = true;
    }
    vg_tooltip("render at a fraction of the window size (CPU devices)");
    if (vg_slider_float("light yaw", &v->cam.light_yaw, -180, 180, "%.0f deg", false)) v->need_render = true;
    if (vg_slider_float("light pitch", &v->cam.light_pitch, -89, 89, "%.0f deg", false)) v->need_render = true;
    if (vg_button("reset view (R)")) view_camera_reset(&v->cam), v->need_render = true;
    vg_same_line();
    if (vg_button("screenshot (P)")) v->shot = true;
    vg_same_line();
    if (vg_button("window shot")) v->window_shot = true;
    vg_tooltip("the whole window, panel included (Shift+P)");
}

static int index_of(const int *values, int n, int v)
{
    for (int i = 0; i < n; ++i)
        if (values[i] == v) return i;
    return 0;
}

static void material_section(view_state *v)
{
    if (!vg_header("Material", true)) return;
    nacre_material *m = v->edit;
    bool changed = false;
    static const char *const modes[] = {"lightmap", "normal-taps", "blurred-normal"};
    int mode = (int)m->lighting;
    if (vg_combo("lighting", &mode, modes, 3)) m->lighting = (nacre_lighting)mode, changed = true;
    static const int taps[] = {1, 4, 8, 12, 16, 32, 64};
    static const char *const tap_names[] = {"1", "4", "8", "12", "16", "32", "64"};
    int t = index_of(taps, 7, m->taps);
    if (vg_combo("taps", &t, tap_names, 7)) m->taps = taps[t], changed = true;
    static const int sizes[] = {16, 32, 64, 128, 256, 512, 1024, 2048, 4096};
    static const char *const size_names[] = {"16", "32", "64", "128", "256", "512", "1024", "2048", "4096"};
    int s = index_of(sizes, 9, m->lightmap_size);
    if (vg_combo("light-map size", &s, size_names, 9)) m->lightmap_size = sizes[s], changed = true;
    changed |= vg_slider_float("specular", &m->specular_strength, 0, 4, "%.3f", false);
    changed |= vg_slider_float("spec. power", &m->specular_power, 1, 10000, "%.1f", true);
    changed |= vg_color3("ambient", m->ambient);
    changed |= vg_slider_float("blur per depth", &m->blur_per_depth, 0, 10, "%.3f", false);
    changed |= length_slider("view falloff", &m->view_falloff_m, m, 20);
    vg_tooltip("0: the total depth of the stack");
    changed |= vg_checkbox("inter-layer shadowing", &m->interlayer_shadowing);
    if (changed) view_material_changed(v);
}

static void layer_section(view_state *v)
{
    if (!vg_header("Layers", true)) return;
    if (v->panel_sync) path_fields_from(v);
    nacre_material *m = v->edit;
    static const char *const kinds[3] = {"base map", "opacity map", "normal map"};
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        char label[128];
        snprintf(label, sizeof label, "%d %s###layer%d", k, l->name ? l->name : "", k);
        vg_push_id(k);
        if (vg_tree_push(label, m->layer_count <= 4)) {
            bool changed = false, display = false;
            display |= vg_checkbox("hide", &v->hidden[k]);
            vg_same_line();
            bool solo = v->solo == k;
            if (vg_checkbox("solo", &solo)) v->solo = solo ? k : -1, display = true;
            vg_same_line();
            bool lm = v->show_lightmap == k;
            if (m->lighting == NACRE_LIGHTING_LIGHTMAP && vg_checkbox("light map", &lm)) v->show_lightmap = lm ? k : -1;
            if (k > 0) changed |= length_slider("depth", &l->depth_m, m, 10);
            else vg_text_disabled("depth 0: the outer surface");
            if (l->opacity_source == NACRE_SOURCE_CONSTANT) changed |= vg_slider_float("opacity", &l->opacity, 0, 1, "%.3f", false);
            else changed |= vg_slider_float("opacity scale", &l->opacity, 0, 1, "%.3f", false);
            changed |= vg_slider_float("blur", &l->blur, 0, 10, "%.3f", false);
            changed |= color_srgb("tint", l->tint);
            if (l->base_source == NACRE_SOURCE_CONSTANT) changed |= color_srgb("base", l->base_color);
            if (l->normal_path) changed |= vg_slider_float("normal strength", &l->normal_strength, 0, 10, "%.3f", false);
            for (int i = 0; i < 3; ++i) {
                if (vg_input_text(kinds[i], v->path_bufs[k][i], sizeof v->path_bufs[k][i])) apply_path(v, k, i);
                vg_tooltip(i == 1 ? "a texture, \"base.a\" or empty for the constant; Enter applies"
                                  : "relative to the material file; empty for none; Enter applies");
            }
            if (vg_small_button("add layer below")) view_layer_insert(v, k + 1);
            if (m->layer_count > 1) {
                vg_same_line();
                if (vg_small_button("remove layer")) view_layer_remove(v, k);
            }
            if (changed) view_material_changed(v);
            else if (display) v->want_renderer = true, v->want_origin = VIEW_FROM_PANEL;
            vg_tree_pop();
        }
        vg_pop_id();
        if (m != v->edit || k >= m->layer_count) break; /* a layer was removed */
    }
}

static void save_section(view_state *v)
{
    if (!vg_header("Save", true)) return;
    vg_input_text("file", v->save_path, sizeof v->save_path);
    if (vg_button("save as")) view_save_as(v, v->save_path);
    vg_same_line();
    if (v->edit_dirty) vg_text_colored(1.0f, 0.8f, 0.4f, "unsaved panel edits");
    else vg_text_disabled("no unsaved edits");
    vg_text_disabled("the file is written atomically; the viewer then follows it");
}

static void perf_section(view_state *v)
{
    if (!vg_header("Performance", true)) return;
    if (!v->renderer) {
        vg_text_disabled("no renderer");
        return;
    }
    const nacre_stats *s = nacre_renderer_stats(v->renderer);
    vg_text("%s (%s), %s path", s->device, s->device_type, s->path);
    vg_text("%dx%d, %d layers, %s, %d taps", s->width, s->height, s->layer_count, s->lighting, s->taps);
    float avg = 0, hi = 1;
    int n = 0;
    for (int i = 0; i < VIEW_FRAME_HISTORY; ++i)
        if (v->frame_ms[i] > 0) avg += v->frame_ms[i], n++, hi = v->frame_ms[i] > hi ? v->frame_ms[i] : hi;
    avg = n ? avg / (float)n : 0;
    int last = (v->frame_i + VIEW_FRAME_HISTORY - 1) % VIEW_FRAME_HISTORY;
    vg_text("frame %.1f ms, %.1f ms average of %d", v->frame_ms[last], avg, n);
    vg_tooltip("the work per frame (events, panel, rebuilds, engine, copy, present), not idle time");
    vg_plot("##frames", v->frame_ms, VIEW_FRAME_HISTORY, v->frame_i, 0, hi * 1.1f, 40);
    vg_text("engine frame: GPU %.2f ms, CPU %.2f ms", v->last_gpu_ms, v->last_render_ms);
    vg_text("renderer built in %.0f ms; %u light-map update%s", v->create_ms, s->lightmap_updates,
            s->lightmap_updates == 1 ? "" : "s");
    for (uint32_t i = 0; i < s->pass_count && i < NACRE_STATS_MAX_PASSES; ++i) {
        if (v->pass_ran[i]) vg_text("  %-22s %8.3f ms", s->passes[i].name, s->passes[i].last_ms);
        else vg_text_disabled("  %-22s %8.3f ms (last ran earlier)", s->passes[i].name, s->passes[i].last_ms);
    }
}

void view_panel(view_state *v)
{
    if (!v->edit) return;
    int fh = v->swap.extent.height ? (int)v->swap.extent.height : 720;
    if (vg_begin("nacre view", 8, 8, 410, (float)(fh - 16 > 200 ? fh - 16 : 200), 0.88f)) {
        vg_push_item_width(-128);
        status_section(v);
        view_section(v);
        material_section(v);
        layer_section(v);
        save_section(v);
        perf_section(v);
        vg_pop_item_width();
    }
    vg_end();
}
