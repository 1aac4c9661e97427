/* Live reload: the material file and every texture it references, polled with stat() a few
 * times a second. Polling is portable, costs microseconds, and sees an editor's save whether it
 * writes in place or renames a temporary file over the original (the inode changes). */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "reload.h"

static view_stamp stamp_of(const char *path)
{
    struct stat st;
    view_stamp s = {0};
    if (stat(path, &st) != 0) return s;
    s.exists = true;
    s.mtime = st.st_mtim;
    s.size = st.st_size;
    s.ino = st.st_ino;
    return s;
}

static bool same(const view_stamp *a, const view_stamp *b)
{
    return a->exists == b->exists && a->mtime.tv_sec == b->mtime.tv_sec && a->mtime.tv_nsec == b->mtime.tv_nsec &&
           a->size == b->size && a->ino == b->ino;
}

void view_watch_add(view_watch *w, const char *path)
{
    /* gltf: names are images inside a glTF, watched through the glTF file itself. */
    if (!path || !strncmp(path, "gltf:", 5)) return;
    for (int i = 0; i < w->count; ++i)
        if (!strcmp(w->paths[i], path)) return;
    if (w->count == w->cap) {
        int cap = w->cap ? 2 * w->cap : 16;
        char **p = realloc(w->paths, (size_t)cap * sizeof *p);
        if (!p) return;
        w->paths = p;
        view_stamp *st = realloc(w->stamps, (size_t)cap * sizeof *st);
        if (!st) return;
        w->stamps = st;
        w->cap = cap;
    }
    char *copy = strdup(path);
    if (!copy) return;
    w->paths[w->count] = copy;
    w->stamps[w->count] = stamp_of(copy);
    w->count++;
}

void view_watch_add_material(view_watch *w, const nacre_material *m)
{
    if (!m) return;
    view_watch_add(w, m->path);
#define WATCH_SURFACE(f) view_watch_add(w, m->f);
    NACRE_SURFACE_MAPS(WATCH_SURFACE)
#undef WATCH_SURFACE
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        if (l->base_source == NACRE_SOURCE_MAP) view_watch_add(w, l->base_path);
        if (l->opacity_source == NACRE_SOURCE_MAP) view_watch_add(w, l->opacity_path);
        view_watch_add(w, l->normal_path);
    }
}

void view_watch_set(view_watch *w, const char *material_path, const nacre_material *m)
{
    view_watch_free(w);
    view_watch_add(w, material_path);
    view_watch_add_material(w, m);
}

bool view_watch_poll(view_watch *w)
{
    bool changed = false;
    for (int i = 0; i < w->count; ++i) {
        view_stamp now = stamp_of(w->paths[i]);
        if (!same(&now, &w->stamps[i])) changed = true;
        w->stamps[i] = now;
    }
    return changed;
}

void view_watch_free(view_watch *w)
{
    for (int i = 0; i < w->count; ++i) free(w->paths[i]);
    free(w->paths);
    free(w->stamps);
    memset(w, 0, sizeof *w);
}
