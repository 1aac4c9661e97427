#version 460
#extension GL_GOOGLE_include_directive : require
/* Compute path, first half: what shade() needs per pixel, for composite.comp. */
#include "surface.glsl"
layout(location = 0) out vec4 g0;
layout(location = 1) out vec4 g1;
layout(location = 2) out vec4 g2;
layout(location = 3) out vec4 g3; /* LM_UV: light-map uv */
layout(location = 4) out vec4 g4; /* LM_UV: UV0-to-light-map 2x2 */
/* NACRE_SURFACE_VERTEX_COLOR: the vertex colour, in the target after the others (3, or 5 with LM_UV) */
layout(location = 5) out vec4 g5;
void main()
{
    Surface s = surface_from_varyings();
    float sign_w = v_tangent.w < 0.0 ? -1.0 : 1.0;
    vec2 d = safe_density(s.density);
    g0 = vec4(s.uv, d.x * sign_w, d.y); /* density > 0 marks coverage; x carries the sign */
    g1 = vec4(s.P, s.footprint);
    g2 = vec4(oct_encode(s.N), oct_encode(s.T));
    if (LM_UV != 0u) {
        g3 = vec4(s.lm_uv, 0.0, 0.0);
        g4 = vec4(s.lm_from_uv[0], s.lm_from_uv[1]);
    }
    if ((SURFACE & uint(NACRE_SURFACE_VERTEX_COLOR)) != 0u) {
        if (LM_UV != 0u) g5 = vec4(s.color, 1.0);
        else g3 = vec4(s.color, 1.0);
    }
}
