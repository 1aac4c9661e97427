#version 460
#extension GL_GOOGLE_include_directive : require
/* Fragment path: the N-layer composite in the mesh pass (fastest on CPU rasterizers). */
#include "surface.glsl"
layout(location = 0) out vec4 out_colour;
void main() { out_colour = shade(surface_from_varyings()); }
