/* Internal: pipeline variants as plain data. Which program a pass runs and which of the
 * specialization constants and attachment formats its pipeline is keyed by; no Vulkan calls,
 * so CPU tests link it (the nacre_variant object library) without a device. */
#ifndef NACRE_VARIANT_H
#define NACRE_VARIANT_H

#include "internal.h"

/* One row of shaders/programs.def. */
typedef struct nacre_program_info {
    const char *name;    /* in stats strings */
    nacre_module first;  /* compute module, or vertex module */
    nacre_module second; /* fragment module; NACRE_MOD_none for compute */
    bool depth;          /* graphics: depth test and write, back faces culled */
    nacre_program f32;   /* used instead when the light maps are rgba32f */
} nacre_program_info;

/* NULL for a value outside the enum. */
const nacre_program_info *nacre_program_get(nacre_program p);

/* The render targets a renderer's pipelines draw into (VkFormat values). */
typedef struct nacre_variant_targets {
    uint32_t lm_format;    /* light maps and stretch map: rgba16f or rgba32f */
    uint32_t color_format; /* the fragment composite's colour attachment */
    uint32_t gbuf_format;  /* each of the three G-buffer attachments */
    uint32_t gbuf_lm_uv_format, gbuf_lm_frame_format; /* the two more with an own light-map UV */
    bool stretch;          /* the light-map pass also writes the stretch map */
    uint32_t depth_format; /* the camera passes' depth attachment; 0: D32_SFLOAT (nacre's own) */
    uint32_t gbuf_color_format; /* the one more with vertex colours (NACRE_SURFACE_VERTEX_COLOR) */
    bool lm_depth; /* the light-map raster has a depth target: the conservative pass's (conservative.h) */
} nacre_variant_targets;

/* `prog`, or the program that replaces it for the light-map format (programs.def's f32). */
nacre_program nacre_variant_program(nacre_program prog, uint32_t lm_format);

/* The pipeline key of `prog` (after nacre_variant_program) for a material's specialization
 * constants `spec`: only the constants the program reads, so materials that differ in other
 * ways share pipelines through the context cache (tests/test_variant.c checks this against
 * each program's SPIR-V). */
nacre_variant_key nacre_variant_key_make(const uint32_t spec[NACRE_SPEC_COUNT], nacre_program prog,
                                         const nacre_variant_targets *t);

#endif
