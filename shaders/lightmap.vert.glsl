#version 460
#extension GL_GOOGLE_include_directive : require
/* Texture-space lighting: the mesh rasterized with its light-map UVs as positions (the talk's
 * light map); UV0 unless the mesh needed a UV set of its own (nacre/mesh.h). */
#include "common.glsl"
#include "vertex.glsl"
void main()
{
    pass_attributes();
    /* UV (0,0) is the top-left texel; Vulkan NDC y points down, so no flip. */
    gl_Position = vec4(in_lm_uv * 2.0 - 1.0, 0.0, 1.0);
}
