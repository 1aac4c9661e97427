#version 460
#extension GL_GOOGLE_include_directive : require
/* The shadow pass (engine/gpu/pass_shadow.c): an object's triangles into one shadow-map layer,
 * depth only; the draw's first instance names the layer (frame.shadow_vp's index). */
#include "common.glsl"
layout(location = 0) in vec3 in_pos;
void main() { gl_Position = frame.shadow_vp[gl_InstanceIndex] * vec4(in_pos, 1.0); }
