/* `nacre view SCENE.json`: the frame loop's scene half (viewer_scene.c): the renderer built from
 * the scene, the picked object's material swapped in from the document as it is edited or
 * reloaded, live reload of every file the scene is made of, and picking by click or panel. */
#ifndef NACRE_VIEW_VIEWER_SCENE_H
#define NACRE_VIEW_VIEWER_SCENE_H

#include <stdbool.h>

#include "view_state.h"

/* Loads the scene, picks the first object that has a material file, and fits the camera to the
 * scene (its own camera, where it has one, as the orbit's start). False after printing why. */
bool viewer_scene_start(view_state *v);
/* What is drawn changed: a new renderer when the scene or the render size did, else the picked
 * object's material replaced from the document (fast: that object's resources only). A new
 * renderer starts as a preview, every light-map object in normal-taps (v->refining set), so a
 * picture is up before any light map is computed; viewer_scene_refine then puts the light maps
 * in place. */
void viewer_scene_rebuild(view_state *v, int width, int height);
void viewer_scene_refine(view_state *v);
/* A renderer from the worker was handed over (error: it failed, said in the panel) and is on
 * screen: the preview or the refined one (the scene's own materials) takes the document's edit
 * of the picked object. */
void viewer_scene_taken(view_state *v, int tag, const char *error);
/* Live reload of the scene's files; true when any changed. */
bool viewer_scene_poll(view_state *v);
/* A click at window coordinates picks the object under it. */
void viewer_scene_click(view_state *v, double x, double y);
/* Picks object i (the panel's list, a click): the document follows its material. */
void viewer_scene_select(view_state *v, int i);
/* The camera frames the part of the window the panel leaves free: lens shift and fit distance
 * follow the panel and the window size. True when they changed. */
bool viewer_scene_frame_panel(view_state *v);
/* The frame: the viewer's camera; the scene's lights until the user moves the light. */
void viewer_scene_frame(const view_state *v, nacre_frame_desc *fd);
/* The frame as the loop draws it now (viewer.c): camera, lights, look, environment. */
void viewer_frame_of(view_state *v, nacre_frame_desc *fd);

#endif
