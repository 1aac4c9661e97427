/* Internal: the C++ island. OpenImageIO and tinygltf behind plain C calls.
 * All return 0 on success, or -1 with a message in err (size errlen). */
#ifndef NACRE_IO_H
#define NACRE_IO_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Header only: size and channel count; fails with OpenImageIO's reason when unreadable. */
int nacre_io_image_info(const char *path, int *width, int *height, int *channels, char *err,
                        size_t errlen);

/* Reads the first subimage as 8-bit RGBA (grey -> rgb, missing alpha -> 255), resized with a
 * good filter to want_w x want_h when those are > 0 and differ. Caller frees *out with free(). */
int nacre_io_image_load_rgba8(const char *path, int want_w, int want_h, uint8_t **out, int *out_w,
                              int *out_h, char *err, size_t errlen);

/* The same two from encoded bytes in memory (a PNG or JPEG embedded in a glTF file: a .glb buffer
 * view or a data URI); `name` stands for the file in messages (NULL: "embedded image"). The
 * bytes are not kept. */
int nacre_io_image_info_mem(const void *data, size_t size, const char *name, int *width, int *height,
                            int *channels, char *err, size_t errlen);
int nacre_io_image_load_rgba8_mem(const void *data, size_t size, const char *name, int want_w, int want_h,
                                  uint8_t **out, int *out_w, int *out_h, char *err, size_t errlen);

/* Reads as float RGBA with no colour conversion (values as stored). */
int nacre_io_image_load_rgbaf(const char *path, float **out, int *out_w, int *out_h, int *channels,
                              char *err, size_t errlen);

/* As above, and *is_float (may be NULL) says whether the file stores floating-point samples
 * (EXR, float TIFF) rather than 8/16-bit integers, which nacre treats as sRGB-encoded. Output is
 * always 4 floats per pixel; *channels is the file's own channel count. */
int nacre_io_image_load_rgbaf_ex(const char *path, float **out, int *out_w, int *out_h,
                                 int *channels, int *is_float, char *err, size_t errlen);

/* Writes float RGBA (linear) atomically: temp file + rename. 8-bit formats get sRGB encoding. */
int nacre_io_image_write_rgbaf(const char *path, int w, int h, const float *rgba, char *err,
                               size_t errlen);

typedef struct nacre_io_mesh {
    float *positions; /* 3 per vertex */
    float *normals;   /* 3 per vertex: the file's, or flat ones where it has none */
    float *uvs;       /* 2 per vertex (UV0; 0 where uv0_missing) */
    float *uvs1;      /* 2 per vertex (TEXCOORD_1, for light maps), NaN on the vertices of primitives
                         without it; NULL when no primitive has it */
    float *tangents;  /* 4 per vertex, or NULL */
    float *colors;    /* 4 per vertex (COLOR_0, linear RGBA, 1 where a primitive has none), or NULL */
    uint8_t *uv0_missing; /* 1 per vertex: 1 where its primitive had no TEXCOORD_0; NULL when all had it */
    uint32_t vertex_count;
    uint32_t *indices;
    uint32_t index_count;
} nacre_io_mesh;

/* All triangle primitives, node transforms applied, merged into one list. */
int nacre_io_gltf_load(const char *path, nacre_io_mesh *out, char *err, size_t errlen);
void nacre_io_mesh_free(nacre_io_mesh *m);

/* ---- a glTF file's animations (gltf_rig.cpp): the file kept open, its clips' channels read and
 * checked, and the merged mesh of nacre_io_gltf_load rebuilt under any pose of its nodes. */

enum { NACRE_IO_PATH_TRANSLATION = 0, NACRE_IO_PATH_ROTATION, NACRE_IO_PATH_SCALE, NACRE_IO_PATH_WEIGHTS };
enum { NACRE_IO_INTERP_LINEAR = 0, NACRE_IO_INTERP_STEP, NACRE_IO_INTERP_CUBICSPLINE };

typedef struct nacre_io_gltf_channel {
    int node, path, interpolation;
    uint32_t key_count;   /* >= 1, times strictly increasing */
    uint32_t comps;       /* numbers per value: 3, 4 (x y z w), or the node's morph weight count */
    float *times;         /* key_count, seconds */
    float *values;        /* key_count x comps; CUBICSPLINE: key_count x (in-tangent, value, out-tangent) x comps */
} nacre_io_gltf_channel;

typedef struct nacre_io_gltf_clip {
    char *name;           /* "" when the file gives none */
    nacre_io_gltf_channel *channels;
    uint32_t channel_count;
    float start, end;     /* the first and last key of its channels, seconds */
} nacre_io_gltf_clip;

/* A node's local pose: translation, rotation (unit quaternion x y z w), scale and morph weights. */
typedef struct nacre_io_gltf_node_pose {
    int has_matrix;       /* the file gives a matrix: not animatable, t r s unused */
    float t[3], r[4], s[3];
    float *weights;       /* weight_count: its mesh's morph targets (0 for a node without a mesh) */
    uint32_t weight_count;
} nacre_io_gltf_node_pose;

enum { NACRE_IO_ALL_MATERIALS = -2 }; /* a rig of the whole file; else of one material's primitives (-1: none) */

typedef struct nacre_io_gltf_rig {
    void *model;          /* the file, owned */
    int material;         /* NACRE_IO_ALL_MATERIALS, or the scene loader's group of that glTF material */
    uint32_t node_count;
    nacre_io_gltf_node_pose *rest; /* the file's own pose, per node (its weights as deform_for reads them) */
    nacre_io_gltf_clip *clips;
    uint32_t clip_count;
    uint32_t vertex_count, index_count; /* of the merged mesh in the default pose */
} nacre_io_gltf_rig;

int nacre_io_gltf_rig_load(const char *path, nacre_io_gltf_rig *out, char *err, size_t errlen);
/* The same for the triangles of one glTF material (-1: the primitives without one), in the order
 * nacre_io_gltf_scene_load groups them: a scene's object. */
int nacre_io_gltf_rig_load_group(const char *path, int material, nacre_io_gltf_rig *out, char *err, size_t errlen);
/* The merged mesh of nacre_io_gltf_load (or the rig's group), every node in `pose` (node_count of them): the same
 * vertices and triangles in the same order, or an error where the pose hides or shows a
 * primitive (a zero scale) and so changes them. */
int nacre_io_gltf_rig_pose(const nacre_io_gltf_rig *rig, const nacre_io_gltf_node_pose *pose, nacre_io_mesh *out,
                           char *err, size_t errlen);
void nacre_io_gltf_rig_free(nacre_io_gltf_rig *rig);

/* The rig as the GPU skin pass poses it (gltf_rig_gpu.cpp): per vertex of the merged mesh its
 * attributes before morphs and skin (in its primitive's space), its morph deltas and its matrix
 * blend, so that a frame needs only a palette of matrices and the morph weights. A vertex's blend
 * is up to 4 palette slots with weights summing to 1: its joints (weights normalised) where its
 * node has a skin, else the node's world matrix; slot 0 is the identity (a skinned vertex without
 * weights). Positions: the blend times (P + sum of weight x delta); normals: the blend's cofactor
 * (times the sign of its determinant where not skinned) times N, normalised, or the face's normal
 * where the file has none (FLAT: the normal of corners face[0..2] as posed); tangents: the
 * blend's 3x3 times T, normalised, w its sign (flipped by a mirroring node). */
enum { NACRE_IO_RIG_SKINNED = 1, NACRE_IO_RIG_FLAT = 2 };

typedef struct nacre_io_gltf_rig_vertex {
    float p[3], n[3], t[4];
    uint32_t slot[4];
    float weight[4];
    uint32_t delta_first, delta_count; /* its deltas, target k at delta_first + k */
    uint32_t weight_first;             /* its instance's first morph weight */
    uint32_t flags;                    /* NACRE_IO_RIG_* */
    uint32_t face[3];                  /* FLAT: the face's corners (merged vertices, file order) */
} nacre_io_gltf_rig_vertex;

typedef struct nacre_io_gltf_rig_delta {
    float p[3], n[3], t[3];
} nacre_io_gltf_rig_delta;

typedef struct nacre_io_gltf_rig_gpu {
    nacre_io_gltf_rig_vertex *vertices; /* vertex_count of the rig */
    nacre_io_gltf_rig_delta *deltas;
    uint32_t vertex_count, delta_count;
    uint32_t slot_count, weight_count;  /* the palette's matrices (slot 0 included) and weights */
    int tangents;                       /* every primitive has TANGENT (the io mesh's tangents) */
    uint8_t *hidden;                    /* per mesh instance of the walk: no vertices (a zero scale) */
    uint32_t instance_count;
} nacre_io_gltf_rig_gpu;

/* Fails (with the reason) where a vertex has more than 4 joints of non-zero weight. */
int nacre_io_gltf_rig_gpu_build(const nacre_io_gltf_rig *rig, nacre_io_gltf_rig_gpu *out, char *err, size_t errlen);
/* The palette of `pose`: slot_count column-major matrices (16 floats each) and weight_count
 * morph weights; fails where the pose hides or shows a mesh instance (as nacre_io_gltf_rig_pose). */
int nacre_io_gltf_rig_palette(const nacre_io_gltf_rig *rig, const nacre_io_gltf_rig_gpu *gpu,
                              const nacre_io_gltf_node_pose *pose, float *matrices, float *weights, char *err,
                              size_t errlen);
void nacre_io_gltf_rig_gpu_free(nacre_io_gltf_rig_gpu *g);

/* ---- a glTF file as a scene (gltf_scene.cpp): triangles grouped by material, the materials'
 * PBR values and textures, KHR_lights_punctual lights and the first camera. */

/* One textureInfo of a material. */
typedef struct nacre_io_gltf_texture {
    int present;          /* the material has this texture */
    int texture, image;   /* indices in the file, for messages */
    char *path;           /* an external image, resolved against the glTF file's directory; or NULL */
    unsigned char *data;  /* the encoded bytes (PNG, JPEG) of an embedded image (data URI, buffer view) */
    size_t size;
    int texcoord;         /* the TEXCOORD set it reads (KHR_texture_transform's own texCoord wins) */
    int has_transform;    /* KHR_texture_transform */
    int wrap_s, wrap_t;   /* the sampler's glTF wrap modes: 33071 clamp, 33648 mirrored repeat, 10497 repeat
                             (the default, also without a sampler) */
    int mag_filter, min_filter; /* the sampler's glTF filters (9728 nearest, 9729 linear, 9984-9987 the
                             mipmap ones), -1 where the file leaves them to the renderer */
    float offset[2], rotation, scale[2];
} nacre_io_gltf_texture;

typedef struct nacre_io_gltf_material {
    char *name;           /* "" when the file gives none */
    float base_color[4];  /* baseColorFactor (linear) */
    nacre_io_gltf_texture base_color_texture, normal_texture;
    float normal_scale;
    float metallic, roughness; /* metallicFactor, roughnessFactor */
    nacre_io_gltf_texture metallic_roughness_texture, occlusion_texture, emissive_texture;
    float occlusion_strength; /* occlusionTexture's strength */
    float emissive[3];    /* emissiveFactor times KHR_materials_emissive_strength (linear) */
    char *layered;        /* NACRE_materials_layered "material", resolved against the glTF's directory */
} nacre_io_gltf_material;

typedef struct nacre_io_gltf_group {
    int material;         /* index into materials; -1 for primitives without a material */
    nacre_io_mesh mesh;   /* node transforms applied */
} nacre_io_gltf_group;

enum { NACRE_IO_LIGHT_DIRECTIONAL = 0, NACRE_IO_LIGHT_POINT = 1, NACRE_IO_LIGHT_SPOT = 2 };

typedef struct nacre_io_gltf_light {
    int type;
    float position[3];    /* world, from the node */
    float direction[3];   /* towards the light: the node's +Z (the light shines down -Z) */
    float color[3];       /* linear */
    float intensity;      /* lux (directional) or candela (point, spot), as the file gives it */
} nacre_io_gltf_light;

typedef struct nacre_io_gltf_scene {
    nacre_io_gltf_group *groups;
    uint32_t group_count;
    nacre_io_gltf_material *materials;
    uint32_t material_count;
    nacre_io_gltf_light *lights; /* of the scene's nodes, in node order */
    uint32_t light_count;
    int has_camera;              /* the first perspective camera of the scene's nodes */
    float camera_eye[3], camera_at[3], camera_yfov_deg;
    int orthographic_cameras;    /* orthographic cameras passed over */
} nacre_io_gltf_scene;

int nacre_io_gltf_scene_load(const char *path, nacre_io_gltf_scene *out, char *err, size_t errlen);
void nacre_io_gltf_scene_free(nacre_io_gltf_scene *s);

#ifdef __cplusplus
}
#endif
#endif
