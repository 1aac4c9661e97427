#version 460
#extension GL_GOOGLE_include_directive : require
/* Outer layer's irradiance: ambient (+ environment) + lights with the outer normal map, per light-map texel.
 * Alpha 1 marks coverage so dilation and blurs know which texels hold surface. The stretch map
 * holds metres per light-map UV, and (LM_UV) the texel's UV0, where propagation reads the layer
 * maps. */
#include "common.glsl"
layout(location = 0) in vec3 v_pos;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
layout(location = 3) in vec4 v_tangent;
layout(location = 4) in vec2 v_density;
layout(location = 6) in vec2 v_lm_density;
layout(location = 0) out vec4 out_light;
layout(location = 1) out vec4 out_stretch;
#ifdef NACRE_LM_CONSERVATIVE
/* The conservative raster (engine/gpu/conservative.h) makes a fragment for every texel its
 * triangle touches; with one sample the attributes are interpolated at the texel centre, which
 * may lie outside the triangle (up to about 0.7 texel, plus the device's
 * primitiveOverestimationSize): extrapolated along the triangle's plane. This pass runs only
 * where the skirts and the exact triangles left a texel empty (the depth test), so the texel is
 * always one beside its triangle. Extrapolation is trusted as uv_skirt.c's
 * skirts trust it, while it cannot run far: the triangle's world position stretched at most
 * CONS_ANISO times more along one light-map axis than the other, and its normal turning less
 * than CONS_TURN (radians) a texel. Past that (a sliver, whose attribute differences
 * extrapolation amplifies) the texel takes the provoking vertex's attributes, a point of the
 * triangle itself, as the spec gives degenerate triangles. */
#define NACRE_PV_IO in
#include "lightmap_pv.glsl"
const float CONS_ANISO = 4.0, CONS_TURN = 0.5;
bool extrapolation_trusted()
{
    vec3 dx = dFdx(v_pos), dy = dFdy(v_pos);
    float a = dot(dx, dx), b = dot(dx, dy), c = dot(dy, dy);
    float h = 0.5 * (a + c), d = sqrt(max(h * h - (a * c - b * b), 0.0)); /* singular values^2: h +- d */
    float turn = length(dFdx(v_normal)) + length(dFdy(v_normal));
    float len = max(length(v_normal), 1e-20);
    return h + d <= CONS_ANISO * CONS_ANISO * (h - d) && turn <= CONS_TURN * len;
}
#endif
void main()
{
    vec3 pos = v_pos, nrm = v_normal;
    vec2 uv = v_uv, lm_density = v_lm_density;
    vec4 tangent = v_tangent;
#ifdef NACRE_LM_CONSERVATIVE
    if (!extrapolation_trusted()) pos = v_pos_pv, nrm = v_normal_pv, uv = v_uv_pv, tangent = v_tangent_pv, lm_density = v_lm_density_pv;
#endif
    vec3 N = safe_normalize(nrm, vec3(0.0, 0.0, 1.0));
    vec3 T = safe_normalize(tangent.xyz - N * dot(N, tangent.xyz), abs(N.x) < 0.9 ? cross(N, vec3(1, 0, 0)) : cross(N, vec3(0, 1, 0)));
    vec3 B = cross(N, T) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 n = vec3(0.0, 0.0, 1.0);
    if (has_normal_map(0)) {
        vec3 t = texture(normal_maps, vec3(uv, float(layers[0].normal_map))).xyz * 2.0 - 1.0;
        t.xy *= layers[0].normal_strength;
        n = safe_normalize(t, vec3(0.0, 0.0, 1.0));
    }
    vec3 Nw = safe_normalize(T * n.x + B * n.y + N * n.z, N);
    shadow_begin(pos, N);
    out_light = vec4(ambient_at(Nw) + direct_light(Nw, pos), 1.0);
    if (STRETCH != 0u) out_stretch = vec4(lm_density, LM_UV != 0u ? uv : vec2(0.0, 1.0));
}
