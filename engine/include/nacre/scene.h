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
/* Light-map texels per metre where a scene file or an entry sets texel_density (and at load,
 * before a picture fits them): the built-in sphere (0.1 m radius) gets a 512 x 512 light map. An
 * object's size is then the power of two nearest to sqrt(world area) x density, clamped to
 * [NACRE_SCENE_LIGHTMAP_MIN, NACRE_SCENE_LIGHTMAP_MAX]. */
#define NACRE_SCENE_TEXEL_DENSITY 1400.0f
#define NACRE_SCENE_LIGHTMAP_MIN 64
#define NACRE_SCENE_LIGHTMAP_MAX 2048
/* The picture's light maps (nacre_scene_fit_lightmaps) together hold at most this many texels x
 * layers (one light map per material layer): 128 MiB of rgba16f light maps (256 MiB where the
 * viewer stages builds and keeps the shown copy), e.g. 2048^2 of a four-layer material or 512^2
 * of a 64-layer one. */
#define NACRE_SCENE_LIGHTMAP_LAYER_TEXELS (1 << 24)

/* What fitting the light maps to a picture chose (nacre_scene_fit_lightmaps,
 * nacre_mesh_fit_lightmap). */
typedef struct nacre_lightmap_fit {
    int side;               /* the mesh's side; for a scene, the largest fitted object's */
    float texels_per_pixel; /* the median light-map texels per pixel over the fitted objects' pixels
                               of the default view at the sides chosen (nacre_texel_footprint) */
    uint32_t pixels;        /* those pixels, at the measured resolution (0: none seen) */
    float wanted;           /* the largest side the view asked for, before the caps */
    bool capped;            /* a side was held below what the view asks (NACRE_SCENE_LIGHTMAP_MAX or
                               NACRE_SCENE_LIGHTMAP_LAYER_TEXELS): the lighting is coarser than the
                               screen there */
} nacre_lightmap_fit;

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
    /* texel_density is the default (neither the entry nor the scene file sets it): the picture
     * sets its side instead (nacre_scene_fit_lightmaps). */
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
/* How fine the lighting is against the screen (issue 21 point 2): light-map texels per pixel over
 * the pixels of a width x height view whose nearest surface has light maps (a CPU raster of the
 * view, the same triangles and camera as the renderer's). A pixel's value is sqrt(|det J|) x the
 * light-map side, J the 2x2 change of light-map UV per pixel step: the side of the square of texels
 * its footprint covers; >= 1 means the light maps hold detail at least as fine as the pixels. */
typedef struct nacre_texel_footprint {
    uint32_t pixels;         /* the pixels counted */
    float p10, median, p90;  /* texels per pixel over them */
    float min_axis_median;   /* the median of J's smaller singular value x the side: texels per
                                pixel along each pixel's coarsest direction (atlas stretch, slant) */
} nacre_texel_footprint;
/* The default view of nacre render and nacre view: the orbit at yaw 0, pitch 15, fitted. */
nacre_camera nacre_default_view(void);
/* Of every object, at its material's lightmap_size (objects without light maps only hide). */
nacre_result nacre_scene_texel_footprint(const nacre_scene *s, const nacre_camera *cam, int width, int height,
                                         nacre_texel_footprint *out);
/* Of one mesh (framed by its bounds) with light maps of lightmap_size texels a side. */
nacre_result nacre_mesh_texel_footprint(const nacre_mesh *m, int lightmap_size, const nacre_camera *cam, int width,
                                        int height, nacre_texel_footprint *out);
/* Fits the light maps of the objects at the default density (texel_budget, lighting
 * "lightmap") to a width x height picture in the default view (the scene's camera, else
 * nacre_default_view): each object's side is the smallest on a quarter-octave grid (2^n times
 * 1, 1.25, 1.5 or 1.75), within [NACRE_SCENE_LIGHTMAP_MIN, NACRE_SCENE_LIGHTMAP_MAX], at which
 * the median of its pixels covers at least one light-map texel (nacre_texel_footprint); an object with fewer than 64 pixels in view
 * takes the other objects' density (texels per metre, their geometric mean). Then, while their
 * texels x layers exceed NACRE_SCENE_LIGHTMAP_LAYER_TEXELS, the costliest is lowered a grid
 * step. Each
 * material's lightmap_size and texel_density (the side over sqrt(area)) follow. Objects with a
 * density of their own or the scene file's keep it. */
nacre_lightmap_fit nacre_scene_fit_lightmaps(nacre_scene *s, int width, int height);
/* The same for one mesh of `layers` light maps shown alone (nacre render MATERIAL --mesh). */
nacre_lightmap_fit nacre_mesh_fit_lightmap(const nacre_mesh *m, int layers, int width, int height);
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
