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

/* The share of the environment's specular that ambient occlusion ao leaves: Lagarde and de
 * Rousiers' specular occlusion ("Moving Frostbite to Physically Based Rendering 3.0", SIGGRAPH
 * 2014 course notes, section 4.10.2), (N.V + ao)^(2^(-16 alpha - 1)) - 1 + ao clamped to [0, 1],
 * at alpha = roughness^2 as Filament's computeSpecularAO takes it: 1 where ao is 1 (exactly, so
 * a surface without an occlusion map is unchanged), 0 where ao is 0, and a rough lobe's occlusion
 * near ao itself while a smooth one seen head-on keeps more of its highlight. ref_shade.c's twin. */
float env_specular_occlusion(float nv, float ao, float roughness)
{
    return clamp(pow(nv + ao, exp2(-16.0 * roughness * roughness - 1.0)) - 1.0 + ao, 0.0, 1.0);
}

/* GGX (pbr.glsl's lobe): the radiance at the reflection times F0 A + B, times pi as ggx_term
 * is (nacre's diffuse is base x irradiance); ao: the surface's ambient occlusion (1: none). */
vec3 env_ggx(vec3 N, vec3 Vw, vec3 F0, float roughness, float ao)
{
    float nv = max(dot(N, Vw), 0.0);
    vec3 dfg = textureLod(env_dfg, vec2(nv, roughness), 0.0).rgb;
    return (ENV_PI * env_specular_occlusion(nv, ao, roughness)) * env_radiance_at(reflect(-Vw, N), roughness) *
           (F0 * dfg.x + dfg.y);
}

/* Blinn-Phong's strength x (N.H)^power: the GGX level of equal width (alpha^2 = 2 / (power + 2))
 * read at the reflection, times the lobe's integral of N.L (the table's b, over 8 pi / (power + 1)). */
vec3 env_blinn_phong(vec3 N, vec3 Vw, float strength, float power, float ao)
{
    float roughness = pow(2.0 / (power + 2.0), 0.25);
    float nv = max(dot(N, Vw), 0.0);
    float lobe = textureLod(env_dfg, vec2(nv, roughness), 0.0).b * (8.0 * ENV_PI / (power + 1.0));
    return (strength * env_specular_occlusion(nv, ao, roughness)) * lobe * env_radiance_at(reflect(-Vw, N), roughness);
}
#endif
