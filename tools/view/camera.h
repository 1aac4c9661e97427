/* `nacre view`: the orbit camera and light (camera.c). */
#ifndef NACRE_VIEW_CAMERA_H
#define NACRE_VIEW_CAMERA_H

#include <stdbool.h>

#include "nacre/nacre.h"
#include "window.h"

typedef struct view_camera {
    float yaw, pitch, distance;  /* distance 0: the engine's fit */
    float target[3];             /* pan */
    float light_yaw, light_pitch;
    float fit_distance, radius;  /* from the mesh bounds */
    float home[5];               /* yaw, pitch, distance, light yaw, light pitch */
    float shift_x;               /* lens shift (nacre_camera.shift): the panel's side left out */
    float fit_scale;             /* the fit distance times this (0 or 1: the engine's fit) */
    bool fit_given;              /* fit_distance is a scene's own camera distance, not the engine's fit */
} view_camera;

void view_camera_init(view_camera *c, const float view[3], int view_n, const float light[2]);
void view_camera_fit(view_camera *c, const nacre_mesh *mesh);  /* new mesh: new radius, no pan */
void view_camera_fit_bounds(view_camera *c, const float bmin[3], const float bmax[3]); /* a scene's */
void view_camera_reset(view_camera *c);
/* Applies drags and scroll; returns true when the view or the light changed. */
bool view_camera_input(view_camera *c, view_input *in, int fb_height);
void view_camera_frame(const view_camera *c, nacre_frame_desc *out);

#endif
