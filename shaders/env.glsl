/* The environment's specular (NACRE_SURFACE_ENV_SPECULAR; docs/lookdev.md, "Environment
 * specular"): the split sum, its prefiltered radiance and DFG table made on the CPU by
 * engine/image/image_env_spec.c, which also reads them for the CPU reference. */
#ifndef NACRE_ENV_GLSL
#define NACRE_ENV_GLSL
#include "common.glsl"

layout(set = 0, binding = NACRE_B_ENV_RADIANCE) uniform sampler2D env_radiance;
layout(set = 0, binding = NACRE_B_ENV_DFG) uniform sampler2D env_dfg;

const float ENV_PI = 3.14159265358979;

/* The prefiltered radiance towards world direction d at a roughness (nacre_env_specular_read):
 * the map's (u, v) of d turned back by the frame's rotation, its level roughness x (levels - 1). */
vec3 env_radiance_at(vec3 d, float roughness)
{
    /* atan(0, 0) is undefined in GLSL (C's atan2 gives 0): straight up or down takes u's 0.5. */
    float u = 0.5 - (abs(d.x) + abs(d.z) > 0.0 ? atan(d.x, d.z) : 0.0) * (0.5 / ENV_PI) + frame.env_turns;
    float v = acos(clamp(d.y, -1.0, 1.0)) * (1.0 / ENV_PI);
    return frame.env_intensity * textureLod(env_radiance, vec2(u, v), roughness * float(NACRE_ENV_LEVELS - 1)).rgb;
}

/* GGX (pbr.glsl's lobe): the radiance at the reflection times F0 A + B, times pi as ggx_term
 * is (nacre's diffuse is base x irradiance). */
vec3 env_ggx(vec3 N, vec3 Vw, vec3 F0, float roughness)
{
    float nv = max(dot(N, Vw), 0.0);
    vec3 dfg = textureLod(env_dfg, vec2(nv, roughness), 0.0).rgb;
    return ENV_PI * env_radiance_at(reflect(-Vw, N), roughness) * (F0 * dfg.x + dfg.y);
}

/* Blinn-Phong's strength x (N.H)^power: the GGX level of equal width (alpha^2 = 2 / (power + 2))
 * read at the reflection, times the lobe's integral of N.L (the table's b, over 8 pi / (power + 1)). */
vec3 env_blinn_phong(vec3 N, vec3 Vw, float strength, float power)
{
    float roughness = pow(2.0 / (power + 2.0), 0.25);
    float nv = max(dot(N, Vw), 0.0);
    float lobe = textureLod(env_dfg, vec2(nv, roughness), 0.0).b * (8.0 * ENV_PI / (power + 1.0));
    return strength * lobe * env_radiance_at(reflect(-Vw, N), roughness);
}
#endif
