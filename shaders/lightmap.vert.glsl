#version 460
#extension GL_GOOGLE_include_directive : require
/* Texture-space lighting: the mesh rasterized with its light-map UVs as positions (the talk's
 * light map); UV0 unless the mesh needed a UV set of its own (nacre/mesh.h). */
#include "common.glsl"
#include "vertex.glsl"
#ifdef NACRE_LM_CONSERVATIVE
#define NACRE_PV_IO out
#include "lightmap_pv.glsl"
#endif
void main()
{
    pass_attributes();
#ifdef NACRE_LM_CONSERVATIVE
    v_pos_pv = in_pos, v_normal_pv = in_normal, v_uv_pv = in_uv, v_tangent_pv = in_tangent;
    v_lm_density_pv = in_lm_density;
#endif
    /* UV (0,0) is the top-left texel; Vulkan NDC y points down, so no flip. */
    /* z: the conservative pass lies behind the exact draws (engine/gpu/conservative.h). */
#ifdef NACRE_LM_CONSERVATIVE
    gl_Position = vec4(in_lm_uv * 2.0 - 1.0, 0.5, 1.0);
#else
    gl_Position = vec4(in_lm_uv * 2.0 - 1.0, 0.0, 1.0);
#endif
}
