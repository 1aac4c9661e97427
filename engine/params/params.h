/* Internal: what the shaders get, computed once from a validated material, the mesh and the
 * frame (docs/technique.md, section 2). Pure functions, no Vulkan: the renderer packs the GPU
 * blocks with them and the CPU reference (engine/ref) reads the same layer parameters in double.
 * Nothing the renderer needs on the CPU is read back out of a GPU block. */
#ifndef NACRE_PARAMS_H
#define NACRE_PARAMS_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/nacre.h"
#include "shared.h"

/* One layer's parameters, in double (the reference's ref_layer): what params.c derives, then
 * each GPU row of nacre/material_keys.def under its field's name (depth_m, base_color, opacity,
 * normal_strength, tint, blur, ...), the layer's stored value. */
#define NACRE_PARAMS_GPU_F1(f) double f;
#define NACRE_PARAMS_GPU_F3(f) double f[3];
#define NACRE_PARAMS_GPU(shape, f) NACRE_PARAMS_GPU_##shape(f)
#define NACRE_PARAMS_NO_GPU(shape, f)
typedef struct nacre_layer_params {
    int base_map, opacity_map, normal_map; /* texture-array layers, -1 when the layer has none */
    bool op_map;        /* opacity from a map or the base alpha (the OPMAP bit) */
    bool op_base_alpha; /* ... from the base alpha */
    uint32_t sampler;   /* NACRE_SAMPLER_* bits (wrap_u, wrap_v, filter, minify) */
    double cum_depth;   /* sum of d_j for j <= k */
    double exponent;    /* e_k = d_{k+1} / D_ref */
    double light_r[3];  /* r_k per channel, light blur radius from layer k-1 (m) */
    double light_R[3];  /* R_k per channel, root of the summed squares of r_j, j <= k (m) */
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    NACRE_PARAMS_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
} nacre_layer_params;

/* The outer surface's maps, one in each texture array (kinds in the order base, opacity,
 * normal, as engine/gpu/texture.c and engine/ref/ref_tex.c keep them): the emission map (sRGB),
 * the occlusion map (red) and the metallic-roughness map (linear). */
enum { NACRE_SURFACE_MAP_KINDS = 3 };
/* The surface map of array `kind` that the material's composite reads, or NULL: the
 * metallic-roughness map only with GGX, the occlusion map only at a strength above 0, the
 * emission map only with an emission. A map not read is not loaded. */
const char *nacre_params_surface_map(const nacre_material *m, int kind);

/* A material on a mesh, fixed for a renderer's life. */
typedef struct nacre_params {
    int layer_count;
    nacre_layer_params layers[NACRE_MAX_LAYERS];
    struct GpuLayer gpu[NACRE_MAX_LAYERS];    /* the storage buffer, `layers` in float */
    struct PassPush propagate[NACRE_MAX_LAYERS]; /* push constants of propagation step k >= 1 */
    bool stretch;                             /* light-map mode on a mesh of varying density, or with lm_own_uv */
    bool vertex_color;                        /* material vertex_color on a mesh with a colour that is not white */
    bool lm_own_uv;                           /* light-map mode through the mesh's own light-map UV (not UV0) */
    float bounds_min[3], bounds_max[3], density_mean[2];
    float ambient[3], spec_strength, spec_power;
    nacre_specular_model spec_model;
    float spec_roughness, spec_metallic, emission[3], occlusion_strength;
    int surface_map[NACRE_SURFACE_MAP_KINDS]; /* the surface's maps' array layers, by kind; -1: none */
} nacre_params;

/* One frame: its uniform block and the light count it holds. */
typedef struct nacre_frame_params {
    struct FrameBlock block;
    uint32_t light_count; /* 1..NACRE_MAX_LIGHTS, the NACRE_SC_LIGHTS of the frame */
} nacre_frame_params;

/* The layer parameters of a validated material; base_map[k], opacity_map[k] and normal_map[k]
 * are layer k's texture-array layers (-1: none). */
void nacre_params_layers(const nacre_material *m, const int *base_map, const int *opacity_map,
                         const int *normal_map, nacre_layer_params out[NACRE_MAX_LAYERS]);

/* Whether light-map mode reads the light maps through the mesh's own light-map UV (an atlas or
 * TEXCOORD_1) rather than UV0. */
bool nacre_params_own_lightmap_uv(const nacre_material *m, const nacre_mesh *mesh);
/* Everything fixed for a renderer: layers, GPU layers, propagation pushes, and the frame
 * constants (the mesh's bounds and mean density, the material's ambient, specular and surface
 * terms); surface_map[kind] is the array layer of nacre_params_surface_map(m, kind) (-1: none). */
void nacre_params_init(nacre_params *p, const nacre_material *m, const nacre_mesh *mesh,
                       const int *base_map, const int *opacity_map, const int *normal_map,
                       const int surface_map[NACRE_SURFACE_MAP_KINDS], int lightmap_size);

/* The specialization constants of a material for frames with `lights` lights. */
void nacre_params_spec(const nacre_params *p, const nacre_material *m, uint32_t lights,
                       uint32_t spec[NACRE_SC_COUNT]);

/* The frame's lights as both renderers use them: at most NACRE_MAX_LIGHTS, one white
 * directional light from yaw 35, pitch 40 when none are given, colour 0 meaning white, intensity
 * 0 meaning 1 and a non-finite one 0. Returns the count. Directions are left as given: each
 * renderer normalizes them in its own precision, a zero or non-finite one becoming +Y. */
int nacre_params_lights(const nacre_frame_desc *f, nacre_light out[NACRE_MAX_LIGHTS]);

/* The frame's uniform block for a width x height image. */
void nacre_params_frame(const nacre_params *p, const nacre_frame_desc *f, int width, int height,
                        nacre_frame_params *out);

#endif
