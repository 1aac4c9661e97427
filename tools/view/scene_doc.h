/* `nacre view SCENE.json`: the scene being viewed (scene_doc.c): the last good scene, the files
 * it is made of (watched for live reload: the scene file, its meshes, materials and textures),
 * and the object picked for editing. The material document (document.h) edits that object's
 * material file; the loop (viewer.c) rebuilds the renderer when the scene changes and swaps the
 * picked object's material in place when the document does. */
#ifndef NACRE_VIEW_SCENE_DOC_H
#define NACRE_VIEW_SCENE_DOC_H

#include <stdbool.h>

#include "document.h"
#include "nacre/scene.h"
#include "reload.h"

typedef struct view_scene {
    char path[VIEW_PATH_MAX];
    nacre_scene *scene;        /* the last good one; NULL before the first */
    char error[NACRE_ERROR_MESSAGE_MAX]; /* the last load's, "" when it loaded */
    view_watch watch;
    unsigned reloads;
    int selected;              /* the object whose material the document edits; -1 none */
    bool want_renderer;        /* the scene changed: the loop builds a new renderer */
} view_scene;

void view_scene_init(view_scene *s, const char *path);
void view_scene_free(view_scene *s);
/* Reads the scene file and everything it names; on failure the last good scene stays (and
 * error says why). */
bool view_scene_load(view_scene *s);
/* Stats the watched files; reloads when any changed. True when any changed. */
bool view_scene_poll(view_scene *s);
/* Whether object i's material can be edited: it came from a material file, not from the
 * glTF material's own values. */
bool view_scene_editable(const view_scene *s, int i);
/* Picks object i: the document follows its material file. False (nothing changes) when the
 * object has no material file of its own. */
bool view_scene_select(view_scene *s, int i, view_doc *d, bool on_screen);

#endif
