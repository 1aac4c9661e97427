/* nacre/mesh.h - triangle meshes: built-in shapes and glTF 2.0 files.
 *
 * Every mesh has positions (metres), normals, UV0 and tangents (xyz + handedness w; generated
 * per triangle and averaged when the source has none, a vertex on a mirror seam split so that
 * each side keeps its own handedness, as MikkTSpace does). Each vertex also carries its UV density
 * as metres per UV unit along u and along v (|dP/du|, |dP/dv|), which converts depths in metres
 * to UV offsets. `uv_density_uniform` says whether that density is the same everywhere (within
 * 1%), in which case the light-map blur needs no stretch map.
 *
 * Light maps need a UV set in which no two parts of the mesh share texels. Every mesh gets one,
 * chosen when it is made (`lightmap_uv`): the file's TEXCOORD_1 where it is unique; else UV0 where
 * that is unique and a light-map layout (at most 16 islands: more is a texture layout, cut for
 * painting and packed edge to edge); else an atlas of UV0's islands where there are that few and
 * they place uniquely (triangles joined across edges whose ends agree in position and UV, with the
 * same UV orientation, so mirrored halves part, and not across creases of more than 65 degrees),
 * each island scaled by the square root of its world area over its UV area, orientation kept;
 * else charts grown over the surface from its geometry (uv_chart.c: normal cones, projected onto
 * their mean plane, split until none folds over itself), which any mesh with area can have.
 * Atlases and charts are packed without overlap in the unit square with a texel floor (no piece
 * under 3 texels of the default light map, and charts given texels for the turn of their
 * normals), padded for the gutter, and get skirts (lm_index_count). Each vertex carries that
 * light-map UV beside UV0 (which the layer textures keep), its density, and the 2x2 that turns UV0
 * offsets (parallax) into light-map offsets. Vertices shared by two pieces are duplicated, so
 * these may add vertices. Only a mesh of more separate pieces than one light map holds gets
 * `lightmap_uv` NACRE_LIGHTMAP_UV_NONE, `lightmap_problem` saying why, and is refused in
 * light-map mode; the other lighting modes do not need light maps.
 */
#ifndef NACRE_MESH_H
#define NACRE_MESH_H

#include <stdbool.h>
#include <stddef.h>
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
    float lm_uv[2];      /* light-map UV; equal to uv where the light maps use UV0 */
    float lm_density[2]; /* metres per light-map UV unit along its u and v */
    float lm_from_uv[4]; /* column-major 2x2: light-map UV offset per UV0 offset (parallax):
                            identity for UV0, scale x identity in an atlas island, d(uv1)/d(uv0)
                            averaged over the vertex's triangles for TEXCOORD_1, 0 where UV0 has
                            no area */
    float color[4];      /* COLOR_0 of a glTF file (linear RGBA), 1 where it has none: it multiplies
                            the base colour of the PBR fallback */
} nacre_vertex;

typedef enum nacre_lightmap_uv {
    NACRE_LIGHTMAP_UV_UV0 = 0, /* UV0 is unique: lm_uv == uv */
    NACRE_LIGHTMAP_UV_UV1,     /* the file's TEXCOORD_1 */
    NACRE_LIGHTMAP_UV_ATLAS,   /* UV0's islands repacked */
    NACRE_LIGHTMAP_UV_CHARTS,  /* charts grown from the geometry, packed (UV0 cannot serve) */
    NACRE_LIGHTMAP_UV_NONE     /* no unique light-map UV: see lightmap_problem */
} nacre_lightmap_uv;

/* What a UV set holds, measured on a 256 x 256 grid of texels over [0,1]^2. */
typedef struct nacre_uv_report {
    bool present;
    uint32_t triangles;          /* triangles that have the set (TEXCOORD_1 may be on some primitives only) */
    float overlap;               /* of the texels the set covers, the fraction covered twice or more */
    uint32_t islands;            /* connected parts (joined as in the atlas) */
    uint32_t degenerate_islands; /* islands without UV area (all their UVs on a line or a point) */
    uint32_t outside_islands;    /* islands reaching outside [0,1]^2 (tiled UVs) */
} nacre_uv_report;

typedef struct nacre_mesh {
    char *name;
    nacre_vertex *vertices;
    uint32_t vertex_count;
    uint32_t *indices;       /* triangle list */
    uint32_t index_count;
    /* Indices index_count .. lm_index_count - 1 (when lm_index_count > index_count) are the
     * light-map skirts: strips past every border of a light-map atlas or TEXCOORD_1, their
     * attributes extrapolated, drawn only into the light maps so that border texels hold the
     * surface's own light. Their vertices follow the mesh's (and may lie past the bounds, which
     * hold the triangles); nothing else draws them. 0: none. */
    uint32_t lm_index_count;
    float bounds_min[3], bounds_max[3];
    bool uv_density_uniform;
    float uv_density_mean[2]; /* area-weighted mean metres per UV unit */
    nacre_lightmap_uv lightmap_uv;  /* which UV set the light maps use */
    nacre_uv_report uv0_report, uv1_report; /* uv1_report.present: the file has TEXCOORD_1 */
    float lightmap_overlap;         /* the light-map UV's own overlap, measured as above */
    char lightmap_problem[200];     /* why lightmap_uv is NONE; else "" */
    bool uv0_generated;             /* TEXCOORD_0 was absent: uv is a box projection (mesh_uvgen.c) for
                                       the layer maps; the light maps get charts (mesh_uv.c) */
} nacre_mesh;

/* "sphere", "plane", "cube" (with UV seams) or "heart"; else NACRE_ERROR_INVALID_ARGUMENT. */
nacre_result nacre_mesh_create_builtin(const char *name, nacre_mesh **out, nacre_error *err);
/* A .gltf or .glb file: all triangle primitives of all meshes, node transforms applied. */
nacre_result nacre_mesh_load(const char *path, nacre_mesh **out, nacre_error *err);
void nacre_mesh_destroy(nacre_mesh *m);
/* True for the names nacre_mesh_create_builtin accepts. */
bool nacre_mesh_is_builtin(const char *name);
/* False when no part of the mesh can shadow another: every vertex lies behind every face's plane
 * (convex or flat); true otherwise, and for meshes too large to check (60 M vertex-face tests). */
bool nacre_mesh_can_shadow_itself(const nacre_mesh *mesh);
/* The light-map skirts' vertices, which follow the surface's (two per skirt quad); 0 without. */
uint32_t nacre_mesh_skirt_vertex_count(const nacre_mesh *mesh);
/* "uv0", "uv1", "atlas", "charts" or "none". */
const char *nacre_lightmap_uv_name(nacre_lightmap_uv uv);
/* A few lines for `nacre check --mesh`: counts, bounds, what each UV set holds and which one the
 * light maps use (and why). Returns chars written (like snprintf). */
int nacre_mesh_summary(const nacre_mesh *m, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
