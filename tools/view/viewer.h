/* `nacre view`: what the command line (tools/cli/cli_view.c) hands the viewer (viewer.c). */
#ifndef NACRE_VIEW_VIEWER_H
#define NACRE_VIEW_VIEWER_H

#include <stdbool.h>

#include "nacre/nacre.h"

typedef struct view_opts {
    const char *material;      /* the file to view and watch */
    const char *mesh;          /* built-in name or .gltf/.glb */
    const char *device;
    const char *screenshot;    /* engine colour image: the screenshot key, and on exit with --frames */
    const char *window_shot;   /* the whole window, panel included */
    const char *save_as;       /* write the (edited) material here on exit */
    int width, height;         /* window size; the render follows the window */
    int frames;                /* 0: interactive; N: exit after N presented frames */
    int beat;                  /* -1: on for the heart sample, 0 off, 1 on */
    int render_scale;          /* render at 1/N of the window; 0: 2 for CPU devices interactively */
    int samples;               /* supersampling per pixel; 0: 4 on GPUs interactively, else 1 */
    const char *env_path;      /* --env (NULL: none); the panel's list and a dropped file change it */
    float env_intensity, env_rotation;
    nacre_tonemap tonemap;     /* --tonemap, with tonemap_set; else a scene's, else neutral */
    float exposure;            /* --exposure EV, with exposure_set */
    bool tonemap_set, exposure_set;
    nacre_light_shadows shadows; /* --shadows on|off; DEFAULT: each light's own */
    float view[3];
    int view_n;
    float light[2];
    bool validate, verbose, no_panel;
    bool trace;                /* print the frame times on exit (trace.h) */
    bool fixed_scale;          /* --adaptive off: every frame at full resolution */
    int orbit;                 /* scripted: frames of a camera drag once the picture is complete */
    const char *pipeline_cache; /* folder of the pipeline cache; NULL: ~/.cache/nacre; "": none */
    bool scene;                /* `material` is a scene file (docs/scenes.md) */
    bool view_set, light_set;  /* given: they replace a scene's own camera and lights */
    bool pick_set;             /* scripted: click at `pick` (window pixels) once a frame is up */
    float pick[2];
} view_opts;

/* Runs the viewer until it is closed (or has shown o->frames frames); a CLI exit code. */
int view_run(const view_opts *o);

#endif
