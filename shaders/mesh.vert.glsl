#version 460
#extension GL_GOOGLE_include_directive : require
/* The camera pass over the mesh; shared by the fragment composite and the G-buffer. */
#include "common.glsl"
#include "vertex.glsl"
void main()
{
    pass_attributes();
    pass_color();
    gl_Position = frame.view_proj * vec4(in_pos, 1.0);
}
