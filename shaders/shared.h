/* One header for C and GLSL: descriptor bindings, specialization constant ids, the frame
 * uniform block, the per-layer storage block and push constants. Never duplicate these. */
#ifndef NACRE_SHARED_H
#define NACRE_SHARED_H

#ifdef VULKAN
#define NACRE_VEC4 vec4
#define NACRE_MAT4 mat4
#define NACRE_UVEC4 uvec4
#else
#include <stdint.h>
typedef struct { float x, y, z, w; } nacre_gpu_vec4;
typedef struct { uint32_t x, y, z, w; } nacre_gpu_uvec4;
typedef struct { float m[16]; } nacre_gpu_mat4; /* column-major */
#define NACRE_VEC4 nacre_gpu_vec4
#define NACRE_MAT4 nacre_gpu_mat4
#define NACRE_UVEC4 nacre_gpu_uvec4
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
#define NACRE_B_COUNT 18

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
#define NACRE_SC_SPECULAR 9      /* 1: outer specular term on */
#define NACRE_SC_STRETCH 10      /* 1: non-uniform UV density, use the stretch map */
#define NACRE_SC_SHADOWING 11    /* 1: inter-layer shadowing in light propagation */
#define NACRE_SC_BLUR_BASE 12    /* 1: some layer blurs its base map (blur > 0 and depth > 0) */
#define NACRE_SC_LIGHTS 13       /* lights in the frame, 1..NACRE_MAX_GPU_LIGHTS: light loops unroll to it */
#define NACRE_SC_LM_UV 14        /* 1: light maps in a UV set of their own (nacre_vertex.lm_uv), not UV0 */

#define NACRE_MAX_GPU_LIGHTS 4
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

struct FrameBlock {
    NACRE_MAT4 view_proj;
    NACRE_VEC4 eye;              /* xyz world eye position */
    NACRE_VEC4 light_pos[NACRE_MAX_GPU_LIGHTS];   /* xyz dir-to-light or position; w 0 dir, 1 point */
    NACRE_VEC4 light_color[NACRE_MAX_GPU_LIGHTS]; /* rgb = colour x intensity */
    NACRE_VEC4 ambient;          /* rgb */
    NACRE_VEC4 density;          /* xy mean metres per UV; z lightmap size; w light count */
    NACRE_VEC4 spec;             /* x strength, y power */
    NACRE_VEC4 misc;             /* x blur_per_depth, y viewport w, z viewport h */
};

/* Per layer, std430. Map indices are array layers, -1 when the layer has none. */
struct GpuLayer {
    NACRE_VEC4 base;      /* rgb constant base (linear), w base map index */
    NACRE_VEC4 opacity;   /* x constant or scale, y opacity map index (-1: base alpha or const),
                             z 1 if from base alpha, w normal map index */
    NACRE_VEC4 tint;      /* rgb tint (linear), w blur scale */
    NACRE_VEC4 depth;     /* x depth below the layer above (m), y cumulative depth (m),
                             z view-attenuation exponent e_k, w normal strength */
    NACRE_VEC4 light;     /* x light-map blur radius (m) from layer k-1 to k,
                             y cumulative light blur radius (m) (root of summed squares) */
};

/* Push constants, 16 bytes, shared by the compute passes. */
struct PassPush {
    int layer;            /* destination layer (propagate) */
    int size;             /* light map size in texels */
    float radius_m;       /* blur radius in metres */
    int flags;            /* propagate: 1 = zero radius (copy with shadowing only) */
};

#endif
