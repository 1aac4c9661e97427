/* `nacre view`: the beating heart (pulse.c). */
#ifndef NACRE_VIEW_PULSE_H
#define NACRE_VIEW_PULSE_H

#include "nacre/nacre.h"

/* Scale factor of a gentle lub-dub at about 66 beats a minute, t in seconds. */
float view_pulse_scale(double t);
/* rest's vertices scaled by `s` about its bounds centre into out (uv density scales with it). */
void view_pulse_apply(const nacre_mesh *rest, float s, nacre_vertex *out);

#endif
