/* The interface's closure (material "fresnel"; docs/technique.md, section 5): radiance leaving
 * the medium of index n is 1 / n^2 of that inside, and the share r_i of the stack's diffuse
 * light that the interface sends back down returns through the stack, R r_i R ... so the
 * layers' light is divided by n^2 (1 - r_i R), R the stack's reflectance along the pixel's path.
 * r_i comes from nacre_optics_internal_reflectance (engine/material/optics.c), the same value the
 * CPU reference and nacre check use. */
#ifndef NACRE_INTERFACE_GLSL
#define NACRE_INTERFACE_GLSL
#include "common.glsl"

layout(constant_id = NACRE_SC_IOR_RI) const float IOR_RI = 0.0;

vec3 interface_closure(vec3 R)
{
    return 1.0 / (IOR * IOR * (1.0 - IOR_RI * clamp(R, vec3(0.0), vec3(1.0))));
}

#endif
