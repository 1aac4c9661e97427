/* The panel: view settings, the material's global and per-layer values, save as, and the
 * per-pass GPU times. Material edits go to the document (its edit, a nacre_material, then
 * view_doc_material_changed); view settings are handed back to the frame loop in view_panel_io.
 * Colours are edited as the file writes them (sRGB), lengths in the file's units. */
#include <stdio.h>
#include <string.h>

#include "imgui_wrap.h"
#include "nacre/util.h"
#include "panel.h"

static const float ERR_R = 1.0f, ERR_G = 0.45f, ERR_B = 0.4f;

/* An sRGB colour picker over a linear value; true when edited. */
static bool color_srgb(const char *label, float lin[3])
{
    float c[3] = {(float)nacre_srgb_encode(lin[0]), (float)nacre_srgb_encode(lin[1]), (float)nacre_srgb_encode(lin[2])};
    if (!vg_color3(label, c)) return false;
    for (int i = 0; i < 3; ++i) lin[i] = (float)nacre_srgb_decode(c[i] < 0 ? 0 : c[i] > 1 ? 1 : c[i]);
    return true;
}

static double unit_of(const nacre_material *m) { return m->unit_m > 0 ? m->unit_m : 0.001; }

/* A scale per channel (r, g, b) as one slider: it shows the largest and scales all three, so
 * their ratios stay as the file set them (the tooltip lists them when they differ). `shown` is
 * the shown value per stored one (the metres per unit of a per-length coefficient, else 1). */
static bool channel_slider(const char *label, float v[3], float hi, double shown)
{
    float was = v[0] > v[1] ? v[0] : v[1];
    was = (float)((was > v[2] ? was : v[2]) * shown);
    float top = was;
    bool changed = vg_slider_float(label, &top, 0, hi, "%.3f", false);
    if (v[0] != v[1] || v[1] != v[2]) /* the slider shows the largest; all three under it */
        vg_text_disabled("  r %.3g, g %.3g, b %.3g", v[0] * shown, v[1] * shown, v[2] * shown);
    for (int c = 0; changed && c < 3; ++c) v[c] = was > 0 ? v[c] * (top / was) : (float)(top / shown);
    return changed;
}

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

static void path_fields_from(view_panel *p, const view_doc *d)
{
    for (int k = 0; k < d->edit->layer_count; ++k)
        for (int i = 0; i < 3; ++i) view_doc_path_text(d, k, i, p->path_bufs[k][i], sizeof p->path_bufs[k][i]);
    p->synced = d->revision;
}

static void status_section(const view_doc *d)
{
    vg_text_wrapped("%s", d->path);
    vg_text_disabled("live: reloaded %u time%s", d->reloads, d->reloads == 1 ? "" : "s");
    if (d->file_error[0]) {
        vg_text_colored(ERR_R, ERR_G, ERR_B, "%s", d->file_error);
        vg_text_disabled("(showing the last good material)");
    }
    if (d->panel_error[0]) vg_text_colored(ERR_R, ERR_G, ERR_B, "panel: %s", d->panel_error);
}

void view_status_line(view_doc *d, float height, double now_ms)
{
    const char *msg = view_doc_status(d, now_ms);
    if (!msg) return;
    float h = height > 0 ? height : 720.0f;
    if (vg_begin_overlay("##status", 8, h - 8, 0.75f)) vg_text("%s", msg);
    vg_end();
}

static void view_section(view_doc *d, view_panel_io *io)
{
    if (!vg_header("View", true)) return;
    static const char *const meshes[] = {"sphere", "plane", "cube", "heart", "(file)"};
    int cur = 4;
    for (int i = 0; i < 4; ++i)
        if (!strcmp(d->mesh_name, meshes[i])) cur = i;
    if (!io->scene) { /* a scene names its meshes */
        if (vg_combo("mesh", &cur, meshes, cur == 4 ? 5 : 4) && cur < 4) io->mesh = meshes[cur];
        vg_tooltip("M cycles the built-in meshes; drop a .gltf/.glb (or a material .json) on the window");
        if (vg_checkbox("heart beat (B)", &io->beat)) io->beat_changed = true;
        view_playback *p = io->play;
        if (p && p->anim) {
            const int clips = (int)nacre_anim_clip_count(p->anim);
            if (clips > 1 && vg_slider_int("clip", &p->clip, 0, clips - 1)) p->pose = true;
            vg_checkbox("play (Space)", &p->playing);
            vg_tooltip("the file's animation; the light maps follow the mesh every frame it moves");
            const float t0 = (float)nacre_anim_clip_start(p->anim, (uint32_t)p->clip),
                        t1 = (float)nacre_anim_clip_end(p->anim, (uint32_t)p->clip);
            if (vg_slider_float("time s", &p->t, t0, t1 > t0 ? t1 : t0 + 1e-3f, "%.3f", false)) p->pose = true;
            vg_slider_float("speed", &p->speed, -4, 4, "%.2fx", false);
            vg_text_disabled("%s", nacre_anim_clip_name(p->anim, (uint32_t)p->clip));
        }
    }
    char items[NACRE_MAX_LAYERS + 1][64];
    const char *ptrs[NACRE_MAX_LAYERS + 1];
    int n = 1;
    snprintf(items[0], sizeof items[0], "colour");
    const nacre_material *m = d->edit;
    if (m->lighting == NACRE_LIGHTING_LIGHTMAP)
        for (int k = 0; k < m->layer_count; ++k, ++n)
            snprintf(items[n], sizeof items[n], "light map %d %s", k, m->layers[k].name ? m->layers[k].name : "");
    for (int i = 0; i < n; ++i) ptrs[i] = items[i];
    int show = d->show_lightmap + 1 < n ? d->show_lightmap + 1 : 0;
    if (vg_combo("show (L)", &show, ptrs, n)) d->show_lightmap = show - 1;
    static const char *const scales[] = {"full", "1/2", "1/4"};
    int sc = io->render_scale == 4 ? 2 : io->render_scale == 2 ? 1 : 0;
    if (vg_combo("resolution", &sc, scales, 3)) {
        io->render_scale = 1 << sc;
        io->scale_changed = true;
    }
    vg_tooltip("render at a fraction of the window size (CPU devices)");
    if (vg_slider_float("light yaw", &io->light_yaw, -180, 180, "%.0f deg", false)) io->light_changed = true;
    if (vg_slider_float("light pitch", &io->light_pitch, -89, 89, "%.0f deg", false)) io->light_changed = true;
    if (vg_button("reset view (R)")) io->reset_view = true;
    vg_same_line();
    if (vg_button("screenshot (P)")) io->shot = true;
    vg_same_line();
    if (vg_button("window shot")) io->window_shot = true;
    vg_tooltip("the whole window, panel included (Shift+P)");
}

static int index_of(const int *values, int n, int v)
{
    for (int i = 0; i < n; ++i)
        if (values[i] == v) return i;
    return 0;
}

/* The light-map size the renderer uses for the edited object (a scene sizes its objects' light
 * maps from their area; a device limit can cap one): 0 when unknown or without light maps. */
static int lightmap_in_use(const view_panel_io *io)
{
    if (!io->stats || !io->stats->objects) return 0;
    int i = io->scene ? io->scene->selected : 0;
    if (i < 0 || (uint32_t)i >= io->stats->object_count) return 0;
    return io->stats->objects[i].lightmap_size;
}

static void material_section(view_doc *d, const view_panel_io *io)
{
    if (!vg_header("Material", true)) return;
    nacre_material *m = d->edit;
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
    if (vg_combo("light-map size", &s, size_names, 9))
        m->lightmap_size = sizes[s], d->lightmap_size_chosen = changed = true;
    int used = lightmap_in_use(io);
    if (used > 0 && used != m->lightmap_size)
        vg_text_disabled("  in use: %d%s", used,
                         io->scene ? " (sized from the object's area)" : " (as fine as the window's pixels)");
    static const char *const models[] = {"blinn_phong", "ggx"};
    int model = (int)m->specular_model;
    if (vg_combo("specular model", &model, models, 2)) m->specular_model = (nacre_specular_model)model, changed = true;
    if (m->specular_model == NACRE_SPECULAR_GGX) {
        changed |= vg_slider_float("roughness", &m->specular_roughness, 0, 1, "%.3f", false);
        changed |= vg_slider_float("metallic", &m->specular_metallic, 0, 1, "%.3f", false);
    } else {
        changed |= vg_slider_float("specular", &m->specular_strength, 0, 4, "%.3f", false);
        changed |= vg_slider_float("spec. power", &m->specular_power, 1, 10000, "%.1f", true);
    }
    changed |= vg_color3("ambient", m->ambient);
    changed |= channel_slider("blur per depth", m->blur_per_depth, 10, 1);
    static const char *const laws[] = {"gap", "depth"};
    int law = (int)m->blur_law;
    if (vg_combo("blur law", &law, laws, 2)) m->blur_law = (nacre_blur_law)law, changed = true;
    vg_tooltip("gap: each gap blurs by its own radius (the talk's); depth: the light at depth z spreads "
               "blur per depth x z however the stack is sliced");
    static const char *const props[] = {"disc", "gaussian", "pyramid"};
    int prop = (int)m->propagation;
    if (vg_combo("propagation", &prop, props, 3)) m->propagation = (nacre_propagation)prop, changed = true;
    vg_tooltip("the light maps' blur per step: disc, the talk's Poisson disc; gaussian, a separable Gaussian of "
               "the same variance in two passes of at most taps + 1 reads; pyramid, that Gaussian read from a "
               "prefiltered pyramid, a few reads whatever the radius");
    static const char *const blurs[] = {"taps", "pyramid"};
    int bb = (int)m->base_blur;
    if (vg_combo("base blur", &bb, blurs, 2)) m->base_blur = (nacre_base_blur)bb, changed = true;
    vg_tooltip("the inner base maps' blur: taps, the talk's Poisson disc; pyramid, a Gaussian of the same variance "
               "read from a pyramid built at load, four reads whatever the radius");
    changed |= length_slider("view falloff", &m->view_falloff_m, m, 20);
    vg_tooltip("0: the total depth of the stack");
    changed |= vg_checkbox("inter-layer shadowing", &m->interlayer_shadowing);
    changed |= vg_checkbox("interreflection", &m->interreflection);
    vg_tooltip("light bouncing between layers (the adding equations): light, half-opaque stacks keep their energy");
    /* ior 0 is "no interface" (the talk's transmission vector); on, it starts at a tissue's 1.4. */
    bool interface = m->ior > 0;
    if (vg_checkbox("refractive surface", &interface)) {
        m->ior = interface ? 1.4f : 0.0f;
        if (!interface) m->fresnel = false;
        changed = true;
    }
    vg_tooltip("the view refracts into the stack through the outer normal (Snell) instead of the talk's "
               "mirrored vector");
    if (interface) {
        changed |= vg_slider_float("ior", &m->ior, 1, 3, "%.3f", false);
        changed |= vg_checkbox("fresnel", &m->fresnel);
        vg_tooltip("the interface's reflectance on the highlight and on the light going in and out");
    }
    if (changed) view_doc_material_changed(d);
}

/* A key's label: its name with spaces ("normal_strength" -> "normal strength"). */
static const char *key_label(const char *key, char *buf, size_t len)
{
    snprintf(buf, len, "%s", key);
    for (char *c = buf; *c; ++c)
        if (*c == '_') *c = ' ';
    return buf;
}

/* Layer k's numbers, one widget per row of nacre/material_keys.def (its widget column); true
 * when one was edited. */
static bool layer_keys(const nacre_material *m, int k)
{
    nacre_layer *l = (nacre_layer *)&m->layers[k];
    bool changed = false;
    char label[64];
#define NK_ALWAYS true
#define NK_INNER (k > 0)
#define NK_CONST(src) (l->src == NACRE_SOURCE_CONSTANT)
#define NK_MAPPED(src) (l->src != NACRE_SOURCE_CONSTANT)
#define NK_HAS(path) (l->path != NULL)
#define W_NONE
#define W_SLIDER(hi, when) \
    if (when) changed |= vg_slider_float(name, v, (float)lo, hi, "%.3f", false);
#define W_LENGTH(hi, when)                          \
    if (when) changed |= length_slider(name, v, m, hi); \
    else vg_text_disabled("%s 0: the outer surface", name);
#define W_CHANNELS(hi, when) \
    if (when) changed |= channel_slider(name, v, hi, shown);
#define W_COLOUR(when) \
    if (when) changed |= color_srgb(name, v);
#define SHOWN_PLAIN 1.0
#define SHOWN_LINEAR 1.0
#define SHOWN_SRGB 1.0
#define SHOWN_LENGTH 1.0 /* length_slider shows the file's units itself */
#define SHOWN_PER_LENGTH unit_of(m)
#define ROW_TOP(key, field, unit, lo_, widget)
#define ROW_SPECULAR(key, field, unit, lo_, widget)
#define ROW_LAYER(key, field, unit, lo_, widget)                \
    {                                                           \
        const char *name = key_label(key, label, sizeof label); \
        float *v = (float *)&l->field;                          \
        double lo = lo_, shown = SHOWN_##unit;                  \
        (void)name, (void)v, (void)lo, (void)shown;             \
        widget                                                  \
    }
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    ROW_##group(key, field, unit, lo, widget)
#include "nacre/material_keys.def"
#undef NACRE_KEY
#undef SHOWN_PLAIN
#undef SHOWN_LINEAR
#undef SHOWN_SRGB
#undef SHOWN_LENGTH
#undef SHOWN_PER_LENGTH
#undef ROW_TOP
#undef ROW_SPECULAR
#undef ROW_LAYER
#undef W_NONE
#undef W_SLIDER
#undef W_LENGTH
#undef W_CHANNELS
#undef W_COLOUR
#undef NK_ALWAYS
#undef NK_INNER
#undef NK_CONST
#undef NK_MAPPED
#undef NK_HAS
    return changed;
}

static void layer_section(view_panel *p, view_doc *d)
{
    if (!vg_header("Layers", true)) return;
    if (p->synced != d->revision) path_fields_from(p, d);
    nacre_material *m = d->edit;
    static const char *const kinds[3] = {"base map", "opacity map", "normal map"};
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        char label[128];
        snprintf(label, sizeof label, "%d %s###layer%d", k, l->name ? l->name : "", k);
        vg_push_id(k);
        if (vg_tree_push(label, m->layer_count <= 4)) {
            bool changed = false, display = false;
            display |= vg_checkbox("hide", &d->hidden[k]);
            vg_same_line();
            bool solo = d->solo == k;
            if (vg_checkbox("solo", &solo)) d->solo = solo ? k : -1, display = true;
            vg_same_line();
            bool lm = d->show_lightmap == k;
            if (m->lighting == NACRE_LIGHTING_LIGHTMAP && vg_checkbox("light map", &lm)) d->show_lightmap = lm ? k : -1;
            changed |= layer_keys(m, k);
            /* beside the coefficients, what the gap derives from them (nacre check's line) */
            char derived[512];
            if (nacre_material_gap_summary(m, k, derived, sizeof derived) > 0) vg_text_wrapped("%s", derived);
            for (int i = 0; i < 3; ++i) {
                if (vg_input_text(kinds[i], p->path_bufs[k][i], sizeof p->path_bufs[k][i]))
                    view_doc_set_path(d, k, i, p->path_bufs[k][i]);
                vg_tooltip(i == 1 ? "a texture, \"base.a\" or empty for the constant; Enter applies"
                                  : "relative to the material file; empty for none; Enter applies");
            }
            if (vg_small_button("add layer below")) view_doc_layer_insert(d, k + 1);
            if (m->layer_count > 1) {
                vg_same_line();
                if (vg_small_button("remove layer")) view_doc_layer_remove(d, k);
            }
            if (changed) view_doc_material_changed(d);
            else if (display) view_doc_display_changed(d);
            vg_tree_pop();
        }
        vg_pop_id();
        if (m != d->edit || k >= m->layer_count) break; /* a layer was removed */
    }
}

static void save_section(view_doc *d)
{
    if (!vg_header("Save", true)) return;
    vg_input_text("file", d->save_path, sizeof d->save_path);
    if (vg_button("save as")) view_doc_save_as(d, d->save_path);
    vg_same_line();
    if (d->dirty) vg_text_colored(1.0f, 0.8f, 0.4f, "unsaved panel edits");
    else vg_text_disabled("no unsaved edits");
    vg_text_disabled("the file is written atomically; the viewer then follows it");
}

static void perf_section(const view_panel_io *io)
{
    if (!vg_header("Performance", true)) return;
    const nacre_stats *s = io->stats;
    if (!s) {
        vg_text_disabled("no renderer");
        return;
    }
    vg_text("%s (%s), %s path", s->device, s->device_type, s->path);
    vg_text("%dx%d, %d layers, %s, %d taps", s->width, s->height, s->layer_count, s->lighting, s->taps);
    const float *ms = io->frame_ms;
    const int count = io->frame_count;
    float avg = 0, hi = 1;
    int n = 0;
    for (int i = 0; i < count; ++i)
        if (ms[i] > 0) avg += ms[i], n++, hi = ms[i] > hi ? ms[i] : hi;
    avg = n ? avg / (float)n : 0;
    int last = (io->frame_i + count - 1) % count;
    vg_text("frame %.1f ms, %.1f ms average of %d", ms[last], avg, n);
    vg_tooltip("the work per frame (events, panel, rebuilds, engine, copy, present), not idle time");
    vg_plot("##frames", ms, count, io->frame_i, 0, hi * 1.1f, 40);
    vg_text("engine frame: GPU %.2f ms, CPU %.2f ms", io->gpu_ms, io->cpu_ms);
    vg_text("renderer built in %.0f ms; %u light-map update%s", io->create_ms, s->lightmap_updates,
            s->lightmap_updates == 1 ? "" : "s");
    if (io->refining) vg_text("refining: a normal-taps preview, the light maps next frame");
    else if (io->lm_total) vg_text("refining: light maps %u/%u", io->lm_done, io->lm_total);
    for (uint32_t i = 0; i < s->pass_count && i < NACRE_STATS_MAX_PASSES; ++i) {
        if (io->pass_ran[i]) vg_text("  %-22s %8.3f ms", s->passes[i].name, s->passes[i].last_ms);
        else vg_text_disabled("  %-22s %8.3f ms (last ran earlier)", s->passes[i].name, s->passes[i].last_ms);
    }
}

void view_panel_build(view_panel *p, view_doc *d, view_panel_io *io)
{
    if (!d->edit && !io->scene) return;
    int fh = io->height > 0 ? (int)io->height : 720;
    if (vg_begin("nacre view", 8, 8, VIEW_PANEL_RIGHT - 8, (float)(fh - 16 > 200 ? fh - 16 : 200), 0.88f)) {
        vg_push_item_width(-128);
        view_panel_scene(io->scene, io);
        if (d->edit) {
            status_section(d);
            view_section(d, io);
            material_section(d, io);
            layer_section(p, d);
            save_section(d);
        }
        perf_section(io);
        vg_pop_item_width();
    }
    vg_end();
}
