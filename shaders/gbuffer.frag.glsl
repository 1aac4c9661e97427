#version 460
#extension GL_GOOGLE_include_directive : require
/* Compute path, first half: what shade() needs per pixel, for composite.comp. */
#include "surface.glsl"
layout(location = 0) out vec4 g0;
layout(location = 1) out vec4 g1;
layout(location = 2) out vec4 g2;
void main()
{
    Surface s = surface_from_varyings();
    float sign_w = v_tangent.w < 0.0 ? -1.0 : 1.0;
    vec2 d = safe_density(s.density);
    g0 = vec4(s.uv, d.x * sign_w, d.y); /* density > 0 marks coverage; x carries the sign */
    g1 = vec4(s.P, s.footprint);
    g2 = vec4(oct_encode(s.N), oct_encode(s.T));
}
