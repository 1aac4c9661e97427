/* nacre/limits.h - the limits the engine's C API and its shaders share. Read by C, C++ and GLSL
 * (shaders/shared.h includes it), so it holds #defines only. */
#ifndef NACRE_LIMITS_H
#define NACRE_LIMITS_H

/* Lights in one frame (nacre_frame_desc.lights); the shaders' light loops run to it. */
#define NACRE_MAX_LIGHTS 4
/* Spherical-harmonic coefficients of an environment's irradiance (bands 0..2). */
#define NACRE_ENV_SH 9
/* An environment's specular part (nacre_env_specular_make): its radiance prefiltered by GGX lobes
 * of roughness 0, 1/(LEVELS-1), ..., 1, one mip level each, level 0 WIDTH x WIDTH/2; and the
 * split-sum table of directional albedo, DFG x DFG texels over (N.V, roughness). */
#define NACRE_ENV_LEVELS 6
#define NACRE_ENV_WIDTH 256
#define NACRE_ENV_DFG 32

#endif
