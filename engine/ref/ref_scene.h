/* Internal to the reference (engine/ref): the scene every pass reads, as nacre_ref_render (ref.c)
 * sets it up: per-layer parameters, lights, camera, the material maps, the BVH and the disc
 * table. Data only; nothing here calls a pass. */
#ifndef NACRE_REF_SCENE_H
#define NACRE_REF_SCENE_H

#include <stdbool.h>

#include "nacre/nacre.h"
#include "params.h"
#include "ref_bvh.h"
#include "ref_disc.h"
#include "ref_tex.h"
#include "shared.h"

/* A layer's parameters, computed by engine/params/params.c for the renderer as well. */
typedef nacre_layer_params ref_layer;

typedef struct ref_light {
    bool point;
    double v[3];     /* unit direction to the light, or the position */
    double color[3]; /* colour x intensity */
} ref_light;

typedef struct ref_scene {
    const nacre_material *m;
    const nacre_mesh *mesh;
    int width, height, L;
    nacre_lighting lighting;
    bool shadowing, specular, interreflection;
    double spec_strength, spec_power, ambient[3], density_mean[2];
    float env_sh[NACRE_ENV_SH][3]; /* the frame's environment (zero: none), nacre/image.h's terms */
    /* Its specular part (NULL: none) as the renderer reads it: the same map and table. */
    const nacre_env_specular *env_spec;
    float *env_dfg;
    double env_intensity, env_rotation;
    bool ggx;                            /* "specular" "model": "ggx" (then `specular` is false) */
    double spec_roughness, spec_metallic, emission[3], occlusion_strength;
    int surface_map[3];                  /* the surface's maps in base, opacity, normal (-1: none) */
    ref_layer layers[NACRE_MAX_LAYERS];
    ref_tex base, opacity, normal;
    double inv_view_proj[16], eye[3];
    int light_count;
    ref_light lights[NACRE_MAX_LIGHTS];
    /* Bit i: light i casts shadows (the renderer's rule: on unless "shadows" is off, on a mesh
     * that can shadow itself); traced as rays through the BVH from `shadow_eps` off the surface
     * to `shadow_far` for a directional light. */
    uint32_t shadow_mask;
    double shadow_eps, shadow_far;
    unsigned long shadow_id; /* this setup's number: the rays' per-thread cache is keyed by it */
    ref_bvh bvh;
    ref_disc_table disc;
    double tol;
} ref_scene;

#endif
