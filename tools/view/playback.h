/* `nacre view`: a mesh file's animation played (playback.c): play, pause, scrub and speed, the
 * mesh posed by the renderer's skin pass on the GPU (on the CPU, uploaded, where the pass cannot
 * pose the file), the light maps following on the next frame; and a scene's animated objects
 * (docs/scenes.md): each on its file's first clip, the scene's time looping over the longest. */
#ifndef NACRE_VIEW_PLAYBACK_H
#define NACRE_VIEW_PLAYBACK_H

#include <stdbool.h>

#include "document.h"
#include "nacre/nacre.h"
#include "nacre/scene.h"

#define VIEW_PLAY_MAX_OBJECTS 64

typedef struct view_playback {
    nacre_anim *anim;          /* the mesh file's clips; NULL for a built-in mesh or a file without */
    const nacre_mesh *for_mesh; /* the mesh they were loaded for */
    char for_name[VIEW_PATH_MAX]; /* and its name (the next mesh may reuse the address) */
    int clip;
    bool playing;
    float speed;               /* clip seconds per wall second */
    float t;                   /* clip time, s: the panel's scrub slider edits it */
    double last_ms;            /* when t last advanced */
    bool pose;                 /* t changed (or a new renderer): pose on the next step */
    bool cpu;                  /* the skin pass refused the file: posed on the CPU */
    /* A scene's animated objects (view_playback_scene_*); t is then the scene's time. */
    const nacre_scene *for_scene;
    uint32_t scene_count, scene_object[VIEW_PLAY_MAX_OBJECTS];
    nacre_anim *scene_anim[VIEW_PLAY_MAX_OBJECTS];
    double span;               /* the longest clip, s */
} view_playback;

/* Follows the document's mesh: the clips loaded when it is a new file's (playing from the
 * clip's start when `autoplay`), dropped for a built-in mesh. A file whose clips cannot be
 * loaded is shown still, with the reason logged. */
void view_playback_sync(view_playback *p, view_doc *d, bool autoplay);
/* While playing, t advances by the wall time since the last step times the speed, looping;
 * then (or after a scrub) the mesh is posed and handed to r. True when it posed. */
bool view_playback_step(view_playback *p, view_doc *d, nacre_renderer *r, double now_ms);
void view_playback_finish(view_playback *p);
/* The same for a scene: its objects' clips loaded when it is a new scene (playing at once), and
 * a step posing every animated object at the scene's time on its skin pass. */
void view_playback_scene_sync(view_playback *p, const nacre_scene *scene);
bool view_playback_scene_step(view_playback *p, nacre_renderer *r, double now_ms);

#endif
