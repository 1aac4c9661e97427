/* anim_sample.h - internal: one glTF animation channel sampled at a time (anim_sample.c). */
#ifndef NACRE_ANIM_SAMPLE_H
#define NACRE_ANIM_SAMPLE_H

#include "io.h"

/* Channel c's value at t seconds into out (c->comps floats), as glTF 2.0 (3.11, appendix C)
 * defines its interpolation: before the first key its first value, after the last its last;
 * LINEAR between keys (rotations by spherical interpolation along the shorter arc), STEP the
 * earlier key's value, CUBICSPLINE the Hermite spline of the values and their tangents scaled by
 * the keys' spacing. Rotations come out unit length. */
void nacre_anim_sample(const nacre_io_gltf_channel *c, double t, float *out);

#endif
