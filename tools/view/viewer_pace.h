/* `nacre view`: the frame loop's pacing for responsiveness (viewer_pace.c, issue 21 point 3):
 * the adaptive render scale around each engine frame, the user's interaction that drives it,
 * the scripted --orbit drag, and the --trace record of what each engine frame ran. */
#ifndef NACRE_VIEW_PACE_H
#define NACRE_VIEW_PACE_H

#include "view_state.h"

/* The picture on screen was drawn at a scale below 1: the full one is still to come. */
bool viewer_pace_reduced(const view_state *v);
/* This frame's input (before it is taken): whether the user interacts; the --orbit step; a
 * full-resolution frame once the interaction is over. */
void viewer_pace_input(view_state *v, double now);
/* The scale of the engine frame about to be drawn (*interacting: while the user interacts). */
float viewer_pace_scale(view_state *v, bool *interacting);
/* After the engine frame drawn at `scale`: its time noted (when it drew a picture), the passes
 * that ran and its phase into the trace. */
void viewer_pace_drawn(view_state *v, const nacre_stats *s, float scale, bool interacting, double t0);
/* Around an engine frame at full resolution: its band of rows (bands.h) before, and after it
 * whether the picture is complete (the window shows the last complete one until then). */
void viewer_pace_band(view_state *v, nacre_frame_desc *fd);
bool viewer_pace_banded(view_state *v, const nacre_frame_desc *fd);
/* The part of the engine's colour image that holds the picture (all of it at scale 1). */
void viewer_pace_source(const view_state *v, nacre_vk_image_info *info);

#endif
