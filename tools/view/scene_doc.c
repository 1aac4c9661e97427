/* The viewer's scene: what is on screen, the files behind it, the picked object. */
#include <stdio.h>
#include <string.h>

#include "console.h"
#include "scene_doc.h"

void view_scene_init(view_scene *s, const char *path)
{
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "%s", path);
    s->selected = -1;
}

void view_scene_free(view_scene *s)
{
    nacre_scene_destroy(s->scene);
    view_watch_free(&s->watch);
    s->scene = NULL;
}

/* Everything the scene is read from. Objects of one glTF share its file; materials and textures
 * are watched once each. */
static void watch_scene(view_scene *s)
{
    view_watch_set(&s->watch, s->path, NULL);
    if (!s->scene) return;
    for (uint32_t i = 0; i < s->scene->object_count; ++i) {
        const nacre_scene_object *o = &s->scene->objects[i];
        view_watch_add(&s->watch, o->mesh_path); /* NULL (built-in) is skipped */
        if (!o->material_from_gltf) view_watch_add_material(&s->watch, o->material);
        for (uint32_t t = 0; t < o->texture_count; ++t) view_watch_add(&s->watch, o->textures[t].path);
    }
}

bool view_scene_load(view_scene *s)
{
    nacre_error err = {0};
    nacre_scene *sc = NULL;
    if (nacre_scene_load(s->path, &sc, &err) != NACRE_OK) {
        snprintf(s->error, sizeof s->error, "%s", err.message);
        view_warn("%s", err.message);
        if (s->scene) view_warn("keeping the last good scene on screen");
        else view_watch_set(&s->watch, s->path, NULL); /* the file itself, until it is fixed */
        return false;
    }
    nacre_scene_destroy(s->scene);
    s->scene = sc;
    s->error[0] = '\0';
    if (s->selected >= (int)sc->object_count) s->selected = -1;
    watch_scene(s);
    s->want_renderer = true;
    return true;
}

bool view_scene_poll(view_scene *s)
{
    if (!view_watch_poll(&s->watch)) return false;
    if (view_scene_load(s)) {
        s->reloads++;
        view_log("reloaded %s", s->path);
    }
    return true;
}

bool view_scene_editable(const view_scene *s, int i)
{
    if (!s->scene || i < 0 || i >= (int)s->scene->object_count) return false;
    const nacre_scene_object *o = &s->scene->objects[i];
    return !o->material_from_gltf && o->material && o->material->path && *o->material->path;
}

bool view_scene_select(view_scene *s, int i, view_doc *d, bool on_screen)
{
    if (!view_scene_editable(s, i)) return false;
    s->selected = i;
    const char *path = s->scene->objects[i].material->path;
    if (strcmp(d->path, path) != 0 || !d->edit) view_doc_open(d, path, on_screen);
    return true;
}
