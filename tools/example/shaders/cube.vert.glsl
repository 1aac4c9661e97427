#version 450
// The example application's own mesh: a cube made from gl_VertexIndex (36 vertices, no vertex
// buffer), placed by push constants, flat shaded per face.
layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 centre_half;  // xyz centre, w half the edge, world metres
    vec4 colour;       // linear RGB
    vec4 light;        // xyz towards the light
} pc;
layout(location = 0) flat out vec3 v_colour;

void main()
{
    int face = gl_VertexIndex / 6, corner = gl_VertexIndex % 6;
    // Two triangles of the unit square per face.
    const vec2 sq[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
    int axis = face % 3;
    float side = face < 3 ? 1.0 : -1.0;
    vec3 n = vec3(0);
    n[axis] = side;
    vec3 p = vec3(0);
    p[axis] = side;
    p[(axis + 1) % 3] = sq[corner].x;
    p[(axis + 2) % 3] = sq[corner].y;
    gl_Position = pc.view_proj * vec4(pc.centre_half.xyz + pc.centre_half.w * p, 1.0);
    v_colour = pc.colour.rgb * (0.25 + 0.75 * max(dot(n, normalize(pc.light.xyz)), 0.0));
}
