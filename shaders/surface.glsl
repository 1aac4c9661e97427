/* Builds the per-pixel Surface from interpolated vertex data (fragment stages only). */
#ifndef NACRE_SURFACE_GLSL
#define NACRE_SURFACE_GLSL
#include "layers.glsl"
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
layout(location = 3) in vec4 v_tangent;
layout(location = 4) in vec2 v_density;
layout(location = 5) in vec2 v_lm_uv;
layout(location = 7) flat in vec4 v_lm_from_uv;
layout(location = 8) in vec3 v_color;

Surface surface_from_varyings()
{
    Surface s;
    s.uv = v_uv;
    s.P = v_pos;
    s.N = safe_normalize(v_normal, vec3(0.0, 0.0, 1.0));
    vec3 fallback = abs(s.N.x) < 0.9 ? cross(s.N, vec3(1, 0, 0)) : cross(s.N, vec3(0, 1, 0));
    s.T = safe_normalize(v_tangent.xyz - s.N * dot(s.N, v_tangent.xyz), safe_normalize(fallback, vec3(1, 0, 0)));
    s.B = cross(s.N, s.T) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
    s.density = v_density;
    s.lm_uv = v_lm_uv;
    s.lm_from_uv = mat2(v_lm_from_uv.xy, v_lm_from_uv.zw);
    s.color = v_color;
    /* Derivatives are taken here, in uniform control flow, and passed down as a footprint. */
    s.footprint = max(length(dFdx(v_uv)), length(dFdy(v_uv)));
    return s;
}
#endif
