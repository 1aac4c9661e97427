/* One header for C and GLSL: descriptor bindings, specialization constant ids, the frame
 * uniform block, the per-layer storage block and push constants. Never duplicate these. On the C
 * side engine/params/params.c fills them; the asserts at the end pin every offset to the std140
 * (FrameBlock) and std430 (GpuLayer, PassPush) layouts the shaders read. */
#ifndef NACRE_SHARED_H
#define NACRE_SHARED_H

#ifdef VULKAN
#define NACRE_VEC2 vec2
#define NACRE_VEC3 vec3
#define NACRE_MAT4 mat4
#define NACRE_INT int
#define NACRE_UINT uint
#define NACRE_ALIGN16
#else
#include <stddef.h>
#include <stdint.h>

typedef struct { float x, y; } nacre_gpu_vec2;
typedef struct { float x, y, z; } nacre_gpu_vec3; /* 12 bytes: a scalar may follow in its 16 */
typedef struct { float m[16]; } nacre_gpu_mat4;   /* column-major */
#define NACRE_VEC2 nacre_gpu_vec2
#define NACRE_VEC3 nacre_gpu_vec3
#define NACRE_MAT4 nacre_gpu_mat4
#define NACRE_INT int32_t
#define NACRE_UINT uint32_t
#define NACRE_ALIGN16 _Alignas(16) /* std430 aligns a struct holding a vec3 to 16 */
typedef struct GpuLight GpuLight; /* GLSL names a struct type without the keyword */
typedef struct GpuEnvCoef GpuEnvCoef;
typedef struct GpuShadow GpuShadow;
#endif

/* Descriptor set 0 bindings (one layout for every pipeline; unused kinds get a 1x1 dummy). */
#define NACRE_B_FRAME 0        /* uniform FrameBlock */
#define NACRE_B_LAYERS 1       /* storage LayerBlock */
#define NACRE_B_BASE 2         /* sampler2DArray, sRGB base colour maps */
#define NACRE_B_OPACITY 3      /* sampler2DArray, linear opacity maps (R) */
#define NACRE_B_NORMAL 4       /* sampler2DArray, linear tangent-space normal maps */
#define NACRE_B_LIGHTMAPS 5    /* sampler2DArray, light map of every layer */
#define NACRE_B_STRETCH 6      /* sampler2D, metres per UV (rg) in light-map space; ba UV0 (LM_UV) */
#define NACRE_B_LM_PREV 7      /* sampler2D, the light map being propagated (one layer) */
#define NACRE_B_LM_OUT 8       /* image2DArray rgba16f, storage view of the light maps */
#define NACRE_B_RAW_LIGHT 9    /* sampler2D, rasterized outer light map before dilation */
#define NACRE_B_RAW_STRETCH 10 /* sampler2D, rasterized stretch before dilation */
#define NACRE_B_STRETCH_OUT 11 /* image2D rgba16f (rg used; rgba needs no extended formats) */
#define NACRE_B_GBUF0 12       /* sampler2D: uv.xy, density.xy (density 0 = empty) */
#define NACRE_B_GBUF1 13       /* sampler2D: world position.xyz, tangent sign */
#define NACRE_B_GBUF2 14       /* sampler2D: octahedral normal.xy, octahedral tangent.xy */
#define NACRE_B_OUTPUT 15      /* image2D rgba16f, compute-path output */
#define NACRE_B_GBUF3 16       /* sampler2D: light-map uv.xy (LM_UV only) */
#define NACRE_B_GBUF4 17       /* sampler2D: UV0-to-light-map 2x2, column-major (LM_UV only) */
#define NACRE_B_PROP_TMP 18    /* sampler2DArray rgba32f, the Gaussian propagation's u-pass result */
#define NACRE_B_PROP_TMP_OUT 19 /* image2DArray rgba32f, storage view of it */
#define NACRE_B_GBUF5 20       /* sampler2D: vertex colour rgb (NACRE_SURFACE_VERTEX_COLOR only) */
#define NACRE_B_SHADOW 21      /* sampler2DArray, depth: the shadow maps, one layer per directional light, 6 per point light */
#define NACRE_B_ENV_RADIANCE 22 /* sampler2D rgba32f: the environment's prefiltered radiance (NACRE_SURFACE_ENV_SPECULAR) */
#define NACRE_B_ENV_DFG 23      /* sampler2D rgba32f: its split-sum table (nacre_env_dfg_table) */
#define NACRE_B_CHART 24       /* usampler2D r32ui, the light map's chart per texel (engine/mesh/uv_seams.h) */
#define NACRE_B_COUNT 25

/* How far dilate.comp fills the gutter past the surface, in texels (the chart map reaches as far). */
#define NACRE_DILATE_GUTTER 8

/* Specialization constant ids. */
#define NACRE_SC_LAYERS 0        /* layer count, 1..64 */
#define NACRE_SC_TAPS 1          /* Poisson taps (besides the centre) */
#define NACRE_SC_LIGHTING 2      /* 0 lightmap, 1 normal-taps, 2 blurred-normal */
#define NACRE_SC_BASE_LO 3       /* bit k: layer k has a base map (layers 0..31) */
#define NACRE_SC_BASE_HI 4       /* layers 32..63 */
#define NACRE_SC_OPMAP_LO 5      /* bit k: layer k's opacity comes from a map or base alpha */
#define NACRE_SC_OPMAP_HI 6
#define NACRE_SC_NORMAL_LO 7     /* bit k: layer k has a normal map */
#define NACRE_SC_NORMAL_HI 8
#define NACRE_SC_SPECULAR 9      /* the outer highlight: NACRE_HL_OFF, _BLINN_PHONG or _GGX */
#define NACRE_SC_STRETCH 10      /* 1: non-uniform UV density, use the stretch map */
#define NACRE_SC_SHADOWING 11    /* 1: inter-layer shadowing in light propagation */
#define NACRE_SC_BLUR_BASE 12    /* 1: some layer blurs its base map (blur > 0 and depth > 0) */
#define NACRE_SC_LIGHTS 13       /* lights in the frame, 1..NACRE_MAX_LIGHTS: light loops unroll to it */
#define NACRE_SC_LM_UV 14        /* 1: light maps in a UV set of their own (nacre_vertex.lm_uv), not UV0 */
#define NACRE_SC_LIGHT_CHANNELS 15 /* 1: some light radius differs by channel: one disc per channel */
#define NACRE_SC_BASE_CHANNELS 16  /* 1: some blurred base's scale differs by channel: one disc each */
#define NACRE_SC_INTERREFLECTION 17 /* 1: light bouncing between layers in the composite */
#define NACRE_SC_OPTICS 18        /* outer interface: 0 none (the talk's vector), 1 refraction, 2 + Fresnel */
#define NACRE_SC_IOR 19           /* float bits: its index of refraction (0 with OPTICS 0) */
#define NACRE_SC_BASE_PYRAMID 20  /* 1: blurred base and opacity maps read from their Gaussian pyramids */
#define NACRE_SC_ABSORPTION 21    /* 1: some gap below layer 0 absorbs (sigma_a > 0) */
#define NACRE_SC_SURFACE 22       /* NACRE_SURFACE_* bits: what the outer surface adds (emission) */
#define NACRE_SC_SHADOWS 23       /* bit i: light i casts shadows (frame.shadows[i]); 0 compiles no lookup */
#define NACRE_SC_SEAMS 24         /* 1: the light map has more than one chart: reads keep to theirs (seams.glsl) */
#define NACRE_SC_IOR_RI 25        /* float bits: the interface's r_i = 1 - (1 - r_e) / n^2 (0 unless OPTICS 2) */
#define NACRE_SC_COUNT (NACRE_SC_IOR_RI + 1) /* the last id + 1 */

/* NACRE_SC_SPECULAR's values: the highlight's model (material "specular"). */
#define NACRE_HL_OFF 0
#define NACRE_HL_BLINN_PHONG 1
#define NACRE_HL_GGX 2
/* NACRE_SC_SURFACE's bits; 0 compiles the composite as it was before them. */
#define NACRE_SURFACE_EMISSION 1 /* frame.emission added unlit */
#define NACRE_SURFACE_OCCLUSION_MAP 2 /* frame.occlusion_map (opacity array, R) scales layer 0's ambient */
#define NACRE_SURFACE_MR_MAP 4    /* frame.mr_map (normal array): G x roughness, B x metallic (GGX) */
#define NACRE_SURFACE_EMISSION_MAP 8 /* frame.emission_map (base array, sRGB) x emission */
#define NACRE_SURFACE_BASE_FACTOR 16 /* some layer's base_factor is not 1: the bases are multiplied */
#define NACRE_SURFACE_VERTEX_COLOR 32 /* material vertex_color on a mesh with colours: layer 0's base x COLOR_0 */
#define NACRE_SURFACE_SAMPLERS 64 /* some layer's GpuLayer.sampling is not 0: its maps' UVs are wrapped first */
/* GpuLayer.sampling's bits (material wrap_u, wrap_v, filter, minify; 0 is repeat, linear, mipmaps).
 * Wrap modes are nacre_wrap's values: 1 clamp, 2 mirror. */
#define NACRE_SAMPLER_WRAP_U_SHIFT 0
#define NACRE_SAMPLER_WRAP_V_SHIFT 2
#define NACRE_SAMPLER_NEAREST 16 /* magnified: the nearest texel */
#define NACRE_SAMPLER_BASE_LEVEL 32 /* minified: the full-size level (the footprint counts as 0) */
#define NACRE_SURFACE_ENV_SPECULAR 128 /* the frame's environment adds its specular (set per frame, not by the material) */
/* GGX: alpha = roughness^2 is kept at least this (roughness 0.05), so D stays finite at the
 * highlight's centre and well below the half-float range there. */
#define NACRE_GGX_ALPHA_MIN 0.0025

/* The light limit, shared with the C API (nacre/limits.h holds only #defines, so GLSL reads it too). */
#include "nacre/limits.h"

/* Deeper layers are skipped once the remaining view transmittance falls below this. */
#define NACRE_TRANSMITTANCE_EPS (1.0 / 1024.0)
/* Transmission vectors are kept at least this far below the surface plane (cosine), ~87.1 deg. */
#define NACRE_TRANSMIT_Z_MIN 0.05
/* Point lights: distances below 1 cm count as 1 cm; irradiance is clamped below the half-float
 * maximum (65504) so light maps never hold Inf. */
#define NACRE_POINT_MIN_D2 1e-4
#define NACRE_LIGHT_MAX 60000.0
/* Smallest view cosine used in pow(N.V, e): keeps pow(0, 0) defined. */
#define NACRE_MU_MIN 1e-6
/* Interreflection: the geometric series' denominator 1 - r_k P_k is kept at least this, so
 * two white opaque layers (R = 1 on both sides) give a finite factor times a zero weight. */
#define NACRE_INTERREFL_DEN_MIN 1e-6

/* Gaussian pyramids of blurred maps (base_blur "pyramid", docs/technique.md 5.2). Level L >= 1
 * holds the map filtered by a Gaussian of variance NACRE_PYR_PREFILTER 4^L (level-0 texels^2);
 * a bilinear read adds on average a tent's 4^L / 6, so a read of level L has variance
 * NACRE_PYR_Q 4^L, and one of level 0 (unfiltered) 1/6. A blurred read takes at most
 * NACRE_PYR_READS trilinear reads (shaders/map_pyramid.glsl). The prefilter of 1 measured better
 * than 0.5 (docs/technique.md 5.2): smoother levels interpolate with less error. */
#define NACRE_PYR_PREFILTER 1.0
#define NACRE_PYR_Q (NACRE_PYR_PREFILTER + 1.0 / 6.0)
#define NACRE_PYR_READS 4

/* One light, 32 bytes in std140. */
struct GpuLight {
    NACRE_VEC3 pos_dir;      /* point: world position (m); directional: unit direction to the light */
    NACRE_UINT is_point;     /* 1 point light, 0 directional */
    NACRE_VEC3 color;        /* linear rgb, colour x intensity */
    float pad0;              /* std140 rounds the struct up to 16 bytes */
};

/* One spherical-harmonic coefficient, 16 bytes in std140. */
struct GpuEnvCoef {
    NACRE_VEC3 c;
    float pad;
};

/* Shadow maps (engine/gpu/pass_shadow.c, shaders/shadow.glsl): their side in texels, and the
 * normal offset and depth bias in shadow-map texels (world size at the receiver). */
#define NACRE_SHADOW_SIZE 1024
#define NACRE_SHADOW_NORMAL_OFFSET 1.5
#define NACRE_SHADOW_DEPTH_BIAS 1.0
/* A point light's faces see a little past 90 degrees (tan of the half angle), so the filter's
 * taps near a face's edge still fall inside it. */
#define NACRE_SHADOW_CUBE_SPAN 1.05

/* One shadow-casting light's map, 16 bytes in std140: which layers, how large a texel is, and
 * the depth range its projection maps to 0..1 (linear for a directional light). */
struct GpuShadow {
    NACRE_INT layer;         /* first array layer (point lights: +X, -X, +Y, -Y, +Z, -Z after it) */
    float texel_m;           /* directional: a texel's side in metres; point: at 1 m along the axis */
    float near_m, far_m;     /* the projection's depth range */
};

/* Per frame, std140. Lights past the frame's count are zero and never read. */
struct FrameBlock {
    NACRE_MAT4 view_proj;
    GpuLight lights[NACRE_MAX_LIGHTS];
    NACRE_VEC3 eye;          /* world eye position */
    float spec_strength;     /* k_s */
    NACRE_VEC3 ambient;      /* A, linear rgb */
    float spec_power;        /* p */
    NACRE_VEC2 density_mean; /* the mesh's mean metres per UV (u, v) */
    float spec_roughness;    /* GGX perceptual roughness */
    float spec_metallic;     /* GGX metallic */
    NACRE_VEC3 emission;     /* the outer surface's unlit light, linear rgb (NACRE_SURFACE_EMISSION) */
    float occlusion_strength; /* NACRE_SURFACE_OCCLUSION_MAP: ambient x (1 + strength (map - 1)) */
    NACRE_INT emission_map;  /* the surface's maps: array layers, -1 when none (NACRE_SURFACE_*_MAP) */
    NACRE_INT occlusion_map;
    NACRE_INT mr_map;
    float pad1;
    /* The environment's irradiance, 9 SH coefficients (nacre/image.h's convention), rgb each in
     * a 16-byte slot; all zero without an environment. */
    GpuEnvCoef env_sh[NACRE_ENV_SH];
    /* Shadow maps (NACRE_SC_SHADOWS): per light, and the light-space view-projection of every
     * map layer; zero without shadows. */
    GpuShadow shadows[NACRE_MAX_LIGHTS];
    NACRE_MAT4 shadow_vp[6 * NACRE_MAX_LIGHTS];
    /* Its specular part (NACRE_SURFACE_ENV_SPECULAR): the prefiltered radiance's scale and its
     * turn about +Y in turns (degrees / 360). */
    float env_intensity;
    float env_turns;
    float pad2;
    float pad3;
};

/* Per layer, std430 (docs/technique.md, section 2). First what params.c derives from several
 * keys (map indices are array layers, -1 when the layer has none), laid out here; then one slot
 * per GPU row of nacre/material_keys.def, named by its field: every per-channel number first, as
 * a vec3 padded to 16 bytes, then every scalar. That order keeps each vec3 on a 16-byte boundary,
 * so the C layout (vec3 12 bytes, 4-aligned) is std430's; the asserts below hold it there and
 * tests/test_variant.c compares every offset with the compiled shaders'. */
#define NACRE_GPU_VEC3_GPU_F3(f) NACRE_VEC3 f; float f##_pad;
#define NACRE_GPU_VEC3_GPU_F1(f)
#define NACRE_GPU_SCALAR_GPU_F3(f)
#define NACRE_GPU_SCALAR_GPU_F1(f) float f;
#define NACRE_GPU_VEC3_NO_GPU(shape, f)
#define NACRE_GPU_SCALAR_NO_GPU(shape, f)
#define NACRE_GPU_VEC3_GPU(shape, f) NACRE_GPU_VEC3_GPU_##shape(f)
#define NACRE_GPU_SCALAR_GPU(shape, f) NACRE_GPU_SCALAR_GPU_##shape(f)
struct GpuLayer {
    NACRE_ALIGN16 NACRE_VEC3 light_radius; /* R_k per channel, cumulative light blur radius (m) */
    float exponent;          /* e_k, view attenuation */
    NACRE_INT base_map;
    NACRE_INT opacity_map;
    NACRE_UINT opacity_from_base; /* 1: opacity is the base map's alpha */
    NACRE_INT normal_map;
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    NACRE_GPU_VEC3_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    NACRE_GPU_SCALAR_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
    NACRE_UINT sampling; /* NACRE_SAMPLER_* bits of the layer's maps (params.c from four keys) */
};

/* Push constants, 32 bytes, shared by the compute passes. */
struct PassPush {
    NACRE_INT layer;         /* destination layer (propagate) */
    NACRE_INT size;          /* light map size in texels */
    NACRE_INT flags;         /* propagate: 1 = every radius 0 (copy with shadowing only) */
    float pad0;
    NACRE_VEC3 radius_m;     /* propagate: r_k per channel, blur radius in metres */
    float pad1;
};

/* The skin pass (skin.comp, engine/gpu/skin.c): a set of its own. The file's vertices before their
 * morphs and skins, their morph deltas and the map to the mesh's vertices stay on the GPU; a frame
 * uploads the palette (matrices) and the morph weights; the pass writes the posed positions,
 * normals and tangents into the object's vertex buffer (nacre_vertex, NACRE_SKIN_VTX_* floats). */
#define NACRE_SKIN_B_SOURCE 0   /* storage GpuSkinVertex[]: per file vertex (io.h's rig vertex) */
#define NACRE_SKIN_B_DELTAS 1   /* storage GpuSkinDelta[] */
#define NACRE_SKIN_B_MAP 2      /* storage GpuSkinOut[]: per mesh vertex */
#define NACRE_SKIN_B_PALETTE 3  /* storage mat4[]: slot 0 the identity, then each instance's */
#define NACRE_SKIN_B_WEIGHTS 4  /* storage float[]: the morph weights */
#define NACRE_SKIN_B_VERTICES 5 /* storage float[]: the vertex buffer, written */
#define NACRE_SKIN_B_COUNT 6
#define NACRE_SKIN_GROUP 64     /* invocations per workgroup, one mesh vertex each */
#define NACRE_SKIN_VTX_FLOATS 26 /* sizeof(nacre_vertex) / 4 */
#define NACRE_SKIN_VTX_POSITION 0
#define NACRE_SKIN_VTX_NORMAL 3
#define NACRE_SKIN_VTX_TANGENT 8
#define NACRE_SKIN_SKINNED 1u   /* io.h's NACRE_IO_RIG_SKINNED */
#define NACRE_SKIN_FLAT 2u      /* io.h's NACRE_IO_RIG_FLAT */
#define NACRE_SKIN_DIRECT 0u    /* GpuSkinOut.src[3]: the file vertex src[0] */
#define NACRE_SKIN_SKIRT 1u     /* the blend of mesh vertices src[0..2] by w[0..2] (uv_skirt.c) */
#define NACRE_SKIN_KEEP 2u      /* a vertex no triangle uses: left as it is */

struct GpuSkinVertex {
    float position[4];        /* xyz before morphs and skin, in its primitive's space */
    float normal[4];          /* xyz (0 where FLAT) */
    float tangent[4];         /* xyzw */
    float weight[4];          /* of slot[0..3], summing to 1 */
    NACRE_UINT slot[4];       /* palette matrices blended */
    NACRE_UINT delta_first, delta_count, weight_first, flags;
    NACRE_UINT face[4];       /* FLAT: the face's corners (file vertices, file order) */
};

struct GpuSkinDelta {
    float position[3], normal[3], tangent[3];
};

struct GpuSkinOut {
    NACRE_UINT src[4];        /* [3]: NACRE_SKIN_DIRECT, _SKIRT or _KEEP */
    float w[4];               /* SKIRT: the weights of src[0..2] */
    float rest_tangent[4];    /* the mesh's own (made where the file has none), for Gram-Schmidt */
};

struct SkinPush {
    NACRE_UINT vertex_count;  /* of the mesh */
    NACRE_UINT file_tangents; /* 1: the file's tangents posed; 0: the rest tangent made normal to the normal */
    NACRE_UINT mirrored;      /* 1: a scene placement with a negative determinant (in the palette) */
    NACRE_UINT pad0;
};

#ifndef VULKAN
/* The offsets glslc gives these blocks; a change here must change the shaders' view too. */
#define NACRE_GPU_AT(type, field, offset) \
    _Static_assert(offsetof(struct type, field) == (offset), #type "." #field " must be at " #offset)
NACRE_GPU_AT(GpuLight, pos_dir, 0);
NACRE_GPU_AT(GpuLight, is_point, 12);
NACRE_GPU_AT(GpuLight, color, 16);
NACRE_GPU_AT(GpuLight, pad0, 28);
_Static_assert(sizeof(struct GpuLight) == 32, "GpuLight is 32 bytes in std140");
NACRE_GPU_AT(FrameBlock, view_proj, 0);
NACRE_GPU_AT(FrameBlock, lights, 64);
NACRE_GPU_AT(FrameBlock, eye, 64 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, spec_strength, 76 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, ambient, 80 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, spec_power, 92 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, density_mean, 96 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, spec_roughness, 104 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, spec_metallic, 108 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, emission, 112 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, occlusion_strength, 124 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, emission_map, 128 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, occlusion_map, 132 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, mr_map, 136 + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, env_sh, 144 + 32 * NACRE_MAX_LIGHTS);
_Static_assert(sizeof(struct GpuEnvCoef) == 16, "GpuEnvCoef is 16 bytes in std140");
NACRE_GPU_AT(FrameBlock, shadows, 144 + 16 * NACRE_ENV_SH + 32 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, shadow_vp, 144 + 16 * NACRE_ENV_SH + 48 * NACRE_MAX_LIGHTS);
NACRE_GPU_AT(FrameBlock, env_intensity, 144 + 16 * NACRE_ENV_SH + 48 * NACRE_MAX_LIGHTS + 6 * 64 * NACRE_MAX_LIGHTS);
_Static_assert(sizeof(struct GpuShadow) == 16, "GpuShadow is 16 bytes in std140");
_Static_assert(sizeof(struct FrameBlock) == 160 + 16 * NACRE_ENV_SH + 48 * NACRE_MAX_LIGHTS + 6 * 64 * NACRE_MAX_LIGHTS,
               "FrameBlock size (std140)");
NACRE_GPU_AT(GpuLayer, light_radius, 0);
NACRE_GPU_AT(GpuLayer, exponent, 12);
NACRE_GPU_AT(GpuLayer, base_map, 16);
NACRE_GPU_AT(GpuLayer, opacity_map, 20);
NACRE_GPU_AT(GpuLayer, opacity_from_base, 24);
NACRE_GPU_AT(GpuLayer, normal_map, 28);
/* The key slots: a vec3 where std430 puts one, and a stride that is the struct's size. */
#define NACRE_GPU_ALIGNED_F3(f) \
    _Static_assert(offsetof(struct GpuLayer, f) % 16 == 0, "GpuLayer." #f " must start a 16-byte slot");
#define NACRE_GPU_ALIGNED_F1(f)
#define NACRE_GPU_ALIGNED_GPU(shape, f) NACRE_GPU_ALIGNED_##shape(f)
#define NACRE_GPU_ALIGNED_NO_GPU(shape, f)
#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    NACRE_GPU_ALIGNED_##gpu(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
#undef NACRE_GPU_ALIGNED_F3
#undef NACRE_GPU_ALIGNED_F1
#undef NACRE_GPU_ALIGNED_GPU
#undef NACRE_GPU_ALIGNED_NO_GPU
_Static_assert(sizeof(struct GpuLayer) % 16 == 0, "GpuLayer's size is its std430 array stride");
NACRE_GPU_AT(PassPush, layer, 0);
NACRE_GPU_AT(PassPush, size, 4);
NACRE_GPU_AT(PassPush, flags, 8);
NACRE_GPU_AT(PassPush, radius_m, 16);
_Static_assert(sizeof(struct PassPush) == 32, "PassPush is 32 bytes");
_Static_assert(sizeof(struct GpuSkinVertex) == 112, "GpuSkinVertex is 112 bytes in std430");
NACRE_GPU_AT(GpuSkinVertex, slot, 64);
NACRE_GPU_AT(GpuSkinVertex, face, 96);
_Static_assert(sizeof(struct GpuSkinDelta) == 36, "GpuSkinDelta is 36 bytes in std430");
_Static_assert(sizeof(struct GpuSkinOut) == 48, "GpuSkinOut is 48 bytes in std430");
_Static_assert(sizeof(struct SkinPush) == 16, "SkinPush is 16 bytes");
/* A new id needs its place in NACRE_SC_COUNT's definition, nacre_variant_key_make (engine/gpu/variant.c) and docs/technique.md. */
_Static_assert(NACRE_SC_COUNT == 26, "specialization constant ids 0..25");
#undef NACRE_GPU_AT
#endif

#endif
