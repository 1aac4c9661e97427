/* nacre/mesh.h - triangle meshes: built-in shapes and glTF 2.0 files.
 *
 * Every mesh has positions (metres), normals, UV0 and tangents (xyz + handedness w; generated
 * per triangle and averaged when the source has none). Each vertex also carries its UV density
 * as metres per UV unit along u and along v (|dP/du|, |dP/dv|), which converts depths in metres
 * to UV offsets. `uv_density_uniform` says whether that density is the same everywhere (within
 * 1%), in which case the light-map blur needs no stretch map.
 */
#ifndef NACRE_MESH_H
#define NACRE_MESH_H

#include <stdbool.h>
#include <stdint.h>

#include "nacre/result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct nacre_vertex {
    float position[3];
    float normal[3];
    float uv[2];
    float tangent[4];    /* xyz unit tangent along +u, w = +-1: bitangent = w * cross(n, t) points
                            along -v ("up" in the image, v = 0 is its top row; glTF/MikkTSpace),
                            so tangent-space offset (x, y) moves UV by (x / du, -y / dv) */
    float uv_density[2]; /* metres per UV unit along u and v */
} nacre_vertex;

typedef struct nacre_mesh {
    char *name;
    nacre_vertex *vertices;
    uint32_t vertex_count;
    uint32_t *indices;       /* triangle list */
    uint32_t index_count;
    float bounds_min[3], bounds_max[3];
    bool uv_density_uniform;
    float uv_density_mean[2]; /* area-weighted mean metres per UV unit */
} nacre_mesh;

/* "sphere", "plane", "cube" (with UV seams) or "heart"; else NACRE_ERROR_INVALID_ARGUMENT. */
nacre_result nacre_mesh_create_builtin(const char *name, nacre_mesh **out, nacre_error *err);
/* A .gltf or .glb file: all triangle primitives of all meshes, node transforms applied. */
nacre_result nacre_mesh_load(const char *path, nacre_mesh **out, nacre_error *err);
void nacre_mesh_destroy(nacre_mesh *m);
/* True for the names nacre_mesh_create_builtin accepts. */
bool nacre_mesh_is_builtin(const char *name);

#ifdef __cplusplus
}
#endif
#endif
