/* `nacre view`: how the picture is shown (look.c): the tone map and exposure of the window and
 * of its PNG screenshots (as nacre render's PNG), and whether the lights cast shadows. Seeded
 * from the command line, else a scene file's keys; the panel's "Look" section edits them. */
#ifndef NACRE_VIEW_LOOK_H
#define NACRE_VIEW_LOOK_H

#include <stdbool.h>

#include "nacre/nacre.h"
#include "nacre/scene.h"

typedef struct view_look {
    nacre_tonemap tonemap;          /* default neutral, as nacre render's */
    float exposure;                 /* EV */
    bool tonemap_set, exposure_set; /* given on the command line: a scene's keys give way */
    bool shadows;                   /* the checkbox: off turns every light's off */
    nacre_light_shadows forced;     /* --shadows: ON turns every light's on while checked */
} view_look;

/* `shadows`: the command line's --shadows (DEFAULT: not given, each light its own). */
void view_look_init(view_look *l, nacre_light_shadows shadows);
/* A scene file's "tonemap" and "exposure", where the command line gave none. */
void view_look_seed_scene(view_look *l, const nacre_scene *s);
/* The frame's lights as the checkbox says. */
void view_look_frame(const view_look *l, nacre_frame_desc *fd);
/* A screenshot's pixels as nacre render writes them: a PNG tone-mapped, an EXR linear. */
void view_look_image(const view_look *l, const char *path, nacre_image *img);
/* The panel's section; *relight is set when the engine must draw again (the shadows). True
 * when anything changed (the tone map needs only the next present). */
bool view_look_panel(view_look *l, bool *relight);

#endif
