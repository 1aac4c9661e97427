/* `nacre view`: a mesh file's animation played (playback.c): play, pause, scrub and speed, the
 * mesh posed on the CPU and handed to the renderer, whose light maps follow on the next frame. */
#ifndef NACRE_VIEW_PLAYBACK_H
#define NACRE_VIEW_PLAYBACK_H

#include <stdbool.h>

#include "document.h"
#include "nacre/nacre.h"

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
} view_playback;

/* Follows the document's mesh: the clips loaded when it is a new file's (playing from the
 * clip's start when `autoplay`), dropped for a built-in mesh. A file whose clips cannot be
 * loaded is shown still, with the reason logged. */
void view_playback_sync(view_playback *p, view_doc *d, bool autoplay);
/* While playing, t advances by the wall time since the last step times the speed, looping;
 * then (or after a scrub) the mesh is posed and handed to r. True when it posed. */
bool view_playback_step(view_playback *p, view_doc *d, nacre_renderer *r, double now_ms);
void view_playback_finish(view_playback *p);

#endif
