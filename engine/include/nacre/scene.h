/* nacre/scene.h - scenes: several objects, each a mesh with its layered material.
 *
 * A scene file (docs/scenes.md; JSON with comments, errors as "file:line:col: message" like
 * material files) lists objects. An object names a mesh (a built-in name or a .gltf/.glb file
 * relative to the scene file) and either one material for all of it ("material") or one per glTF
 * material name ("materials"). Loading resolves everything into plain data the renderer takes:
 * one nacre_scene_object per (mesh file, glTF material) pair, with the glTF node transforms and
 * the object's own translate/rotate/scale applied to its vertices (world space, metres), its own
 * light-map UV (nacre/mesh.h) and a validated material. A glTF material that no file binds (by
 * name in "materials", or through the NACRE_materials_layered extension on the glTF material) is
 * drawn as a one-layer nacre material made from its own PBR base colour and normal map, so nothing
 * in the asset is dropped. Each object owns its material (a copy), with lightmap_size set from the
 * object's world area and texel density (below).
 *
 * Textures: a material layer may name a map of the glTF material it replaces, e.g.
 * "base": "gltf:baseColorTexture" (docs/scenes.md lists the names). The loader resolves such
 * names per object into `textures`: the image file the glTF refers to, or the encoded bytes of an
 * embedded image (.glb buffer view, data URI). The renderer looks a layer's path up there before
 * opening it as a file.
 */
#ifndef NACRE_SCENE_H
#define NACRE_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "nacre/nacre.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Limits of a scene file (errors past them name the limit). */
#define NACRE_SCENE_MAX_OBJECTS 256             /* entries of "objects" */
#define NACRE_SCENE_MAX_PARTS 1024              /* scene objects, after glTF files split by material */
#define NACRE_SCENE_MAX_TRIANGLES (1u << 24)    /* over all objects */
/* Light-map texels per metre when neither the scene nor the object says: the built-in sphere
 * (0.1 m radius) gets a 512 x 512 light map. An object's size is the power of two nearest to
 * sqrt(world area) x density, clamped to [NACRE_SCENE_LIGHTMAP_MIN, NACRE_SCENE_LIGHTMAP_MAX]. */
#define NACRE_SCENE_TEXEL_DENSITY 1400.0f
#define NACRE_SCENE_LIGHTMAP_MIN 64
#define NACRE_SCENE_LIGHTMAP_MAX 2048
/* The per-picture budget (nacre_scene_fit_lightmaps): the light maps of the objects at the
 * default density hold together at most this many texels per output pixel. */
#define NACRE_SCENE_TEXELS_PER_PIXEL 1.0

/* An image a material path resolves to on one object. */
typedef struct nacre_texture_source {
    char *name;          /* as the material writes it, e.g. "gltf:baseColorTexture" */
    char *path;          /* an image file, or NULL when the image is embedded */
    unsigned char *data; /* the encoded image (PNG, JPEG) when embedded; else NULL */
    size_t size;
} nacre_texture_source;

typedef struct nacre_scene_object {
    char *name;           /* "<mesh file base name>/<glTF material name>", or the mesh name */
    char *gltf_material;  /* the glTF material the object replaces, as a scene file binds it: its
                             name, or "#N" (its index) when it has none; NULL for built-in meshes */
    char *mesh_path;      /* the .gltf/.glb file, resolved; NULL for built-in meshes */
    int gltf_group;       /* the glTF material index of its primitives (-1: none), for nacre_anim_load_part */
    double placement[16]; /* the entry's transform (column-major), also for nacre_anim_load_part */
    nacre_mesh *mesh;     /* world space: node and object transforms applied */
    nacre_material *material;
    bool material_from_gltf; /* made from the glTF material's PBR values (no nacre file bound) */
    /* Light-map texels per metre (square root of world area); 0: the material's lightmap_size. */
    float texel_density;
    /* texel_density is the default (neither the entry nor the scene file sets it): a picture's
     * texel budget may lower it (nacre_scene_fit_lightmaps). */
    bool texel_budget;
    nacre_texture_source *textures;
    uint32_t texture_count;
    nacre_srcloc loc;     /* the object's entry in the scene file */
    uint32_t entry;       /* index of that entry in "objects" (a glTF file gives several objects) */
} nacre_scene_object;

typedef struct nacre_scene {
    char *path;
    nacre_scene_object *objects;
    uint32_t object_count;
    /* The scene's lights and camera: from the file, else the first glTF's KHR_lights_punctual
     * lights and first camera, else none (has_* false: the frame's own or nacre's defaults). */
    bool has_lights, has_camera;
    nacre_frame_desc frame;
    /* The file's "tonemap" and "exposure" (EV) for its PNGs (docs/lookdev.md); has_* false: the
     * tool's own (nacre render: neutral, 0). */
    bool has_tonemap, has_exposure;
    /* The file's "environment": its irradiance is in frame.env_sh, its prefiltered radiance in
     * env_specular, which frame.env_specular points at (docs/lookdev.md). */
    bool has_environment;
    nacre_env_specular env_specular;
    char *env_map;                 /* its file, resolved (for a background of it) */
    nacre_tonemap tonemap;
    float exposure;
    /* The file's "background" (kind and colour; ENV is the scene's environment, env_map) for its
     * renders, as nacre render --background; has_background false: the tool's own (transparent). */
    bool has_background;
    nacre_background background;
    float bounds_min[3], bounds_max[3]; /* of all objects */
    /* What was approximated or left out on the way (a spot light drawn as a point light, lights
     * past NACRE_MAX_LIGHTS, an orthographic camera), one per line; "" when nothing was. */
    char notes[512];
} nacre_scene;

/* Parse a scene file and load every mesh, material and texture it names. On failure *out is
 * NULL and err holds "file:line:col: message" (the scene file's, or the material's). */
nacre_result nacre_scene_load(const char *path, nacre_scene **out, nacre_error *err);
/* Same, from memory; `name` is used in messages and base_dir resolves paths. */
nacre_result nacre_scene_parse(const char *text, size_t len, const char *name, const char *base_dir,
                               nacre_scene **out, nacre_error *err);
/* A scene of one object: `material` on `mesh` (both copied). */
nacre_result nacre_scene_from_object(const nacre_material *material, const nacre_mesh *mesh, nacre_scene **out,
                                     nacre_error *err);
void nacre_scene_destroy(nacre_scene *s);
/* The light-map side for a world area (m^2) at `density` texels per metre: the power of two
 * nearest to sqrt(area) x density, clamped to [NACRE_SCENE_LIGHTMAP_MIN, NACRE_SCENE_LIGHTMAP_MAX]. */
int nacre_lightmap_side(double area_m2, double density);
/* Fits the light maps of the objects at the default density (texel_budget, lighting
 * "lightmap") to a width x height picture: their density is lowered by one factor, in steps of
 * 2^(1/4), until their texels together are at most NACRE_SCENE_TEXELS_PER_PIXEL x width x
 * height (or each is at the minimum side); each material's lightmap_size and texel_density
 * follow. Objects with a density of their own or the scene file's keep it. Returns the density
 * the fitted objects got (the default when they fit already). */
float nacre_scene_fit_lightmaps(nacre_scene *s, int width, int height);
/* The light-map side of a mesh shown alone in a width x height picture (nacre render MATERIAL
 * --mesh FILE): the default density on its area, fitted to the same budget. */
int nacre_mesh_lightmap_size(const nacre_mesh *m, int width, int height);
/* True when `path` names a scene file: its top-level object has the key "nacre_scene" (the
 * whole file is read and parsed, so its length and comments do not matter; a file that does not
 * parse is scanned for the key among its top-level members). */
bool nacre_scene_file_is_scene(const char *path);
/* The object under pixel (x, y) (pixel units, row 0 at the top) of a width x height frame seen by
 * `cam` (as nacre_camera_eval places it for the scene's bounds): the nearest triangle hit by the
 * pixel's ray, on the CPU. -1 when the ray hits nothing. */
int nacre_scene_pick(const nacre_scene *s, const nacre_camera *cam, int width, int height, float x, float y);
/* A few lines for `nacre check SCENE`: objects, meshes, materials, light-map UV sources, lights
 * and camera. Returns chars written (like snprintf). */
int nacre_scene_summary(const nacre_scene *s, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
