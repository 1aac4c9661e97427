#version 460
#extension GL_GOOGLE_include_directive : require
/* Texture-space lighting: the mesh rasterized with its UVs as positions (the talk's light map). */
#include "common.glsl"
layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_tangent;
layout(location = 4) in vec2 in_density;
layout(location = 0) out vec3 v_pos;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;
layout(location = 3) out vec4 v_tangent;
layout(location = 4) out vec2 v_density;
void main()
{
    v_pos = in_pos;
    v_normal = in_normal;
    v_uv = in_uv;
    v_tangent = in_tangent;
    v_density = in_density;
    /* UV (0,0) is the top-left texel; Vulkan NDC y points down, so no flip. */
    gl_Position = vec4(in_uv * 2.0 - 1.0, 0.0, 1.0);
}
