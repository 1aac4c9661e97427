/* nacre phys: the physical reference through Blender Cycles (docs/physics.md). The CLI command
 * (tools/cli/cli_phys.c) puts these together: the scene description the Blender script reads
 * (scene.c), the cache key over every input (hash.c), the cache itself (cache.c) and the
 * Blender process (blender.c). */
#ifndef NACRE_PHYS_H
#define NACRE_PHYS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "nacre/nacre.h"

/* Fills *err (when non-NULL) with code and the message; returns false, for `return phys_fail(...)`. */
bool phys_fail(nacre_error *err, nacre_result code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* The media between the first and the last sheet, top down: each homogeneous, with scattering and
 * absorption per mm for r, g and b (Cycles takes them per metre), Henyey-Greenstein anisotropy g,
 * and a thickness (mm) from where the one above ends; the last one reaches the deepest sheet
 * (thickness 0). Two stand for epidermis over dermis. count 0: vacuum. */
#define PHYS_MEDIA_MAX 4
typedef struct phys_slab {
    float scatter[3], absorb[3];
    float g;
    float thickness_mm;
} phys_slab;
typedef struct phys_medium {
    int count;
    phys_slab slab[PHYS_MEDIA_MAX];
} phys_medium;
/* The command-line form: "S,A[,G]" for one medium; media top down joined by ";", each but the
 * last ending "@T" (its thickness in mm). S and A are each a number or R/G/B, >= 0, -1 < G < 1. */
#define PHYS_MEDIUM_SYNTAX                                                                          \
    "SCATTER,ABSORB[,G][@THICKNESS];...: per mm, each a number or R/G/B, >= 0, -1 < G < 1; media " \
    "top down, each but the last with its thickness in mm"
bool phys_medium_parse(const char *s, phys_medium *out);
/* Whether any medium scatters or absorbs. */
bool phys_medium_on(const phys_medium *m);
/* The same form back ("0.74/0.88/1.01,0.032/0.17/0.48,0"), for options strings and reports. */
void phys_medium_text(const phys_medium *m, char *buf, size_t len);

/* The reference's pixel filter (docs/physics.md, section 5). BOX (the default) averages each
 * pixel over its whole square, Cycles' box filter: the footprint of nacre's supersampling at
 * PHYS_BOX_AA samples per pixel (its 4 x 4 grid, box-resolved), so the two are compared at one
 * filter. POINT puts every sample within 0.01 px of the pixel centre, where nacre's rasterizer
 * samples at one sample per pixel: silhouettes pixel for pixel, no partial coverage. */
typedef enum phys_filter { PHYS_FILTER_BOX = 0, PHYS_FILTER_POINT = 1 } phys_filter;
#define PHYS_BOX_AA 16
/* nacre's samples per pixel at the same filter (nacre_renderer_desc.samples, render --aa). */
int phys_filter_aa(phys_filter f);
/* "box" or "point" (also the scene JSON's "pixel_filter"); from_name false on anything else. */
const char *phys_filter_name(phys_filter f);
bool phys_filter_from_name(const char *s, phys_filter *out);

/* What the physical scene needs besides the material, mesh and frame. */
typedef struct phys_settings {
    int width, height;
    phys_filter filter;
    int start_samples, max_samples; /* the first round's samples; the cap on the doubling */
    double tolerance;               /* stop when the RMS change of a doubling falls under it */
    phys_medium medium;
    /* --env: an equirectangular image on Cycles' world (NULL: none), nacre's intensity and
     * rotation (docs/physics.md, "Environment"); with env_background the camera sees it too. */
    const char *env_path;
    double env_intensity, env_rotation;
    bool env_background;
    /* --truth: the continuous-medium ground truth (docs/physics.md, section 11): every layer but
     * the deepest an absorbing film in the medium instead of a reflecting sheet, under the
     * material's ior, with bounces enough for diffusion (PHYS_TRUTH_BOUNCES). */
    bool truth;
    /* --ground: a plain diffuse floor under the object (phys_ground_of). */
    bool ground;
} phys_settings;
/* Bounces of every kind in the ground truth: a dermis of reduced albedo 0.99 needs several
 * hundred scattering events (docs/physics.md, section 11: measured). */
#define PHYS_TRUTH_BOUNCES 1024

/* A curved mesh's offsets (docs/physics.md, section 1): sheet k is each vertex moved by
 * -z_k dir[vertex], dir being its position's direction (the same for every vertex welded there:
 * d.n_i = 1 for each normal n_i met there), so faces meeting at a crease stay joined. */
typedef struct phys_offsets {
    double (*dir)[3];        /* per vertex */
    bool closed;             /* every edge between welded positions has exactly two triangles */
    uint32_t *boundary;      /* the other edges' vertex pairs, in their triangle's order */
    uint32_t boundary_count; /* pairs */
    double max_len;          /* the largest |d| (1 where smooth, sqrt 2 on a cube's edge) */
    double max_curvature;    /* the largest rate an edge shrinks per unit depth (1/m; 1/R on a sphere) */
    uint32_t max_len_vertex, max_curvature_vertex; /* where (for messages) */
} phys_offsets;
bool phys_offsets_build(const nacre_mesh *mesh, phys_offsets *out, nacre_error *err);
void phys_offsets_free(phys_offsets *o);
/* The fold limits: the deepest sheet at most this fraction of the smallest radius of curvature
 * (1 / max_curvature), and |d| at most this (normals up to 120 degrees apart at a crease). */
#define PHYS_FOLD_FRACTION 0.5
#define PHYS_MITRE_MAX 2.0

/* The scene as JSON for tools/phys/nacre_phys.py: camera (from nacre_camera_eval, so it is
 * nacre's), lights, ambient, the mesh and one sheet per layer, specular, medium, bounces and
 * convergence. Refuses (NACRE_ERROR_UNSUPPORTED, a message saying why) what it cannot stand for
 * yet: a curved mesh deeper than its fold limits, glTF texture names. Returns a malloc'd string or NULL. */
char *phys_scene_json(const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *fd,
                      const phys_settings *s, nacre_error *err);

/* s as a JSON string, quoted and escaped. */
void phys_json_string(FILE *f, const char *s);

/* --ground (docs/physics.md, "Ground"): a square of side PHYS_GROUND_SIDE times the mesh's
 * bounding radius (half its bounds' diagonal), level (+Y up), centred under the bounds' centre,
 * PHYS_GROUND_GAP radii below their bottom, a Lambertian of albedo PHYS_GROUND_ALBEDO lit by the
 * same sun and world as the object. */
#define PHYS_GROUND_SIDE 6.0
#define PHYS_GROUND_GAP 0.01
#define PHYS_GROUND_ALBEDO 0.5
typedef struct phys_ground {
    double centre[3]; /* metres, on its top face */
    double side;      /* metres */
    double albedo;
} phys_ground;
void phys_ground_of(const nacre_mesh *mesh, phys_ground *g);
/* The scene JSON's "ground" entry (one line, with its trailing comma). */
void phys_ground_json(FILE *f, const nacre_mesh *mesh);
/* nacre's side of the same physical scene (--scene-out): a nacre scene file (docs/scenes.md) at
 * path holding the mesh with the material, with s->ground the built-in plane as the ground under
 * a one-layer material of its albedo (written beside it, PATH-ground.json, with the material's
 * ambient), a camera placed where phys's is, the same lights and environment. Both atomically;
 * false (err set) when a path cannot be resolved or written. */
bool phys_nacre_scene_write(const char *path, const char *material_path, const char *mesh_name,
                            const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *fd,
                            const phys_settings *s, nacre_error *err);

/* 64-bit FNV-1a, chained: start from PHYS_HASH_SEED. */
#define PHYS_HASH_SEED 0xcbf29ce484222325ull
uint64_t phys_hash_bytes(uint64_t h, const void *data, size_t len);
/* The file's length and bytes; false when it cannot be read. */
bool phys_hash_file(uint64_t *h, const char *path);
/* The cache key: the material file, each texture it names, the scene JSON (mesh, view, light,
 * size, convergence), and the Blender script. false (err set) when a file cannot be read. */
bool phys_cache_key(const nacre_material *m, const char *scene_json, const char *script, const char *env, char key[17],
                    nacre_error *err);

/* A converged result: the image and how it was reached. */
typedef struct phys_result {
    nacre_image image;
    int samples;
    double change, seconds;
} phys_result;
/* The reference's own noise as a mean square per covered pixel and channel: its last change
 * (the RMS over every pixel of half the difference of two equal, independent halves, which is
 * the noise left in their mean) over the pixels it covers (alpha > 0: the transparent rest is
 * exactly 0). An RMSE against it holds this in quadrature; sqrt(RMSE^2 - noise) estimates the
 * error against the converged reference (docs/physics.md, section 13). 0 without coverage. */
double phys_noise_ms(const phys_result *r);

/* The cache directory: `dir` when given, else $XDG_CACHE_HOME/nacre/phys, else
 * $HOME/.cache/nacre/phys; created when missing. false (err set) when it cannot be. */
bool phys_cache_dir(const char *dir, char *out, size_t len, nacre_error *err);
/* KEY.f32 (raw float RGBA, row 0 on top) and KEY.txt ("nacre-phys 1 W H SAMPLES CHANGE
 * SECONDS") under dir: true with *r filled when both are there and agree in size. */
bool phys_cache_load(const char *dir, const char *key, int width, int height, phys_result *r);
/* Moves the script's raw image `raw` into the cache as KEY.f32 and writes KEY.txt after it
 * (atomically, so a reader sees a whole entry or none), then loads it into *r. */
bool phys_cache_store(const char *dir, const char *key, const char *raw, int width, int height, int samples,
                      double change, double seconds, phys_result *r, nacre_error *err);

/* The Blender executable: `given` (a path) when set, else $NACRE_BLENDER, else "blender" on
 * $PATH. false (err says how to install it) when there is none. */
bool phys_blender_find(const char *given, char *out, size_t len, nacre_error *err);
/* Called for each round the script reports. */
typedef void (*phys_progress_fn)(void *user, int samples, double change, double seconds);
/* Runs `blender -b --factory-startup --python SCRIPT -- SCENE OUT` and waits. Its output is read
 * line by line: the script's "nacre-phys: progress ..." lines go to `progress`, "done" fills
 * samples, change and seconds; anything else is kept so that a failure (an exit status other
 * than 0, or no "done") quotes its last lines in err. */
bool phys_blender_run(const char *blender, const char *script, const char *scene_path, const char *out_path,
                      phys_progress_fn progress, void *user, int *samples, double *change, double *seconds,
                      nacre_error *err);

/* Where and how a reference is made: the cache directory (NULL: phys_cache_dir's default), the
 * Blender executable (NULL: found as phys_blender_find does) and a progress callback (may be
 * NULL). */
typedef struct phys_run {
    const char *cache, *blender;
    phys_progress_fn progress;
    void *user;
} phys_run;
/* The script: $NACRE_PHYS_SCRIPT, else the source tree's, else the installed one. */
const char *phys_script_path(void);
/* The converged reference of material m on mesh in frame fd: from the cache when it is there
 * (no Blender needed; *cached true), else rendered by Blender into the cache. key (17 chars) gets
 * the cache key when non-NULL. false with err set on any failure (the scene refused, no
 * Blender, Blender failing, the cache not writable). */
bool phys_reference(const nacre_material *m, const nacre_mesh *mesh, const nacre_frame_desc *fd,
                    const phys_settings *s, const phys_run *run, phys_result *r, bool *cached, char *key,
                    nacre_error *err);

#endif
