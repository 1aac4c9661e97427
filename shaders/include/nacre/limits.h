/* nacre/limits.h - the limits the engine's C API and its shaders share. Read by C, C++ and GLSL
 * (shaders/shared.h includes it), so it holds #defines only. */
#ifndef NACRE_LIMITS_H
#define NACRE_LIMITS_H

/* Lights in one frame (nacre_frame_desc.lights); the shaders' light loops run to it. */
#define NACRE_MAX_LIGHTS 4
/* Spherical-harmonic coefficients of an environment's irradiance (bands 0..2). */
#define NACRE_ENV_SH 9

#endif
