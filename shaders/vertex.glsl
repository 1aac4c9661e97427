/* The mesh vertex layout (engine/gpu/pipeline.c's vertex input over nacre_vertex) and its
 * pass-through to the fragment stage: the light-map raster and the camera pass differ only in
 * gl_Position. The light-map UV's 2x2 is constant per atlas island, so it is not interpolated.
 * The vertex colour is read only where the composite multiplies by it (SURFACE's
 * NACRE_SURFACE_VERTEX_COLOR, a constant, so other variants fold the fetch away). */
layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_tangent;
layout(location = 4) in vec2 in_density;
layout(location = 5) in vec2 in_lm_uv;
layout(location = 6) in vec2 in_lm_density;
layout(location = 7) in vec4 in_lm_from_uv;
layout(location = 8) in vec4 in_color;
layout(location = 0) out vec3 v_pos;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;
layout(location = 3) out vec4 v_tangent;
layout(location = 4) out vec2 v_density;
layout(location = 5) out vec2 v_lm_uv;
layout(location = 6) out vec2 v_lm_density;
layout(location = 7) flat out vec4 v_lm_from_uv;
layout(location = 8) out vec3 v_color;

void pass_attributes()
{
    v_pos = in_pos;
    v_normal = in_normal;
    v_uv = in_uv;
    v_tangent = in_tangent;
    v_density = in_density;
    v_lm_uv = in_lm_uv;
    v_lm_density = in_lm_density;
    v_lm_from_uv = in_lm_from_uv;
}

/* The camera pass's alone: the light-map raster never reads the colour (nor the constant). */
void pass_color() { v_color = (SURFACE & uint(NACRE_SURFACE_VERTEX_COLOR)) != 0u ? in_color.rgb : vec3(1.0); }
