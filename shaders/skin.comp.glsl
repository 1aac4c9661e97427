#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
/* Skinning and morphing (engine/gpu/skin.c): one invocation per mesh vertex writes its posed
 * position, normal and tangent into the vertex buffer the light maps and the camera passes read.
 * The same arithmetic as the CPU's nacre_anim_pose (engine/io/gltf_pose.cpp, gltf_primitive.cpp),
 * which stays the reference: the morph deltas weighed in, the palette's matrices blended, normals
 * by the blend's cofactor (its determinant's sign where no skin), flat normals from the posed
 * face, tangents by its 3x3 or, where the file has none, the rest tangent made normal to the new
 * normal; a light-map skirt vertex the fixed blend of the mesh vertices it extends, posed here
 * too, so the skirts follow in the same dispatch. */
#include "shared.h"
layout(local_size_x = NACRE_SKIN_GROUP) in;
layout(set = 0, binding = NACRE_SKIN_B_SOURCE, std430) readonly buffer Source { GpuSkinVertex src[]; };
layout(set = 0, binding = NACRE_SKIN_B_DELTAS, std430) readonly buffer Deltas { GpuSkinDelta deltas[]; };
layout(set = 0, binding = NACRE_SKIN_B_MAP, std430) readonly buffer Map { GpuSkinOut map[]; };
layout(set = 0, binding = NACRE_SKIN_B_PALETTE, std430) readonly buffer Palette { mat4 palette[]; };
layout(set = 0, binding = NACRE_SKIN_B_WEIGHTS, std430) readonly buffer Weights { float weights[]; };
layout(set = 0, binding = NACRE_SKIN_B_VERTICES, std430) writeonly buffer Vertices { float vtx[]; };
layout(push_constant) uniform Push { SkinPush pc; };

vec3 v3(float a[4]) { return vec3(a[0], a[1], a[2]); }

mat4 blend(uint f)
{
    mat4 A = mat4(0.0);
    for (int i = 0; i < 4; i++)
        if (src[f].weight[i] != 0.0) A += src[f].weight[i] * palette[src[f].slot[i]];
    return A;
}

/* Position of file vertex f under the morph weights and its blend A. */
vec3 posed_position(uint f, mat4 A)
{
    vec3 p = v3(src[f].position);
    for (uint k = 0u; k < src[f].delta_count; k++) {
        uint d = src[f].delta_first + k;
        p += weights[src[f].weight_first + k] *
             vec3(deltas[d].position[0], deltas[d].position[1], deltas[d].position[2]);
    }
    return (A * vec4(p, 1.0)).xyz;
}

vec3 safe_normalize(vec3 v)
{
    float l = length(v);
    return l > 0.0 ? v / l : vec3(0.0);
}

struct Posed {
    vec3 p, n, t;
    float w; /* tangent handedness */
};

Posed pose_file_vertex(uint f)
{
    Posed o;
    mat4 A = blend(f);
    mat3 a = mat3(A);
    vec3 n = v3(src[f].normal), t = v3(src[f].tangent);
    for (uint k = 0u; k < src[f].delta_count; k++) {
        uint d = src[f].delta_first + k;
        float w = weights[src[f].weight_first + k];
        n += w * vec3(deltas[d].normal[0], deltas[d].normal[1], deltas[d].normal[2]);
        t += w * vec3(deltas[d].tangent[0], deltas[d].tangent[1], deltas[d].tangent[2]);
    }
    o.p = posed_position(f, A);
    const bool skinned = (src[f].flags & NACRE_SKIN_SKINNED) != 0u;
    /* A node's mirror flips normals and handedness; a skin's blend is taken as it comes, only a
     * scene's mirroring placement (in the palette too) flipping it. */
    float sgn = skinned ? (pc.mirrored != 0u ? -1.0 : 1.0) : dot(a[0], cross(a[1], a[2])) >= 0.0 ? 1.0 : -1.0;
    if ((src[f].flags & NACRE_SKIN_FLAT) != 0u) {
        vec3 c[3];
        [[dont_unroll]] for (int k = 0; k < 3; k++) c[k] = posed_position(src[f].face[k], blend(src[f].face[k]));
        o.n = sgn * safe_normalize(cross(c[1] - c[0], c[2] - c[0]));
    } else {
        mat3 cof = mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
        o.n = safe_normalize(sgn * (cof * n));
    }
    o.t = safe_normalize(a * t);
    o.w = (src[f].tangent[3] < 0.0 ? -1.0 : 1.0) * sgn;
    return o;
}

/* Mesh vertex v (a direct one): its posed values, the tangent as nacre_anim_pose makes it. */
Posed pose_mesh_vertex(uint v)
{
    Posed o = pose_file_vertex(map[v].src[0]);
    if (pc.file_tangents == 0u) {
        vec3 t0 = v3(map[v].rest_tangent);
        o.t = safe_normalize(t0 - dot(t0, o.n) * o.n);
        o.w = map[v].rest_tangent[3];
    }
    return o;
}

void main()
{
    uint v = gl_GlobalInvocationID.x;
    if (v >= pc.vertex_count) return;
    uint mode = map[v].src[3], base = v * NACRE_SKIN_VTX_FLOATS;
    if (mode == NACRE_SKIN_KEEP) return;
    /* A direct vertex is its own one source; a skirt blends three, unnormalised as the CPU
     * blends them, and keeps its handedness. One loop, so the pose is compiled once (lavapipe
     * compiles at the first dispatch). */
    const bool direct = mode == NACRE_SKIN_DIRECT;
    Posed o;
    o.p = vec3(0.0), o.n = vec3(0.0), o.t = vec3(0.0), o.w = 1.0;
    [[dont_unroll]] for (uint j = 0u; j < (direct ? 1u : 3u); j++) {
        float w = direct ? 1.0 : map[v].w[j];
        if (w == 0.0) continue;
        Posed q = pose_mesh_vertex(direct ? v : map[v].src[j]);
        o.p += w * q.p, o.n += w * q.n, o.t += w * q.t, o.w = q.w;
    }
    if (direct) vtx[base + NACRE_SKIN_VTX_TANGENT + 3] = o.w;
    for (uint c = 0u; c < 3u; c++) {
        vtx[base + NACRE_SKIN_VTX_POSITION + c] = o.p[c];
        vtx[base + NACRE_SKIN_VTX_NORMAL + c] = o.n[c];
        vtx[base + NACRE_SKIN_VTX_TANGENT + c] = o.t[c];
    }
}
