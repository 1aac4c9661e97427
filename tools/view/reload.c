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

static void add(view_watch *w, const char *path)
{
    if (!path || w->count >= (int)(sizeof w->paths / sizeof w->paths[0])) return;
    for (int i = 0; i < w->count; ++i)
        if (!strcmp(w->paths[i], path)) return;
    char *copy = strdup(path);
    if (!copy) return;
    w->paths[w->count] = copy;
    w->stamps[w->count] = stamp_of(copy);
    w->count++;
}

void view_watch_set(view_watch *w, const char *material_path, const nacre_material *m)
{
    view_watch_free(w);
    add(w, material_path);
    if (!m) return;
    for (int k = 0; k < m->layer_count; ++k) {
        const nacre_layer *l = &m->layers[k];
        if (l->base_source == NACRE_SOURCE_MAP) add(w, l->base_path);
        if (l->opacity_source == NACRE_SOURCE_MAP) add(w, l->opacity_path);
        add(w, l->normal_path);
    }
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
    memset(w, 0, sizeof *w);
}
