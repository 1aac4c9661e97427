/* Internal: the converged CPU reference renderer (nacre/ref.h), shared by the files of
 * engine/ref/. Everything is double precision; nothing here touches Vulkan. */
#ifndef NACRE_REF_INTERNAL_H
#define NACRE_REF_INTERNAL_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "nacre/ref.h"
#include "params.h"
#include "shared.h"

/* ---- material maps (ref_tex.c) ------------------------------------------------------------ */

/* One kind of map (base, opacity or normal) as the GPU holds it: every file of the kind resized
 * to the largest among them, one array layer per file. Texels are decoded to linear doubles; the
 * summed-area table makes a box average over any footprint O(1). */
typedef struct ref_tex {
    int w, h, layers, channels;
    double *texels; /* layers x h x w x channels */
    double *sat;    /* layers x (h+1) x (w+1) x channels: sum of texels [0,x) x [0,y) */
} ref_tex;

typedef enum ref_kind { REF_KIND_BASE, REF_KIND_OPACITY, REF_KIND_NORMAL } ref_kind;

/* Loads the kind's files in layer order (each once), fills index[k] (-1: layer k has none). */
nacre_result ref_tex_load(ref_tex *t, ref_kind kind, const nacre_material *m, int index[NACRE_MAX_LAYERS],
                          nacre_error *err);
void ref_tex_free(ref_tex *t);
/* Bilinear reconstruction at (u, v), REPEAT, like the GPU's mip-0 lookup. */
void ref_tex_bilinear(const ref_tex *t, int layer, double u, double v, double *out);
/* Mean of the bilinear reconstruction over the square of `side` texels centred at (u, v),
 * REPEAT: the converged form of a mip lookup at lod log2(side). side 0 is the bilinear value. */
void ref_tex_box(const ref_tex *t, int layer, double u, double v, double side, double *out);

/* ---- ray casting (ref_bvh.c) -------------------------------------------------------------- */

typedef struct ref_bvh_node {
    double lo[3], hi[3];
    int32_t first; /* leaf: first index into tris; inner: left child (right = first + 1) */
    int32_t count; /* > 0: leaf */
} ref_bvh_node;

typedef struct ref_bvh {
    const nacre_mesh *mesh;
    ref_bvh_node *nodes;
    uint32_t *tris;
    int node_count;
} ref_bvh;

nacre_result ref_bvh_build(ref_bvh *b, const nacre_mesh *mesh, nacre_error *err);
void ref_bvh_free(ref_bvh *b);
/* Closest front-facing (counter-clockwise seen from the ray's origin) triangle hit by o + t d,
 * t in [0, 1]; equal depths go to the lower triangle index, like a LESS depth test in draw
 * order. Returns the triangle or -1, with t and the barycentrics of its vertices 1 and 2. */
int64_t ref_bvh_hit(const ref_bvh *b, const double o[3], const double d[3], double *t, double *b1, double *b2);

/* ---- disc integrals (ref_disc.c) ---------------------------------------------------------- */

/* Level l samples the unit disc at the midpoints of 2^l x 6*2^l equal-area polar cells. */
#define REF_DISC_LEVELS 8
#define REF_DISC_MAX_CHANNELS 8

typedef struct ref_disc_table {
    double *pts; /* x, y pairs of every level, level after level */
    size_t first[REF_DISC_LEVELS + 1];
} ref_disc_table;

typedef struct ref_counters {
    uint64_t integrals, samples, unconverged;
} ref_counters;

/* Integrand at point (px, py) of the unit disc; writes `channels` values. */
typedef void (*ref_disc_fn)(const void *ctx, double px, double py, double *out);

nacre_result ref_disc_table_init(ref_disc_table *t, nacre_error *err);
void ref_disc_table_free(ref_disc_table *t);
/* Mean of fn over the unit disc, refined level by level until no channel changes by more than
 * tol. `extent` is the disc's radius in units of the integrand's finest detail (texels), which
 * picks the first level. With ratio >= 0, channel `ratio` is a weight and the other channels
 * are compared after dividing by it (coverage-normalized blurs). */
void ref_disc_mean(const ref_disc_table *t, ref_disc_fn fn, const void *ctx, int channels, int ratio, double extent,
                   double tol, double *out, ref_counters *cnt);

/* ---- threads and progress (ref_pool.c) ---------------------------------------------------- */

typedef struct ref_pool {
    int threads;
    nacre_ref_progress_fn progress;
    void *progress_user;
    uint64_t total_units;
    atomic_uint_fast64_t done_units;
    atomic_bool cancel;
} ref_pool;

typedef void (*ref_item_fn)(void *ctx, int item, int thread);
/* Runs fn(ctx, i, thread) for i in [0, n) on the pool's threads (items claimed in order, each
 * writing only its own outputs, so the result does not depend on the thread count). Item i
 * adds units[i] (or `unit` when units is NULL) to the progress count, which the calling thread
 * reports. Returns false when the progress callback cancelled. */
bool ref_pool_run(ref_pool *p, int n, ref_item_fn fn, void *ctx, const uint64_t *units, uint64_t unit);
void ref_pool_report(ref_pool *p);

/* ---- the scene: material, mesh, frame, maps (ref.c) --------------------------------------- */

/* A layer's parameters, computed by engine/src/params.c for the renderer as well. */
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
    bool shadowing, specular;
    double spec_strength, spec_power, ambient[3], density_mean[2];
    ref_layer layers[NACRE_MAX_LAYERS];
    ref_tex base, opacity, normal;
    double inv_view_proj[16], eye[3];
    int light_count;
    ref_light lights[NACRE_MAX_LIGHTS];
    ref_bvh bvh;
    ref_disc_table disc;
    double tol;
} ref_scene;

/* ---- per-pixel shading (ref_shade.c) ------------------------------------------------------ */

typedef struct ref_surface {
    double uv[2], P[3];
    double N[3], T[3], B[3];
    double density[2];
    double footprint;
} ref_surface;

/* State of one pixel while the layers are composited one after another. */
typedef struct ref_pixel {
    bool hit;
    ref_surface s;
    double Vw[3], V[3], N0w[3], mu;
    double Tv[3];          /* transmission vector (x, y, clamped z) */
    double uv[2], travelled;
    double view_t, light_t[3], colour[3];
} ref_pixel;

typedef struct ref_lightmaps ref_lightmaps;

double ref_dot(const double a[3], const double b[3]);
void ref_safe_normalize(const double v[3], const double fallback[3], double out[3]);
double ref_sat(double x);
/* Ambient excluded: sum over lights of colour x falloff x max(N.L, 0), clamped to 60000. */
void ref_direct_light(const ref_scene *sc, const double Nw[3], const double P[3], double out[3]);
/* Tangent-space normal of layer k's map at uv, box-filtered over `side` normal-map texels. */
void ref_layer_normal(const ref_scene *sc, int k, double u, double v, double side, double n[3]);
void ref_to_world(const ref_surface *s, const double n[3], double out[3]);

/* Casts the pixel's ray and sets up the state before layer 0. */
void ref_pixel_init(const ref_scene *sc, int x, int y, ref_pixel *px);
/* The parallax step into layer k (k >= 1), and the bend an inner normal map makes after it. */
void ref_pixel_enter(const ref_scene *sc, ref_pixel *px, int k);
void ref_pixel_bend(const ref_scene *sc, ref_pixel *px, int k);
/* Composites layer k (after ref_pixel_enter); lm is the light map of layer k (NULL outside
 * light-map mode or for k = 0). */
void ref_pixel_layer(const ref_scene *sc, ref_pixel *px, int k, const ref_lightmaps *lm, ref_counters *cnt);
/* Adds the specular term and writes rgba (0 where the ray missed). */
void ref_pixel_finish(const ref_scene *sc, const ref_pixel *px, float rgba[4]);

/* ---- light maps (ref_lightmap.c) ---------------------------------------------------------- */

struct ref_lightmaps {
    int S;           /* texels per side */
    int gutter;      /* dilation reach in texels */
    uint8_t *cov;    /* coverage after dilation, 0 or 1 (the same for every layer) */
    double *stretch; /* metres per UV (u, v) per texel; NULL when the mesh's density is uniform */
    double *prev;    /* light map k-1: rgb premultiplied by coverage */
    double *cur;     /* light map k */
    atomic_uint_least32_t *need; /* per layer, one bit per texel: read by the layers below or the composite */
    size_t words;                /* 32-bit words per layer of `need` */
};

/* Outer light map L_0 (raster in UV space, point-sampled per texel centre, then the gutter
 * dilation), into lm->prev. */
nacre_result ref_lightmap_outer(const ref_scene *sc, ref_lightmaps *lm, int size, ref_pool *pool, nacre_error *err);
/* Marks the texels that layers 1..L-1 need: those the composite reads, then, deepest first,
 * the support of each needed texel's disc in the layer above. */
bool ref_lightmap_mark(const ref_scene *sc, ref_lightmaps *lm, ref_pool *pool, ref_counters *cnt);
/* Light map k from k-1 (lm->prev) into lm->cur at the needed texels. */
bool ref_lightmap_propagate(const ref_scene *sc, ref_lightmaps *lm, int k, ref_pool *pool, ref_counters *cnts);
void ref_lightmap_free(ref_lightmaps *lm);
/* Bilinear, clamp-to-edge read of lm->cur: rgb and coverage. */
void ref_lightmap_sample(const ref_lightmaps *lm, double u, double v, double rgb[3], double *coverage);
/* Estimated work units of propagating layer k (for progress). */
uint64_t ref_lightmap_cost(const ref_scene *sc, const ref_lightmaps *lm, int k);

#endif
