#version 460
#extension GL_GOOGLE_include_directive : require
/* Fetch-rate probe, fragment stage: one fragment per pixel of a full-screen triangle. */
#include "peak.glsl"
layout(location = 0) out vec4 peak_colour;
void main() { peak_colour = peak_fetch(gl_FragCoord.xy); }
