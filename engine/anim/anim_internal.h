/* Internal to engine/anim, and read by the GPU skin pass (engine/gpu/skin.c): the state of a
 * nacre_anim (anim.c) and what the pass needs of it (anim_gpu.c). */
#ifndef NACRE_ANIM_INTERNAL_H
#define NACRE_ANIM_INTERNAL_H

#include <stdbool.h>

#include "io.h"
#include "nacre/anim.h"

/* A skirt vertex: w[0..2] of vertices v[0..2] (mesh vertices below the skirts). */
typedef struct skirt_src {
    uint32_t v[3];
    float w[3];
} skirt_src;

struct nacre_anim {
    uint32_t refs;                 /* holders: the loader's caller, each renderer object it is attached to */
    nacre_io_gltf_rig rig;
    nacre_io_gltf_node_pose *pose; /* scratch: the rest pose with a clip's values */
    float *weights;                /* the pose's weight arrays, one block */
    uint32_t vertex_count, tri_vertices; /* the mesh's; tri_vertices: those below the skirts */
    uint32_t *src;                 /* per mesh vertex below the skirts: its file vertex, or UINT32_MAX (unused) */
    skirt_src *skirt;              /* per skirt vertex (vertex_count - tri_vertices of them) */
    float *rest_tangent;           /* 4 per vertex: re-orthogonalised per frame where the file has none */
    bool placed;                   /* a scene object's: every pose placed by `placement` */
    double placement[16];          /* column-major */
    nacre_io_gltf_rig_gpu gpu;     /* for the GPU skin pass, made on first use (anim_gpu.c) */
    bool gpu_built;
};

/* Another holder (a renderer's skin pass); nacre_anim_destroy drops one, freeing with the last. */
nacre_anim *nacre_anim_retain(nacre_anim *a);
/* a->pose: the rest pose with clip c's channels at t. */
void nacre_anim_sample_pose(nacre_anim *a, uint32_t c, double t);

/* The rig as the GPU poses it (io.h), built on first use; fails where the pass cannot pose this
 * file (more than 4 joints on a vertex), and the CPU path (nacre_anim_pose) then serves. */
nacre_result nacre_anim_gpu(nacre_anim *a, const nacre_io_gltf_rig_gpu **out, nacre_error *err);
/* Whether the placement mirrors (the skin pass flips a skinned vertex's normal and handedness). */
bool nacre_anim_mirrored(const nacre_anim *a);
/* The palette of clip `clip` at t (placed, for a scene's object): a->gpu.slot_count matrices (16 floats, column-major) and
 * a->gpu.weight_count morph weights. */
nacre_result nacre_anim_palette(nacre_anim *a, uint32_t clip, double t, float *matrices, float *weights,
                                nacre_error *err);

#endif
