/* The viewer's document: the material being edited, the file behind it, the display-only layer
 * choices (hide, solo, light map shown) that follow the layers as they move, the mesh, the
 * rebuild the loop owes, save as, and the status line's text. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "document.h"
#include "nacre/material.h"

#define PANEL_NAME "panel edit" /* what errors in the panel's edits are reported against */

static void copy_str(char *dst, size_t n, const char *src) { snprintf(dst, n, "%s", src ? src : ""); }

void view_doc_init(view_doc *d, const char *path)
{
    memset(d, 0, sizeof *d);
    d->solo = -1;
    d->show_lightmap = -1;
    copy_str(d->path, sizeof d->path, path);
    char *dir = nacre_material_dir(path);
    copy_str(d->dir, sizeof d->dir, dir);
    free(dir);
}

void view_doc_free(view_doc *d)
{
    nacre_mesh_destroy(d->mesh);
    free(d->posed);
    nacre_material_destroy(d->edit);
    nacre_material_destroy(d->checked);
    view_watch_free(&d->watch);
}

const char *view_doc_file_name(const view_doc *d)
{
    const char *s = strrchr(d->path, '/');
    return s ? s + 1 : d->path;
}

void view_doc_message(view_doc *d, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->message, sizeof d->message, fmt, ap);
    va_end(ap);
    d->message_at = 0; /* the status line stamps it when first drawn */
}

const char *view_doc_status(view_doc *d, double now_ms)
{
    if (!d->message[0]) return NULL;
    if (d->message_at == 0) d->message_at = now_ms;
    if (now_ms - d->message_at > 6000) {
        d->message[0] = '\0';
        d->message_at = 0;
        return NULL;
    }
    return d->message;
}

/* ---- the file ------------------------------------------------------------------------------ */

static void set_file_error(view_doc *d, const char *msg, bool on_screen)
{
    copy_str(d->file_error, sizeof d->file_error, msg);
    view_warn("%s", msg);
    if (on_screen) view_warn("keeping the last good material on screen");
}

bool view_doc_load(view_doc *d, bool on_screen)
{
    nacre_error err = {0};
    nacre_material *m = NULL;
    if (nacre_material_load(d->path, &m, &err) != NACRE_OK) {
        set_file_error(d, err.message, on_screen);
        /* Keep watching what we had, and the file itself (it may come back). */
        if (!d->edit) view_watch_set(&d->watch, d->path, NULL);
        return false;
    }
    if (d->dirty) view_doc_message(d, "%s changed on disk: it replaces the panel's unsaved edits", view_doc_file_name(d));
    nacre_material_destroy(d->edit);
    d->edit = m;
    nacre_material_destroy(d->checked); /* the file may name the same maps with new contents */
    d->checked = NULL;
    d->dirty = false;
    d->revision++;
    d->file_error[0] = '\0';
    d->panel_error[0] = '\0';
    view_watch_set(&d->watch, d->path, m);
    if (d->show_lightmap >= m->layer_count) d->show_lightmap = -1;
    if (d->solo >= m->layer_count) d->solo = -1;
    d->want_renderer = true;
    d->want_origin = VIEW_FROM_FILE;
    return true;
}

bool view_doc_poll(view_doc *d, bool on_screen)
{
    if (!view_watch_poll(&d->watch)) return false;
    if (view_doc_load(d, on_screen)) {
        d->reloads++;
        view_log("reloaded %s", d->path);
    }
    return true;
}

/* The file viewed, watched and resolved against from now on. */
static void follow(view_doc *d, const char *path)
{
    char *dir = nacre_material_dir(path);
    copy_str(d->path, sizeof d->path, path);
    copy_str(d->dir, sizeof d->dir, dir ? dir : ".");
    free(dir);
}

void view_doc_open(view_doc *d, const char *path, bool on_screen)
{
    follow(d, path);
    memset(d->hidden, 0, sizeof d->hidden);
    d->solo = -1;
    if (view_doc_load(d, on_screen)) view_log("opened %s", path);
    else view_watch_set(&d->watch, d->path, NULL);
}

bool view_doc_placeholder(view_doc *d)
{
    d->edit = nacre_material_create_default(1);
    if (!d->edit) return false;
    d->want_renderer = true;
    d->revision++;
    return true;
}

void view_doc_default_save_path(view_doc *d)
{
    char name[200];
    snprintf(name, sizeof name, "%s", d->edit->name && *d->edit->name ? d->edit->name : "material");
    if (strlen(d->dir) + strlen(name) + 16 < sizeof d->save_path)
        snprintf(d->save_path, sizeof d->save_path, "%.800s/%s-edited.json", d->dir, name);
}

bool view_doc_save_as(view_doc *d, const char *path)
{
    nacre_error err = {0};
    if (!path || !*path) {
        view_doc_message(d, "save as: no file name");
        return false;
    }
    if (nacre_material_write(d->edit, path, &err) != NACRE_OK) {
        view_doc_message(d, "save as failed: %s", err.message);
        view_warn("%s", d->message);
        return false;
    }
    view_doc_message(d, "saved %s", path);
    view_log("saved %s", path);
    follow(d, path);
    free(d->edit->path);
    d->edit->path = strdup(path);
    d->dirty = false;
    d->revision++;
    view_watch_set(&d->watch, d->path, d->edit);
    return true;
}

/* ---- edits --------------------------------------------------------------------------------- */

void view_doc_material_changed(view_doc *d)
{
    d->dirty = true;
    d->want_renderer = true;
    d->want_origin = VIEW_FROM_PANEL;
}

void view_doc_display_changed(view_doc *d)
{
    d->want_renderer = true;
    d->want_origin = VIEW_FROM_PANEL;
}

bool view_doc_layer_insert(view_doc *d, int at)
{
    nacre_material *m = d->edit;
    if (m->layer_count >= NACRE_MAX_LAYERS || at < 0 || at > m->layer_count) return false;
    nacre_material *def = nacre_material_create_default(1);
    if (!def) return false;
    memmove(&m->layers[at + 1], &m->layers[at], sizeof m->layers[0] * (size_t)(m->layer_count - at));
    memmove(&d->hidden[at + 1], &d->hidden[at], sizeof d->hidden[0] * (size_t)(m->layer_count - at));
    m->layers[at] = def->layers[0];
    memset(&def->layers[0], 0, sizeof def->layers[0]); /* its strings now belong to m */
    nacre_material_destroy(def);
    m->layers[at].depth_m = at > 0 ? (float)(m->unit_m > 0 ? m->unit_m : 0.001f) : 0.0f;
    if (at == 0 && m->layer_count > 0) m->layers[1].depth_m = (float)(m->unit_m > 0 ? m->unit_m : 0.001f);
    d->hidden[at] = false;
    m->layer_count++;
    d->solo = -1;
    d->revision++;
    view_doc_material_changed(d);
    return true;
}

void view_doc_layer_remove(view_doc *d, int k)
{
    nacre_material *m = d->edit;
    if (m->layer_count <= 1 || k < 0 || k >= m->layer_count) return;
    nacre_layer *l = &m->layers[k];
    free(l->name), free(l->base_path), free(l->opacity_path), free(l->normal_path);
    memmove(&m->layers[k], &m->layers[k + 1], sizeof m->layers[0] * (size_t)(m->layer_count - k - 1));
    memmove(&d->hidden[k], &d->hidden[k + 1], sizeof d->hidden[0] * (size_t)(m->layer_count - k - 1));
    m->layer_count--;
    memset(&m->layers[m->layer_count], 0, sizeof m->layers[0]);
    d->hidden[m->layer_count] = false;
    m->layers[0].depth_m = 0;
    if (d->show_lightmap >= m->layer_count) d->show_lightmap = -1;
    d->solo = -1;
    d->revision++;
    view_doc_material_changed(d);
}

void view_doc_path_text(const view_doc *d, int k, int kind, char *out, size_t len)
{
    const nacre_layer *l = &d->edit->layers[k];
    const char *src = kind == VIEW_PATH_BASE ? (l->base_source == NACRE_SOURCE_MAP ? l->base_path : NULL)
                      : kind == VIEW_PATH_OPACITY ? (l->opacity_source == NACRE_SOURCE_MAP ? l->opacity_path
                                                     : l->opacity_source == NACRE_SOURCE_BASE_ALPHA ? "base.a"
                                                                                                    : NULL)
                                                  : l->normal_path;
    char *rel = src && strcmp(src, "base.a") ? nacre_material_relative_path(src, d->dir) : NULL;
    snprintf(out, len, "%s", rel ? rel : src ? src : "");
    free(rel);
}

static char *resolve(const view_doc *d, const char *typed)
{
    if (typed[0] == '/') return strdup(typed);
    size_t n = strlen(d->dir) + strlen(typed) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", d->dir, typed);
    return p;
}

void view_doc_set_path(view_doc *d, int k, int kind, const char *t)
{
    nacre_layer *l = &d->edit->layers[k];
    char *p = *t && !(kind == VIEW_PATH_OPACITY && !strcmp(t, "base.a")) ? resolve(d, t) : NULL;
    if (kind == VIEW_PATH_BASE) {
        free(l->base_path);
        l->base_path = p;
        l->base_source = p ? NACRE_SOURCE_MAP : NACRE_SOURCE_CONSTANT;
    } else if (kind == VIEW_PATH_OPACITY) {
        free(l->opacity_path);
        l->opacity_path = p;
        bool base_a = !strcmp(t, "base.a");
        l->opacity_source = base_a ? NACRE_SOURCE_BASE_ALPHA : p ? NACRE_SOURCE_MAP : NACRE_SOURCE_CONSTANT;
    } else {
        free(l->normal_path);
        l->normal_path = p;
    }
    view_doc_material_changed(d);
}

/* ---- the mesh ------------------------------------------------------------------------------ */

bool view_doc_set_mesh(view_doc *d, const char *name)
{
    nacre_error err = {0};
    nacre_mesh *mesh = NULL;
    nacre_result r = nacre_mesh_is_builtin(name) ? nacre_mesh_create_builtin(name, &mesh, &err)
                                                 : nacre_mesh_load(name, &mesh, &err);
    if (r != NACRE_OK) {
        view_doc_message(d, "mesh: %s", err.message);
        view_warn("%s", d->message);
        return false;
    }
    nacre_vertex *posed = malloc(sizeof *posed * mesh->vertex_count);
    if (!posed) {
        nacre_mesh_destroy(mesh);
        view_doc_message(d, "mesh: out of memory");
        return false;
    }
    nacre_mesh_destroy(d->mesh);
    free(d->posed);
    d->mesh = mesh;
    d->posed = posed;
    copy_str(d->mesh_name, sizeof d->mesh_name, name);
    d->mesh_changed = true;
    d->want_renderer = true;
    d->message[0] = '\0';
    return true;
}

/* ---- what is drawn ------------------------------------------------------------------------- */

static bool same_str(const char *a, const char *b) { return a == b || (a && b && !strcmp(a, b)); }

/* True when a and b take the same maps from the same files: an edit from one to the other
 * changed numbers only. */
static bool same_maps(const nacre_material *a, const nacre_material *b)
{
    if (a->layer_count != b->layer_count) return false;
    for (int k = 0; k < a->layer_count; ++k) {
        const nacre_layer *x = &a->layers[k], *y = &b->layers[k];
        if (x->base_source != y->base_source || x->opacity_source != y->opacity_source ||
            !same_str(x->base_path, y->base_path) || !same_str(x->opacity_path, y->opacity_path) ||
            !same_str(x->normal_path, y->normal_path))
            return false;
    }
    return true;
}

nacre_result view_doc_shown_material(view_doc *d, nacre_material **out, nacre_error *err)
{
    nacre_result r;
    if (d->checked && same_maps(d->edit, d->checked)) {
        /* Its maps went through the file format before: the range check alone, in memory. */
        r = nacre_material_clone(d->edit, out, err);
        if (r == NACRE_OK && (r = nacre_material_validate(*out, err)) != NACRE_OK) {
            nacre_material_destroy(*out);
            *out = NULL;
        }
    } else {
        r = nacre_material_copy(d->edit, d->dir, d->want_origin == VIEW_FROM_PANEL ? PANEL_NAME : d->path, out, err);
        nacre_material *c = NULL;
        if (r == NACRE_OK && nacre_material_clone(d->edit, &c, NULL) == NACRE_OK) {
            nacre_material_destroy(d->checked);
            d->checked = c;
        }
    }
    if (r != NACRE_OK) return r;
    nacre_material *m = *out;
    for (int k = 0; k < m->layer_count; ++k) {
        nacre_layer *l = &m->layers[k];
        bool hide = d->hidden[k] || (d->solo >= 0 && k < d->solo);
        if (hide || (d->solo == k)) {
            free(l->opacity_path);
            l->opacity_path = NULL;
            l->opacity_source = NACRE_SOURCE_CONSTANT;
            l->opacity = hide ? 0.0f : 1.0f;
        }
        if (hide) l->tint[0] = l->tint[1] = l->tint[2] = 1.0f;
    }
    return NACRE_OK;
}

void view_doc_build_failed(view_doc *d, const char *msg, bool on_screen)
{
    if (d->want_origin == VIEW_FROM_FILE) {
        set_file_error(d, msg, on_screen);
        return;
    }
    /* The panel's edit was checked as generated JSON, whose line:col mean nothing to the user:
     * keep the reason only. */
    const char *pre = PANEL_NAME ":";
    if (!strncmp(msg, pre, strlen(pre))) {
        const char *p = msg + strlen(pre);
        while ((*p >= '0' && *p <= '9') || *p == ':') ++p;
        msg = *p == ' ' ? p + 1 : msg;
    }
    copy_str(d->panel_error, sizeof d->panel_error, msg);
    view_warn("panel edit: %s", msg);
}

void view_doc_build_ok(view_doc *d)
{
    if (d->want_origin == VIEW_FROM_PANEL) d->panel_error[0] = '\0';
}

void view_doc_render_failed(view_doc *d, const char *msg)
{
    view_warn("%s", msg);
    copy_str(d->panel_error, sizeof d->panel_error, msg);
}
