/* `nacre view`: watching the material and its textures for changes (reload.c). */
#ifndef NACRE_VIEW_RELOAD_H
#define NACRE_VIEW_RELOAD_H

#include <stdbool.h>
#include <sys/types.h>
#include <time.h>

#include "nacre/nacre.h"

typedef struct view_stamp {
    bool exists;
    struct timespec mtime;
    off_t size;
    ino_t ino;
} view_stamp;

typedef struct view_watch {
    char **paths;        /* the material (or scene) file, then each file it uses once */
    view_stamp *stamps;
    int count, cap;
} view_watch;

/* Watches `material_path` and, when `m` is given, every texture it references. */
void view_watch_set(view_watch *w, const char *material_path, const nacre_material *m);
/* Adds one file (once), or a material's file and textures, to what is watched. */
void view_watch_add(view_watch *w, const char *path);
void view_watch_add_material(view_watch *w, const nacre_material *m);
/* stat()s every file; true when any changed (appeared, vanished, new mtime, size or inode). */
bool view_watch_poll(view_watch *w);
void view_watch_free(view_watch *w);

#endif
