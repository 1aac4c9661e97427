/* `nacre view`: the panel (panel.c), built each frame between vg_new_frame and vg_render. It edits
 * the document (document.h) directly and hands back what else the user asked for; the frame loop
 * (viewer.c) acts on that. */
#ifndef NACRE_VIEW_PANEL_H
#define NACRE_VIEW_PANEL_H

#include <stdbool.h>
#include <stdint.h>

#include "document.h"
#include "playback.h"
#include "scene_doc.h"
#include "nacre/nacre.h"

/* The panel's own state: the texture path fields being typed into. */
typedef struct view_panel {
    char path_bufs[NACRE_MAX_LAYERS][3][512];
    unsigned synced; /* the document revision the fields show */
} view_panel;

/* One frame of the panel: what it shows besides the document, the values its widgets edit in
 * place (set them before, read them after), and what the user asked for. */
typedef struct view_panel_io {
    /* shown */
    float height;                /* the window's, for the layout */
    const nacre_stats *stats;    /* NULL: no renderer */
    const float *frame_ms;       /* frame_count frame times, a ring ending before frame_i */
    int frame_count, frame_i;
    double gpu_ms, cpu_ms, create_ms;
    bool refining;               /* a normal-taps preview on screen, the light maps next */
    uint32_t lm_done, lm_total;  /* light-map passes of the build under way (nacre_renderer_refining) */
    const bool *pass_ran;        /* per pass of stats: ran in the last engine frame */
    /* edited in place */
    bool beat;
    int render_scale;            /* 1, 2 or 4 */
    float light_yaw, light_pitch;
    const view_scene *scene;     /* a scene is viewed: its objects, the picked one (or NULL) */
    view_playback *play;         /* the mesh file's animation: play, pause, scrub, speed */
    /* asked for */
    bool beat_changed, scale_changed, light_changed, reset_view, shot, window_shot;
    const char *mesh;            /* a built-in mesh chosen, or NULL */
    int pick;                    /* an object picked in the scene list; -1 none */
} view_panel_io;

void view_panel_build(view_panel *p, view_doc *d, view_panel_io *io);
/* The scene section (panel_scene.c). */
void view_panel_scene(const view_scene *s, view_panel_io *io);
/* The panel's width in pixels from the window's left edge: the camera frames what is right of it. */
#define VIEW_PANEL_RIGHT 418.0f
/* Passing messages (screenshot written, saved, mesh errors) in a status line at the bottom, so
 * they never move the panel's widgets under the cursor. */
void view_status_line(view_doc *d, float height, double now_ms);

#endif
