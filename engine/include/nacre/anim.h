/* nacre/anim.h - glTF animations played on a mesh loaded from the same file.
 *
 * nacre_mesh_load shows a file in its default pose: morph targets at the node's (else the mesh's)
 * weights, skins with their joints at the joints' node transforms as the file gives them (not the
 * first frame of an animation). An animation (a clip: the file's animations[i]) moves node
 * translations, rotations, scales and morph weights; nacre_anim_pose samples every channel at a
 * time (LINEAR, STEP, CUBICSPLINE as glTF 2.0 defines them), rebuilds the file's triangles in that
 * pose on the CPU and writes the mesh's positions, normals and tangents in place, the light-map
 * skirts carried with the triangles they extend. UVs, the light-map UVs and their densities stay
 * those of the rest pose (the light maps' layout is made once), as do the bounds (the camera
 * keeps its fit). Hand the vertices to nacre_renderer_update_object_vertices: the object's light
 * maps then recompute on the next frame. Or leave the posing to the GPU: nacre_renderer_attach_anim
 * and nacre_renderer_pose_object (nacre/nacre.h) give the same vertices from a compute pass, the
 * CPU computing only the frame's matrices and morph weights; nacre_anim_pose stays the reference. */
#ifndef NACRE_ANIM_H
#define NACRE_ANIM_H

#include <stdint.h>

#include "nacre/mesh.h"
#include "nacre/result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct nacre_anim nacre_anim;

/* The animations of the .gltf/.glb file at `path`, for `mesh`, which nacre_mesh_load made from
 * it (its triangles are matched to the file's; another mesh is refused). A file without
 * animations loads with no clips. */
nacre_result nacre_anim_load(const char *path, const nacre_mesh *mesh, nacre_anim **out, nacre_error *err);
/* A scene object's animation (nacre/scene.h): the triangles of the file's glTF material
 * `material` (-1: the primitives without one; -2: every triangle, as nacre_anim_load), grouped as
 * the scene loader groups them, each pose placed by `placement` (column-major 4x4, the object's
 * placement in the scene; NULL: none). */
nacre_result nacre_anim_load_part(const char *path, const nacre_mesh *mesh, int material, const double placement[16],
                                  nacre_anim **out, nacre_error *err);
/* Frees it, or (attached to a renderer's object: nacre_renderer_attach_anim keeps a hold) lets
 * go of the caller's hold, the renderer freeing it when it no longer needs it. */
void nacre_anim_destroy(nacre_anim *a);
uint32_t nacre_anim_clip_count(const nacre_anim *a);
/* The clip's name ("" when the file gives none) and its span in seconds (its first and last key). */
const char *nacre_anim_clip_name(const nacre_anim *a, uint32_t clip);
double nacre_anim_clip_start(const nacre_anim *a, uint32_t clip);
double nacre_anim_clip_end(const nacre_anim *a, uint32_t clip);
/* `mesh` (the one given to nacre_anim_load) posed at t seconds of clip `clip`, in place. */
nacre_result nacre_anim_pose(nacre_anim *a, uint32_t clip, double t, nacre_mesh *mesh, nacre_error *err);

#ifdef __cplusplus
}
#endif
#endif
