/* The conservative light-map raster's flat copies of the provoking vertex's attributes
 * (engine/gpu/conservative.h): out of lightmap.vert, into lightmap.frag (NACRE_PV_IO says which),
 * a point of the triangle itself for texels where extrapolation is not trusted. */
layout(location = 9) flat NACRE_PV_IO vec3 v_pos_pv;
layout(location = 10) flat NACRE_PV_IO vec3 v_normal_pv;
layout(location = 11) flat NACRE_PV_IO vec2 v_uv_pv;
layout(location = 12) flat NACRE_PV_IO vec4 v_tangent_pv;
layout(location = 13) flat NACRE_PV_IO vec2 v_lm_density_pv;
