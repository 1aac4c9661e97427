/* `nacre view`: the frame loop's state (viewer.c), shared with its scene half (viewer_scene.c). */
#ifndef NACRE_VIEW_STATE_H
#define NACRE_VIEW_STATE_H

#include "bands.h"
#include "builder.h"
#include "camera.h"
#include "document.h"
#include "env_state.h"
#include "look.h"
#include "panel.h"
#include "playback.h"
#include "scene_doc.h"
#include "responsive.h"
#include "swapchain.h"
#include "tone_pass.h"
#include "trace.h"
#include "ui_setup.h"
#include "viewer.h"
#include "window.h"

#define FRAME_HISTORY 120

/* What a renderer from the worker is for, when it is taken (viewer.c take_built). */
enum { BUILD_PREVIEW = 1, BUILD_FINAL, BUILD_REFINE };

/* The loop's own state; the document and the panel keep theirs. */
typedef struct view_state {
    const view_opts *opts;
    GLFWwindow *window;
    char title[VIEW_PATH_MAX + 64]; /* as last set */
    view_input input;
    nacre_context *ctx;
    view_swap swap;
    view_ui ui;
    bool panel_visible;
    int ui_frames;                 /* frames still to draw for the UI to settle after input */

    view_doc doc;
    view_panel panel;
    bool scene_mode;               /* a scene file: doc edits the picked object's material */
    view_scene scene;
    bool scene_lights;             /* frames use the scene's lights until the light is moved */
    double next_poll;
    int render_scale;              /* 1, 2 or 4: render at 1/scale of the window */
    bool beat;
    double beat_t0;
    view_playback play;            /* a mesh file's animation (playback.c) */

    nacre_renderer *renderer;
    /* New renderers are built on the worker (builder.h) while this one stays on screen. */
    view_builder builder;
    unsigned build_frames;         /* frames presented while a build was under way (--trace) */
    unsigned builds;               /* renderers swapped in from the worker */
    double build_ms_max;           /* the longest of them on the worker */
    double next_rebuild;           /* throttles rebuilds from panel edits */
    double size_changed_at;
    bool need_render;              /* the engine must draw a frame */
    bool have_frame;
    /* The renderer on screen is a normal-taps preview (made at frame preview_frame); the light
     * maps go in once that frame is up (viewer.c refine). refined_at: when they went in. */
    bool refining;
    /* The engine builds light maps a few passes a frame (VIEW_LIGHTMAP_STEPS) and shows the
     * last complete state meanwhile: staged while the last frame left a build under way. */
    bool staged;
    uint32_t lm_done, lm_total;
    unsigned preview_frame;
    double refined_at;

    view_camera cam;
    view_env env;                  /* the environment lighting the view (env_state.c) */
    view_look look;                /* tone map, exposure, shadows (look.c) */
    view_tone tone;                /* the window's display transform (tone_pass.c) */

    float frame_ms[FRAME_HISTORY];
    int frame_i;
    double last_present, last_render_ms, last_gpu_ms, create_ms;
    uint32_t pass_runs[NACRE_STATS_MAX_PASSES];
    bool pass_ran[NACRE_STATS_MAX_PASSES];

    view_trace trace;              /* --trace */
    /* The adaptive render scale (responsive.h): the frames' times, the scale of the picture on
     * screen, and until when the user counts as interacting (drags, wheel, a widget held). */
    view_scale scale;
    float drawn_scale;
    /* A heavy full-resolution picture drawn in bands (bands.h), the last complete one shown
     * meanwhile; band_restart: a light-map build ended under the bands (they start again). */
    view_bands bands;
    bool band_restart;
    double interact_until;
    int orbited;                   /* --orbit frames done */

    bool shot, window_shot;
    bool picked;                   /* the scripted --pick was done */
    unsigned frames;
} view_state;

#endif
