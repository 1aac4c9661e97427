/* nacre/material.h - material files: parse, validate, describe.
 *
 * A material is a stack of 1..NACRE_MAX_LAYERS parallel layers; layer 0 is the outer surface.
 * The file format is documented in docs/materials.md. Loading a material parses the JSON (with
 * comments), checks every key, type and range, resolves texture paths relative to the material
 * file and checks each texture can be opened. Every failure is reported as
 * "file:line:col: message" in the nacre_error the caller passes.
 *
 * Lengths (depths, view falloff depth) are stored here in metres, converted from the file's unit;
 * their limit (1e6) is in that unit. Meshes are in metres too (glTF's unit; the built-in meshes
 * are about 0.1 m across).
 */
#ifndef NACRE_MATERIAL_H
#define NACRE_MATERIAL_H

#include <stdbool.h>
#include <stddef.h>

#include "nacre/result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Build constant; the GPU code is written for any count up to this. */
#define NACRE_MAX_LAYERS 64
#define NACRE_MAX_TAPS 64

typedef enum nacre_lighting {
    NACRE_LIGHTING_LIGHTMAP = 0,       /* texture-space light maps propagated down the layers */
    NACRE_LIGHTING_NORMAL_TAPS = 1,    /* inner lighting from Poisson taps of the outer normal map */
    NACRE_LIGHTING_BLURRED_NORMAL = 2, /* inner lighting from a coarse mip of the outer normal map */
    NACRE_LIGHTING_COUNT
} nacre_lighting;

/* How the light blur grows with depth (docs/technique.md, section 3). */
typedef enum nacre_blur_law {
    NACRE_BLUR_LAW_GAP = 0,   /* the talk's: gap k blurs the light by b beta_k d_k, discs composed,
                               * so n slices of one gap blur it by 1/sqrt(n) of the whole */
    NACRE_BLUR_LAW_DEPTH = 1, /* the light at depth z has spread b z, however the stack is sliced:
                               * gap k blurs by b beta_k sqrt(z_k^2 - z_(k-1)^2) */
    NACRE_BLUR_LAW_COUNT
} nacre_blur_law;

/* How a light map is propagated to the layer below (docs/technique.md, section 4). */
typedef enum nacre_propagation {
    NACRE_PROPAGATION_DISC = 0,     /* the talk's: one Poisson disc of the radius per step */
    NACRE_PROPAGATION_GAUSSIAN = 1, /* a separable Gaussian of the disc's variance (sigma = r/2
                                     * per axis): two 1D passes through a temporary map */
    NACRE_PROPAGATION_PYRAMID = 2,  /* the same Gaussian read from a prefiltered pyramid of the
                                     * shadowed map at the level of its variance: a cost per
                                     * step that does not grow with the radius */
    NACRE_PROPAGATION_COUNT
} nacre_propagation;

/* How an inner layer's base (and opacity) map is blurred in the composite (docs/technique.md,
 * section 5.2). */
typedef enum nacre_base_blur {
    NACRE_BASE_BLUR_TAPS = 0,    /* the talk's: the centre and `taps` Poisson taps over the disc */
    NACRE_BASE_BLUR_PYRAMID = 1, /* a Gaussian of the disc's variance (sigma = r/2 per axis) read
                                  * from a pyramid built when the material loads: one trilinear
                                  * read, a few along a stretched axis, whatever the radius */
    NACRE_BASE_BLUR_COUNT
} nacre_base_blur;

/* The outer surface's highlight (material "specular" "model"). */
typedef enum nacre_specular_model {
    NACRE_SPECULAR_BLINN_PHONG = 0, /* strength x (N.H)^power, on when strength > 0 */
    NACRE_SPECULAR_GGX = 1,         /* glTF's metallic-roughness: GGX, Smith, Schlick; always on */
    NACRE_SPECULAR_MODEL_COUNT
} nacre_specular_model;

/* How a layer's maps are read outside [0, 1] (material "wrap_u", "wrap_v"; glTF's wrapS, wrapT). */
typedef enum nacre_wrap {
    NACRE_WRAP_REPEAT = 0, /* the map tiles (default) */
    NACRE_WRAP_CLAMP = 1,  /* the edge texels continue */
    NACRE_WRAP_MIRROR = 2, /* the map tiles mirrored every other time */
    NACRE_WRAP_COUNT
} nacre_wrap;

/* A layer's magnification (material "filter"; glTF's magFilter). */
typedef enum nacre_filter {
    NACRE_FILTER_LINEAR = 0,  /* bilinear (default) */
    NACRE_FILTER_NEAREST = 1, /* the nearest texel: hard texel edges */
    NACRE_FILTER_COUNT
} nacre_filter;

/* A layer's minification (material "minify"; glTF's minFilter with or without a mipmap). */
typedef enum nacre_minify {
    NACRE_MINIFY_MIPMAPS = 0, /* the mip level the footprint needs (default) */
    NACRE_MINIFY_BASE = 1,    /* the full-size level always */
    NACRE_MINIFY_COUNT
} nacre_minify;

typedef enum nacre_source {
    NACRE_SOURCE_CONSTANT = 0, /* the constant value is used */
    NACRE_SOURCE_MAP = 1,      /* a texture file */
    NACRE_SOURCE_BASE_ALPHA = 2 /* opacity only: the alpha channel of the layer's base map */
} nacre_source;

/* Where a value came from in the material file, for error messages about it later. */
typedef struct nacre_srcloc {
    int line, col; /* 1-based; 0 when not from a file */
} nacre_srcloc;

/* The per-layer numbers are declared by their rows of nacre/material_keys.def, in its order:
 * each LAYER row of shape F1 is a float member, F3 a float[3] (r, g, b), named by its field
 * column (depth_m, base_color, opacity, ...); its doc column says what it holds. Stored as
 * nacre_material_validate expects them: colours linear (the file gives sRGB), lengths in metres,
 * coefficients per length per metre. base_color is used when base_source is CONSTANT; opacity
 * when opacity_source is CONSTANT, and it scales the map or base alpha otherwise. */
#define NACRE_LAYER_MEMBER_F1(field) float field;
#define NACRE_LAYER_MEMBER_F3(field) float field[3];
#define NACRE_LAYER_MEMBER_OWN(field)
#define NACRE_LAYER_MEMBER_NONE(field)
#define NACRE_MEMBER_TOP(shape, field)
#define NACRE_MEMBER_SPECULAR(shape, field)
#define NACRE_MEMBER_LAYER(shape, field) NACRE_LAYER_MEMBER_##shape(field)

typedef struct nacre_layer {
    char *name;                 /* may be NULL */

    nacre_source base_source;   /* CONSTANT or MAP */
    char *base_path;            /* resolved path when MAP, else NULL */
    nacre_srcloc base_loc;

    nacre_source opacity_source; /* CONSTANT, MAP or BASE_ALPHA */
    char *opacity_path;
    nacre_srcloc opacity_loc;

    char *normal_path;           /* NULL: no normal map (flat) */
    nacre_srcloc normal_loc;

    nacre_wrap wrap_u, wrap_v;   /* how the layer's maps read outside [0, 1]; default REPEAT */
    nacre_filter filter;         /* magnification; default LINEAR */
    nacre_minify minify;         /* minification; default MIPMAPS */

#define NACRE_KEY(group, key, field, type, unit, lo, hi, flags, def, shape, gpu, widget, summary, extra, doc) \
    NACRE_MEMBER_##group(shape, field)
#include "nacre/material_keys.def"
#undef NACRE_KEY
} nacre_layer;

/* X(member) for each map of the outer surface in nacre_material, for the code that walks them
 * all (freeing, copying, texture lists). */
#define NACRE_SURFACE_MAPS(X) X(metallic_roughness_path) X(occlusion_path) X(emission_path)

typedef struct nacre_material {
    char *path;                  /* the file it was read from, or NULL */
    char *name;                  /* "name" key, else the file's base name */
    int version;                 /* format version, 1 */
    nacre_lighting lighting;
    int lightmap_size;           /* texels per side; files: a power of two 16..4096, the API: 1 to
                                  * the device's limit; default 512 */
    int taps;                    /* Poisson taps: 1, 4, 8, 12, 16, 32 or 64; default 12 */
    char *units;                 /* "m", "cm", "mm" or "um"; default "mm" */
    float unit_m;                /* metres per unit */
    float specular_strength;     /* Blinn-Phong, >= 0; 0 leaves it out */
    float specular_power;        /* Blinn-Phong exponent, >= 1; default 64 */
    nacre_specular_model specular_model; /* default BLINN_PHONG */
    float specular_roughness;    /* GGX: perceptual roughness in [0, 1]; default 0.5 */
    float specular_metallic;     /* GGX: [0, 1]; default 0 */
    float emission[3];           /* unlit light of the outer surface, linear RGB; default 0 */
    float occlusion_strength;    /* [0, 1]; default 1 */
    bool vertex_color;           /* the mesh's COLOR_0 multiplies layer 0's base; default false (the
                                  * glTF fallback sets it) */
    /* The outer surface's maps, resolved paths or NULL (NACRE_SURFACE_MAPS lists them). */
    char *metallic_roughness_path; /* GGX: G x roughness, B x metallic, linear */
    char *occlusion_path;        /* R: ambient occlusion of layer 0, linear */
    char *emission_path;         /* sRGB, x emission */
    float ambient[3];            /* constant ambient light, linear RGB; default 0.03 */
    float view_falloff_m;        /* depth over which view attenuation reaches N.V; 0 = total depth */
    bool interlayer_shadowing;   /* light maps multiplied by (1 - opacity) per tap; default true */
    bool interreflection;        /* light bouncing between layers (the adding equations); default
                                  * false, the single-scattering composite */
    float blur_per_depth[3];     /* light-map blur radius per metre of depth (dimensionless), per
                                  * channel (r, g, b); default 1 */
    nacre_blur_law blur_law;     /* how that radius grows over several gaps; default GAP */
    nacre_propagation propagation; /* the light maps' blur per step; default DISC */
    nacre_base_blur base_blur;   /* the inner layers' base-map blur; default TAPS */
    float ior;                   /* index of refraction of the outer interface, [1, 3]; 0 = none,
                                  * the talk's reflect-then-mirror transmission vector (default) */
    bool fresnel;                /* dielectric Fresnel at that interface; needs ior; default false */
    int layer_count;
    nacre_layer layers[NACRE_MAX_LAYERS];
} nacre_material;

/* Parse and validate a material file. On failure *out is NULL and err holds file:line:col. The
 * result passes nacre_material_validate. */
nacre_result nacre_material_load(const char *path, nacre_material **out, nacre_error *err);
/* Same, from memory; `name` is used in messages and base_dir resolves texture paths. */
nacre_result nacre_material_parse(const char *text, size_t len, const char *name,
                                  const char *base_dir, nacre_material **out, nacre_error *err);
/* A material with `layers` constant layers, filled with defaults; for tests and generators. */
nacre_material *nacre_material_create_default(int layers);
void nacre_material_destroy(nacre_material *m);

/* Checks a material in memory against the key table of docs/materials.md, so materials built or
 * edited through the API hold what a file may: every range of the file format in the stored
 * space (colours linear; a length at most the file's limit in the material's own units, so
 * 1e6 mm or 1e6 m), layer 0's depth 0, the choices (lighting, taps, units with a matching
 * unit_m), layer_count 1..NACRE_MAX_LAYERS, and map sources with their paths ("base.a" needs a
 * base map). One range is wider than in files: lightmap_size may be any size from 1 (files: a
 * power of two in [16, 4096]); nacre_renderer_create also holds it to the device's limit.
 * Textures are not opened. NACRE_ERROR_INVALID_ARGUMENT with "material: ..." naming the key and
 * the member (e.g. "layer 1 depth (depth_m)") when a value is outside. */
nacre_result nacre_material_validate(const nacre_material *m, nacre_error *err);

/* Writes m as a material file at `path`, replacing it atomically (a temporary file beside it,
 * renamed over it). Texture paths are written relative to the file's directory where they can
 * be. Only a material that validates is written, and only when the parser reads the text back
 * (textures opened) equal to m; else nothing is written and err says "PATH: not saved, ...".
 * NACRE_ERROR_IO when the file cannot be written. */
nacre_result nacre_material_write(const nacre_material *m, const char *path, nacre_error *err);
/* A deep copy in memory: every member, its strings duplicated; no file is opened and nothing is
 * checked (nacre_material_validate does that without opening files). */
nacre_result nacre_material_clone(const nacre_material *m, nacre_material **out, nacre_error *err);
/* A deep copy through the file format: m as nacre_material_write would write it into directory
 * `dir`, parsed back (errors naming `name`, textures resolved against `dir`), so it is checked as
 * a file would be; the copy keeps m->path. */
nacre_result nacre_material_copy(const nacre_material *m, const char *dir, const char *name,
                                 nacre_material **out, nacre_error *err);
/* Paths as material files hold them: the directory of `path` ("." when it has none), and `path`
 * relative to directory `dir` when both resolve and share more than the root, else made
 * absolute, else as given. Both malloc'd; NULL when out of memory. */
char *nacre_material_dir(const char *path);
char *nacre_material_relative_path(const char *path, const char *dir);

/* Texture paths that name a map of the glTF material a scene object replaces (docs/scenes.md),
 * usable wherever a texture path is (base, opacity, normal, the surface's maps). They are kept as written, never
 * opened: a scene resolves them per object (nacre/scene.h, nacre_scene_object.textures). */
#define NACRE_GLTF_BASE_COLOR "gltf:baseColorTexture"
#define NACRE_GLTF_NORMAL "gltf:normalTexture"
#define NACRE_GLTF_METALLIC_ROUGHNESS "gltf:metallicRoughnessTexture" /* "specular" "metallic_roughness" */
#define NACRE_GLTF_OCCLUSION "gltf:occlusionTexture"                  /* "occlusion" */
#define NACRE_GLTF_EMISSIVE "gltf:emissiveTexture"                    /* "emission_map" */
/* True when `path` is one of the names above. */
bool nacre_material_path_is_gltf(const char *path);
/* True when a layer of m takes a map from a glTF material (it then needs a glTF scene object). */
bool nacre_material_uses_gltf(const nacre_material *m);

/* Total depth of the stack (sum of layer depths), metres. */
double nacre_material_total_depth(const nacre_material *m);
/* The light blur radius per channel (r, g, b), in metres: r[c] of the gap above layer k (0 for
 * layer 0) and R[c] accumulated down to layer k (root of the summed squares of the gaps' r), as
 * the material's blur_law makes them. Either may be NULL. */
void nacre_material_light_radii(const nacre_material *m, int k, double r[3], double R[3]);
const char *nacre_lighting_name(nacre_lighting l);
/* Whether the renderer makes light maps for m: lighting "lightmap" with an inner layer to light.
 * The outer layer is lit per pixel in every mode, so a one-layer material needs none (and its
 * mesh needs no unique light-map UV). */
bool nacre_material_uses_lightmaps(const nacre_material *m);
/* Returns false if `s` is not a lighting mode name. */
bool nacre_lighting_from_name(const char *s, nacre_lighting *out);

/* Human-readable summary for `nacre check`: layers, depths, textures, mode. Returns chars
 * written (like snprintf). */
int nacre_material_summary(const nacre_material *m, char *buf, size_t len);
/* What the scattering gap above layer k derives from its coefficients (nacre/optics.h: glow,
 * transmittance, absorption, light radius, albedo), on one line in the file's units, as
 * `nacre check` and the viewer show it beside the coefficients; 0 (buf "") for a gap without
 * sigma_s. Returns chars written (like snprintf). */
int nacre_material_gap_summary(const nacre_material *m, int k, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
