/* mesh_build.h - internal: meshes made from arrays under a transform, for scenes (mesh.c,
 * mesh_xform.c). The transform is applied before the mesh is finished, so normals, tangents,
 * UV density, bounds and the light-map UV are those of the placed mesh (world metres). */
#ifndef NACRE_MESH_BUILD_H
#define NACRE_MESH_BUILD_H

#include <stdbool.h>

#include "io.h"
#include "nacre/mesh.h"

/* A mesh from the io arrays (copied): `name` is the mesh's, `label` starts its messages. xform:
 * column-major 4x4 with a positive determinant, or NULL for none. */
nacre_result nacre_mesh_from_io(const char *name, const char *label, const nacre_io_mesh *io, const double *xform,
                                nacre_mesh **out, nacre_error *err);
/* mesh_uvgen.c: UV0 for the triangles whose vertices are `missing` (1 per vertex; a primitive
 * without TEXCOORD_0): each projected onto the axis plane its normal faces most, one UV unit per
 * the largest extent of those triangles, vertices split where two faces meet; sets uv0_generated.
 * On an unfinished, placed mesh; may add vertices, and then extends *uv1 (TEXCOORD_1, 2 floats a
 * vertex, malloc'd; *uv1 may be NULL) to match. */
nacre_result nacre_mesh_project_uv0(nacre_mesh *m, const uint8_t *missing, float **uv1, const char *label,
                                    nacre_error *err);
/* A built-in shape (nacre_mesh_create_builtin) under xform. */
nacre_result nacre_mesh_builtin_xform(const char *name, const double *xform, nacre_mesh **out, nacre_error *err);
/* Total triangle area, square metres. */
double nacre_mesh_area(const nacre_mesh *m);

/* mesh_xform.c: positions by xform, normals by its inverse transpose, tangents' xyz by its upper
 * 3x3 (both renormalised), in place on an unfinished mesh. */
void nacre_mesh_apply_xform(nacre_mesh *m, const double xform[16]);
/* One vertex's position, normal and tangent as nacre_mesh_apply_xform places them (the tangent's
 * w flipped by a mirror); returns the determinant of xform's upper 3x3. */
double nacre_xform_vertex(const double xform[16], float position[3], float normal[3], float tangent[4]);

#endif
